// Conditional plans, the simulated world and the executor, on the shipped
// NAMO and table scenes: one test per fault type and per contemplated event,
// each asserting the outcome, the number of replans the event needs, and that
// every object is accounted for.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "../common/time_scale.hpp"
#include "ctamp/execution/executor.hpp"
#include "ctamp/execution/simulated_world.hpp"
#include "ctamp/io/events.hpp"
#include "ctamp/tamp/plan_check.hpp"

using namespace ctamp;
using namespace ctamp::execution;

namespace {

const std::string kExamples = CTAMP_EXAMPLES_DIR;

struct Outcome {
  ExecutionReport report;
  WorldState truth;
  std::vector<InjectedFault> log;
  Accounting accounting;
};

Outcome run(const std::string& scene, const std::string& faults_yaml, ExecutionOptions opt = {},
        SimulationOptions sim_opt = {}) {
  const io::LoadedScene ls = io::build_scene(io::load_scene(kExamples + "/" + scene));
  const io::FaultScript script = io::load_faults_string(faults_yaml.empty() ? "faults: []\n" : faults_yaml, "test faults");
  SimulatedWorld sim(ls, script.faults, sim_opt);
  opt.solver.time_limit = 60;
  opt.solver = test_support::scaled(opt.solver);
  Outcome r;
  r.report = execute(ls, sim, opt);
  r.truth = sim.truth();
  r.log = sim.log();
  r.accounting = account(r.report.belief, r.truth, r.report.ever_seen);
  return r;
}

bool has_event(const ExecutionReport& r, const std::string& kind, const std::string& text) {
  return std::any_of(r.events.begin(), r.events.end(),
                     [&](const ExecutionEvent& e) { return e.kind == kind && e.what.find(text) != std::string::npos; });
}

std::string describe(const Outcome& r) {
  std::string s = r.report.message + "\n";
  for (const auto& e : r.report.events) s += "  " + e.kind + ": " + e.what + "\n";
  for (const auto& p : r.accounting.problems) s += "  accounting: " + p + "\n";
  return s;
}

const char* const kLong = "namo/long_detour.yaml";

}  // namespace

TEST(Execution, FaultFreeRunExecutesThePlanAsPlanned) {
  const Outcome r = run(kLong, "");
  ASSERT_TRUE(r.report.succeeded) << describe(r);
  EXPECT_EQ(r.report.replans, 0);
  EXPECT_NEAR(r.report.executed_effort, r.report.planned_effort, 1e-6);
  EXPECT_TRUE(r.accounting.ok) << describe(r);
  // The board was really moved and the robot really stands at the goal.
  EXPECT_GT((r.truth.find("board")->pose.translation() - Eigen::Vector3d(0, 0, 0.251)).norm(), 0.3);
  EXPECT_NEAR(r.truth.q[0], 3.0, 0.05);
}

// A push executed: the crate slides with the base in the simulated world to
// where the plan put it, no event along the way, the plan's effort spent.
TEST(Execution, APushMovesTheCrateWithTheBase) {
  const Outcome r = run("namo/crate.yaml", "");
  ASSERT_TRUE(r.report.succeeded) << describe(r);
  EXPECT_EQ(r.report.replans, 0);
  EXPECT_TRUE(r.report.events.empty()) << describe(r);
  EXPECT_NEAR(r.report.executed_effort, r.report.planned_effort, 1e-6);
  EXPECT_TRUE(r.accounting.ok) << describe(r);
  const auto pushed = std::find_if(r.report.executed.begin(), r.report.executed.end(),
                                   [](const ExecutedAction& a) { return a.name == "push"; });
  ASSERT_NE(pushed, r.report.executed.end());
  EXPECT_GT(r.truth.find("crate")->pose.translation().x(), 0.15 + 0.4);  // through the doorway
  EXPECT_NEAR(r.truth.q[0], 3.0, 0.05);
}

