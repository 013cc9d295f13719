#include <gtest/gtest.h>

#include <random>

#include <cmath>

#include "ctamp/motion/robot_motion.hpp"

using namespace ctamp;
using namespace ctamp::motion;
using geometry::CheckMode;
using geometry::Isometry;
using geometry::Shape;

namespace {

Isometry at(double x, double y, double z) {
  Isometry p = Isometry::Identity();
  p.translation() << x, y, z;
  return p;
}

// A room split by a wall at x = 0 with two openings: a short one in the middle
// (1.2 m wide, blocked by a movable box) and one near the top wall (1.1 m).
struct Fixture {
  std::shared_ptr<const robot::RobotModel> model =
      robot::RobotModel::load_urdf(std::string(CTAMP_EXAMPLES_DIR) + "/robots/mobile_manipulator/mobile_manipulator.urdf");
  robot::PlanningGroups groups = robot::make_groups(*model, "arm_base_link", "tool_link", {"left_finger_joint"});
  std::unique_ptr<RobotMotion> motion;
  Eigen::VectorXd q0;

  Fixture() {
    geometry::CollisionWorld w;
    w.add_object("wall_low", Shape::box(0.3, 2.4, 1.0), at(0, -1.8, 0.5), false);   // y in [-3, -0.6]
    w.add_object("wall_mid", Shape::box(0.3, 1.3, 1.0), at(0, 1.25, 0.5), false);   // y in [0.6, 1.9]
    w.add_object("box", Shape::box(0.5, 0.5, 0.5), at(0, 0, 0.25), true);
    motion = std::make_unique<RobotMotion>(model, groups, w);
    motion->set_base_bounds(-4, 4, -3, 3);
    q0 = model->neutral();
    q0[0] = -2.5;
  }
};

bool recheck(const RobotMotion& m, const std::vector<Eigen::VectorXd>& path, CheckMode mode) {
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const Eigen::VectorXd d = path[i + 1] - path[i];
    const int n = std::max(1, static_cast<int>(std::ceil(d.head(2).norm() / 0.01 + std::fabs(d[2]) / 0.01)));
    for (int k = 0; k <= n; ++k) {
      if (!m.valid(path[i] + d * (static_cast<double>(k) / n), mode)) return false;
    }
  }
  return true;
}

}  // namespace

TEST(RobotMotion, LazyQueryReportsTheBlockingBoxAndTheFullQueryGoesAround) {
  seed_motion_planning(7);
  Fixture f;
  TimeEffort effort;
  MotionQuery opt;
  opt.planner = "rrtconnect";
  opt.termination = Termination::after_seconds(20.0);
  const Eigen::Vector3d goal(2.5, 0, 0);
  const RobotMotionResult lazy = f.motion->plan(Group::kBase, f.q0, goal, CheckMode::kStaticOnly, opt, effort);
  ASSERT_TRUE(lazy.exact()) << to_string(lazy.status);
  ASSERT_FALSE(lazy.blocking.empty());
  EXPECT_EQ(lazy.blocking.front().object, "box");
  EXPECT_TRUE(recheck(*f.motion, lazy.path, CheckMode::kStaticOnly));
  opt.planner = "kpiece";
  const RobotMotionResult full = f.motion->plan(Group::kBase, f.q0, goal, CheckMode::kAll, opt, effort);
  ASSERT_TRUE(full.exact()) << to_string(full.status);
  EXPECT_TRUE(full.blocking.empty());
  EXPECT_TRUE(recheck(*f.motion, full.path, CheckMode::kAll));
  // Around through the top opening is longer than straight through the box.
  const double bound = f.motion->base_lower_bound(f.q0, full.path.back());
  EXPECT_NEAR(bound, trapezoid_duration(5.0, 0.5, 0.5), 1e-9);
  EXPECT_GE(lazy.effort, bound - 1e-9);
  EXPECT_GT(full.effort, lazy.effort);
  EXPECT_DOUBLE_EQ(full.effort, full.trajectory.duration());
  // The lazy query's blocking list is movables_along of its own path; the
  // full path crosses nothing; a straight path through the box meets it, with
  // a parameter in the box's stretch of the way.
  const auto again = f.motion->movables_along(lazy.path);
  ASSERT_EQ(again.size(), lazy.blocking.size());
  for (std::size_t i = 0; i < again.size(); ++i) EXPECT_EQ(again[i].object, lazy.blocking[i].object);
  EXPECT_TRUE(f.motion->movables_along(full.path).empty());
  Eigen::VectorXd through = f.q0;
  through[0] = 2.5;
  const auto hit = f.motion->movables_along({f.q0, through});
  ASSERT_EQ(hit.size(), 1u);
  EXPECT_EQ(hit[0].object, "box");
  EXPECT_GT(hit[0].s, 0.25);  // met on the way in: the box's near face is 2.25 m along the 5 m
  EXPECT_LT(hit[0].s, 0.5);
  EXPECT_TRUE(f.motion->movables_along({f.q0}).empty());  // standing clear of it
  EXPECT_TRUE(f.motion->movables_along({}).empty());
}

