// The skill registry: an action of a user's domain (examples/custom_skill's
// wipe) planned and refined by a skill the test registers, its fact reaching
// the goal; failures of a skill reported with its reason; a shipped action's
// skill replaced; a domain action without a skill, a skill without an
// action and a bad name in a skill's goal atom refused as bad input.
#include <gtest/gtest.h>

#include <algorithm>

#include "../common/time_scale.hpp"
#include "ctamp/motion/effort.hpp"
#include "ctamp/tamp/skill.hpp"

namespace ctamp {
namespace {

io::LoadedScene wipe_scene(const std::string& goal = "") {
  io::Scene sc = io::load_scene(std::string(CTAMP_EXAMPLES_DIR) + "/custom_skill/wipe.yaml");
  if (!goal.empty()) sc.task.goal = goal;
  return io::build_scene(sc);
}

// Wipes from one stance west of the surface, for a fixed time; or fails as told.
class ScriptedWipe : public tamp::Skill {
 public:
  ScriptedWipe(const io::Scene& scene, double seconds) : scene_(scene), seconds_(seconds) {}
  void contribute(tamp::SymbolicProblem& p, const tamp::WorldState&) const override {
    for (const io::Surface& sf : scene_.surfaces) {
      const std::string sym = p.symbol(sf.name);
      p.stance("stance-" + sym, stance(sf).head<2>(), 0.0);
      p.fact("wipes-from", {sym, "stance-" + sym});
      p.cost("wipe-cost", {sym}, seconds_);
    }
  }
  tamp::SkillResult refine(tamp::SkillContext& c, const tamp::WorldState& s, const tamp::TreeAction& a,
                           double budget) override {
    ++calls;
    tamp::SkillResult r;
    if (!fail_with.empty()) {
      r.reason = tamp::FailureReason::kProven;
      r.why = fail_with;
      return r;
    }
    const io::Surface* sf = &scene_.surfaces.front();
    for (const io::Surface& x : scene_.surfaces) sf = x.name == a.args.at(0) ? &x : sf;
    r = c.drive(s, stance(*sf), "wipe", budget);
    for (tamp::SkillOutcome& o : r.outcomes) {
      tamp::SolvedAction w;
      w.name = "wipe";
      w.args = {sf->name};
      w.duration = seconds_;
      w.effort = c.effort_model().dwell(seconds_);
      o.actions.push_back(w);
      o.effort += w.effort;
      o.end.facts.insert({"wiped", sf->name});
      o.ktree_node = -1;
    }
    return r;
  }
  int calls = 0;
  std::string fail_with;