// A World that cannot slide objects gets plans without pushes or pulls.
TEST(Execution, AWorldThatCannotSlideGetsPlansWithoutSlides) {
  struct NoSlides : SimulatedWorld {
    using SimulatedWorld::SimulatedWorld;
    bool can_slide() const override { return false; }
  };
  const io::LoadedScene ls = io::build_scene(io::load_scene(kExamples + "/namo/crate.yaml"));
  NoSlides sim(ls, {}, {});
  ExecutionOptions opt;
  opt.solver.time_limit = 60;
  opt.solver = test_support::scaled(opt.solver);
  const ExecutionReport r = execute(ls, sim, opt);
  ASSERT_TRUE(r.succeeded) << r.message;
  EXPECT_EQ(r.replans, 0);
  for (const auto& a : r.executed) EXPECT_NE(a.name, "push");
  EXPECT_NEAR(sim.truth().find("crate")->pose.translation().x(), 0.0, 1e-9);  // left where it was
}

TEST(Execution, DroppedObjectIsReplannedOnce) {
  const Outcome r = run(kLong, "faults:\n  - {type: drop, at: 0.3}\n");
  ASSERT_EQ(r.log.size(), 1u);
  EXPECT_TRUE(r.log[0].injected);
  ASSERT_TRUE(r.report.succeeded) << describe(r);
  EXPECT_EQ(r.report.replans, 1) << describe(r);
  EXPECT_TRUE(has_event(r.report, "unexpected", "fell from the gripper")) << describe(r);
  EXPECT_TRUE(r.accounting.ok) << describe(r);
  EXPECT_TRUE(r.truth.held.empty());
  EXPECT_NEAR(r.truth.q[0], 3.0, 0.05);
}

TEST(Execution, NewStaticObstacleOnThePathIsReplannedOnce) {
  const Outcome r = run(kLong, "faults:\n  - {type: new_static, at: 0.5, size: [0.4, 0.4, 0.8]}\n");
  ASSERT_EQ(r.log.size(), 1u);
  ASSERT_TRUE(r.log[0].injected) << r.log[0].what;
  ASSERT_TRUE(r.report.succeeded) << describe(r);
  EXPECT_EQ(r.report.replans, 1) << describe(r);
  EXPECT_TRUE(has_event(r.report, "seen", "new static object")) << describe(r);
  EXPECT_NE(r.report.belief.find("new_static_0"), nullptr);
  EXPECT_TRUE(r.accounting.ok) << describe(r);
}

TEST(Execution, NewMovableObstacleIsReplannedOnce) {
  // Halfway: the robot is carrying the board, with the rest of the way ahead
  // (later, the last drive may be too short to put the crate on).
  const Outcome r = run(kLong, "faults:\n  - {type: new_movable, at: 0.5, name: crate, size: [0.3, 0.08, 0.4], mass: 1}\n");
  ASSERT_EQ(r.log.size(), 1u);
  ASSERT_TRUE(r.log[0].injected) << r.log[0].what;
  ASSERT_TRUE(r.report.succeeded) << describe(r);
  EXPECT_EQ(r.report.replans, 1) << describe(r);
  const io::SceneObject* crate = r.report.belief.find("crate");
  ASSERT_NE(crate, nullptr);
  EXPECT_TRUE(crate->movable);
  EXPECT_TRUE(r.accounting.ok) << describe(r);
}

// An obstacle appears halfway while the board is carried (seed 7): the replan
// must put the board down first. Sampled spots beside the robot, with any yaw,
// were all out of the arm's reach there; the replaced plan's release posture,
// swung round the first arm joint, puts it on the floor beside the robot.
TEST(Execution, HeldBoardIsPutDownInTheReleasePosture) {
  ExecutionOptions opt;
  opt.solver.seed = 7;
  SimulationOptions so;
  so.seed = 7;
  const Outcome r = run(kLong, "faults:\n  - {type: new_static, at: 0.5, size: [0.4, 0.4, 0.8]}\n", opt, so);
  ASSERT_EQ(r.log.size(), 1u) << describe(r);
  ASSERT_TRUE(r.log[0].injected) << r.log[0].what;
  ASSERT_TRUE(r.report.succeeded) << describe(r);
  EXPECT_EQ(r.report.replans, 1) << describe(r);
  EXPECT_TRUE(r.accounting.ok) << describe(r);
}

TEST(Execution, GraspFailingTwiceNeedsTwoReplans) {
  const Outcome r = run(kLong, "faults:\n  - {type: grasp_fail, object: board, count: 2}\n");
  ASSERT_TRUE(r.report.succeeded) << describe(r);
  EXPECT_EQ(r.report.replans, 2) << describe(r);
  EXPECT_EQ(std::count_if(r.report.events.begin(), r.report.events.end(),
                          [](const ExecutionEvent& e) { return e.what.find("grasp of board failed") != std::string::npos; }),
            2);
  EXPECT_TRUE(r.accounting.ok) << describe(r);
}

