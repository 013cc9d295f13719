#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

#include "ctamp/geometry/collision_world.hpp"

using namespace ctamp::geometry;

namespace {

Isometry at(double x, double y, double z, double yaw = 0.0) {
  Isometry p = Isometry::Identity();
  p.translation() << x, y, z;
  p.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return p;
}

// An ASCII STL of an axis-aligned cube of side `side` centred at the origin.
std::string write_cube_stl(const std::string& name, double side, const Eigen::Vector3d& centre = Eigen::Vector3d::Zero()) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream out(path);
  const double h = side / 2;
  double v[8][3] = {{-h, -h, -h}, {h, -h, -h}, {h, h, -h}, {-h, h, -h},
                    {-h, -h, h},  {h, -h, h},  {h, h, h},  {-h, h, h}};
  for (auto& p : v) {
    for (int k = 0; k < 3; ++k) p[k] += centre[k];
  }
  const int f[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                        {2, 3, 7}, {2, 7, 6}, {1, 2, 6}, {1, 6, 5}, {0, 4, 7}, {0, 7, 3}};
  out << "solid cube\n";
  for (const auto& t : f) {
    out << " facet normal 0 0 0\n  outer loop\n";
    for (int k = 0; k < 3; ++k) out << "   vertex " << v[t[k]][0] << " " << v[t[k]][1] << " " << v[t[k]][2] << "\n";
    out << "  endloop\n endfacet\n";
  }
  out << "endsolid cube\n";
  return path;
}

// A one-link "robot": a 0.2 m cube on link 0.
CollisionWorld world_with_cube_robot() {
  CollisionWorld w;
  w.set_robot({RobotBody{0, Shape::box(0.2, 0.2, 0.2), Isometry::Identity(), "body"}}, 1);
  return w;
}

}  // namespace

TEST(Shapes, RejectNonPositiveSizes) {
  EXPECT_THROW(Shape::box(0.1, 0.0, 0.1), GeometryError);
  EXPECT_THROW(Shape::cylinder(-1, 1), GeometryError);
  EXPECT_THROW(Shape::sphere(std::nan("")), GeometryError);
  EXPECT_NEAR(Shape::box(2, 2, 2).bounding_radius(), std::sqrt(3.0), 1e-12);
  EXPECT_TRUE(Shape::cylinder(0.1, 0.4).half_extents().isApprox(Eigen::Vector3d(0.1, 0.1, 0.2)));
}

TEST(Mesh, LoadsStlWithScaleAndReportsMissingFiles) {
  const std::string path = write_cube_stl("ctamp_cube.stl", 1.0);
  auto m = load_mesh(path, Eigen::Vector3d(0.5, 0.5, 0.5));
  EXPECT_EQ(m->triangles.size(), 12u);
  EXPECT_NEAR(Shape::from_mesh(m).half_extents().x(), 0.25, 1e-9);
  try {
    load_mesh("/nonexistent/part.stl");
    FAIL() << "no throw";
  } catch (const GeometryError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/part.stl"), std::string::npos);
  }
}

TEST(CollisionWorld, BoxesAtKnownDistances) {
  CollisionWorld w;
  w.add_object("a", Shape::box(1, 1, 1), at(0, 0, 0), false);
  w.add_object("b", Shape::box(1, 1, 1), at(1.5, 0, 0), true);
  EXPECT_NEAR(w.object_distance("a", "b"), 0.5, 1e-6);
  w.set_pose("b", at(0.9, 0, 0));  // overlapping after a move: AABB and manager must follow
  EXPECT_EQ(w.objects_touching("a"), std::vector<std::string>{"b"});
  EXPECT_DOUBLE_EQ(w.object_distance("a", "b"), 0.0);
  w.set_pose("b", at(0, 3, 0));
  EXPECT_TRUE(w.objects_touching("a").empty());
  EXPECT_NEAR(w.object_distance("a", "b"), 2.0, 1e-6);
  EXPECT_THROW(w.add_object("a", Shape::sphere(1), at(0, 0, 0), false), std::invalid_argument);
  EXPECT_THROW(w.set_pose("zzz", at(0, 0, 0)), std::invalid_argument);
}

