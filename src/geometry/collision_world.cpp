// The collision world on FCL 0.7. FCL stays in this file: the public header
// only knows ctamp shapes. Pitfalls handled (deps.md): user data is set on
// every object, AABBs are recomputed and the manager updated after every
// move, and broadphase callbacks call the narrow phase themselves.
#include "ctamp/geometry/collision_world.hpp"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <unordered_map>

namespace ctamp::geometry {

namespace {

using Manager = fcl::DynamicAABBTreeCollisionManagerd;
using GeomPtr = std::shared_ptr<fcl::CollisionGeometryd>;

GeomPtr make_geometry(const Shape& s) {
  switch (s.type) {
    case Shape::Type::kBox: return std::make_shared<fcl::Boxd>(s.box_size.x(), s.box_size.y(), s.box_size.z());
    case Shape::Type::kCylinder: return std::make_shared<fcl::Cylinderd>(s.radius, s.length);
    case Shape::Type::kSphere: return std::make_shared<fcl::Sphered>(s.radius);
    case Shape::Type::kMesh: {
      auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
      std::vector<fcl::Triangle> tris;
      tris.reserve(s.mesh->triangles.size());
      for (const auto& t : s.mesh->triangles) tris.emplace_back(t[0], t[1], t[2]);
      model->beginModel();
      model->addSubModel(s.mesh->vertices, tris);
      model->endModel();
      return model;
    }
  }
  throw GeometryError("unknown shape type");
}

// FCL's default libccd GJK returns distances that are off by centimetres for
// boxes; its own GJK implementation is exact on primitives.
fcl::DistanceRequestd exact_distance_request() {
  fcl::DistanceRequestd req;
  req.gjk_solver_type = fcl::GST_INDEP;
  return req;
}

// What an FCL object's user data points to.
struct Tag {
  enum class Kind { kObject, kBody } kind = Kind::kObject;
  int index = 0;  // object slot or robot body index
};

}  // namespace

struct CollisionWorld::Impl {
  struct Object {
    std::string name;
    Shape shape;
    Isometry pose = Isometry::Identity();
    bool movable = false;
    GeomPtr geom;
    std::unique_ptr<fcl::CollisionObjectd> fcl;
    Tag tag;
    int attached_link = -1;
    Isometry attach_offset = Isometry::Identity();
    // Fingerprint of `shape`, made when first asked and kept (copies too):
    // a mesh has thousands of numbers. 0: not made yet.
    std::uint64_t shape_print = 0;
    std::vector<int> touch_links;  // links a carried object may touch (fingers)
    // Its bounding capsule (as a body's), posed while it is carried: a long
    // board in the hand overlaps the base's box in most postures.
    Eigen::Vector3d cap_a = Eigen::Vector3d::Zero(), cap_b = Eigen::Vector3d::Zero();
    double cap_r = -1.0;
    mutable Eigen::Vector3d world_a = Eigen::Vector3d::Zero(), world_b = Eigen::Vector3d::Zero();
  };
  struct Body {
    RobotBody spec;
    GeomPtr geom;
    std::unique_ptr<fcl::CollisionObjectd> fcl;
    Tag tag;
    // A capsule that contains the body (radius < 0: none, an empty mesh):
    // segment ends in the body's frame, and in the world as last posed.
    Eigen::Vector3d cap_a = Eigen::Vector3d::Zero(), cap_b = Eigen::Vector3d::Zero();
    double cap_r = -1.0;
    mutable Eigen::Vector3d world_a = Eigen::Vector3d::Zero(), world_b = Eigen::Vector3d::Zero();
  };

