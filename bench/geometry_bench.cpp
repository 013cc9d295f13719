// geometry_bench: whole-robot collision checks per second against scenes of
// 10, 100 and 1000 boxes, through ctamp's CollisionWorld and through a bare FCL
// loop doing the same broadphase + narrowphase work, in the same run.
#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision.h>

#include <chrono>
#include <cstdio>
#include <random>

#include "ctamp/geometry/collision_world.hpp"

using namespace ctamp::geometry;

namespace {

Isometry at(double x, double y, double z, double yaw) {
  Isometry p = Isometry::Identity();
  p.translation() << x, y, z;
  p.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return p;
}

bool bare_cb(fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, void* data) {
  fcl::CollisionRequestd req;
  fcl::CollisionResultd res;
  if (fcl::collide(a, b, req, res) > 0) {
    *static_cast<bool*>(data) = true;
    return true;
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  const int queries = argc > 1 ? std::atoi(argv[1]) : 20000;
  std::printf("%8s %14s %14s %10s %8s\n", "objects", "ctamp_chk/s", "bare_fcl_chk/s", "overhead", "hits");
  // An 8-body robot: a base box and seven arm boxes stacked in front of it.
  std::vector<RobotBody> bodies;
  bodies.push_back({0, Shape::box(0.6, 0.5, 0.3), at(0, 0, 0.15, 0), "base"});
  for (int i = 1; i < 8; ++i) bodies.push_back({i, Shape::box(0.08, 0.08, 0.15), Isometry::Identity(), "arm"});
  for (int n : {10, 100, 1000}) {
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> ux(-10, 10), uyaw(-3.14, 3.14);
    CollisionWorld w;
    w.set_robot(bodies, 8);
    fcl::DynamicAABBTreeCollisionManagerd mgr;
    std::vector<std::unique_ptr<fcl::CollisionObjectd>> objs;
    for (int i = 0; i < n; ++i) {
      const Isometry p = at(ux(rng), ux(rng), 0.25, uyaw(rng));
      w.add_object("o" + std::to_string(i), Shape::box(0.5, 0.5, 0.5), p, i % 2 == 0);
      objs.push_back(std::make_unique<fcl::CollisionObjectd>(std::make_shared<fcl::Boxd>(0.5, 0.5, 0.5),
                                                             fcl::Transform3d(p.matrix())));
      objs.back()->computeAABB();
      mgr.registerObject(objs.back().get());
    }
    mgr.setup();
    std::vector<std::unique_ptr<fcl::CollisionObjectd>> parts;
    for (const auto& b : bodies) {
      parts.push_back(std::make_unique<fcl::CollisionObjectd>(std::make_shared<fcl::Boxd>(b.shape.box_size)));
    }
    // The same random configurations for both: base pose plus a bent arm.
    std::vector<std::vector<Isometry>> configs(static_cast<std::size_t>(queries), std::vector<Isometry>(8));
    for (auto& c : configs) {
      const Isometry base = at(ux(rng), ux(rng), 0, uyaw(rng));
      c[0] = base;
      for (int i = 1; i < 8; ++i) c[i] = base * at(0.35 + 0.08 * i, 0, 0.35 + 0.05 * i, 0);
    }
    int hits_ctamp = 0, hits_bare = 0;
    auto t0 = std::chrono::steady_clock::now();
    for (const auto& c : configs) hits_ctamp += w.robot_in_collision(c, CheckMode::kAll);
    auto t1 = std::chrono::steady_clock::now();
    for (const auto& c : configs) {
      bool hit = false;
      for (std::size_t b = 0; b < parts.size() && !hit; ++b) {
        parts[b]->setTransform(fcl::Transform3d((c[bodies[b].link] * bodies[b].origin).matrix()));
        parts[b]->computeAABB();
        mgr.collide(parts[b].get(), &hit, &bare_cb);
      }
      hits_bare += hit;
    }
    auto t2 = std::chrono::steady_clock::now();
    const double ours = queries / std::chrono::duration<double>(t1 - t0).count();
    const double bare = queries / std::chrono::duration<double>(t2 - t1).count();
    std::printf("%8d %14.0f %14.0f %9.2fx %8d%s\n", n, ours, bare, bare / ours, hits_ctamp,
                hits_ctamp == hits_bare ? "" : " (MISMATCH with bare FCL)");
  }
  return 0;
}
