// The NAMO examples as behaviour tests: effort mode moves the board only where
// moving pays, the baseline only where there is no detour.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <atomic>
#include <sstream>
#include <thread>

#include "../common/time_scale.hpp"
#include "ctamp/tamp/solver.hpp"

using namespace ctamp;

namespace {
tamp::Solution run(const std::string& scene, tamp::Mode mode) {
  const io::LoadedScene ls = io::build_scene(io::load_scene(std::string(CTAMP_EXAMPLES_DIR) + "/namo/" + scene));
  tamp::SolverOptions opt;
  opt.mode = mode;
  opt.seed = 1;
  opt.time_limit = 60;
  return tamp::solve(ls, test_support::scaled(opt));
}
bool moved(const tamp::Solution& s, const std::string& o) {
  return std::find(s.moved_objects.begin(), s.moved_objects.end(), o) != s.moved_objects.end();
}
}  // namespace

TEST(Namo, LongDetourEffortModeMovesTheBoardAndBeatsTheBaseline) {
  const tamp::Solution effort = run("long_detour.yaml", tamp::Mode::kEffort);
  ASSERT_EQ(effort.status, tamp::Status::kSolved) << effort.message;
  EXPECT_TRUE(moved(effort, "board"));
  const tamp::Solution base = run("long_detour.yaml", tamp::Mode::kBlockedOnly);
  ASSERT_EQ(base.status, tamp::Status::kSolved) << base.message;
  EXPECT_FALSE(moved(base, "board"));
  EXPECT_LT(effort.total_effort, base.total_effort);
  // The effort is the sum of the actions' efforts, and pick precedes place.
  double sum = 0;
  int pick = -1, place = -1;
  for (std::size_t i = 0; i < effort.actions.size(); ++i) {
    sum += effort.actions[i].effort;
    if (effort.actions[i].name == "pick") pick = static_cast<int>(i);
    if (effort.actions[i].name == "place") place = static_cast<int>(i);
  }
  EXPECT_NEAR(sum, effort.total_effort, 1e-9);
  EXPECT_GE(pick, 0);
  EXPECT_GT(place, pick);
  EXPECT_GT(effort.stats.task_planner_calls, 1);
  EXPECT_GT(effort.stats.lazy_queries, 0);
  // The move aside is a root edge of its own: the drive is refined, then
  // refined on from where the board was put down (without the baseline's run,
  // whose counts a solve adds to its own). The baseline's detour is one.
  EXPECT_EQ(base.stats.refinements, 1);
  const io::LoadedScene ls = io::build_scene(io::load_scene(std::string(CTAMP_EXAMPLES_DIR) + "/namo/long_detour.yaml"));
  tamp::SolverOptions alone;
  alone.seed = 1;
  alone.baseline_first = false;
  const tamp::Solution own = tamp::solve(ls, test_support::scaled(alone));
  ASSERT_EQ(own.status, tamp::Status::kSolved) << own.message;
  EXPECT_TRUE(moved(own, "board"));
  EXPECT_GE(own.stats.refinements, 2);
}

TEST(Namo, ShortDetourNobodyMovesAnything) {
  for (tamp::Mode m : {tamp::Mode::kEffort, tamp::Mode::kBlockedOnly}) {
    const tamp::Solution s = run("short_detour.yaml", m);
    ASSERT_EQ(s.status, tamp::Status::kSolved) << s.message;
    EXPECT_TRUE(s.moved_objects.empty());
    ASSERT_EQ(s.actions.size(), 1u);
    EXPECT_EQ(s.actions[0].name, "move-base");
  }
}

TEST(Namo, AllBlockedIsSolvedByMovingInBothModes) {
  for (tamp::Mode m : {tamp::Mode::kEffort, tamp::Mode::kBlockedOnly}) {
    const tamp::Solution s = run("all_blocked.yaml", m);
    ASSERT_EQ(s.status, tamp::Status::kSolved) << s.message;
    EXPECT_TRUE(moved(s, "board"));
  }
}