  std::vector<std::unique_ptr<Object>> objects;  // null slots after removal
  std::unordered_map<std::string, int> by_name;
  std::vector<int> attached_slots;  // objects carried by the robot
  Manager static_mgr, movable_mgr;
  std::vector<Body> bodies;
  std::vector<RobotBody> body_specs;
  int num_links = 0;
  std::set<std::pair<int, int>> disabled;
  // Link pairs whose own bodies never meet: only body-to-body checks skip them
  // (a carried object on one of the links may still hit the other).
  std::set<std::pair<int, int>> bodies_apart;
  // Robot body pairs (indices into bodies) that self collision tests: not on
  // the same link, not disabled. Rebuilt when the robot or the exclusions change.
  mutable std::vector<std::pair<int, int>> body_pairs;
  mutable bool body_pairs_valid = false;
  std::unordered_map<const Mesh*, GeomPtr> mesh_cache;
  // A mesh's capsule walks its vertices: once per mesh, not per world copy.
  // The entry holds the mesh, so that its address is not reused for another.
  struct Capsule {
    Eigen::Vector3d a, b;
    double r;
    std::shared_ptr<const Mesh> mesh;
  };
  std::unordered_map<const Mesh*, Capsule> capsule_cache;
  mutable CollisionStats stats;

  // bounding_capsule, cached for meshes.
  void capsule_for(const Shape& s, Eigen::Vector3d& a, Eigen::Vector3d& b, double& r);

  GeomPtr geometry_for(const Shape& s) {
    if (s.type != Shape::Type::kMesh) return make_geometry(s);
    auto it = mesh_cache.find(s.mesh.get());
    if (it != mesh_cache.end()) return it->second;
    GeomPtr g = make_geometry(s);
    mesh_cache.emplace(s.mesh.get(), g);
    return g;
  }

  Object& get(const std::string& name) {
    auto it = by_name.find(name);
    if (it == by_name.end()) throw std::invalid_argument("collision world: no object named '" + name + "'");
    return *objects[it->second];
  }
  const Object& get(const std::string& name) const { return const_cast<Impl*>(this)->get(name); }

  static void place(fcl::CollisionObjectd& o, const Isometry& pose) {
    o.setTransform(fcl::Transform3d(pose.matrix()));
    o.computeAABB();
  }

  void check_poses(const std::vector<Isometry>& link_poses) const {
    if (static_cast<int>(link_poses.size()) != num_links) {
      throw std::invalid_argument("collision world: expected " + std::to_string(num_links) + " link poses, got " +
                                  std::to_string(link_poses.size()));
    }
  }

  // Puts every robot body and carried object where the link poses say.
  void pose_robot(const std::vector<Isometry>& link_poses) const {
    check_poses(link_poses);
    for (const Body& b : bodies) {
      const Isometry pose = link_poses[b.spec.link] * b.spec.origin;
      place(*b.fcl, pose);
      b.world_a = pose * b.cap_a;
      b.world_b = pose * b.cap_b;
    }
    for (int slot : attached_slots) {
      const Object& o = *objects[slot];
      const Isometry pose = link_poses[o.attached_link] * o.attach_offset;
      place(*o.fcl, pose);
      o.world_a = pose * o.cap_a;
      o.world_b = pose * o.cap_b;
    }
  }

  // Calls f on every FCL object that moves with the robot (bodies, then carried
  // objects) until f returns true; no allocation, this is the hot path.
  template <class F>
  bool any_part(F&& f) const {
    for (const Body& b : bodies) {
      if (f(b.fcl.get())) return true;
    }
    for (int slot : attached_slots) {
      if (f(objects[slot]->fcl.get())) return true;
    }
    return false;
  }

  struct HitData {
    const Impl* world = nullptr;
    bool stop_at_first = true;
    bool hit = false;
    std::vector<int> hits;  // object slots
  };

  static bool collide_cb(fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, void* raw) {
    auto* d = static_cast<HitData*>(raw);
    ++d->world->stats.pair_tests;
    fcl::CollisionRequestd req;
    fcl::CollisionResultd res;
    if (fcl::collide(a, b, req, res) == 0) return false;
    d->hit = true;
    // Whichever of the two is the world object (the manager's side); a carried
    // object is the robot's side.
    for (auto* o : {a, b}) {
      const auto* tag = static_cast<const Tag*>(o->getUserData());
      if (tag && tag->kind == Tag::Kind::kObject && d->world->objects[tag->index]->attached_link < 0) {
        d->hits.push_back(tag->index);
      }
    }
    return d->stop_at_first;
  }