// touches_movables answers as movables_along does, on base paths that pass
// the box at every distance (its reach filter skips only samples too far to
// touch) and on paths that also move the arm (no filter).
TEST(RobotMotion, TouchesMovablesAgreesWithMovablesAlong) {
  Fixture f;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> y(-1.5, 1.5), yaw(-M_PI, M_PI), joint(-1.0, 1.0);
  int touching = 0, clear = 0;
  for (int i = 0; i < 60; ++i) {
    Eigen::VectorXd a = f.q0, b = f.q0;
    a[0] = -1.5;
    b[0] = 1.5;
    a[1] = y(rng);
    b[1] = y(rng);
    a[2] = yaw(rng);
    b[2] = yaw(rng);
    if (i % 3 == 0) b[4] += joint(rng);  // an arm joint moves too
    const bool along = !f.motion->movables_along({a, b}).empty();
    EXPECT_EQ(f.motion->touches_movables({a, b}), along) << "path " << i;
    (along ? touching : clear) += 1;
  }
  EXPECT_GT(touching, 5);  // both answers were asked for
  EXPECT_GT(clear, 5);
  EXPECT_FALSE(f.motion->touches_movables({}));
}

TEST(RobotMotion, ArmQueriesKeepTheBaseFixedAndRejectInvalidStarts) {
  seed_motion_planning(7);
  Fixture f;
  TimeEffort effort;
  MotionQuery opt;
  opt.planner = "lbkpiece";
  opt.termination = Termination::after_seconds(20.0);
  Eigen::VectorXd goal = f.motion->extract(Group::kArm, f.q0);
  goal[1] = 1.0;  // shoulder forward
  goal[2] = 1.0;
  const RobotMotionResult r = f.motion->plan(Group::kArm, f.q0, goal, CheckMode::kAll, opt, effort);
  ASSERT_TRUE(r.exact()) << to_string(r.status);
  for (const auto& q : r.path) EXPECT_DOUBLE_EQ(q[0], f.q0[0]);  // the base never moves
  EXPECT_TRUE(recheck(*f.motion, r.path, CheckMode::kAll));
  EXPECT_TRUE(r.path.back().segment(3, 6).isApprox(goal, 1e-9));
  // Start in collision: the robot placed on the box.
  Eigen::VectorXd on_box = f.q0;
  on_box[0] = 0;
  EXPECT_FALSE(f.motion->valid(on_box, CheckMode::kAll));
  EXPECT_TRUE(f.motion->valid(on_box, CheckMode::kStaticOnly));
  EXPECT_EQ(f.motion->plan(Group::kArm, on_box, goal, CheckMode::kAll, opt, effort).status, MotionStatus::kInvalidStart);
  EXPECT_THROW(f.motion->plan(Group::kArm, Eigen::VectorXd::Zero(3), goal, CheckMode::kAll, opt, effort),
               std::invalid_argument);
}

TEST(RobotMotion, SceneVelocityOverridesReplaceTheUrdfLimits) {
  Fixture f;
  motion::MotionLimits limits;
  limits.arm_velocity_override = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6};
  RobotMotion slow(f.model, f.groups, f.motion->world(), limits);
  const TimingModel t = slow.timing(Group::kArm);
  ASSERT_EQ(t.max_velocity.size(), 6u);
  EXPECT_DOUBLE_EQ(t.max_velocity[0], 0.1);
  EXPECT_DOUBLE_EQ(t.max_acceleration[5], 2.0 * 0.6);
  EXPECT_NE(f.motion->timing(Group::kArm).max_velocity[0], 0.1);
  limits.arm_velocity_override = {1.0};
  EXPECT_THROW(RobotMotion(f.model, f.groups, f.motion->world(), limits), std::invalid_argument);
}

