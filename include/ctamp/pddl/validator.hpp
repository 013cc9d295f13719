#pragma once
/// A plan reader (IPC format) and a plan validator that executes a plan on the
/// lifted semantics directly, independent of the grounder, so it can check the
/// task planner's output.

#include <string>
#include <vector>

#include "ctamp/pddl/ast.hpp"

namespace ctamp::pddl {

/// One step of a plan: "(action arg ...)" as written, lower-cased.
struct PlanStep {
  std::string action;
  std::vector<std::string> args;
  SourceLocation loc;
};

/// A sequential plan.
using Plan = std::vector<PlanStep>;

/// Reads an IPC plan: one "(action arg ...)" per line; ';' starts a comment;
/// an optional "N:" step prefix and "[d]" duration suffix are accepted.
/// Throws ParseError for malformed lines.
Plan read_plan_file(const std::string& path, const ParseLimits& limits = {});
Plan read_plan_string(const std::string& text, const std::string& source_name = "<string>");

/// The outcome of validating a plan.
struct ValidationResult {
  bool valid = false;
  /// 0-based index of the first failing step; plan.size() when every step
  /// applied but the goal does not hold; -1 when valid.
  int failed_step = -1;
  std::string reason;  ///< human-readable, names the action and the failing condition
  double cost = 0.0;   ///< total-cost under the metric, else the number of steps
};

/// Executes `plan` from the problem's initial state under the domain's lifted
/// semantics (quantifiers, conditional effects, costs) and checks the goal.
/// Unknown actions, unknown objects, wrong arity and type mismatches are
/// reported as failures at their step, not thrown.
ValidationResult validate_plan(const Domain& domain, const Problem& problem, const Plan& plan);

}  // namespace ctamp::pddl