  bool part_hits(fcl::CollisionObjectd* part, Manager& mgr, HitData& d) const {
    mgr.collide(part, &d, &collide_cb);
    return d.hit;
  }

  static bool distance_cb(fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, void* raw, double& dist) {
    auto* best = static_cast<double*>(raw);
    fcl::DistanceRequestd req = exact_distance_request();
    fcl::DistanceResultd res;
    const double d = fcl::distance(a, b, req, res);
    *best = std::min(*best, d < 0 ? 0.0 : d);
    dist = *best;
    return *best <= 0.0;
  }

  void add_to_manager(Object& o) {
    (o.movable ? movable_mgr : static_mgr).registerObject(o.fcl.get());
    (o.movable ? movable_mgr : static_mgr).update();
  }
  void remove_from_manager(Object& o) {
    (o.movable ? movable_mgr : static_mgr).unregisterObject(o.fcl.get());
    (o.movable ? movable_mgr : static_mgr).update();
  }
};

CollisionWorld::CollisionWorld() : impl_(std::make_unique<Impl>()) {}
CollisionWorld::~CollisionWorld() = default;
CollisionWorld::CollisionWorld(CollisionWorld&&) noexcept = default;
CollisionWorld& CollisionWorld::operator=(CollisionWorld&&) noexcept = default;

namespace {

// A capsule (segment a-b, radius r) that contains the shape, in its frame;
// meshes round their vertices' box; r < 0 for a mesh without vertices
// (no capsule: the narrow phase alone decides).
void bounding_capsule(const Shape& shape, Eigen::Vector3d& a, Eigen::Vector3d& b, double& r) {
  a.setZero();
  b.setZero();
  r = -1.0;
  switch (shape.type) {
    case Shape::Type::kCylinder:
      a.z() = -0.5 * shape.length;
      b.z() = 0.5 * shape.length;
      r = shape.radius;
      break;
    case Shape::Type::kSphere:
      r = shape.radius;
      break;
    case Shape::Type::kBox: {
      // Along the longest side, as wide as the cross-section's half diagonal.
      int k = 0;
      shape.box_size.maxCoeff(&k);
      const Eigen::Vector3d h = 0.5 * shape.box_size;
      a[k] = -h[k];
      b[k] = h[k];
      r = std::sqrt(h.squaredNorm() - h[k] * h[k]);
      break;
    }
    case Shape::Type::kMesh: {
      // Round the vertices' box in the mesh's frame, as for a box.
      if (!shape.mesh || shape.mesh->vertices.empty()) break;
      Eigen::Vector3d lo = shape.mesh->vertices.front(), hi = lo;
      for (const Eigen::Vector3d& v : shape.mesh->vertices) {
        lo = lo.cwiseMin(v);
        hi = hi.cwiseMax(v);
      }
      const Eigen::Vector3d c = 0.5 * (lo + hi), h = 0.5 * (hi - lo);
      int k = 0;
      h.maxCoeff(&k);
      a = c;
      b = c;
      a[k] -= h[k];
      b[k] += h[k];
      r = std::sqrt(h.squaredNorm() - h[k] * h[k]);
      break;
    }
  }
}

// The distance between segments p0-p1 and q0-q1 (either may be a point).
double segment_distance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& q0,
                        const Eigen::Vector3d& q1) {
  const Eigen::Vector3d d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  constexpr double kTiny = 1e-18;
  double s = 0.0, t = 0.0;
  if (a <= kTiny && e <= kTiny) return r.norm();
  if (a <= kTiny) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kTiny) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      // Parallel segments (denom 0): any s; 0 is as good as another.
      s = denom > kTiny ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return (p0 + d1 * s - (q0 + d2 * t)).norm();
}

}  // namespace

