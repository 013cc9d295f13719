#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "ctamp/motion/base_grid.hpp"
#include "ctamp/motion/robot_motion.hpp"

using namespace ctamp;
using namespace ctamp::motion;
using geometry::CheckMode;
using geometry::Isometry;
using geometry::Shape;

namespace {

Isometry at(double x, double y, double z, double yaw = 0.0) {
  Isometry p = Isometry::Identity();
  p.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  p.translation() << x, y, z;
  return p;
}

double length(const std::vector<Eigen::Vector2d>& p) {
  double l = 0.0;
  for (std::size_t i = 0; i + 1 < p.size(); ++i) l += (p[i + 1] - p[i]).norm();
  return l;
}

}  // namespace

TEST(BaseGrid, HullAndDistanceOfARotatedBox) {
  const Footprint f = footprint_of(Shape::box(2.0, 1.0, 0.5), at(1.0, 0.0, 0.25, M_PI / 2));
  ASSERT_EQ(f.hull.size(), 4u);
  EXPECT_NEAR(f.z_min, 0.0, 1e-9);
  EXPECT_NEAR(f.z_max, 0.5, 1e-9);
  // Rotated a quarter turn: 1 m along x, 2 m along y.
  EXPECT_DOUBLE_EQ(distance_to_polygon(f.hull, {1.0, 0.9}), 0.0);
  EXPECT_NEAR(distance_to_polygon(f.hull, {2.0, 0.0}), 0.5, 1e-9);
  EXPECT_NEAR(distance_to_polygon(f.hull, {1.0, 1.5}), 0.5, 1e-9);
}

TEST(BaseGrid, ShortestPathGoesThroughTheOpeningAndIsTaut) {
  geometry::CollisionWorld w;
  // A wall at x = 0 with one opening for y in [1, 2].
  w.add_object("south", Shape::box(0.2, 4.0, 1.0), at(0, -1.0, 0.5), false);  // y in [-3, 1]
  w.add_object("north", Shape::box(0.2, 1.0, 1.0), at(0, 2.5, 0.5), false);   // y in [2, 3]
  BaseGrid::Options o;
  o.radius = 0.3;
  const BaseGrid g(w, CheckMode::kAll, -3, 3, -3, 3, o);
  const auto p = g.shortest_path({-2, 0}, {2, 0});
  ASSERT_GE(p.size(), 3u);
  EXPECT_EQ(p.front(), Eigen::Vector2d(-2, 0));
  EXPECT_EQ(p.back(), Eigen::Vector2d(2, 0));
  // Via the opening: at least the two straight legs to it, and not much more.
  const double via = 2.0 * std::hypot(2.0, 1.3);
  EXPECT_GE(length(p), via - 0.1);
  EXPECT_LE(length(p), via + 0.3);
  EXPECT_LE(p.size(), 6u);  // a few corners, not one point per cell
  for (const auto& v : p) EXPECT_TRUE(g.free(v) || (v - p.front()).norm() < 1e-9);
}

TEST(BaseGrid, ClosedWallDisconnectsAndMovablesCountOnlyInFullMode) {
  geometry::CollisionWorld w;
  w.add_object("south", Shape::box(0.2, 4.0, 1.0), at(0, -1.0, 0.5), false);
  w.add_object("north", Shape::box(0.2, 1.0, 1.0), at(0, 2.5, 0.5), false);
  w.add_object("door", Shape::box(0.2, 1.2, 1.0), at(0, 1.5, 0.5), true);
  BaseGrid::Options o;
  o.radius = 0.2;
  EXPECT_FALSE(BaseGrid(w, CheckMode::kAll, -3, 3, -3, 3, o).connected({-2, 0}, {2, 0}));
  EXPECT_TRUE(BaseGrid(w, CheckMode::kStaticOnly, -3, 3, -3, 3, o).connected({-2, 0}, {2, 0}));
  // An object above the band does not count.
  o.z_max = -0.1;
  EXPECT_TRUE(BaseGrid(w, CheckMode::kAll, -3, 3, -3, 3, o).connected({-2, 0}, {2, 0}));
}

TEST(BaseGrid, EscapeLetsARobotLeaveAStartNextToAnObstacle) {
  geometry::CollisionWorld w;
  w.add_object("post", Shape::box(0.2, 0.2, 1.0), at(0.35, 0, 0.5), false);
  BaseGrid::Options o;
  o.radius = 0.5;
  const BaseGrid g(w, CheckMode::kAll, -3, 3, -3, 3, o);
  EXPECT_FALSE(g.free({0, 0}));
  EXPECT_TRUE(g.shortest_path({0, 0}, {-2, 0}).empty());
  EXPECT_FALSE(g.shortest_path({0, 0}, {-2, 0}, 0.6).empty());
}

