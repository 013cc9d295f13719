#pragma once
// Helpers shared by the task-module test suites: grounding inline PDDL and
// benchmark instances, naming facts, validating and replaying plans.

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "ctamp/pddl/parser.hpp"
#include "ctamp/pddl/validator.hpp"
#include "ctamp/task/search.hpp"
#include "ctamp/task/task.hpp"

namespace ctamp_task_test {

using TaskPtr = std::shared_ptr<const ctamp::task::GroundTask>;

inline TaskPtr ground_text(const std::string& domain, const std::string& problem,
                           const ctamp::task::GroundingOptions& options = {}) {
  const ctamp::pddl::Domain d = ctamp::pddl::parse_domain_string(domain, "domain.pddl");
  const ctamp::pddl::Problem p = ctamp::pddl::parse_problem_string(d, problem, "problem.pddl");
  return ctamp::task::GroundTask::ground(d, p, options);
}

inline std::string bench_file(const std::string& dir, const std::string& file) {
  return std::string(CTAMP_BENCH_DIR) + "/ipc/" + dir + "/" + file;
}

inline TaskPtr ground_bench(const std::string& dir, const std::string& problem,
                            const std::string& domain_file = "domain.pddl",
                            const ctamp::task::GroundingOptions& options = {}) {
  const ctamp::pddl::Domain d = ctamp::pddl::parse_domain_file(bench_file(dir, domain_file));
  const ctamp::pddl::Problem p = ctamp::pddl::parse_problem_file(d, bench_file(dir, problem));
  return ctamp::task::GroundTask::ground(d, p, options);
}

/// The names of a list of facts, as a sorted set (readable in failure messages).
inline std::set<std::string> names(const ctamp::task::GroundTask& t, const std::vector<ctamp::task::FactId>& fs) {
  std::set<std::string> out;
  for (ctamp::task::FactId f : fs) out.insert(t.fact_name(f));
  return out;
}

/// The names of the facts true in `s`.
inline std::set<std::string> true_facts(const ctamp::task::GroundTask& t, const ctamp::task::State& s) {
  std::set<std::string> out;
  for (ctamp::task::FactId f = 0; f < t.num_facts(); ++f) {
    if (s.test(f)) out.insert(t.fact_name(f));
  }
  return out;
}

/// Operator ids with the given name, e.g. "(drive a b)".
inline std::vector<ctamp::task::OpId> ops_named(const ctamp::task::GroundTask& t, const std::string& name) {
  std::vector<ctamp::task::OpId> out;
  for (ctamp::task::OpId o = 0; o < t.num_operators(); ++o) {
    if (t.op(o).name == name) out.push_back(o);
  }
  return out;
}

/// A state built from fact names; every name must be a known fact.
inline ctamp::task::State state_of(const ctamp::task::GroundTask& t, const std::vector<std::string>& facts) {
  std::vector<ctamp::task::FactId> ids;
  for (const std::string& n : facts) {
    const ctamp::task::FactId f = t.find_fact(n);
    EXPECT_GE(f, 0) << "unknown fact " << n;
    if (f >= 0) ids.push_back(f);
  }
  return t.make_state(ids);
}

/// The cost of an operator under the task's metric (what SearchResult::cost sums).
inline double metric_cost(const ctamp::task::GroundTask& t, ctamp::task::OpId o) {
  return t.op(o).artificial ? 0.0 : t.op(o).cost;
}

/// Replays `plan` with GroundTask::apply from `init`: every step must be
/// applicable and the final state must satisfy `goal`. Returns the metric cost.
inline double replay(const ctamp::task::GroundTask& t, const ctamp::task::State& init, const ctamp::task::Goal& goal,
                     const std::vector<ctamp::task::OpId>& plan) {
  ctamp::task::State s = init;
  double cost = 0.0;
  for (std::size_t i = 0; i < plan.size(); ++i) {
    const ctamp::task::OpId o = plan[i];
    EXPECT_GE(o, 0);
    EXPECT_LT(o, t.num_operators());
    if (o < 0 || o >= t.num_operators()) return cost;
    EXPECT_FALSE(t.op(o).artificial) << "artificial operator in the plan at step " << i;
    EXPECT_TRUE(t.applicable(s, o)) << "step " << i << " " << t.op(o).name << " is not applicable";
    s = t.apply(s, o);
    cost += metric_cost(t, o);
  }
  if (!t.satisfies(s, goal)) {
    // A compiled (disjunctive or quantified) goal: one artificial operator
    // must become applicable at the end; it costs nothing and is never printed.
    for (ctamp::task::OpId o = 0; o < t.num_operators(); ++o) {
      if (t.op(o).artificial && t.applicable(s, o)) {
        s = t.apply(s, o);
        break;
      }
    }
  }
  EXPECT_TRUE(t.satisfies(s, goal)) << "the plan does not reach the goal";
  return cost;
}

/// Validates a solved result with the independent lifted validator and by
/// replay on the ground task; the validator's cost must equal result.cost.
inline void expect_valid_plan(const ctamp::task::GroundTask& t, const ctamp::task::SearchResult& r) {
  ASSERT_EQ(r.status, ctamp::task::SearchStatus::kSolved) << r.message;
  const std::string text = ctamp::task::format_plan(t, r.plan);
  const ctamp::pddl::Plan plan = ctamp::pddl::read_plan_string(text, "plan.txt");
  EXPECT_EQ(plan.size(), r.plan.size());
  const ctamp::pddl::ValidationResult v = ctamp::pddl::validate_plan(t.domain(), t.problem(), plan);
  EXPECT_TRUE(v.valid) << v.reason << "\nplan:\n" << text;
  EXPECT_NEAR(v.cost, r.cost, 1e-9) << "plan:\n" << text;
  const double c = replay(t, t.initial_state(), t.goal(), r.plan);
  EXPECT_NEAR(c, r.cost, 1e-9);
}

}  // namespace ctamp_task_test
