// Quantified conditional effects (issue 24): a container's move carries its
// content through forall/when. Grounding of the effect, h_FF's value with the
// goal-deletion penalty and negation facts on hand-computed states, and
// generated instances of task_bench's containers family solved and validated.
#include <gtest/gtest.h>

#include "ctamp/task/heuristics.hpp"
#include "task_test_util.hpp"

namespace {

using namespace ctamp::task;
using ctamp_task_test::ground_text;
using ctamp_task_test::names;
using ctamp_task_test::ops_named;
using ctamp_task_test::state_of;
using Names = std::set<std::string>;

// Untyped on purpose: (package ?p) is static, inside the when-condition, and
// must be compiled away per binding (no effect for t or the locations).
const char* kTruck = R"((define (domain truck)
  (:requirements :strips :conditional-effects :negative-preconditions)
  (:predicates (at ?x ?l) (in ?p ?t) (road ?a ?b) (carried ?p) (package ?p) (truck ?t))
  (:action load :parameters (?p ?t ?l)
    :precondition (and (package ?p) (truck ?t) (at ?t ?l) (at ?p ?l) (not (carried ?p)))
    :effect (and (in ?p ?t) (carried ?p)))
  (:action unload :parameters (?p ?t ?l)
    :precondition (and (package ?p) (truck ?t) (at ?t ?l) (in ?p ?t))
    :effect (and (not (in ?p ?t)) (not (carried ?p))))
  (:action drive :parameters (?t ?a ?b)
    :precondition (and (truck ?t) (at ?t ?a) (road ?a ?b))
    :effect (and (at ?t ?b) (not (at ?t ?a))
                 (forall (?p) (when (and (package ?p) (in ?p ?t)) (and (at ?p ?b) (not (at ?p ?a)))))))))";

std::string truck_problem(const std::string& goal) {
  return R"((define (problem one) (:domain truck) (:objects p q t l0 l1)
  (:init (package p) (package q) (truck t) (road l0 l1) (road l1 l0) (at t l0) (at p l0) (at q l0))
  (:goal )" + goal + "))";
}

TEST(ConditionalEffects, ForallWhenGroundsOneEffectPerPackageWithBothLiterals) {
  const auto t = ground_text(kTruck, truck_problem("(at p l1)"));
  const auto drive = ops_named(*t, "(drive t l0 l1)");
  ASSERT_EQ(drive.size(), 1u);
  const Operator& op = t->op(drive[0]);
  EXPECT_EQ(names(*t, op.pre_pos), (Names{"(at t l0)"}));  // (truck t), (road l0 l1) are static
  EXPECT_EQ(names(*t, op.add), (Names{"(at t l1)"}));
  EXPECT_EQ(names(*t, op.del), (Names{"(at t l0)"}));
  // One effect per package (not for t, l0, l1: (package ?p) is false and
  // static there), each holding both literals of the when under one condition.
  ASSERT_EQ(op.cond.size(), 2u);
  std::set<std::vector<Names>> effects;
  for (const ConditionalEffect& ce : op.cond) {
    EXPECT_TRUE(ce.pre_neg.empty());
    effects.insert({names(*t, ce.pre_pos), names(*t, ce.add), names(*t, ce.del)});
  }
  const std::set<std::vector<Names>> expected{
      {Names{"(in p t)"}, Names{"(at p l1)"}, Names{"(at p l0)"}},
      {Names{"(in q t)"}, Names{"(at q l1)"}, Names{"(at q l0)"}}};
  EXPECT_EQ(effects, expected);
  // Moving carries p only.
  const State s = t->apply(state_of(*t, {"(at t l0)", "(at p l0)", "(at q l0)", "(in p t)", "(carried p)"}), drive[0]);
  EXPECT_TRUE(s.test(t->find_fact("(at p l1)")));
  EXPECT_FALSE(s.test(t->find_fact("(at p l0)")));
  EXPECT_TRUE(s.test(t->find_fact("(at q l0)")));
}

double h_ff(const GroundTask& t, const State& s, std::vector<std::string>* helpful = nullptr) {
  auto h = make_heuristic(t, HeuristicKind::kFF, false, true);
  const double v = h->evaluate(s, t.goal());
  if (helpful) {
    for (OpId o : h->helpful()) helpful->push_back(t.op(o).name);
  }
  return v;
}