TEST(Namo, UnsupportedGoalsAndBudgetsAreReported) {
  io::LoadedScene ls = io::build_scene(io::load_scene(std::string(CTAMP_EXAMPLES_DIR) + "/namo/all_blocked.yaml"));
  tamp::SolverOptions opt;
  opt.max_attempts = 2;  // the lazy and the full query, then nothing is left for a relocation
  const tamp::Solution s = tamp::solve(ls, test_support::scaled(opt));
  EXPECT_NE(s.status, tamp::Status::kSolved);
  EXPECT_NE(s.message.find("Tried:"), std::string::npos) << s.message;
  // A fluent no skill reaches, and a goal that does not parse: bad input, named by its key.
  for (const char* goal : {"(item-at board p)", "(robot-at goal"}) {
    ls.scene.task.goal = goal;
    try {
      tamp::solve(ls, opt);
      ADD_FAILURE() << "the goal " << goal << " was accepted";
    } catch (const io::SceneError& e) {
      EXPECT_EQ(e.key_path(), "task.goal");
      EXPECT_NE(e.message().find(goal[1] == 'i' ? "no skill that reaches (item-at" : "unbalanced parentheses"),
                std::string::npos)
          << e.what();
    }
  }
}

TEST(ClutteredTable, TheCanIsPickedAfterTheCupsAreMovedAside) {
  for (tamp::Mode m : {tamp::Mode::kEffort, tamp::Mode::kBlockedOnly}) {
    const io::LoadedScene ls =
        io::build_scene(io::load_scene(std::string(CTAMP_EXAMPLES_DIR) + "/cluttered_table/table.yaml"));
    tamp::SolverOptions opt;
    opt.mode = m;
    opt.time_limit = 120;
    const tamp::Solution s = tamp::solve(ls, test_support::scaled(opt));
    ASSERT_EQ(s.status, tamp::Status::kSolved) << s.message;
    EXPECT_EQ(s.actions.front().name, "move-base");  // drives to the table first
    EXPECT_EQ(s.actions.back().name, "pick");
    EXPECT_EQ(s.actions.back().object, "can");
    EXPECT_TRUE(moved(s, "cup1"));
    EXPECT_TRUE(moved(s, "cup2"));
    // Manipulation effort counts: arm motions, grasps and releases are in the total.
    double arm = 0;
    for (const auto& a : s.actions) arm += a.name == "move-arm" ? a.effort : 0.0;
    EXPECT_GT(arm, 0.0);
    EXPECT_GT(s.total_effort, s.actions.front().effort + arm);
  }
}

// Twenty cups round the can: every occluder cleared is cleared once, off the
// lazy arm path it was cleared from (before, the next depth planned a fresh
// path through the cup's new place, and cleared it again until the attempts
// ran out).
TEST(ClutteredTable, DenseTableClearsEachOccluderOnce) {
  std::ifstream in(std::string(CTAMP_TEST_DATA_DIR) + "/scenes/dense_table.yaml");
  ASSERT_TRUE(in) << "missing test scene";
  const std::string yaml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const io::LoadedScene ls = io::build_scene(io::load_scene_string(yaml, CTAMP_EXAMPLES_DIR, "dense_table.yaml"));
  tamp::SolverOptions opt;
  opt.time_limit = 120;
  const tamp::Solution s = tamp::solve(ls, test_support::scaled(opt));
  ASSERT_EQ(s.status, tamp::Status::kSolved) << s.message;
  EXPECT_EQ(s.actions.back().name, "pick");
  EXPECT_EQ(s.actions.back().object, "can");
  ASSERT_FALSE(s.moved_objects.empty());  // the can is occluded
  for (const auto& o : s.moved_objects) {
    EXPECT_EQ(std::count(s.moved_objects.begin(), s.moved_objects.end(), o), 1) << o << " moved more than once";
  }
}