void CollisionWorld::Impl::capsule_for(const Shape& s, Eigen::Vector3d& a, Eigen::Vector3d& b, double& r) {
  if (s.type != Shape::Type::kMesh || !s.mesh) {
    bounding_capsule(s, a, b, r);
    return;
  }
  auto it = capsule_cache.find(s.mesh.get());
  if (it == capsule_cache.end()) {
    Capsule c;
    bounding_capsule(s, c.a, c.b, c.r);
    c.mesh = s.mesh;
    it = capsule_cache.emplace(s.mesh.get(), c).first;
  }
  a = it->second.a;
  b = it->second.b;
  r = it->second.r;
}

CollisionWorld::CollisionWorld(const CollisionWorld& other) : impl_(std::make_unique<Impl>()) {
  // Rebuild rather than copy FCL state: managers hold raw pointers.
  impl_->mesh_cache = other.impl_->mesh_cache;
  impl_->capsule_cache = other.impl_->capsule_cache;
  std::vector<RobotBody> bodies;
  for (const auto& b : other.impl_->bodies) bodies.push_back(b.spec);
  set_robot(bodies, other.impl_->num_links);
  impl_->disabled = other.impl_->disabled;
  impl_->bodies_apart = other.impl_->bodies_apart;
  impl_->body_pairs_valid = false;
  for (const auto& o : other.impl_->objects) {
    if (!o) continue;
    add_object(o->name, o->shape, o->pose, o->movable);
    impl_->get(o->name).shape_print = o->shape_print;
    if (o->attached_link >= 0) {
      Impl::Object& mine = impl_->get(o->name);
      impl_->remove_from_manager(mine);
      mine.attached_link = o->attached_link;
      mine.attach_offset = o->attach_offset;
      mine.touch_links = o->touch_links;
      impl_->attached_slots.push_back(mine.tag.index);
    }
  }
}

CollisionWorld& CollisionWorld::operator=(const CollisionWorld& other) {
  if (this != &other) *this = CollisionWorld(other);
  return *this;
}

void CollisionWorld::add_object(const std::string& name, const Shape& shape, const Isometry& pose, bool movable) {
  if (impl_->by_name.count(name)) throw std::invalid_argument("collision world: duplicate object name '" + name + "'");
  auto o = std::make_unique<Impl::Object>();
  o->name = name;
  o->shape = shape;
  o->pose = pose;
  o->movable = movable;
  o->geom = impl_->geometry_for(shape);
  impl_->capsule_for(shape, o->cap_a, o->cap_b, o->cap_r);
  o->fcl = std::make_unique<fcl::CollisionObjectd>(o->geom);
  o->tag = {Tag::Kind::kObject, static_cast<int>(impl_->objects.size())};
  o->fcl->setUserData(&o->tag);
  Impl::place(*o->fcl, pose);
  impl_->add_to_manager(*o);
  impl_->by_name[name] = o->tag.index;
  impl_->objects.push_back(std::move(o));
}

void CollisionWorld::remove_object(const std::string& name) {
  Impl::Object& o = impl_->get(name);
  const int slot = o.tag.index;
  if (o.attached_link < 0) {
    impl_->remove_from_manager(o);
  } else {
    auto& slots = impl_->attached_slots;
    slots.erase(std::remove(slots.begin(), slots.end(), slot), slots.end());
  }
  impl_->by_name.erase(name);
  impl_->objects[slot].reset();
}

bool CollisionWorld::has_object(const std::string& name) const { return impl_->by_name.count(name) != 0; }

void CollisionWorld::set_pose(const std::string& name, const Isometry& pose) {
  Impl::Object& o = impl_->get(name);
  if (o.attached_link >= 0) throw std::invalid_argument("collision world: '" + name + "' is attached; detach it first");
  o.pose = pose;
  Impl::place(*o.fcl, pose);
  (o.movable ? impl_->movable_mgr : impl_->static_mgr).update(o.fcl.get());
}

