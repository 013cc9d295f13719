// Tests of GroundTask::with_costs, the cost view the TAMP engine searches
// each symbolic problem through: the same grounding under other action costs.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "ctamp/task/search.hpp"
#include "task_test_util.hpp"

using namespace ctamp::task;
using ctamp_task_test::ground_text;

namespace {

// Two ways from a to d: by b or by c, every leg costed by (leg ?x ?y).
const char* kLegs = R"((define (domain legs)
  (:requirements :strips :typing :action-costs)
  (:types spot)
  (:predicates (at ?p - spot) (link ?a ?b - spot))
  (:functions (total-cost) - number (leg ?a ?b - spot) - number)
  (:action go
    :parameters (?a ?b - spot)
    :precondition (and (at ?a) (link ?a ?b))
    :effect (and (not (at ?a)) (at ?b) (increase (total-cost) (leg ?a ?b))))))";

const char* kLegsProblem = R"((define (problem legs1) (:domain legs)
  (:objects a b c d - spot)
  (:init (at a) (link a b) (link b d) (link a c) (link c d)
         (= (leg a b) 1) (= (leg b d) 1) (= (leg a c) 2) (= (leg c d) 2))
  (:goal (at d))
  (:metric minimize (total-cost))))";

GroundingOptions with_terms() {
  GroundingOptions o;
  o.keep_cost_terms = true;
  return o;
}

std::vector<std::string> plan_of(const GroundTask& t) {
  SearchOptions so;
  so.algorithm = SearchAlgorithm::kAStar;
  so.heuristic = HeuristicKind::kLmCut;
  const SearchResult r = search(t, so);
  EXPECT_EQ(r.status, SearchStatus::kSolved);
  std::vector<std::string> out;
  for (OpId o : r.plan) out.push_back(t.op(o).name);
  return out;
}

ctamp::pddl::FunctionValue leg(const GroundTask& t, const char* from, const char* to, double v) {
  const auto& p = t.problem();
  return {t.domain().find_function("leg"), {p.find_object(from), p.find_object(to)}, v};
}

}  // namespace

TEST(CostView, TheOptimumFollowsTheCostsOfTheView) {
  const auto t = ground_text(kLegs, kLegsProblem, with_terms());
  EXPECT_EQ(plan_of(*t), (std::vector<std::string>{"(go a b)", "(go b d)"}));
  // The way by c made the cheaper one: the same grounding, another plan.
  const auto view = t->with_costs({leg(*t, "a", "b", 5), leg(*t, "b", "d", 5), leg(*t, "a", "c", 1), leg(*t, "c", "d", 1)});
  EXPECT_EQ(view->num_operators(), t->num_operators());
  EXPECT_EQ(view->num_facts(), t->num_facts());
  EXPECT_EQ(plan_of(*view), (std::vector<std::string>{"(go a c)", "(go c d)"}));
  int seen = 0;
  for (int o = 0; o < view->num_operators(); ++o) {
    if (view->op(o).name == "(go a c)") {
      ++seen;
      EXPECT_DOUBLE_EQ(view->op(o).cost, 1.0);
    }
  }
  EXPECT_EQ(seen, 1);
  // The grounding itself keeps its own costs.
  EXPECT_EQ(plan_of(*t), (std::vector<std::string>{"(go a b)", "(go b d)"}));
  EXPECT_FALSE(t->unit_cost());
  EXPECT_FALSE(view->unit_cost());
  EXPECT_TRUE(t->with_costs({leg(*t, "a", "b", 1), leg(*t, "b", "d", 1), leg(*t, "a", "c", 1), leg(*t, "c", "d", 1)})->unit_cost());
}

TEST(CostView, AValueMissingOrNegativeIsAnErrorNamingTheFunction) {
  const auto t = ground_text(kLegs, kLegsProblem, with_terms());
  try {
    (void)t->with_costs({leg(*t, "a", "b", 1), leg(*t, "b", "d", 1), leg(*t, "a", "c", 1)});
    FAIL() << "a missing value was accepted";
  } catch (const GroundingError& e) {
    EXPECT_NE(std::string(e.what()).find("(leg c d)"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)t->with_costs({leg(*t, "a", "b", 1), leg(*t, "b", "d", -1), leg(*t, "a", "c", 1), leg(*t, "c", "d", 1)}),
               GroundingError);
}

TEST(CostView, NeedsTheCostTermsKeptWhenGrounding) {
  const auto t = ground_text(kLegs, kLegsProblem);
  for (int o = 0; o < t->num_operators(); ++o) EXPECT_TRUE(t->cost_terms(o).empty());
  EXPECT_THROW((void)t->with_costs({}), std::logic_error);
}