TEST(Execution, GivesUpClearlyAfterMaxAttempts) {
  ExecutionOptions opt;
  opt.max_attempts = 3;
  const Outcome r = run(kLong, "faults:\n  - {type: grasp_fail, object: board, count: 50}\n", opt);
  EXPECT_FALSE(r.report.succeeded);
  EXPECT_EQ(r.report.replans, 4);  // the fourth event is the one given up on
  EXPECT_NE(r.report.message.find("gave up after 3 replans"), std::string::npos) << r.report.message;
  EXPECT_NE(r.report.message.find("grasp of board failed"), std::string::npos) << r.report.message;
  EXPECT_TRUE(r.accounting.ok) << describe(r);
}

TEST(Execution, ObjectNotWhereBelievedIsReplannedOnce) {
  const Outcome r = run(kLong, "faults:\n  - {type: pose_noise, object: board, offset: [0.3, 0.0, 0.0]}\n");
  ASSERT_TRUE(r.report.succeeded) << describe(r);
  EXPECT_EQ(r.report.replans, 1) << describe(r);
  EXPECT_TRUE(has_event(r.report, "seen", "board is not where it was believed")) << describe(r);
  EXPECT_TRUE(r.accounting.ok) << describe(r);
}

TEST(Execution, LimitedSensorSeesTheDisplacementOnlyWhenNear) {
  SimulationOptions so;
  so.sensor_range = 2.0;  // the board is 3 m from the start
  const Outcome r = run(kLong, "faults:\n  - {type: pose_noise, object: board, offset: [0.3, 0.0, 0.0]}\n", {}, so);
  ASSERT_TRUE(r.report.succeeded) << describe(r);
  EXPECT_EQ(r.report.replans, 1) << describe(r);
  const auto seen = std::find_if(r.report.events.begin(), r.report.events.end(), [](const ExecutionEvent& e) {
    return e.what.find("board is not where it was believed") != std::string::npos;
  });
  ASSERT_NE(seen, r.report.events.end());
  EXPECT_GT(seen->time, 0.5);  // not at the start: the robot had to drive closer
  EXPECT_LT(std::hypot(seen->x, seen->y), 2.0 + 0.3);
  EXPECT_TRUE(r.accounting.ok) << describe(r);
}

TEST(Execution, UnexpectedObjectInTheHandIsPutDownThenThePlanGoesOn) {
  const Outcome r = run(kLong,
                    "faults:\n  - {type: gripper_not_empty, object: {name: parcel, shape: box, size: [0.08, 0.3, 0.55], mass: 1}}\n");
  ASSERT_TRUE(r.report.succeeded) << describe(r);
  EXPECT_EQ(r.report.replans, 1) << describe(r);  // no contingency declared: an unexpected event
  EXPECT_TRUE(r.report.branches_taken.empty());
  EXPECT_TRUE(r.truth.held.empty());
  ASSERT_NE(r.truth.find("parcel"), nullptr);
  EXPECT_LT(r.truth.find("parcel")->pose.translation().z(), 0.5);  // on the floor
  EXPECT_TRUE(r.accounting.ok) << describe(r);
}

// A cup is too small to put down on the floor (the arm does not reach that
// low): the robot carries it to the table and puts it down there.
TEST(Execution, ObjectTheArmCannotSetOnTheFloorIsCarriedToASurface) {
  const Outcome r = run("replanning/open_table.yaml",
                        "faults:\n  - {type: gripper_not_empty, object: {name: mug, shape: cylinder, radius: 0.04,"
                        " length: 0.1, mass: 0.2}}\n");
  ASSERT_TRUE(r.report.succeeded) << describe(r);
  EXPECT_EQ(r.report.replans, 1) << describe(r);
  // Carried: the robot drives before it lets go of the mug.
  const auto release = std::find_if(r.report.executed.begin(), r.report.executed.end(), [](const auto& a) {
    return a.name == "place" && !a.args.empty() && a.args[0] == "mug";
  });
  ASSERT_NE(release, r.report.executed.end()) << describe(r);
  EXPECT_TRUE(std::any_of(r.report.executed.begin(), release, [](const auto& a) { return a.name == "move-base"; }))
      << describe(r);
  ASSERT_NE(r.truth.find("mug"), nullptr);
  EXPECT_GT(r.truth.find("mug")->pose.translation().z(), 0.5) << describe(r);  // on the table
  EXPECT_EQ(r.truth.held, "can");
  EXPECT_TRUE(r.accounting.ok) << describe(r);
}