TEST(BaseGrid, TiltedAndMeshObjectsAreLeftOutOfTheProofGrid) {
  geometry::CollisionWorld w;
  Isometry tilted = at(0, 0, 0.5);
  tilted.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).toRotationMatrix();
  w.add_object("tilted", Shape::box(0.2, 6.0, 1.0), tilted, false);
  BaseGrid::Options o;
  o.radius = 0.2;
  EXPECT_FALSE(BaseGrid(w, CheckMode::kAll, -3, 3, -3, 3, o).connected({-2, 0}, {2, 0}));
  o.upright_primitives_only = true;
  EXPECT_TRUE(BaseGrid(w, CheckMode::kAll, -3, 3, -3, 3, o).connected({-2, 0}, {2, 0}));
}

TEST(BaseGrid, RobotBaseQueryProvesThatNoPathExists) {
  seed_motion_planning(7);
  auto model = robot::RobotModel::load_urdf(std::string(CTAMP_EXAMPLES_DIR) +
                                            "/robots/mobile_manipulator/mobile_manipulator.urdf");
  const auto groups = robot::make_groups(*model, "arm_base_link", "tool_link", {"left_finger_joint"});
  geometry::CollisionWorld w;
  w.add_object("wall", Shape::box(0.3, 6.0, 1.0), at(0, 0, 0.5), false);  // wall to wall
  RobotMotion m(model, groups, w);
  m.set_base_bounds(-4, 4, -3, 3);
  Eigen::VectorXd q0 = model->neutral();
  q0[0] = -2.5;
  TimeEffort effort;
  MotionQuery opt;
  opt.termination = Termination::after_seconds(5.0);
  Eigen::VectorXd goal(3);
  goal << 2.5, 0.0, 0.0;
  const auto r = m.plan(Group::kBase, q0, goal, CheckMode::kAll, opt, effort);
  EXPECT_EQ(r.status, MotionStatus::kNoPath);
  // With an opening the grid guide gives a path the exact checker accepts.
  geometry::CollisionWorld open;
  open.add_object("south", Shape::box(0.3, 3.5, 1.0), at(0, -1.25, 0.5), false);  // y in [-3, 0.5]
  open.add_object("north", Shape::box(0.3, 1.0, 1.0), at(0, 2.5, 0.5), false);    // y in [2, 3]
  RobotMotion m2(model, groups, open);
  m2.set_base_bounds(-4, 4, -3, 3);
  const auto r2 = m2.plan(Group::kBase, q0, goal, CheckMode::kAll, opt, effort);
  ASSERT_TRUE(r2.exact());
  for (const auto& q : r2.path) EXPECT_TRUE(m2.valid(q, CheckMode::kAll));
  double len = 0.0;
  for (std::size_t i = 0; i + 1 < r2.path.size(); ++i) len += (r2.path[i + 1] - r2.path[i]).head<2>().norm();
  EXPECT_LT(len, 2.0 * std::hypot(2.5, 1.25) + 0.5);  // near the shortest way through the opening
}

TEST(BaseGrid, StepDistanceIsALowerBoundThatStopsAtItsCap) {
  geometry::CollisionWorld w;
  // A wall at x = 0 from y = -3 up to 1.5; the way round is through y > 1.5.
  w.add_object("wall", Shape::box(0.2, 4.5, 1.0), at(0, -0.75, 0.5), false);
  BaseGrid::Options o;
  o.radius = 0.3;
  const BaseGrid g(w, CheckMode::kAll, -3, 3, -3, 3, o);
  const Eigen::Vector2d a(-1, -2), b(1, -2);
  const double d = g.step_distance(a, b, std::numeric_limits<double>::infinity());
  const auto p = g.shortest_path(a, b);
  ASSERT_GE(p.size(), 3u);
  // A lower bound of a path in free cells (less one cell), and not a loose one:
  // up past the wall's end and down again is about 7.6 m in steps.
  EXPECT_LE(d, length(p) + g.resolution());
  EXPECT_GE(d, 2.0 * (1.5 + o.radius + 2.0) - 0.3);
  EXPECT_EQ(g.step_distance(a, b, 0.9 * d), std::numeric_limits<double>::infinity());
  EXPECT_DOUBLE_EQ(g.step_distance(a, b, d), d);
  // Not connected, or an end in a blocked cell: -1, whatever the cap.
  geometry::CollisionWorld closed = w;
  closed.add_object("gap", Shape::box(0.2, 1.5, 1.0), at(0, 2.25, 0.5), false);
  EXPECT_EQ(BaseGrid(closed, CheckMode::kAll, -3, 3, -3, 3, o).step_distance(a, b, 100.0), -1.0);
  EXPECT_EQ(g.step_distance({0, -2}, b, 100.0), -1.0);
}