TEST(CollisionWorld, MeshAgainstPrimitive) {
  CollisionWorld w;
  w.add_object("mesh", Shape::from_mesh(load_mesh(write_cube_stl("ctamp_cube2.stl", 1.0))), at(0, 0, 0), false);
  w.add_object("ball", Shape::sphere(0.2), at(0.85, 0, 0), true);
  EXPECT_TRUE(w.objects_touching("mesh").empty());
  EXPECT_NEAR(w.object_distance("mesh", "ball"), 0.15, 1e-3);
  w.set_pose("ball", at(0.6, 0, 0));  // the sphere crosses the mesh surface
  EXPECT_EQ(w.objects_touching("mesh"), std::vector<std::string>{"ball"});
}

// The key of the motion-query cache: a copy of a world prints the same; an
// object moved, resized, attached or added prints otherwise.
TEST(CollisionWorld, FingerprintTellsWorldsApart) {
  auto print = [](const CollisionWorld& w) {
    Fingerprint f;
    w.fingerprint(f);
    return f.value();
  };
  CollisionWorld w = world_with_cube_robot();
  w.add_object("crate", Shape::box(0.4, 0.4, 0.4), at(1, 0, 0), true);
  const std::uint64_t first = print(w);
  EXPECT_EQ(print(CollisionWorld(w)), first);
  CollisionWorld moved = w;
  moved.set_pose("crate", at(1.001, 0, 0));
  EXPECT_NE(print(moved), first);
  CollisionWorld bigger = world_with_cube_robot();
  bigger.add_object("crate", Shape::box(0.4, 0.4, 0.5), at(1, 0, 0), true);
  EXPECT_NE(print(bigger), first);
  CollisionWorld held = w;
  held.attach("crate", 0, {at(0.8, 0, 0)});
  EXPECT_NE(print(held), first);
  EXPECT_EQ(print(CollisionWorld(held)), print(held));
  CollisionWorld more = w;
  more.add_object("wall", Shape::box(0.1, 2, 1), at(2, 0, 0), false);
  EXPECT_NE(print(more), first);
}

TEST(CollisionWorld, StaticOnlyIgnoresMovables) {
  CollisionWorld w = world_with_cube_robot();
  w.add_object("wall", Shape::box(0.1, 2, 1), at(2, 0, 0), false);
  w.add_object("crate", Shape::box(0.4, 0.4, 0.4), at(1, 0, 0), true);
  const std::vector<Isometry> on_crate{at(1, 0, 0)}, on_wall{at(2, 0, 0)}, free_pose{at(0, 0, 0)};
  EXPECT_FALSE(w.robot_in_collision(free_pose, CheckMode::kAll));
  EXPECT_TRUE(w.robot_in_collision(on_crate, CheckMode::kAll));
  EXPECT_FALSE(w.robot_in_collision(on_crate, CheckMode::kStaticOnly));
  EXPECT_TRUE(w.robot_in_collision(on_wall, CheckMode::kStaticOnly));
  EXPECT_EQ(w.touching_movables(on_crate), std::vector<std::string>{"crate"});
  EXPECT_TRUE(w.touching_movables(on_wall).empty());
  EXPECT_NEAR(w.clearance(free_pose, CheckMode::kAll), 1.0 - 0.2 - 0.1, 1e-6);
  EXPECT_NEAR(w.clearance(free_pose, CheckMode::kStaticOnly), 2.0 - 0.05 - 0.1, 1e-6);
  EXPECT_THROW(w.robot_in_collision({}, CheckMode::kAll), std::invalid_argument);
}

TEST(CollisionWorld, OrderOfObstaclesAlongAStraightPath) {
  CollisionWorld w = world_with_cube_robot();
  // Inserted out of path order on purpose.
  w.add_object("c", Shape::box(0.2, 0.2, 0.2), at(3, 0, 0), true);
  w.add_object("a", Shape::box(0.2, 0.2, 0.2), at(1, 0, 0), true);
  w.add_object("off_path", Shape::box(0.2, 0.2, 0.2), at(2, 2, 0), true);
  w.add_object("b", Shape::box(0.2, 0.2, 0.2), at(2, 0.05, 0), true);
  auto path = [](double s, std::vector<Isometry>& poses) { poses[0] = at(4.0 * s, 0, 0); };
  const auto contacts = w.movables_along_path(path, 400);
  ASSERT_EQ(contacts.size(), 3u);
  EXPECT_EQ(contacts[0].object, "a");
  EXPECT_EQ(contacts[1].object, "b");
  EXPECT_EQ(contacts[2].object, "c");
  // First contact when the robot's front face (x + 0.1) meets the box's back face (x - 0.1).
  EXPECT_NEAR(contacts[0].s * 4.0, 0.8, 0.011);
  EXPECT_NEAR(contacts[2].s * 4.0, 2.8, 0.011);
}