TEST(Execution, ContemplatedGripperNotEmptyTakesItsBranchWithoutReplanning) {
  const Outcome r = run("replanning/namo_contingencies.yaml",
                    "faults:\n  - {type: gripper_not_empty, object: {name: parcel, shape: box, size: [0.08, 0.3, 0.55], mass: 1}}\n");
  ASSERT_TRUE(r.report.succeeded) << describe(r);
  EXPECT_EQ(r.report.replans, 0) << describe(r);
  ASSERT_EQ(r.report.branches_taken.size(), 1u);
  EXPECT_EQ(r.report.branches_taken[0], "gripper holds parcel");
  EXPECT_TRUE(r.accounting.ok) << describe(r);
}

TEST(Execution, ContemplatedOcclusionTakesItsBranchWithoutReplanning) {
  SimulationOptions so;
  so.sensor_range = 1.5;  // the cup is seen on the way to the table, not at the start
  const Outcome r = run("replanning/open_table.yaml",
                        "faults:\n  - {type: new_movable, name: cup, shape: cylinder, radius: 0.04, length: 0.1,"
                        " pose: [1.19, 0, 0.751, 0], mass: 0.2}\n",
                        {}, so);
  ASSERT_TRUE(r.report.succeeded) << describe(r);
  EXPECT_EQ(r.report.replans, 0) << describe(r);
  ASSERT_EQ(r.report.branches_taken.size(), 1u) << describe(r);
  EXPECT_EQ(r.report.branches_taken[0], "can occluded by cup");
  EXPECT_TRUE(has_event(r.report, "contemplated", "new movable object cup")) << describe(r);
  EXPECT_EQ(r.truth.held, "can");
  EXPECT_GT((r.truth.find("cup")->pose.translation() - Eigen::Vector3d(1.19, 0, 0.751)).norm(), 0.05);  // moved aside
  EXPECT_TRUE(r.accounting.ok) << describe(r);
}

TEST(Execution, WithoutTheOccluderTheNominalPlanRuns) {
  const Outcome r = run("replanning/open_table.yaml", "");
  ASSERT_TRUE(r.report.succeeded) << describe(r);
  EXPECT_EQ(r.report.replans, 0);
  EXPECT_TRUE(r.report.branches_taken.empty());
  EXPECT_NEAR(r.report.executed_effort, r.report.planned_effort, 1e-6);
  // The occlusion branch was planned and costs more; the expected effort weighs both.
  const ConditionalPlan& cp = r.report.first_plan;
  EXPECT_EQ(cp.uncovered(), 0);
  ASSERT_TRUE(std::isfinite(r.report.worst_effort));
  EXPECT_LT(r.report.planned_effort, r.report.worst_effort);
  ASSERT_EQ(cp.branches[0].decisions.size(), 1u);
  const Decision& d = cp.branches[0].decisions[0];
  double prefix = 0;
  for (std::size_t i = 0; i < d.action; ++i) prefix += cp.branches[0].plan.actions[i].effort;
  const double branch = prefix + cp.branches[static_cast<std::size_t>(d.child)].plan.total_effort;
  EXPECT_NEAR(r.report.expected_effort, d.probability * branch + (1 - d.probability) * r.report.planned_effort, 1e-9);
  EXPECT_NEAR(r.report.worst_effort, std::max(branch, r.report.planned_effort), 1e-9);
  EXPECT_EQ(r.truth.held, "can");
}

TEST(Execution, CancelledBeforeItStarts) {
  ExecutionOptions opt;
  opt.solver.stop.request_stop();
  const Outcome r = run(kLong, "", opt);
  EXPECT_FALSE(r.report.succeeded);
  EXPECT_EQ(r.report.replans, 0);
  EXPECT_NE(r.report.message.find("stopped on request"), std::string::npos) << r.report.message;
  EXPECT_TRUE(r.report.executed.empty());
}