TEST(BaseGrid, RobotBaseQueryRefusesOnlyDetoursProvenLongerThanItsBound) {
  seed_motion_planning(7);
  auto model = robot::RobotModel::load_urdf(std::string(CTAMP_EXAMPLES_DIR) +
                                            "/robots/mobile_manipulator/mobile_manipulator.urdf");
  const auto groups = robot::make_groups(*model, "arm_base_link", "tool_link", {"left_finger_joint"});
  geometry::CollisionWorld w;
  w.add_object("wall", Shape::box(0.3, 4.5, 1.0), at(0, -0.75, 0.5), false);  // y in [-3, 1.5]
  RobotMotion m(model, groups, w);
  m.set_base_bounds(-4, 4, -3, 3);
  Eigen::VectorXd q0 = model->neutral();
  q0[0] = -1.5;
  q0[1] = -2.0;
  TimeEffort effort;
  MotionQuery opt;
  opt.termination = Termination::after_seconds(5.0);
  Eigen::VectorXd goal(3);
  goal << 1.5, -2.0, 0.0;
  // The straight line is 3 m; any way round the wall's end is over 8 m.
  opt.max_length = 6.0;
  EXPECT_EQ(m.plan(Group::kBase, q0, goal, CheckMode::kAll, opt, effort).status, MotionStatus::kTooLong);
  opt.max_length = 2.5;  // shorter than the straight line: refused before any search
  EXPECT_EQ(m.plan(Group::kBase, q0, goal, CheckMode::kAll, opt, effort).status, MotionStatus::kTooLong);
  opt.max_length = std::numeric_limits<double>::infinity();
  const auto r = m.plan(Group::kBase, q0, goal, CheckMode::kAll, opt, effort);
  ASSERT_TRUE(r.exact());
  double len = 0.0;
  for (std::size_t i = 0; i + 1 < r.path.size(); ++i) len += (r.path[i + 1] - r.path[i]).head<2>().norm();
  EXPECT_GT(len, 6.0);
  // A bound at the length of a path that exists is never refused (only proven-longer ones are).
  opt.max_length = len;
  EXPECT_NE(m.plan(Group::kBase, q0, goal, CheckMode::kAll, opt, effort).status, MotionStatus::kTooLong);
}

// Shared grids: the same objects give the same grid; a moved movable object
// gives a fresh one in full mode but not in static-only mode, where it does
// not count.
TEST(BaseGrid, SharedGridsFollowTheObjectsTheyDependOn) {
  geometry::CollisionWorld w;
  w.add_object("south", Shape::box(0.2, 4.0, 1.0), at(0, -1.0, 0.5), false);
  w.add_object("north", Shape::box(0.2, 1.0, 1.0), at(0, 2.5, 0.5), false);
  w.add_object("door", Shape::box(0.2, 1.0, 1.0), at(0, 1.5, 0.5), true);
  BaseGrid::Options o;
  o.radius = 0.2;
  const auto full = BaseGrid::shared(w, CheckMode::kAll, -3, 3, -3, 3, o);
  const auto stat = BaseGrid::shared(w, CheckMode::kStaticOnly, -3, 3, -3, 3, o);
  EXPECT_FALSE(full->connected({-2, 0}, {2, 0}));
  EXPECT_TRUE(stat->connected({-2, 0}, {2, 0}));
  EXPECT_EQ(BaseGrid::shared(w, CheckMode::kAll, -3, 3, -3, 3, o).get(), full.get());
  geometry::CollisionWorld copy = w;  // another world, the same objects
  EXPECT_EQ(BaseGrid::shared(copy, CheckMode::kAll, -3, 3, -3, 3, o).get(), full.get());
  // Other options: another grid.
  BaseGrid::Options wider = o;
  wider.radius = 0.3;
  EXPECT_NE(BaseGrid::shared(w, CheckMode::kAll, -3, 3, -3, 3, wider).get(), full.get());
  // The door moved out of the opening.
  w.set_pose("door", at(1.5, 2.5, 0.5));
  const auto moved = BaseGrid::shared(w, CheckMode::kAll, -3, 3, -3, 3, o);
  EXPECT_NE(moved.get(), full.get());
  EXPECT_TRUE(moved->connected({-2, 0}, {2, 0}));
  EXPECT_EQ(BaseGrid::shared(w, CheckMode::kStaticOnly, -3, 3, -3, 3, o).get(), stat.get());
}
