// Whole planning runs on goals beyond a single fluent: an object carried from
// table to table past the ring of cups round it, several objects rearranged
// then a drive back, the goal already true, and a goal that can be posed but
// not reached. Every solved plan's final state is checked against the goal.
#include <gtest/gtest.h>

#include <algorithm>

#include "../common/time_scale.hpp"
#include "ctamp/tamp/solver.hpp"

namespace ctamp {
namespace {

io::LoadedScene load(const std::string& file, const std::string& goal = "") {
  io::Scene sc = io::load_scene(std::string(CTAMP_EXAMPLES_DIR) + "/" + file);
  if (!goal.empty()) sc.task.goal = goal;
  return io::build_scene(sc);
}

std::vector<std::string> missed(const io::LoadedScene& ls, const tamp::Solution& s) { return tamp::unmet_goal(ls, s); }

double sum_of_actions(const tamp::Solution& s) {
  double total = 0.0;
  for (const auto& a : s.actions) total += a.effort;
  return total;
}

TEST(GoalsPlan, TransportCarriesTheCanPastItsRingAndDrivesBack) {
  for (tamp::Mode m : {tamp::Mode::kEffort, tamp::Mode::kBlockedOnly}) {
    const io::LoadedScene ls = load("transport/transport.yaml");
    tamp::SolverOptions opt;
    opt.mode = m;
    const tamp::Solution s = tamp::solve(ls, test_support::scaled(opt));
    ASSERT_EQ(s.status, tamp::Status::kSolved) << s.message;
    EXPECT_TRUE(missed(ls, s).empty()) << missed(ls, s).front();
    EXPECT_NEAR(s.total_effort, sum_of_actions(s), 1e-9);
    // The cup in front hides every side grasp of the can from the robot's side.
    EXPECT_NE(std::find(s.moved_objects.begin(), s.moved_objects.end(), "cup_front"), s.moved_objects.end());
    // The distractors are in nobody's way.
    for (const char* d : {"mug1", "mug2"}) {
      const auto& p = s.final_state.objects.at(d);
      const auto& start = ls.scene.find_object(d)->pose.translation();
      EXPECT_NEAR(p[0], start.x(), 1e-9) << d;
      EXPECT_NEAR(p[1], start.y(), 1e-9) << d;
    }
    EXPECT_EQ(s.actions.back().name, "move-base");
    // The relocations of the cups are symbolic problems over the same few
    // objects: each object set is grounded once, the other calls search it.
    EXPECT_GT(s.stats.task_groundings, 0);
    EXPECT_LT(2 * s.stats.task_groundings, s.stats.task_planner_calls);
  }
}

TEST(GoalsPlan, RearrangeMovesOnlyWhatIsNotWhereTheGoalWantsIt) {
  const io::LoadedScene ls = load("rearrange/rearrange.yaml");
  tamp::SolverOptions opt;
  const tamp::Solution s = tamp::solve(ls, test_support::scaled(opt));
  ASSERT_EQ(s.status, tamp::Status::kSolved) << s.message;
  EXPECT_TRUE(missed(ls, s).empty()) << missed(ls, s).front();
  int picks = 0;
  for (const auto& a : s.actions) {
    if (a.name == "pick") {
      ++picks;
      EXPECT_NE(a.object, "red") << "red rests on its goal surface already";
    }
  }
  EXPECT_EQ(picks, 3);
  const auto& red = s.final_state.objects.at("red");
  EXPECT_NEAR(red[0], ls.scene.find_object("red")->pose.translation().x(), 1e-9);
  EXPECT_NEAR(s.total_effort, sum_of_actions(s), 1e-9);
}

TEST(GoalsPlan, AGoalTrueAtTheStartNeedsNoAction) {
  const io::LoadedScene ls = load("rearrange/rearrange.yaml", "(and (on red right_top) (hand-empty))");
  const tamp::Solution s = tamp::solve(ls, tamp::SolverOptions{});
  ASSERT_EQ(s.status, tamp::Status::kSolved) << s.message;
  EXPECT_TRUE(s.actions.empty());
  EXPECT_EQ(s.total_effort, 0.0);
  EXPECT_TRUE(missed(ls, s).empty());
}

TEST(GoalsPlan, HoldingAndALocationCarriesTheObjectThere) {
  const io::LoadedScene ls = load("rearrange/rearrange.yaml", "(and (holding green) (robot-at start))");
  tamp::SolverOptions opt;
  const tamp::Solution s = tamp::solve(ls, test_support::scaled(opt));
  ASSERT_EQ(s.status, tamp::Status::kSolved) << s.message;
  EXPECT_EQ(s.final_state.held, "green");
  EXPECT_TRUE(missed(ls, s).empty()) << missed(ls, s).front();
  EXPECT_EQ(s.actions.back().name, "move-base");
}

// Replanning mid-carry: the gripper holds green at the start; the goal puts
// it on the left table. It is carried there, not put down first.
TEST(GoalsPlan, AnObjectHeldAtTheStartIsCarriedToItsGoalSurface) {
  io::Scene sc = io::load_scene(std::string(CTAMP_EXAMPLES_DIR) + "/rearrange/rearrange.yaml");
  sc.task.goal = "(on green left_top)";
  io::LoadedScene ls = io::build_scene(sc);
  // First plan a pick of green, then start from the configuration it ends in.
  ls.scene.task.goal = "(holding green)";
  tamp::SolverOptions opt;
  const tamp::Solution pick = tamp::solve(ls, test_support::scaled(opt));
  ASSERT_EQ(pick.status, tamp::Status::kSolved) << pick.message;
  ls.scene.task.goal = "(on green left_top)";
  ls.q_start = pick.final_state.q;
  for (auto& o : ls.scene.objects) {
    if (o.name == "green") {
      const auto& p = pick.final_state.objects.at("green");
      o.pose.translation() << p[0], p[1], p[2];
      ls.world.set_pose("green", o.pose);
    }
  }
  opt.held_object = "green";
  const tamp::Solution s = tamp::solve(ls, test_support::scaled(opt));
  ASSERT_EQ(s.status, tamp::Status::kSolved) << s.message;
  EXPECT_TRUE(missed(ls, s).empty()) << missed(ls, s).front();
  for (const auto& a : s.actions) EXPECT_NE(a.name, "pick") << "green is in the hand already";
}

// robot.poses.carry: after a pick the arm goes to the carry pose for the drive.
TEST(GoalsPlan, TheArmCarriesInTheCarryPose) {
  io::Scene sc = io::load_scene(std::string(CTAMP_EXAMPLES_DIR) + "/rearrange/rearrange.yaml");
  sc.task.goal = "(and (on green left_top) (robot-at start))";
  sc.robot.poses["carry"] = {{"arm_joint_1", 0.4}};
  const io::LoadedScene ls = io::build_scene(sc);
  tamp::SolverOptions opt;
  const tamp::Solution s = tamp::solve(ls, test_support::scaled(opt));
  ASSERT_EQ(s.status, tamp::Status::kSolved) << s.message;
  EXPECT_TRUE(missed(ls, s).empty());
  const int j1 = ls.model->joints()[ls.model->joint_index("arm_joint_1")].q_index;
  bool stowed = false;
  for (std::size_t i = 1; i < s.actions.size(); ++i) {
    if (s.actions[i - 1].name != "pick" || s.actions[i - 1].object != "green" || s.actions[i].name != "move-arm") continue;
    ASSERT_FALSE(s.actions[i].path.empty());
    EXPECT_NEAR(s.actions[i].path.back()[j1], 0.4, 1e-6);
    EXPECT_EQ(s.actions[i].args.back(), "carry");
    stowed = true;
  }
  EXPECT_TRUE(stowed);
}

TEST(GoalsPlan, ASurfaceTooSmallForTheObjectIsUnsolvableWithTheReason) {
  io::Scene sc = io::load_scene(std::string(CTAMP_EXAMPLES_DIR) + "/rearrange/rearrange.yaml");
  io::Surface tiny;
  tiny.name = "coaster";
  tiny.x_min = 1.7, tiny.x_max = 1.72, tiny.y_min = 0.5, tiny.y_max = 0.52, tiny.z = 0.7;
  sc.surfaces.push_back(tiny);
  sc.task.goal = "(on green coaster)";
  const io::LoadedScene ls = io::build_scene(sc);
  tamp::SolverOptions opt;
  const tamp::Solution s = tamp::solve(ls, test_support::scaled(opt));
  EXPECT_EQ(s.status, tamp::Status::kUnsolvable) << s.message;
  EXPECT_NE(s.message.find("no refinement of (place green coaster)"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("green needs a surface over 0.08 m across (its footprint's diagonal); coaster is 0.02 x 0.02 m"),
            std::string::npos)
      << s.message;
}

// SolverOptions::baseline_first: the effort mode starts its branch and bound
// from the baseline's plan (traced as c*), so it is never the dearer of the
// two; without it the search runs from c* = infinity and still reaches the
// goal. (OMPL's random stream runs on across solves in one process, so a
// baseline solved separately here would not be the same plan.)
TEST(GoalsPlan, TheEffortModeIsNeverDearerThanTheBaselineItStartsFrom) {
  const io::LoadedScene ls = load("transport/transport.yaml");
  tamp::SolverOptions opt;
  double baseline = -1.0;
  opt.trace = [&](const std::string& line) {
    if (line.rfind("baseline first: c* = ", 0) == 0) baseline = std::stod(line.substr(21));
  };
  const tamp::Solution effort = tamp::solve(ls, test_support::scaled(opt));
  ASSERT_EQ(effort.status, tamp::Status::kSolved) << effort.message;
  ASSERT_GT(baseline, 0.0) << "no baseline traced";
  EXPECT_LE(effort.total_effort, baseline + 1e-6);
  EXPECT_TRUE(missed(ls, effort).empty());
  opt.baseline_first = false;
  baseline = -1.0;
  const tamp::Solution alone = tamp::solve(ls, test_support::scaled(opt));
  ASSERT_EQ(alone.status, tamp::Status::kSolved) << alone.message;
  EXPECT_EQ(baseline, -1.0) << "a baseline was solved first";
  EXPECT_TRUE(missed(ls, alone).empty());
}

}  // namespace
}  // namespace ctamp