Isometry CollisionWorld::pose(const std::string& name) const { return impl_->get(name).pose; }
const Shape& CollisionWorld::shape(const std::string& name) const { return impl_->get(name).shape; }
bool CollisionWorld::is_movable(const std::string& name) const { return impl_->get(name).movable; }

void CollisionWorld::fingerprint(Fingerprint& f) const {
  for (std::uint64_t p : object_prints()) f.number(p);
}

std::vector<std::uint64_t> CollisionWorld::object_prints() const {
  std::vector<std::uint64_t> out;
  for (const auto& o : impl_->objects) {
    if (!o) continue;
    if (o->shape_print == 0) {
      Fingerprint print;
      print.shape(o->shape);
      o->shape_print = print.value();
    }
    Fingerprint f;
    f.text(o->name);
    f.number(o->shape_print);
    f.number(o->movable ? 1 : 0);
    f.number(o->attached_link);
    f.pose(o->attached_link >= 0 ? o->attach_offset : o->pose);  // an attached object's pose is its link's
    for (int l : o->touch_links) f.number(l);
    out.push_back(f.value());
  }
  return out;
}

std::vector<std::string> CollisionWorld::object_names() const {
  std::vector<std::string> st, mv;
  for (const auto& o : impl_->objects) {
    if (o) (o->movable ? mv : st).push_back(o->name);
  }
  st.insert(st.end(), mv.begin(), mv.end());
  return st;
}

void CollisionWorld::set_robot(std::vector<RobotBody> bodies, int num_links) {
  if (num_links < 0) throw std::invalid_argument("collision world: negative link count");
  impl_->bodies.clear();
  impl_->body_pairs_valid = false;
  impl_->num_links = num_links;
  impl_->bodies.reserve(bodies.size());
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    if (bodies[i].link < 0 || bodies[i].link >= num_links) {
      throw std::invalid_argument("collision world: robot body '" + bodies[i].name + "' names link " +
                                  std::to_string(bodies[i].link) + " of " + std::to_string(num_links));
    }
    Impl::Body b;
    b.spec = std::move(bodies[i]);
    impl_->capsule_for(b.spec.shape, b.cap_a, b.cap_b, b.cap_r);
    b.geom = impl_->geometry_for(b.spec.shape);
    b.fcl = std::make_unique<fcl::CollisionObjectd>(b.geom);
    b.tag = {Tag::Kind::kBody, static_cast<int>(i)};
    impl_->bodies.push_back(std::move(b));
  }
  // Tags live in the vector's elements: point user data at their final address.
  impl_->body_specs.clear();
  for (auto& b : impl_->bodies) {
    b.fcl->setUserData(&b.tag);
    impl_->body_specs.push_back(b.spec);
  }
}

void CollisionWorld::disable_self_collision(int a, int b) {
  impl_->disabled.insert({std::min(a, b), std::max(a, b)});
  impl_->body_pairs_valid = false;
}

void CollisionWorld::skip_body_pair(int a, int b) {
  impl_->bodies_apart.insert({std::min(a, b), std::max(a, b)});
  impl_->body_pairs_valid = false;
}

const std::vector<RobotBody>& CollisionWorld::robot_bodies() const { return impl_->body_specs; }

void CollisionWorld::attach(const std::string& name, int link, const std::vector<Isometry>& link_poses,
                            const std::vector<int>& touch_links) {
  impl_->check_poses(link_poses);
  Impl::Object& o = impl_->get(name);
  if (!o.movable) throw std::invalid_argument("collision world: cannot attach static object '" + name + "'");
  if (o.attached_link >= 0) throw std::invalid_argument("collision world: '" + name + "' is already attached");
  if (link < 0 || link >= impl_->num_links) throw std::invalid_argument("collision world: attach to unknown link");
  impl_->remove_from_manager(o);
  o.attached_link = link;
  o.attach_offset = link_poses[link].inverse() * o.pose;
  o.touch_links = touch_links;
  impl_->attached_slots.push_back(o.tag.index);
}

