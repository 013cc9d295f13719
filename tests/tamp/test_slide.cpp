// Push and pull (examples/namo/crate.yaml, sofa.yaml): an object too wide for
// the gripper slid out of the way where that beats the detour; one too heavy
// for the robot's force, or one the scene lets only be grasped, is not; a sofa
// boxed in by a cabinet is pulled back out of the doorway.
#include <gtest/gtest.h>

#include <algorithm>

#include "../common/time_scale.hpp"
#include "ctamp/motion/effort.hpp"
#include "ctamp/tamp/solver.hpp"

using namespace ctamp;

namespace {

io::Scene scene(const std::string& file) { return io::load_scene(std::string(CTAMP_EXAMPLES_DIR) + "/namo/" + file); }

tamp::Solution run(const io::Scene& sc, tamp::Mode mode, const std::string& effort = "time",
                   tamp::SolverOptions opt = {}, std::vector<std::string>* trace = nullptr) {
  const io::LoadedScene ls = io::build_scene(sc);
  if (trace) opt.trace = [trace](const std::string& line) { trace->push_back(line); };
  opt.mode = mode;
  opt.seed = 1;
  opt.time_limit = 60;
  opt.effort = effort;
  return tamp::solve(ls, test_support::scaled(opt));
}

const tamp::SolvedAction* find_action(const tamp::Solution& s, const std::string& name) {
  for (const auto& a : s.actions) {
    if (a.name == name) return &a;
  }
  return nullptr;
}

bool any_line_has(const std::vector<std::string>& lines, const std::string& text) {
  return std::any_of(lines.begin(), lines.end(), [&](const std::string& l) { return l.find(text) != std::string::npos; });
}

}  // namespace

TEST(Slide, TheCrateIsPushedThroughTheDoorwayAndBeatsTheDetour) {
  const io::Scene sc = scene("crate.yaml");
  const tamp::Solution effort = run(sc, tamp::Mode::kEffort);
  ASSERT_EQ(effort.status, tamp::Status::kSolved) << effort.message;
  const tamp::SolvedAction* push = find_action(effort, "push");
  ASSERT_NE(push, nullptr);
  EXPECT_EQ(push->object, "crate");
  const tamp::Solution base = run(sc, tamp::Mode::kBlockedOnly);
  ASSERT_EQ(base.status, tamp::Status::kSolved) << base.message;
  EXPECT_EQ(find_action(base, "push"), nullptr);
  EXPECT_LT(effort.total_effort, 0.9 * base.total_effort);
  // The crate moves rigidly with the base: the same displacement, on a straight line.
  ASSERT_EQ(push->path.size(), 2u);
  const Eigen::Vector2d base_moved = push->path.back().head<2>() - push->path.front().head<2>();
  const Eigen::Vector2d crate_moved = push->object_pose.translation().head<2>() - sc.objects[0].pose.translation().head<2>();
  EXPECT_NEAR((base_moved - crate_moved).norm(), 0.0, 1e-9);
  // Its duration counts making and breaking contact; the crate ends out of the doorway (wall |x| < 0.15, crate 0.8 wide).
  EXPECT_NEAR(push->duration, push->trajectory.duration() + sc.durations.grasp + sc.durations.release, 1e-9);
  EXPECT_GT(std::abs(effort.final_state.objects.at("crate")[0]), 0.15 + 0.4);
  double sum = 0;
  for (const auto& a : effort.actions) sum += a.effort;
  EXPECT_NEAR(sum, effort.total_effort, 1e-9);
}

TEST(Slide, TooHeavyForTheRobotsForceIsNotPushed) {
  io::Scene sc = scene("crate.yaml");
  sc.objects[0].mass = 100;  // 392 N of friction, the robot pushes with 250 N
  std::vector<std::string> trace;
  const tamp::Solution s = run(sc, tamp::Mode::kEffort, "time", {}, &trace);
  ASSERT_EQ(s.status, tamp::Status::kSolved) << s.message;
  EXPECT_EQ(find_action(s, "push"), nullptr);
  EXPECT_TRUE(s.moved_objects.empty());
  EXPECT_TRUE(any_line_has(trace, "not moved aside: crate: too heavy to push (sliding friction 392 N, the robot exerts at most 250 N)"));
}

TEST(Slide, AnObjectTheSceneLetsOnlyBeGraspedIsNotPushed) {
  io::Scene sc = scene("crate.yaml");
  sc.objects[0].pushable = false;
  sc.objects[0].graspable = true;
  std::vector<std::string> trace;
  const tamp::Solution s = run(sc, tamp::Mode::kEffort, "time", {}, &trace);
  ASSERT_EQ(s.status, tamp::Status::kSolved) << s.message;
  EXPECT_TRUE(s.moved_objects.empty());
  EXPECT_TRUE(any_line_has(trace, "not moved aside: crate: no grasp fits the gripper"));
}

TEST(Slide, TheSofaIsPulledOutOfTheDoorway) {
  const io::Scene sc = scene("sofa.yaml");
  for (tamp::Mode mode : {tamp::Mode::kBlockedOnly, tamp::Mode::kEffort}) {
    const tamp::Solution s = run(sc, mode);
    ASSERT_EQ(s.status, tamp::Status::kSolved) << s.message;
    const tamp::SolvedAction* pull = find_action(s, "pull");
    ASSERT_NE(pull, nullptr);
    // Pulled: the robot backs away from the sofa, which it faces.
    const Eigen::Vector2d travel = pull->path.back().head<2>() - pull->path.front().head<2>();
    const Eigen::Vector2d heading(std::cos(pull->path.front()[2]), std::sin(pull->path.front()[2]));
    EXPECT_LT(travel.dot(heading), 0.0);
    EXPECT_NEAR(s.final_state.x, 3.0, 0.05);
  }
}

