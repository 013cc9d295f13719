// The swept check: the levers bound how far any point of the robot moves,
// and conservative advancement finds a graze the samples of a coarse
// resolution step over, where the discrete check passes the path.
#include <gtest/gtest.h>

#include <random>

#include "ctamp/motion/robot_motion.hpp"
#include "ctamp/motion/swept_check.hpp"

using namespace ctamp;
using namespace ctamp::motion;
using geometry::CheckMode;
using geometry::Isometry;
using geometry::Shape;

namespace {

std::shared_ptr<const robot::RobotModel> manipulator() {
  return robot::RobotModel::load_urdf(std::string(CTAMP_EXAMPLES_DIR) +
                                      "/robots/mobile_manipulator/mobile_manipulator.urdf");
}

Eigen::VectorXd random_q(const robot::RobotModel& m, std::mt19937_64& rng) {
  Eigen::VectorXd q = m.neutral();
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const robot::Joint& j : m.joints()) {
    if (j.q_index < 0 || j.mimic_of >= 0) continue;
    for (int k = 0; k < j.nq; ++k) {
      const double lo = std::max(-3.0, j.lower[static_cast<std::size_t>(k)]);
      const double hi = std::min(3.0, j.upper[static_cast<std::size_t>(k)]);
      q[j.q_index + k] = lo + (hi - lo) * u(rng);
    }
  }
  return q;
}

// The robot turning in place from yaw 0 to 1 rad, and a 2 mm ball that the
// torso's corner passes through at 0.5 rad only.
struct Turn {
  std::shared_ptr<const robot::RobotModel> model = manipulator();
  robot::PlanningGroups groups = robot::make_groups(*model, "arm_base_link", "tool_link", {"left_finger_joint"});
  Eigen::VectorXd a = model->neutral(), b = model->neutral();
  Eigen::Vector3d ball;

  Turn() {
    b[2] = 1.0;
    Eigen::VectorXd mid = a;
    mid[2] = 0.5;
    robot::KinematicsData data = model->make_data();
    robot::forward_kinematics(*model, mid, data);
    ball = data.link_poses[static_cast<std::size_t>(model->link_index("torso_link"))] *
           Eigen::Vector3d(0.09 * 0.98, 0.11 * 0.98, 0.25);
  }
  RobotMotion motion(const Eigen::Vector3d& where) const {
    geometry::CollisionWorld w;
    Isometry p = Isometry::Identity();
    p.translation() = where;
    w.add_object("rod", Shape::sphere(0.002), p, false);
    RobotMotion m(model, groups, w);
    m.set_base_bounds(-3, 3, -3, 3);
    return m;
  }
};

}  // namespace