TEST(Execution, GraspFailuresCountPerObject) {
  // Failures scripted for an object that is never grasped do not touch the board's grasp.
  const Outcome r = run(kLong,
                        "faults:\n  - {type: grasp_fail, object: ghost, count: 3}\n"
                        "  - {type: grasp_fail, object: board, count: 1}\n");
  ASSERT_TRUE(r.report.succeeded) << describe(r);
  EXPECT_EQ(r.report.replans, 1) << describe(r);
}

TEST(ConditionalPlan, BranchesAtThePickWithExpectedAndWorstEffort) {
  const io::LoadedScene ls = io::build_scene(io::load_scene(kExamples + "/replanning/namo_contingencies.yaml"));
  const tamp::SolverOptions opt = test_support::scaled({});
  const ConditionalPlan cp = plan_conditional(ls, initial_state(ls), opt);
  ASSERT_TRUE(cp.solved());
  ASSERT_EQ(cp.branches.size(), 2u);
  ASSERT_EQ(cp.branches[0].decisions.size(), 1u);
  const Decision& d = cp.branches[0].decisions[0];
  ASSERT_EQ(d.child, 1);
  EXPECT_EQ(d.condition, "gripper holds parcel");
  // Checked where the arm leaves the tucked pose towards the board.
  const auto& acts = cp.branches[0].plan.actions;
  ASSERT_LT(d.action + 1, acts.size());
  EXPECT_EQ(acts[d.action].name, "move-arm");
  EXPECT_EQ(acts[d.action + 1].name, "pick");
  // The branch starts with the parcel in the hand and puts it down first.
  const PlanBranch& b = cp.branches[1];
  EXPECT_EQ(b.start.held, "parcel");
  ASSERT_TRUE(b.plan.status == tamp::Status::kSolved) << b.plan.message;
  const auto place = std::find_if(b.plan.actions.begin(), b.plan.actions.end(),
                                  [](const tamp::SolvedAction& a) { return a.name == "place"; });
  ASSERT_NE(place, b.plan.actions.end());
  EXPECT_EQ(place->object, "parcel");
  // Expected effort: p (prefix + branch) + (1 - p) nominal; the worst is the larger one.
  double prefix = 0;
  for (std::size_t i = 0; i < d.action; ++i) prefix += acts[i].effort;
  const double p = ls.scene.contingencies[0].probability;
  const double nominal = cp.branches[0].plan.total_effort, branch = prefix + b.plan.total_effort;
  EXPECT_NEAR(cp.expected_effort(), p * branch + (1 - p) * nominal, 1e-9);
  EXPECT_NEAR(cp.worst_effort(), std::max(nominal, branch), 1e-9);
  EXPECT_EQ(cp.uncovered(), 0);
  const std::string dot = cp.to_dot();
  EXPECT_NE(dot.find("gripper holds parcel"), std::string::npos);
  EXPECT_NE(dot.find("b0 -> b1"), std::string::npos);
}

// The occlusion's branch plans in the nominal world with the cup added: the
// motions the cup leaves clear are taken from the nominal plan's answers
// (the branches are solves of one session), and its plan still runs in that
// world.
TEST(ConditionalPlan, ABranchTakesTheAnswersItsObjectLeavesStanding) {
  const io::LoadedScene ls = io::build_scene(io::load_scene(kExamples + "/replanning/open_table.yaml"));
  tamp::SolverOptions opt = test_support::scaled({});
  int from_fewer = 0;  // answers kept from a world with fewer objects: only the branch's world has more
  opt.trace = [&](const std::string& line) {
    from_fewer += line.find("in a world with fewer objects") != std::string::npos ? 1 : 0;
  };
  const ConditionalPlan cp = plan_conditional(ls, initial_state(ls), opt);
  ASSERT_TRUE(cp.solved());
  ASSERT_EQ(cp.branches.size(), 2u);
  const PlanBranch& b = cp.branches[1];
  ASSERT_EQ(b.plan.status, tamp::Status::kSolved) << b.plan.message;
  EXPECT_GT(from_fewer, 0);
  EXPECT_LT(b.plan.stats.cached_queries, b.plan.stats.motion_queries);  // the cup is in some of the way
  const io::LoadedScene seen = rebase(ls, b.start);
  motion::RobotMotion rm(seen.model, seen.groups, seen.world);
  tamp::PlanCheck check;
  check.end = b.plan.actions.size();
  EXPECT_EQ(tamp::plan_conflict(seen, rm, b.start.held, b.start.q, b.plan.actions, check), "");
}