void CollisionWorld::detach(const std::string& name, const std::vector<Isometry>& link_poses) {
  impl_->check_poses(link_poses);
  Impl::Object& o = impl_->get(name);
  if (o.attached_link < 0) throw std::invalid_argument("collision world: '" + name + "' is not attached");
  o.pose = link_poses[o.attached_link] * o.attach_offset;
  o.attached_link = -1;
  auto& slots = impl_->attached_slots;
  slots.erase(std::remove(slots.begin(), slots.end(), o.tag.index), slots.end());
  Impl::place(*o.fcl, o.pose);
  impl_->add_to_manager(o);
}

std::pair<int, Isometry> CollisionWorld::attachment(const std::string& name) const {
  const Impl::Object& o = impl_->get(name);
  return {o.attached_link, o.attach_offset};
}

std::vector<std::string> CollisionWorld::attached() const {
  std::vector<std::string> out;
  for (const auto& o : impl_->objects) {
    if (o && o->attached_link >= 0) out.push_back(o->name);
  }
  return out;
}

bool CollisionWorld::robot_in_collision(const std::vector<Isometry>& link_poses, CheckMode mode) const {
  ++impl_->stats.robot_checks;
  impl_->pose_robot(link_poses);
  return impl_->any_part([&](fcl::CollisionObjectd* part) {
    Impl::HitData d;
    d.world = impl_.get();
    return impl_->part_hits(part, impl_->static_mgr, d) ||
           (mode == CheckMode::kAll && impl_->part_hits(part, impl_->movable_mgr, d));
  });
}

bool CollisionWorld::robot_collides(const std::vector<Isometry>& link_poses, CheckMode mode, bool check_self) const {
  // Posed once for both tests: placing every body (and its box) was a fifth
  // of a validity check in clutter when each test posed the robot itself.
  if (robot_in_collision(link_poses, mode)) return true;
  return check_self && self_collision_posed();
}

bool CollisionWorld::robot_self_collision(const std::vector<Isometry>& link_poses) const {
  impl_->pose_robot(link_poses);
  return self_collision_posed();
}

std::vector<std::pair<int, int>> CollisionWorld::self_colliding_links(const std::vector<Isometry>& link_poses) const {
  impl_->pose_robot(link_poses);
  std::vector<std::pair<int, int>> pairs;
  self_collision_posed(&pairs);
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  return pairs;
}