// A can out of every reach (lifted 2 m above the table): each of the four
// rounds of base sampling finds nothing, and only then is it reported, as a
// sampling failure that says how many rounds found none.
TEST(ClutteredTable, UnreachableCanIsReportedAfterEveryRound) {
  io::LoadedScene ls = io::build_scene(io::load_scene(std::string(CTAMP_EXAMPLES_DIR) + "/cluttered_table/table.yaml"));
  bool lifted = false;
  for (auto& o : ls.scene.objects) {
    if (o.name != "can") continue;
    o.pose.translation().z() += 2.0;
    ls.world.set_pose("can", o.pose);
    lifted = true;
  }
  ASSERT_TRUE(lifted);
  tamp::SolverOptions opt;
  opt.time_limit = 60;
  const tamp::Solution s = tamp::solve(ls, test_support::scaled(opt));
  // Sampling found none: not a proof, so "limit reached", saying so.
  EXPECT_EQ(s.status, tamp::Status::kLimitReached) << s.message;
  EXPECT_NE(s.message.find("not a proof"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("none sampled in 4 rounds"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("round 4: no base pose sampled"), std::string::npos) << s.message;
  EXPECT_TRUE(s.actions.empty());
}

// Energy is the alternative effort: the same scene is solved with every action
// costed in joules, and the total is the sum of the actions' efforts.
TEST(Namo, EnergyEffortIsAccepted) {
  const io::LoadedScene ls = io::build_scene(io::load_scene(std::string(CTAMP_EXAMPLES_DIR) + "/namo/long_detour.yaml"));
  tamp::SolverOptions opt;
  opt.effort = "energy";
  const tamp::Solution s = tamp::solve(ls, test_support::scaled(opt));
  ASSERT_EQ(s.status, tamp::Status::kSolved) << s.message;
  double sum = 0, seconds = 0;
  for (const auto& a : s.actions) sum += a.effort, seconds += a.duration;
  EXPECT_NEAR(s.total_effort, sum, 1e-6);
  EXPECT_GT(s.total_effort, 20.0 * seconds);  // idle power alone is 20 W
}

// A replan reuses the placements of the plan it replaces (SolverOptions::placement_hints):
// a hinted placement that is still valid is refined as a branch of its own.
TEST(Namo, PlacementHintsAreRefinedFirst) {
  const io::LoadedScene ls = io::build_scene(io::load_scene(std::string(CTAMP_EXAMPLES_DIR) + "/namo/long_detour.yaml"));
  auto solve_tracing = [](const io::LoadedScene& scene, const tamp::SolverOptions& base, std::vector<std::string>& lines) {
    tamp::SolverOptions opt = test_support::scaled(base);
    opt.trace = [&](const std::string& line) { lines.push_back(line); };
    return tamp::solve(scene, opt);
  };
  auto refined_at = [](const std::vector<std::string>& lines, const Eigen::Vector3d& p) {
    char where[64];
    std::snprintf(where, sizeof where, "relocation of board to (%.2f, %.2f)", p.x(), p.y());
    return std::any_of(lines.begin(), lines.end(), [&](const std::string& l) { return l.find(where) != std::string::npos; });
  };
  std::vector<std::string> lines;
  const tamp::Solution first = solve_tracing(ls, {}, lines);
  ASSERT_EQ(first.status, tamp::Status::kSolved) << first.message;
  const auto place = std::find_if(first.actions.begin(), first.actions.end(),
                                  [](const tamp::SolvedAction& a) { return a.name == "place"; });
  ASSERT_NE(place, first.actions.end());
  // The hint is that placement and stance, both 5 cm along x: the replan
  // draws the same samples as the first plan did, so the placement itself
  // would be found again without any hint.
  geometry::Isometry used = place->object_pose;
  used.translation().x() += 0.05;
  Eigen::VectorXd stance = (place - 1)->path.back();  // the arm's motion to the release
  stance[0] += 0.05;
  // The robot starts elsewhere: the placement stays valid.
  io::LoadedScene moved_start = ls;
  moved_start.q_start[1] += 0.7;
  lines.clear();
  const tamp::Solution fresh = solve_tracing(moved_start, {}, lines);
  ASSERT_EQ(fresh.status, tamp::Status::kSolved) << fresh.message;
  EXPECT_FALSE(refined_at(lines, used.translation()));  // no sample lands there by chance
  // A hint inside the wall is checked like any sample and dropped; the valid one is refined.
  geometry::Isometry wall = geometry::Isometry::Identity();
  wall.translation() << 0.0, 3.0, 0.251;
  tamp::SolverOptions hinted;
  hinted.placement_hints["board"] = {{wall, {}}, {used, stance}};
  lines.clear();
  const tamp::Solution reused = solve_tracing(moved_start, hinted, lines);
  ASSERT_EQ(reused.status, tamp::Status::kSolved) << reused.message;
  EXPECT_TRUE(refined_at(lines, used.translation()));
  EXPECT_TRUE(std::any_of(lines.begin(), lines.end(), [](const std::string& l) {
    return l.find("placement hint for board at") != std::string::npos &&
           l.find("the earlier stance still holds") != std::string::npos;
  }));  // the earlier stance, not a fresh base sample
  EXPECT_TRUE(std::any_of(lines.begin(), lines.end(), [](const std::string& l) {
    return l.find("placement hint for board at (0.00, 3.00) dropped: not free") != std::string::npos;
  }));
}

// Closed in by fixed walls: the floor grid proves that no way out exists, so
// the answer is unsolvable (a proof), not a limit reached.
TEST(Namo, AGoalOutsideAClosedRoomIsProvenUnsolvable) {
  const io::LoadedScene ls =
      io::build_scene(io::load_scene(std::string(CTAMP_TEST_DATA_DIR) + "/scenes/walled_in.yaml"));
  tamp::SolverOptions opt;
  const tamp::Solution sol = tamp::solve(ls, test_support::scaled(opt));
  EXPECT_EQ(sol.status, tamp::Status::kUnsolvable) << sol.message;
  EXPECT_NE(sol.message.find("no path exists"), std::string::npos) << sol.message;
  ASSERT_FALSE(sol.failures.empty());
  EXPECT_EQ(sol.failures.front().kind, "proven");
}

namespace {
// What a plan is, to compare two: its actions, their arguments and efforts,
// the configurations its motions pass through, and the total.
std::string plan_signature(const tamp::Solution& s) {
  std::ostringstream o;
  o.precision(12);
  o << tamp::to_string(s.status) << " " << s.total_effort << "\n";
  for (const auto& a : s.actions) {
    o << a.name;
    for (const auto& x : a.args) o << " " << x;
    o << " effort " << a.effort << " path";
    for (const auto& q : a.path) o << " " << q.transpose();
    o << "\n";
  }
  return o.str();
}
}  // namespace

// One seed, one plan: the same solve twice in one process, the second beside
// two threads that keep both cores busy, gives the same plan (OMPL's seeds
// restart with every solve; the motion queries stop at a count of checks,
// not at a time).
TEST(Namo, TheSameSeedGivesTheSamePlanTwiceInOneProcessAndUnderLoad) {
  const io::LoadedScene ls = io::build_scene(io::load_scene(std::string(CTAMP_EXAMPLES_DIR) + "/namo/long_detour.yaml"));
  tamp::SolverOptions opt;
  opt.seed = 5;
  const tamp::Solution first = tamp::solve(ls, test_support::scaled(opt));
  ASSERT_EQ(first.status, tamp::Status::kSolved) << first.message;
  std::atomic<bool> done{false};
  std::vector<std::thread> load;
  for (int i = 0; i < 2; ++i) {
    load.emplace_back([&done] {
      volatile double x = 1.0;
      while (!done.load()) x = x * 1.0000001 + 1e-9;
    });
  }
  const tamp::Solution second = tamp::solve(ls, test_support::scaled(opt));
  done = true;
  for (auto& t : load) t.join();
  EXPECT_EQ(plan_signature(first), plan_signature(second));
  opt.seed = 6;  // and the seed matters: another one plans other paths
  EXPECT_NE(plan_signature(first), plan_signature(tamp::solve(ls, test_support::scaled(opt))));
}