TEST(ConditionalPlan, StateAfterFollowsPicksAndPlaces) {
  const io::LoadedScene ls = io::build_scene(io::load_scene(kExamples + "/" + kLong));
  const tamp::SolverOptions opt = test_support::scaled({});
  const tamp::Solution sol = tamp::solve(ls, opt);
  ASSERT_EQ(sol.status, tamp::Status::kSolved);
  const WorldState start = initial_state(ls);
  std::size_t pick = 0, place = 0;
  for (std::size_t i = 0; i < sol.actions.size(); ++i) {
    if (sol.actions[i].name == "pick") pick = i;
    if (sol.actions[i].name == "place") place = i;
  }
  ASSERT_LT(pick, place);
  const WorldState carrying = state_after(ls, start, sol.actions, pick + 2);  // picked, arm tucked
  EXPECT_EQ(carrying.held, "board");
  EXPECT_GT(carrying.find("board")->pose.translation().z(), 0.4);  // lifted with the arm
  const WorldState after = state_after(ls, start, sol.actions, sol.actions.size());
  EXPECT_TRUE(after.held.empty());
  EXPECT_TRUE(after.find("board")->pose.isApprox(sol.actions[place].object_pose));
  EXPECT_TRUE(after.q.isApprox(sol.actions.back().path.back()));
}

// A drop while the second object is carried: the replan searches the KTree of
// the first plan and takes the steps that still hold (the drive back, say)
// instead of planning them anew; without the tree every step is new. Both
// reach the goal.
TEST(Execution, AReplanReusesTheStepsOfTheTreeThatStillHold) {
  for (bool reuse : {true, false}) {
    ExecutionOptions opt;
    opt.reuse_tree = reuse;
    const Outcome r = run("rearrange/rearrange.yaml", "faults:\n  - {type: drop, at: 0.4}\n", opt);
    ASSERT_TRUE(r.report.succeeded) << describe(r);
    ASSERT_EQ(r.report.replan_log.size(), 1u) << describe(r);
    if (reuse) {
      EXPECT_GT(r.report.replan_log[0].reused_edges, 0) << describe(r);
      EXPECT_TRUE(has_event(r.report, "replan", "steps reused")) << describe(r);
    } else {
      EXPECT_EQ(r.report.replan_log[0].reused_edges, 0) << describe(r);
    }
    EXPECT_TRUE(r.accounting.ok) << describe(r);
  }
}

// The board falls, is picked again, and then an obstacle appears while it is
// held: the replan puts it down where it is out of the way on (the put-down
// places are weighed with the plan after them), not in the doorway, from
// where it would be picked a third time.
TEST(Execution, AnObjectPutDownInAReplanIsNotInTheWayAgain) {
  const Outcome r = run(kLong,
                        "faults:\n  - {type: drop, at: 0.3}\n  - {type: new_static, at: 0.6, size: [0.4, 0.4, 0.8]}\n");
  ASSERT_TRUE(r.report.succeeded) << describe(r);
  EXPECT_EQ(r.report.replans, 2) << describe(r);
  const auto picks = std::count_if(r.report.executed.begin(), r.report.executed.end(),
                                   [](const ExecutedAction& a) { return a.name == "pick" && a.completed; });
  EXPECT_EQ(picks, 2) << describe(r);  // the first and the one after the drop
  EXPECT_TRUE(r.accounting.ok) << describe(r);
}

// Seed 2: an obstacle appears while the board is held, and the replanned
// board retreat grazes a wall between the planner's check points, which the
// monitor's points meet. Replanning from the same state with the same seed
// and cached answers made that plan five times over and gave up; a plan
// refused before the robot moves now makes the next replan take another
// seed, without the tree and the cache, and the run reaches the goal.
TEST(Execution, APlanRefusedAtOnceIsNotMadeAgain) {
  ExecutionOptions opt;
  opt.solver.seed = 2;
  SimulationOptions so;
  so.seed = 2;
  const Outcome r = run(kLong, "faults:\n  - {at: 0.25, type: new_static, size: [0.3, 0.3, 0.6]}\n", opt, so);
  ASSERT_TRUE(r.report.succeeded) << describe(r);
  EXPECT_LE(r.report.replans, 3) << describe(r);
  EXPECT_TRUE(r.accounting.ok) << describe(r);
}