// A lighter crate: the friction work of the 40 kg one (157 N over 1.5 m)
// and the power drawn while pushing slowly cost more than the detour's energy.
TEST(Slide, EnergyCountsTheFrictionWork) {
  io::Scene sc = scene("crate.yaml");
  sc.objects[0].mass = 10;
  const tamp::Solution s = run(sc, tamp::Mode::kEffort, "energy");
  ASSERT_EQ(s.status, tamp::Status::kSolved) << s.message;
  const tamp::SolvedAction* push = find_action(s, "push");
  ASSERT_NE(push, nullptr);
  const double distance = (push->path.back().head<2>() - push->path.front().head<2>()).norm();
  const auto energy = motion::make_effort_model("energy", 3);
  const double without_drag = energy->motion(push->trajectory, {}) + energy->action(motion::DiscreteAction::kGrasp) +
                              energy->action(motion::DiscreteAction::kRelease);
  EXPECT_NEAR(push->effort - without_drag, 0.4 * 10 * 9.81 * distance, 1e-6);
}

// The crate on the direct line is too heavy to move; the light box closing the
// side door is off that line: found once the crate counts as a wall.
TEST(Slide, ABlockerOffTheDirectPathIsFoundPastOneNoSkillCanMove) {
  const io::Scene sc = scene("side_door.yaml");
  const tamp::Solution effort = run(sc, tamp::Mode::kEffort);
  ASSERT_EQ(effort.status, tamp::Status::kSolved) << effort.message;
  EXPECT_EQ(effort.moved_objects, std::vector<std::string>{"box"});
  const tamp::Solution base = run(sc, tamp::Mode::kBlockedOnly);
  ASSERT_EQ(base.status, tamp::Status::kSolved) << base.message;
  EXPECT_TRUE(base.moved_objects.empty());
  EXPECT_LT(effort.total_effort, 0.7 * base.total_effort);
}

// The crate on the direct line can be slid, but barely (199.8 N of friction
// against the robot's 200 N: any slide takes over 35 s); the light box in the
// side door is off that line. Moving the crate is possible but no plan that
// does beats the detour. The crossing route prices the crate by the slide as
// deep as a way through the doorway runs into it and finds the box's route;
// so do SolverOptions::other_routes, taking the crate as a wall; with neither
// the detour stays.
TEST(Slide, ABlockerOffTheDirectPathIsFoundPastOneMovedOnlyDearly) {
  io::Scene sc = scene("side_door.yaml");
  ASSERT_EQ(sc.objects[0].name, "crate");
  sc.objects[0].mass = 67.9;
  sc.objects[0].friction = 0.3;
  std::vector<std::string> lines;
  const tamp::Solution effort = run(sc, tamp::Mode::kEffort, "time", {}, &lines);
  ASSERT_EQ(effort.status, tamp::Status::kSolved) << effort.message;
  EXPECT_EQ(effort.moved_objects, std::vector<std::string>{"box"});
  EXPECT_TRUE(any_line_has(lines, "the crossing route, past box"));
  tamp::SolverOptions one_more;
  one_more.crossing_routes = false;
  one_more.other_routes = 1;
  const tamp::Solution walled_crate = run(sc, tamp::Mode::kEffort, "time", one_more);
  ASSERT_EQ(walled_crate.status, tamp::Status::kSolved) << walled_crate.message;
  EXPECT_EQ(walled_crate.moved_objects, std::vector<std::string>{"box"});
  tamp::SolverOptions neither;
  neither.crossing_routes = false;
  const tamp::Solution only_first = run(sc, tamp::Mode::kEffort, "time", neither);
  ASSERT_EQ(only_first.status, tamp::Status::kSolved) << only_first.message;
  EXPECT_GT(only_first.total_effort, effort.total_effort);
  const tamp::Solution base = run(sc, tamp::Mode::kBlockedOnly);
  ASSERT_EQ(base.status, tamp::Status::kSolved) << base.message;
  EXPECT_TRUE(base.moved_objects.empty());
  EXPECT_LT(effort.total_effort, 0.7 * base.total_effort);
  // With the side door walled up, the crate is the only thing worth moving, and
  // moving it does not beat the detour.
  ASSERT_EQ(sc.objects[1].name, "box");
  sc.objects[1].movable = false;
  const tamp::Solution walled = run(sc, tamp::Mode::kEffort);
  ASSERT_EQ(walled.status, tamp::Status::kSolved) << walled.message;
  EXPECT_TRUE(walled.moved_objects.empty());
  EXPECT_NEAR(walled.total_effort, base.total_effort, 1e-6);
}

// Stilman's order: the crate (push only) can go only north, where the box
// stands; the box is pulled away first, then the crate pushed.
TEST(Slide, TwoPiecesAreMovedInTheRightOrder) {
  const io::Scene sc = scene("stilman.yaml");
  const tamp::Solution effort = run(sc, tamp::Mode::kEffort);
  ASSERT_EQ(effort.status, tamp::Status::kSolved) << effort.message;
  EXPECT_EQ(effort.moved_objects, (std::vector<std::string>{"box", "crate"}));
  const tamp::SolvedAction* push = find_action(effort, "push");
  ASSERT_NE(push, nullptr);
  EXPECT_EQ(push->object, "crate");
  EXPECT_GT(push->object_pose.translation().y(), 0.5);  // north, where the box stood
  const tamp::Solution base = run(sc, tamp::Mode::kBlockedOnly);
  ASSERT_EQ(base.status, tamp::Status::kSolved) << base.message;
  EXPECT_LT(effort.total_effort, base.total_effort);
}