TEST(CollisionWorld, AttachedObjectMovesWithTheLinkAndIsChecked) {
  CollisionWorld w;
  // Link 0 the base, link 1 the hand 0.5 m in front of it.
  w.set_robot({RobotBody{0, Shape::box(0.2, 0.2, 0.2), Isometry::Identity(), "base"},
               RobotBody{1, Shape::sphere(0.05), Isometry::Identity(), "hand"}},
              2);
  w.disable_self_collision(0, 1);
  w.add_object("cup", Shape::cylinder(0.04, 0.1), at(0.5, 0, 0.1), true);
  w.add_object("shelf", Shape::box(0.3, 0.3, 0.02), at(2, 2, 0.3), false);
  std::vector<Isometry> poses{at(0, 0, 0), at(0.5, 0, 0.1)};
  w.attach("cup", 1, poses);
  EXPECT_EQ(w.attached(), std::vector<std::string>{"cup"});
  EXPECT_TRUE(w.touching_movables(poses).empty());  // carried: not an obstacle of its carrier
  EXPECT_FALSE(w.robot_in_collision(poses, CheckMode::kAll));
  // Move the hand so that the cup (not the hand) reaches into the shelf.
  poses = {at(1.5, 2, 0), at(2.0, 2, 0.27)};
  EXPECT_TRUE(w.robot_in_collision(poses, CheckMode::kStaticOnly));
  poses = {at(1.5, 2, 0), at(2.0, 2, 0.18)};
  EXPECT_FALSE(w.robot_in_collision(poses, CheckMode::kStaticOnly));
  w.detach("cup", poses);
  EXPECT_TRUE(w.pose("cup").translation().isApprox(Eigen::Vector3d(2.0, 2, 0.18)));
  // Back in the movable set where it was put down.
  EXPECT_EQ(w.touching_movables({at(2.0, 2, 0.18), at(0, 0, 0)}), std::vector<std::string>{"cup"});
  EXPECT_THROW(w.attach("shelf", 1, poses), std::invalid_argument);
}

TEST(CollisionWorld, SelfCollisionHonoursDisabledPairs) {
  CollisionWorld w;
  w.set_robot({RobotBody{0, Shape::box(0.2, 0.2, 0.2), Isometry::Identity(), "a"},
               RobotBody{1, Shape::box(0.2, 0.2, 0.2), Isometry::Identity(), "b"},
               RobotBody{2, Shape::box(0.2, 0.2, 0.2), Isometry::Identity(), "c"}},
              3);
  const std::vector<Isometry> overlapping{at(0, 0, 0), at(0.15, 0, 0), at(3, 0, 0)};
  EXPECT_TRUE(w.robot_self_collision(overlapping));
  w.disable_self_collision(1, 0);
  EXPECT_FALSE(w.robot_self_collision(overlapping));
  EXPECT_TRUE(w.robot_self_collision({at(0, 0, 0), at(3, 0, 0), at(0.1, 0.1, 0)}));
}

// A pair proven apart skips its bodies only: what link 0 carries is still
// checked against link 1, and copies keep the rule; a disabled pair's too,
// unless the link is one the object may touch.
TEST(CollisionWorld, SkippedBodyPairStillChecksWhatTheLinkCarries) {
  CollisionWorld w;
  w.set_robot({RobotBody{0, Shape::box(0.2, 0.2, 0.2), Isometry::Identity(), "a"},
               RobotBody{1, Shape::box(0.2, 0.2, 0.2), Isometry::Identity(), "b"}},
              2);
  const std::vector<Isometry> overlapping{at(0, 0, 0), at(0.15, 0, 0)};
  w.skip_body_pair(1, 0);
  EXPECT_FALSE(w.robot_self_collision(overlapping));
  const std::vector<Isometry> apart{at(0, 0, 0), at(0.6, 0, 0)};
  w.add_object("bar", Shape::box(0.4, 0.1, 0.1), at(0.35, 0, 0), true);
  w.attach("bar", 0, apart);
  EXPECT_TRUE(w.robot_self_collision(apart));  // the bar reaches link 1
  const CollisionWorld copy = w;
  EXPECT_TRUE(copy.robot_self_collision(apart));
  EXPECT_FALSE(copy.robot_self_collision({at(0, 0, 0), at(3, 0, 0)}));
  // A disabled pair (adjacent links) too: its bodies are not checked, what
  // one carries is (a long object meets the forearm when the wrist bends).
  w.disable_self_collision(0, 1);
  EXPECT_TRUE(w.robot_self_collision(apart));
  w.detach("bar", apart);
  w.attach("bar", 0, apart, {1});  // unless the link is one it may touch
  EXPECT_FALSE(w.robot_self_collision(apart));
}