 private:
  static Eigen::Vector3d stance(const io::Surface& sf) {
    return {sf.x_min - 0.6, (sf.y_min + sf.y_max) / 2, 0.0};
  }
  const io::Scene& scene_;
  double seconds_;
};

tamp::SolverOptions with(const std::shared_ptr<tamp::Skill>& skill, const std::string& action = "wipe") {
  auto reg = std::make_shared<tamp::SkillRegistry>();
  reg->add(action, skill);
  tamp::SolverOptions opt;
  opt.skills = reg;
  return test_support::scaled(opt);
}

TEST(Skills, AUserActionIsPlannedAndItsFactReachesTheGoal) {
  const io::LoadedScene ls = wipe_scene();
  auto wipe = std::make_shared<ScriptedWipe>(ls.scene, 7.0);
  const tamp::SolverOptions opt = with(wipe);
  const tamp::Solution s = tamp::solve(ls, opt);
  ASSERT_EQ(s.status, tamp::Status::kSolved) << s.message;
  EXPECT_GE(wipe->calls, 1);
  const auto w = std::find_if(s.actions.begin(), s.actions.end(), [](const auto& a) { return a.name == "wipe"; });
  ASSERT_NE(w, s.actions.end());
  EXPECT_DOUBLE_EQ(w->effort, 7.0);
  // The drive before it ends at the skill's stance.
  ASSERT_NE(w, s.actions.begin());
  const auto& drive = *(w - 1);
  ASSERT_EQ(drive.name, "move-base");
  const io::Surface& sf = ls.scene.surfaces.front();
  EXPECT_NEAR(drive.path.back()[0], sf.x_min - 0.6, 1e-6);
  // The goal's fact, then the drive back to start.
  EXPECT_EQ(s.final_state.facts, (std::vector<std::vector<std::string>>{{"wiped", "table_top"}}));
  EXPECT_EQ(s.actions.back().name, "move-base");
  double total = 0.0;
  for (const auto& a : s.actions) total += a.effort;
  EXPECT_NEAR(s.total_effort, total, 1e-9);
  EXPECT_TRUE(tamp::unmet_goal(ls, s, opt.skills.get()).empty());
  // Without the registry the goal's predicate is no fluent of the engine's.
  EXPECT_THROW(tamp::unmet_goal(ls, s), io::SceneError);
}

TEST(Skills, AFailingSkillIsReportedWithItsReason) {
  const io::LoadedScene ls = wipe_scene();
  auto wipe = std::make_shared<ScriptedWipe>(ls.scene, 7.0);
  wipe->fail_with = "the sponge is dry";
  const tamp::Solution s = tamp::solve(ls, with(wipe));
  EXPECT_EQ(s.status, tamp::Status::kUnsolvable);
  EXPECT_NE(s.message.find("no refinement of (wipe table_top"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("the sponge is dry"), std::string::npos) << s.message;
  const auto f = std::find_if(s.failures.begin(), s.failures.end(),
                              [](const tamp::StepFailure& x) { return x.step.rfind("(wipe table_top", 0) == 0; });
  ASSERT_NE(f, s.failures.end());
  EXPECT_EQ(f->kind, "proven");
  EXPECT_NE(f->why.find("the sponge is dry"), std::string::npos) << f->why;
}

// Replaces the shipped move-base skill: every drive to a location through the context.
class CountingDrive : public tamp::Skill {
 public:
  explicit CountingDrive(const io::Scene& scene) : scene_(scene) {}
  std::optional<tamp::TreeAction> step(const tamp::PlanStep& a, tamp::PlanReading&) const override {
    if (a.scene.at(1).empty()) return std::nullopt;
    return tamp::TreeAction{a.action, {a.scene.at(1)}};
  }
  bool waypoint() const override { return true; }
  tamp::SkillResult refine(tamp::SkillContext& c, const tamp::WorldState& s, const tamp::TreeAction& a,
                           double budget) override {
    ++calls;
    for (const io::Location& l : scene_.locations) {
      if (l.name == a.args[0]) return c.drive(s, {l.base->x, l.base->y, l.base->yaw}, l.name, budget);
    }
    return {};
  }
  int calls = 0;

 private:
  const io::Scene& scene_;
};

TEST(Skills, AShippedActionsSkillCanBeReplaced) {
  const io::LoadedScene ls = io::build_scene(io::load_scene(std::string(CTAMP_EXAMPLES_DIR) + "/namo/short_detour.yaml"));
  auto drive = std::make_shared<CountingDrive>(ls.scene);
  const tamp::Solution s = tamp::solve(ls, with(drive, "move-base"));
  ASSERT_EQ(s.status, tamp::Status::kSolved) << s.message;
  EXPECT_GE(drive->calls, 1);  // the baseline run first, then the effort run (SolverOptions::baseline_first)
  EXPECT_NEAR(s.final_state.x, 3.0, 0.1);
}

TEST(Skills, ADomainActionWithoutASkillIsAnError) {
  const io::LoadedScene ls = wipe_scene();
  try {
    tamp::solve(ls, test_support::scaled(tamp::SolverOptions{}));
    FAIL() << "solved without a skill for wipe";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("action 'wipe' has no skill"), std::string::npos) << e.what();
  }
}

TEST(Skills, ASkillForAnActionTheDomainLacksIsAnError) {
  const io::LoadedScene ls = wipe_scene();
  tamp::SolverOptions opt = with(std::make_shared<ScriptedWipe>(ls.scene, 7.0));
  auto reg = std::make_shared<tamp::SkillRegistry>(*opt.skills);
  reg->add("polish", std::make_shared<ScriptedWipe>(ls.scene, 1.0));
  opt.skills = reg;
  try {
    tamp::solve(ls, opt);
    FAIL() << "accepted a skill for an action the domain lacks";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'polish'"), std::string::npos) << e.what();
  }
}

TEST(Skills, ABadNameInASkillsGoalAtomIsBadInput) {
  const io::LoadedScene ls = wipe_scene("(and (wiped tabel_top) (robot-at start))");
  try {
    tamp::solve(ls, with(std::make_shared<ScriptedWipe>(ls.scene, 7.0)));
    FAIL() << "accepted an unknown surface";
  } catch (const io::SceneError& e) {
    EXPECT_EQ(e.key_path(), "task.goal");
    EXPECT_NE(std::string(e.what()).find("unknown name 'tabel_top'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ctamp