bool CollisionWorld::self_collision_posed(std::vector<std::pair<int, int>>* pairs) const {
  auto& bodies = impl_->bodies;
  if (!impl_->body_pairs_valid) {
    impl_->body_pairs.clear();
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      for (std::size_t j = i + 1; j < bodies.size(); ++j) {
        const int a = bodies[i].spec.link, b = bodies[j].spec.link;
        const std::pair<int, int> key{std::min(a, b), std::max(a, b)};
        if (a == b || impl_->disabled.count(key) || impl_->bodies_apart.count(key)) continue;
        impl_->body_pairs.emplace_back(static_cast<int>(i), static_cast<int>(j));
      }
    }
    impl_->body_pairs_valid = true;
  }
  auto collide = [&](fcl::CollisionObjectd* x, fcl::CollisionObjectd* y) {
    // Most pairs are far apart: their boxes (computed when posed) say so cheaply.
    if (!x->getAABB().overlap(y->getAABB())) return false;
    ++impl_->stats.pair_tests;
    fcl::CollisionRequestd req;
    fcl::CollisionResultd res;
    return fcl::collide(x, y, req, res) > 0;
  };
  // Between bodies, first their capsules: neighbours along an arm have boxes
  // that overlap in nearly every posture (a rotated cylinder's box is loose)
  // and meet in few; 3.4 narrow-phase tests per check, 1 hit in 8000, were
  // half the time of an arm query in clutter.
  // Two capsules (radius < 0: none) that do not meet: their contents cannot either.
  auto apart = [](double ra, const Eigen::Vector3d& a0, const Eigen::Vector3d& a1, double rb, const Eigen::Vector3d& b0,
                  const Eigen::Vector3d& b1) { return ra >= 0 && rb >= 0 && segment_distance(a0, a1, b0, b1) > ra + rb; };
  for (const auto& [i, j] : impl_->body_pairs) {
    const Impl::Body& x = bodies[i];
    const Impl::Body& y = bodies[j];
    if (!x.fcl->getAABB().overlap(y.fcl->getAABB())) continue;
    if (apart(x.cap_r, x.world_a, x.world_b, y.cap_r, y.world_a, y.world_b)) continue;
    if (!collide(x.fcl.get(), y.fcl.get())) continue;
    if (!pairs) return true;
    pairs->emplace_back(std::min(x.spec.link, y.spec.link), std::max(x.spec.link, y.spec.link));
  }
  if (pairs) return !pairs->empty();  // the links' own pairs only
  // A carried object belongs to its link and may touch its touch links; it
  // is checked against every other link, also those next to its own (a
  // long object meets the forearm when the wrist bends).
  const auto& slots = impl_->attached_slots;
  for (std::size_t k = 0; k < slots.size(); ++k) {
    const auto& o = *impl_->objects[slots[k]];
    auto exempt = [&](const Impl::Object& c, int link) {
      return c.attached_link == link ||
             std::find(c.touch_links.begin(), c.touch_links.end(), link) != c.touch_links.end();
    };
    for (const auto& body : bodies) {
      if (exempt(o, body.spec.link)) continue;
      if (apart(o.cap_r, o.world_a, o.world_b, body.cap_r, body.world_a, body.world_b)) continue;
      if (collide(o.fcl.get(), body.fcl.get())) return true;
    }
    for (std::size_t l = k + 1; l < slots.size(); ++l) {
      const auto& p = *impl_->objects[slots[l]];
      if (exempt(o, p.attached_link) || exempt(p, o.attached_link)) continue;
      if (apart(o.cap_r, o.world_a, o.world_b, p.cap_r, p.world_a, p.world_b)) continue;
      if (collide(o.fcl.get(), p.fcl.get())) return true;
    }
  }
  return false;
}

std::vector<RobotContact> CollisionWorld::robot_contacts(const std::vector<Isometry>& link_poses, CheckMode mode) const {
  impl_->pose_robot(link_poses);
  std::vector<RobotContact> out;
  auto hits_of = [&](fcl::CollisionObjectd* part, int link, const std::string& carried) {
    Impl::HitData d;
    d.world = impl_.get();
    d.stop_at_first = false;
    impl_->part_hits(part, impl_->static_mgr, d);
    if (mode == CheckMode::kAll) impl_->part_hits(part, impl_->movable_mgr, d);
    std::set<int> seen;
    for (int slot : d.hits)
      if (seen.insert(slot).second) out.push_back({link, carried, impl_->objects[slot]->name});
  };
  for (const Impl::Body& b : impl_->bodies) hits_of(b.fcl.get(), b.spec.link, "");
  for (int slot : impl_->attached_slots) hits_of(impl_->objects[slot]->fcl.get(), -1, impl_->objects[slot]->name);
  return out;
}

std::vector<std::string> CollisionWorld::touching_movables(const std::vector<Isometry>& link_poses) const {
  impl_->pose_robot(link_poses);
  std::set<std::string> names;
  impl_->any_part([&](fcl::CollisionObjectd* part) {
    Impl::HitData d;
    d.world = impl_.get();
    d.stop_at_first = false;
    impl_->part_hits(part, impl_->movable_mgr, d);
    for (int slot : d.hits) names.insert(impl_->objects[slot]->name);
    return false;
  });
  return {names.begin(), names.end()};
}