bool contains(const std::vector<std::string>& v, const std::string& x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

// By hand: load p, drive l0 l1 (2 actions), and p's goal reached through the
// drive's conditional effect costs its protection, the unload (1): h = 3.
TEST(ConditionalEffects, GoalReachedThroughAConditionalEffectPaysItsProtection) {
  const auto t = ground_text(kTruck, truck_problem("(at p l1)"));
  EXPECT_EQ(h_ff(*t, t->initial_state()), 3.0);
  const State there = state_of(*t, {"(at t l1)", "(at p l1)", "(at q l0)", "(in p t)", "(carried p)"});
  EXPECT_EQ(h_ff(*t, there), 0.0);
}

// The truck must go back to l0 with p inside, at its goal l1: the relaxed
// plan's drive l1 l0 deletes (at p l1) through its conditional effect. h =
// 1 (drive) + 1 (unload p first); the unload is helpful, and after it h = 1.
TEST(ConditionalEffects, RelaxedPlanDeletingAHeldGoalMakesTheUnloadHelpful) {
  const auto t = ground_text(kTruck, truck_problem("(and (at p l1) (at t l0))"));
  const State s = state_of(*t, {"(at t l1)", "(at p l1)", "(at q l0)", "(in p t)", "(carried p)"});
  std::vector<std::string> helpful;
  EXPECT_EQ(h_ff(*t, s, &helpful), 2.0);
  EXPECT_TRUE(contains(helpful, "(unload p t l1)"));
  EXPECT_TRUE(contains(helpful, "(drive t l1 l0)"));
  const State unloaded = state_of(*t, {"(at t l1)", "(at p l1)", "(at q l0)"});
  EXPECT_EQ(h_ff(*t, unloaded), 1.0);
}

// A negative goal counts in the relaxation (FF's negation facts): p carried
// and the goal (not (carried p)) needs the unload, h = 1 (it was 0).
TEST(ConditionalEffects, NegativeGoalCountsTheActionThatFalsifiesIt) {
  const auto t = ground_text(kTruck, truck_problem("(not (carried p))"));
  const State s = state_of(*t, {"(at t l0)", "(at p l0)", "(at q l0)", "(in p t)", "(carried p)"});
  std::vector<std::string> helpful;
  EXPECT_EQ(h_ff(*t, s, &helpful), 1.0);
  EXPECT_EQ(helpful, (std::vector<std::string>{"(unload p t l0)"}));
  EXPECT_EQ(h_ff(*t, t->initial_state()), 0.0);
}

// A relaxed plan may not load p into a second truck while it is in the first:
// load's (not (carried p)) is a negation fact, so the unload is counted too.
TEST(ConditionalEffects, NegativePreconditionCountsInTheRelaxedPlan) {
  const std::string problem = R"((define (problem two) (:domain truck) (:objects p t u l0 l1)
  (:init (package p) (truck t) (truck u) (road l0 l1) (at t l0) (at u l0) (at p l0) (in p t) (carried p))
  (:goal (in p u))))";
  const auto t = ground_text(kTruck, problem);
  EXPECT_EQ(h_ff(*t, t->initial_state()), 2.0);  // unload p t l0, load p u l0
}

ctamp_task_test::TaskPtr ground_data(const std::string& domain, const std::string& problem) {
  const std::string dir = std::string(CTAMP_TEST_DATA_DIR) + "/containers/";
  const ctamp::pddl::Domain d = ctamp::pddl::parse_domain_file(dir + domain);
  const ctamp::pddl::Problem p = ctamp::pddl::parse_problem_file(d, dir + problem);
  return GroundTask::ground(d, p);
}

// Generated by bench/gen_containers.py (task_bench --family containers). The
// expansion bounds are about ten times what FF's mode needs now; before the
// goal-deletion penalty it needed 28,000 to 92,000 and more (EHC failed).
struct Generated {
  const char* name;
  const char* domain;
  const char* problem;
  std::uint64_t max_expansions;
};

class GeneratedContainers : public ::testing::TestWithParam<Generated> {};

TEST_P(GeneratedContainers, SolvedInFFModeAndValidated) {
  const auto t = ground_data(GetParam().domain, GetParam().problem);
  SearchOptions o;
  o.termination.set_max_expansions(GetParam().max_expansions);
  const SearchResult r = search(*t, o);
  ctamp_task_test::expect_valid_plan(*t, r);
  EXPECT_FALSE(r.stats.ehc_failed);
}

// EHC's breadth-first step expands each depth lowest h first: the improving
// state is still found at FF's depth (plans as short), with fewer evaluations
// where a truck must drive and come back before h falls. The gap grows with
// the instance (150 packages: 8,944 evaluations against 61,653); at 50 it is
// small but fixed, the search being deterministic.
TEST(EnforcedHillClimbing, LayerOrderEvaluatesLessThanGenerationOrder) {
  const auto t = ground_data("typed-pos-domain.pddl", "containers-50-6-3-s1.pddl");
  SearchOptions layered;
  layered.termination.set_max_expansions(2000);
  SearchOptions generated = layered;
  generated.ehc_layer_order = false;
  const SearchResult a = search(*t, layered), b = search(*t, generated);
  ctamp_task_test::expect_valid_plan(*t, a);
  ctamp_task_test::expect_valid_plan(*t, b);
  EXPECT_FALSE(a.stats.ehc_failed);
  EXPECT_FALSE(b.stats.ehc_failed);
  EXPECT_LT(a.stats.evaluations, b.stats.evaluations);
  EXPECT_LE(a.plan.size(), b.plan.size() + b.plan.size() / 10);
}

INSTANTIATE_TEST_SUITE_P(Family, GeneratedContainers,
                         ::testing::Values(Generated{"UntypedNeg25", "untyped-neg-domain.pddl", "containers-25-5-2-s1.pddl", 3000},
                                           Generated{"TypedPos50", "typed-pos-domain.pddl", "containers-50-6-3-s1.pddl", 2000}),
                         [](const ::testing::TestParamInfo<Generated>& info) { return std::string(info.param.name); });

}  // namespace