// Self collision tests two bodies' bounding capsules before the narrow phase:
// over random poses of every pair of primitive kinds, close enough that their
// boxes overlap, it agrees with the exact distance between the same shapes.
TEST(CollisionWorld, SelfCollisionCapsulesNeverHideAContact) {
  // A mesh too, long and off its origin (its capsule rounds the vertices' box).
  const Shape mesh = Shape::from_mesh(
      load_mesh(write_cube_stl("ctamp_capsule_mesh.stl", 1.0, Eigen::Vector3d(0.6, -0.5, 1.0)), Eigen::Vector3d(0.3, 0.1, 0.06)));
  const std::vector<Shape> shapes{Shape::box(0.4, 0.1, 0.05), Shape::cylinder(0.04, 0.3), Shape::sphere(0.06),
                                  Shape::box(0.1, 0.1, 0.1), mesh};
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> pos(-0.25, 0.25), ang(-M_PI, M_PI);
  auto random_pose = [&]() {
    Isometry p = Isometry::Identity();
    p.linear() = (Eigen::AngleAxisd(ang(rng), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(ang(rng), Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(ang(rng), Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
    p.translation() << pos(rng), pos(rng), pos(rng);
    return p;
  };
  int hits = 0, misses = 0;
  // The bodies' own origins are not the identity: the capsule follows them.
  const Isometry oa = at(0.01, 0.02, 0.0, 0.3), ob = at(0.0, -0.02, 0.01, -0.7);
  // Random link poses: the robot's self-collision answer against FCL's exact
  // distance between the two shapes posed alike.
  auto agree = [&](const CollisionWorld& w, const Shape& sa, const Shape& sb, const char* what) {
    for (int k = 0; k < 300; ++k) {
      const std::vector<Isometry> links{random_pose(), random_pose()};
      CollisionWorld exact;
      exact.add_object("a", sa, links[0] * oa, false);
      exact.add_object("b", sb, links[1] * ob, false);
      // FCL's distance (GJK through libccd) and its collision test (box-box
      // by separating axes) disagree near contact, by up to 4 mm between
      // boxes here; within 5 mm either answer is taken as right.
      const double d = exact.object_distance("a", "b");
      if (d > 0.0 && d < 5e-3) continue;
      const bool touching = d <= 0.0;
      EXPECT_EQ(w.robot_self_collision(links), touching) << what << ", shapes " << static_cast<int>(sa.type) << " and "
                                                         << static_cast<int>(sb.type) << ", pose " << k << ", distance " << d;
      (touching ? hits : misses) += 1;
    }
  };
  for (const Shape& sa : shapes) {
    for (const Shape& sb : shapes) {
      CollisionWorld w;
      w.set_robot({RobotBody{0, sa, oa, "a"}, RobotBody{1, sb, ob, "b"}}, 2);
      agree(w, sa, sb, "bodies");
      // The same with b an object carried by link 1 (it has no body of its own).
      CollisionWorld carrying;
      carrying.set_robot({RobotBody{0, sa, oa, "a"}}, 2);
      carrying.add_object("b", sb, ob, true);
      carrying.attach("b", 1, {Isometry::Identity(), Isometry::Identity()}, {});
      agree(carrying, sa, sb, "carried");
    }
  }
  // Both outcomes are exercised.
  EXPECT_GT(hits, 200);
  EXPECT_GT(misses, 200);
}

TEST(CollisionWorld, CopiesAreIndependentAndRemovalWorks) {
  CollisionWorld w = world_with_cube_robot();
  w.add_object("crate", Shape::box(0.4, 0.4, 0.4), at(1, 0, 0), true);
  CollisionWorld copy = w;
  copy.set_pose("crate", at(5, 5, 0));
  const std::vector<Isometry> p{at(1, 0, 0)};
  EXPECT_TRUE(w.robot_in_collision(p, CheckMode::kAll));
  EXPECT_FALSE(copy.robot_in_collision(p, CheckMode::kAll));
  w.remove_object("crate");
  EXPECT_FALSE(w.has_object("crate"));
  EXPECT_FALSE(w.robot_in_collision(p, CheckMode::kAll));
  EXPECT_TRUE(copy.has_object("crate"));
  EXPECT_EQ(copy.object_names(), std::vector<std::string>{"crate"});
  EXPECT_GT(w.stats().robot_checks, 0u);
}