// Every point of the robot's bodies, and of an object carried 0.3 m from
// `tool`, moves no farther than the levers say along random straight
// segments, turns taken the short way round (across +-pi too).
void levers_bound_the_motion(const std::shared_ptr<const robot::RobotModel>& model, const std::string& tool_link) {
  const int tool = model->link_index(tool_link);
  ASSERT_GE(tool, 0) << tool_link;
  int yaw = -1;
  for (const robot::Joint& j : model->joints())
    if (j.type == robot::Joint::Type::kPlanar) yaw = j.q_index + 2;
  std::vector<double> carried(model->links().size(), 0.0);
  carried[static_cast<std::size_t>(tool)] = 0.3;
  const Levers levers = motion_levers(*model, carried);
  std::mt19937_64 rng(3);
  robot::KinematicsData at_a = model->make_data(), at_t = model->make_data();
  std::vector<std::pair<int, Eigen::Vector3d>> points;  // link, a point within its reach
  for (const auto& body : model->collision_bodies()) {
    const double r = body.shape.bounding_radius();
    for (const Eigen::Vector3d& d : {Eigen::Vector3d(r, 0, 0), Eigen::Vector3d(0, -r, 0), Eigen::Vector3d(0, 0, r)})
      points.push_back({body.link, body.origin * d});
  }
  for (const Eigen::Vector3d& d : {Eigen::Vector3d(0.3, 0, 0), Eigen::Vector3d(0, 0.3, 0), Eigen::Vector3d(0, 0, -0.3)})
    points.push_back({tool, d});
  int compared = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::VectorXd a = random_q(*model, rng), b = random_q(*model, rng);
    robot::forward_kinematics(*model, a, at_a);
    for (double t = 0.1; t <= 1.0; t += 0.1) {
      Eigen::VectorXd q = a + t * (b - a);
      if (yaw >= 0) q[yaw] = a[yaw] + t * std::remainder(b[yaw] - a[yaw], 2.0 * M_PI);
      robot::forward_kinematics(*model, q, at_t);
      for (const auto& [link, p] : points) {
        const auto l = static_cast<std::size_t>(link);
        const double bound = swept_bound(*model, levers[l], a, q);
        const double moved = (at_t.link_poses[l] * p - at_a.link_poses[l] * p).norm();
        EXPECT_LE(moved, bound + 1e-9) << model->links()[l].name << " trial " << trial << " t " << t;
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 1000);
}

TEST(SweptCheck, TheLeversBoundHowFarAnyPointOfALinkMoves) { levers_bound_the_motion(manipulator(), "tool_link"); }

// A robot of another shape: a 7-joint arm on a column, prismatic fingers one
// of which mimics the other.
TEST(SweptCheck, TheLeversBoundASevenJointArmWithMimicFingers) {
  levers_bound_the_motion(robot::RobotModel::load_urdf(std::string(CTAMP_TEST_DATA_DIR) + "/robots/side_grip/side_grip.urdf"),
                          "hand");
}

TEST(SweptCheck, AGrazeBetweenTwoSamplesIsFoundAndAClearTurnPasses) {
  const Turn turn;
  const RobotMotion m = turn.motion(turn.ball);
  Eigen::VectorXd mid = turn.a;
  mid[2] = 0.5;
  ASSERT_TRUE(m.valid(turn.a, CheckMode::kAll));
  ASSERT_TRUE(m.valid(turn.b, CheckMode::kAll));
  ASSERT_FALSE(m.valid(mid, CheckMode::kAll)) << "the ball must sit in the torso's corner half way";
  const SweptCheck hit = m.swept({turn.a, turn.b}, CheckMode::kAll, 1e-4, 0);
  EXPECT_FALSE(hit.clear);
  EXPECT_FALSE(hit.gave_up);
  EXPECT_EQ(hit.segment, 0);
  EXPECT_GT(hit.where[2], 0.3);
  EXPECT_LT(hit.where[2], 0.7);
  // The same turn with the ball half a metre further out.
  const RobotMotion away = turn.motion(turn.ball + Eigen::Vector3d(0.5, 0.5, 0.0));
  const SweptCheck ok = away.swept({turn.a, turn.b}, CheckMode::kAll, 1e-4, 0);
  EXPECT_TRUE(ok.clear);
  EXPECT_GT(ok.distances, 0u);
  // A budget of one clearance query gives up before covering the turn.
  EXPECT_TRUE(away.swept({turn.a, turn.b}, CheckMode::kAll, 1e-4, 1).gave_up);
}

TEST(SweptCheck, AQueryWithTheCheckNeverAnswersWithAGrazingPath) {
  const Turn turn;
  const RobotMotion m = turn.motion(turn.ball);
  TimeEffort effort;
  MotionQuery q;
  q.planner = "rrtconnect";
  q.resolution = 1.0;  // the straight turn is sampled at its ends only
  q.termination = Termination::after_seconds(5.0);
  seed_motion_planning(5);
  const RobotMotionResult blind = m.plan(Group::kBase, turn.a, turn.b.head<3>(), CheckMode::kAll, q, effort);
  ASSERT_TRUE(blind.exact());
  EXPECT_FALSE(m.swept(blind.path, CheckMode::kAll, 1e-4, 0).clear);  // the samples passed a graze
  q.swept_contact = 1e-4;
  seed_motion_planning(5);
  const RobotMotionResult swept = m.plan(Group::kBase, turn.a, turn.b.head<3>(), CheckMode::kAll, q, effort);
  EXPECT_GT(swept.swept_distances, 0u);
  // Planned again at a quarter of the resolution (0.25 rad, still blind to a
  // 2 mm ball), the path found grazes it too: the query fails, naming it,
  // rather than answer with a path the samples passed.
  EXPECT_FALSE(swept.exact());
  EXPECT_TRUE(swept.path.empty());
  EXPECT_NE(swept.collision.find("grazes"), std::string::npos) << swept.collision;
  EXPECT_NE(swept.collision.find("torso_link and rod"), std::string::npos) << swept.collision;
  // At a resolution that sees it, the planner's own path passes the sweep.
  q.resolution = 0.01;
  seed_motion_planning(5);
  const RobotMotionResult fine = m.plan(Group::kBase, turn.a, turn.b.head<3>(), CheckMode::kAll, q, effort);
  ASSERT_TRUE(fine.exact()) << to_string(fine.status) << " " << fine.collision;
  EXPECT_TRUE(m.swept(fine.path, CheckMode::kAll, 1e-4, 0).clear);
  EXPECT_THROW(m.swept(fine.path, CheckMode::kAll, 0.0, 0), std::invalid_argument);
}
