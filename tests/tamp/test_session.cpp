// A planning session (tamp/session.hpp): a replan searches the KTree of the
// solves before and takes the edges that still hold in the world as now
// seen, refining only those an event has spoilt (Castaman et al., Fig. 2).
#include <gtest/gtest.h>

#include "../common/time_scale.hpp"
#include "ctamp/tamp/plan_check.hpp"
#include "ctamp/tamp/session.hpp"

using namespace ctamp;

namespace {

io::Scene rearrange() { return io::load_scene(std::string(CTAMP_EXAMPLES_DIR) + "/rearrange/rearrange.yaml"); }

// What stops `plan` in `scene`'s world from the scene's start ("" if nothing).
std::string conflict(const io::LoadedScene& scene, const tamp::Solution& plan) {
  motion::RobotMotion rm(scene.model, scene.groups, scene.world);
  tamp::PlanCheck check;
  check.end = plan.actions.size();
  return tamp::plan_conflict(scene, rm, "", scene.q_start, plan.actions, check);
}

}  // namespace

TEST(Session, ASecondSolveFromTheSameStateReusesEveryStep) {
  const io::LoadedScene ls = io::build_scene(rearrange());
  const tamp::SolverOptions opt = test_support::scaled({});
  tamp::Session session;
  const tamp::Solution first = session.solve(ls, opt);
  ASSERT_EQ(first.status, tamp::Status::kSolved) << first.message;
  EXPECT_EQ(first.stats.reused_edges, 0);
  EXPECT_EQ(conflict(ls, first), "");
  const tamp::Solution again = session.solve(ls, opt);
  ASSERT_EQ(again.status, tamp::Status::kSolved) << again.message;
  EXPECT_GT(again.stats.reused_edges, 2);
  EXPECT_EQ(again.stats.motion_queries, 0);  // nothing planned anew
  EXPECT_EQ(again.stats.task_groundings, 0);  // the symbolic problems are those grounded before
  EXPECT_DOUBLE_EQ(again.total_effort, first.total_effort);
  ASSERT_EQ(again.actions.size(), first.actions.size());
  for (std::size_t i = 0; i < first.actions.size(); ++i) EXPECT_EQ(again.actions[i].name, first.actions[i].name);
  EXPECT_GE(static_cast<int>(again.ktree.size()), static_cast<int>(first.ktree.size()));
}

// A box appears on the drive back to the start: that drive is planned anew
// round it, the picks and places before it are taken from the tree, and the
// new plan runs in the new world where the old one does not.
TEST(Session, AReplanAfterANewObstacleRefinesOnlyWhatItBlocks) {
  io::Scene sc = rearrange();
  const io::LoadedScene ls = io::build_scene(sc);
  const tamp::SolverOptions opt = test_support::scaled({});
  tamp::Session session;
  const tamp::Solution first = session.solve(ls, opt);
  ASSERT_EQ(first.status, tamp::Status::kSolved) << first.message;
  ASSERT_EQ(first.actions.back().name, "move-base");
  const auto& back = first.actions.back().path;
  ASSERT_GE(back.size(), 2u);
  const Eigen::Vector2d mid = 0.5 * (back.front().head<2>() + back.back().head<2>());
  io::SceneObject box;
  box.name = "new_box";
  box.shape = geometry::Shape::box(0.3, 0.3, 0.8);
  box.pose.translation() << mid.x(), mid.y(), 0.401;
  sc.objects.push_back(box);
  const io::LoadedScene seen = io::build_scene(sc);
  EXPECT_NE(conflict(seen, first), "");  // the old plan drives through the box
  const tamp::Solution replan = session.solve(seen, opt);
  ASSERT_EQ(replan.status, tamp::Status::kSolved) << replan.message;
  EXPECT_EQ(conflict(seen, replan), "");
  EXPECT_GT(replan.stats.reused_edges, 0);
  EXPECT_GT(replan.stats.motion_queries, 0);  // the drive round the box
  EXPECT_LT(replan.stats.motion_queries, first.stats.motion_queries);
  EXPECT_TRUE(tamp::unmet_goal(seen, replan).empty());
}

// The effort search after the baseline asks many of the baseline's motion
// queries again, in the same world: they are answered from the session's
// cache, and the plan is still valid and no dearer than the baseline's.
TEST(Session, TheEffortSearchTakesTheBaselinesAnswersFromTheCache) {
  const io::LoadedScene ls = io::build_scene(rearrange());
  tamp::SolverOptions opt = test_support::scaled({});
  tamp::Session session;
  const tamp::Solution s = session.solve(ls, opt);
  ASSERT_EQ(s.status, tamp::Status::kSolved) << s.message;
  EXPECT_GT(s.stats.cached_queries, 0);
  EXPECT_LT(s.stats.cached_queries, s.stats.motion_queries);
  // The effort search's symbolic problem is the baseline's, grounded once.
  EXPECT_GT(s.stats.task_groundings, 0);
  EXPECT_LT(s.stats.task_groundings, s.stats.task_planner_calls);
  EXPECT_EQ(conflict(ls, s), "");
  opt.mode = tamp::Mode::kBlockedOnly;
  const tamp::Solution baseline = tamp::solve(ls, opt);
  ASSERT_EQ(baseline.status, tamp::Status::kSolved) << baseline.message;
  EXPECT_EQ(baseline.stats.cached_queries, 0);  // a fresh session, one run: nothing asked twice
  EXPECT_LE(s.total_effort, baseline.total_effort + 1e-9);
}