double CollisionWorld::clearance(const std::vector<Isometry>& link_poses, CheckMode mode) const {
  if (robot_in_collision(link_poses, mode)) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  impl_->any_part([&](fcl::CollisionObjectd* part) {
    impl_->static_mgr.distance(part, &best, &Impl::distance_cb);
    if (mode == CheckMode::kAll) impl_->movable_mgr.distance(part, &best, &Impl::distance_cb);
    return false;
  });
  return best;
}

void CollisionWorld::part_distances(const std::vector<Isometry>& link_poses, CheckMode mode,
                                    std::vector<std::pair<int, double>>& out) const {
  impl_->pose_robot(link_poses);
  out.clear();
  auto measure = [&](fcl::CollisionObjectd* part, int link) {
    double best = std::numeric_limits<double>::infinity();
    impl_->static_mgr.distance(part, &best, &Impl::distance_cb);
    if (mode == CheckMode::kAll && best > 0.0) impl_->movable_mgr.distance(part, &best, &Impl::distance_cb);
    out.emplace_back(link, best);
  };
  for (const auto& b : impl_->bodies) measure(b.fcl.get(), b.spec.link);
  for (int slot : impl_->attached_slots) measure(impl_->objects[slot]->fcl.get(), impl_->objects[slot]->attached_link);
}

std::vector<PathContact> CollisionWorld::movables_along_path(
    const std::function<void(double, std::vector<Isometry>&)>& at, int steps) const {
  if (steps < 1) throw std::invalid_argument("collision world: a path needs at least 1 step");
  std::vector<PathContact> out;
  std::set<std::string> seen;
  std::vector<Isometry> poses(static_cast<std::size_t>(impl_->num_links), Isometry::Identity());
  for (int i = 0; i <= steps; ++i) {
    const double s = static_cast<double>(i) / steps;
    at(s, poses);
    // Within one sample the order is by name: contacts at the same s are simultaneous.
    for (const std::string& n : touching_movables(poses)) {
      if (seen.insert(n).second) out.push_back({n, s});
    }
  }
  return out;
}

double CollisionWorld::object_distance(const std::string& a, const std::string& b) const {
  const Impl::Object& x = impl_->get(a);
  const Impl::Object& y = impl_->get(b);
  fcl::DistanceRequestd req = exact_distance_request();
  fcl::DistanceResultd res;
  const double d = fcl::distance(x.fcl.get(), y.fcl.get(), req, res);
  return d < 0 ? 0.0 : d;
}

double CollisionWorld::link_distance(const std::vector<Isometry>& link_poses, int a, int b) const {
  impl_->pose_robot(link_poses);
  double best = std::numeric_limits<double>::infinity();
  for (const auto& x : impl_->bodies) {
    if (x.spec.link != a) continue;
    for (const auto& y : impl_->bodies) {
      if (y.spec.link != b) continue;
      fcl::DistanceRequestd req = exact_distance_request();
      fcl::DistanceResultd res;
      best = std::min(best, std::max(0.0, fcl::distance(x.fcl.get(), y.fcl.get(), req, res)));
    }
  }
  return best;
}

std::vector<std::string> CollisionWorld::objects_touching(const std::string& name) const {
  const Impl::Object& o = impl_->get(name);
  std::set<std::string> names;
  for (Manager* mgr : {&impl_->static_mgr, &impl_->movable_mgr}) {
    Impl::HitData d;
    d.world = impl_.get();
    d.stop_at_first = false;
    mgr->collide(o.fcl.get(), &d, &Impl::collide_cb);
    for (int slot : d.hits) {
      if (slot != o.tag.index) names.insert(impl_->objects[slot]->name);
    }
  }
  return {names.begin(), names.end()};
}

const CollisionStats& CollisionWorld::stats() const { return impl_->stats; }
void CollisionWorld::reset_stats() { impl_->stats = {}; }

}  // namespace ctamp::geometry
