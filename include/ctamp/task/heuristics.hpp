#pragma once
/// Delete-relaxation heuristics on a GroundTask: h_max, h_add, h_FF (with
/// helpful actions) and LM-cut. Each evaluates a state against a goal, so the
/// same object serves searches from arbitrary starts to arbitrary goals.
/// Negative preconditions and goals are ignored by the relaxation (which keeps
/// h_max and LM-cut admissible).

#include <limits>
#include <memory>
#include <vector>

#include "ctamp/task/task.hpp"

namespace ctamp::task {

/// The heuristics ctamp offers.
enum class HeuristicKind { kFF, kAdd, kMax, kLmCut, kBlind };

/// The value used for dead ends (the goal is unreachable even when relaxed).
constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// A heuristic evaluator. Not thread-safe: one per thread (it owns scratch space).
class Heuristic {
 public:
  virtual ~Heuristic() = default;
  /// Estimated cost from `s` to `g`; kInfinity for a proven dead end.
  virtual double evaluate(const State& s, const Goal& g) = 0;
  /// Operators applicable in the last evaluated state that the relaxed plan
  /// deems helpful (FF's helpful actions). Empty for heuristics without them.
  virtual const std::vector<OpId>& helpful() const { return no_helpful_; }
  /// True if the heuristic never overestimates (safe for optimal A*).
  virtual bool admissible() const = 0;

 protected:
  std::vector<OpId> no_helpful_;
};

/// Makes a heuristic. `use_costs`: false evaluates as if every action cost 1
/// (FF's own behaviour); true uses the task's action costs.
/// `want_helpful` makes h_FF compute helpful actions.
std::unique_ptr<Heuristic> make_heuristic(const GroundTask& task, HeuristicKind kind, bool use_costs,
                                          bool want_helpful = true);

/// As make_heuristic with use_costs = true, but with `cost_offset` added to the
/// cost of every non-artificial action in the relaxation (LAMA's "cost + 1",
/// which keeps zero-cost actions from looking free). Applies to kFF, kAdd and
/// kMax; the other kinds are made with plain costs.
std::unique_ptr<Heuristic> make_heuristic_cost_offset(const GroundTask& task, HeuristicKind kind, double cost_offset,
                                                      bool want_helpful = true);

}  // namespace ctamp::task