// A post thinner than the robot is wide, on the straight line well past its
// first coarse validation strides: the straight line is refused (every state
// at the query's resolution is checked, in whatever order), and the path that
// comes back is valid at that resolution everywhere.
TEST(RobotMotion, ThinPostOnTheStraightLineIsNotSteppedOver) {
  seed_motion_planning(7);
  auto model = robot::RobotModel::load_urdf(std::string(CTAMP_EXAMPLES_DIR) +
                                            "/robots/mobile_manipulator/mobile_manipulator.urdf");
  const auto groups = robot::make_groups(*model, "arm_base_link", "tool_link", {"left_finger_joint"});
  for (const double x : {-1.37, 0.0, 1.91}) {
    geometry::CollisionWorld w;
    w.add_object("post", Shape::box(0.02, 0.02, 1.0), at(x, 0.0, 0.5), false);
    RobotMotion m(model, groups, w);
    m.set_base_bounds(-4, 4, -3, 3);
    Eigen::VectorXd q0 = model->neutral();
    q0[0] = -3.0;
    Eigen::VectorXd goal(3);
    goal << 3.0, 0.0, 0.0;
    TimeEffort effort;
    MotionQuery opt;
    opt.termination = Termination::after_seconds(5.0);
    const auto r = m.plan(Group::kBase, q0, goal, CheckMode::kAll, opt, effort);
    ASSERT_TRUE(r.exact()) << x;
    EXPECT_GT(r.path.size(), 2u) << x;  // not the straight line
    for (std::size_t i = 0; i + 1 < r.path.size(); ++i) {
      const Eigen::VectorXd a = r.path[i], b = r.path[i + 1];
      Eigen::VectorXd d = b - a;
      d[2] = std::remainder(d[2], 2.0 * M_PI);
      const int n = std::max(1, static_cast<int>(std::ceil(d.norm() / opt.resolution)));
      for (int k = 0; k <= n; ++k) EXPECT_TRUE(m.valid(a + d * (static_cast<double>(k) / n), CheckMode::kAll)) << x;
    }
  }
}

// A goal heading of exactly pi (what atan2 gives for the -x direction) or
// just past it is the same heading as -pi: OMPL's SO2 holds [-pi, pi), and
// the sampling planner must not refuse the goal as out of bounds.
TEST(RobotMotion, AGoalHeadingOfPiOrJustPastItIsPlanned) {
  seed_motion_planning(3);
  Fixture f;
  TimeEffort effort;
  MotionQuery opt;
  opt.planner = "rrtconnect";
  opt.termination = Termination::after_seconds(20.0);
  f.motion->set_grid_resolution(0.0);  // OMPL alone: no grid path first
  for (const double yaw : {M_PI, 3.141593, -M_PI, 3.0 * M_PI}) {
    // Round the wall: the straight line is blocked, so the planner itself runs.
    const Eigen::Vector3d goal(2.5, 0, yaw);
    const RobotMotionResult r = f.motion->plan(Group::kBase, f.q0, goal, CheckMode::kAll, opt, effort);
    ASSERT_TRUE(r.exact()) << "yaw " << yaw << ": " << to_string(r.status);
    EXPECT_NEAR(std::remainder(r.path.back()[2] - yaw, 2.0 * M_PI), 0.0, 1e-6);
  }
}

// A query refused at its goal says what collides there: the base inside the
// movable box names the box under a full check, nothing under a lazy one (the
// box is not checked, so the goal is valid); a goal inside the wall names the wall.
TEST(RobotMotion, AnInvalidGoalNamesWhatCollidesThere) {
  Fixture f;
  TimeEffort effort;
  MotionQuery opt;
  opt.termination = Termination::after_seconds(5.0);
  const auto in_box = f.motion->plan(Group::kBase, f.q0, Eigen::Vector3d(0, 0, 0), CheckMode::kAll, opt, effort);
  ASSERT_EQ(in_box.status, MotionStatus::kInvalidGoal);
  EXPECT_NE(in_box.collision.find("base_link and box"), std::string::npos) << in_box.collision;
  EXPECT_EQ(in_box.collision.find("wall"), std::string::npos) << in_box.collision;
  const auto in_wall = f.motion->plan(Group::kBase, f.q0, Eigen::Vector3d(0, 1.25, 0), CheckMode::kStaticOnly, opt, effort);
  ASSERT_EQ(in_wall.status, MotionStatus::kInvalidGoal);
  EXPECT_NE(in_wall.collision.find("and wall_mid"), std::string::npos) << in_wall.collision;
  EXPECT_EQ(f.motion->collision_at(f.q0, CheckMode::kAll), "");
}
