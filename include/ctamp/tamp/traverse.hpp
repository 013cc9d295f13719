#pragma once
/// Traverse (Castaman et al., Algorithm 3): a depth-first branch and bound over
/// a KTree. From a node it asks the refiner for the plan still to do
/// (TP(state, goal)), refines its first action (each alternative a child),
/// and goes on from every child that could still beat c*, the cheapest
/// complete plan found so far. A branch is pruned when its cost so far plus
/// an admissible bound of the rest reaches c*. Traverse knows no geometry:
/// the refiner does, so a user can run it over a refiner of their own.
///
/// The body is in traverse-inl.hpp (include it to instantiate Traverse for a
/// state type of your own); the engine's instantiation is compiled once in
/// the library.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ctamp/core/termination.hpp"
#include "ctamp/tamp/ktree.hpp"

namespace ctamp::tamp {

/// One way to carry out an action from a state.
template <class State>
struct Refinement {
  State state;        ///< where it ends
  std::string key;    ///< identifies `state` (equal keys: the same KTree node)
  double cost = 0.0;  ///< its effort
  /// True when the refinement did something else first (moved an object out
  /// of the way) and ends short of the action: the plan on, the action again
  /// among it, is asked for anew, TP(s, goal).
  bool replan = false;
  /// The refiner's handle on what it planned (trajectories, say), kept on the
  /// KTree edge so that the solution can be read back; -1: none.
  int tag = -1;
};

/// What Traverse asks of the task and motion layers.
template <class State>
class Refiner {
 public:
  virtual ~Refiner() = default;
  /// TP(s, goal): the actions still to do (empty when the goal holds), or
  /// nullopt when there is no plan.
  virtual std::optional<std::vector<TreeAction>> plan(const State& s) = 0;
  /// An admissible bound of the effort of doing `rest` from `s` (0 is always admissible).
  virtual double bound(const State& s, const std::vector<TreeAction>& rest) = 0;
  /// The ways to do `action` from `s`, cheapest first or in any order; those
  /// whose effort reaches `budget` are not wanted. Empty: none found, with
  /// `why` and `reason` set.
  virtual std::vector<Refinement<State>> refine(const State& s, const TreeAction& action, double budget,
                                                std::string& why, FailureReason& reason) = 0;
  /// Whether `s`, where a plan ends, satisfies the goal (a refinement may end
  /// elsewhere than the plan foresaw). Default: yes.
  virtual bool reached(const State& s) {
    (void)s;
    return true;
  }
  /// Whether a refined edge of the tree (out of `from` by `action`, with the
  /// refinement `done` it was refined to: its end state, cost and tag) may be
  /// taken again without refining it anew, when a later search (a replan from
  /// an observed state) meets `from`: the place to check it against a world
  /// that has changed since. Default: yes.
  virtual bool reusable(const State& from, const TreeAction& action, const Refinement<State>& done) {
    (void)from, (void)action, (void)done;
    return true;
  }
};

struct TraverseOptions {
  /// Refine calls allowed (MaxAttempts): the work budget, counted, so that a
  /// loaded machine explores the same tree. On exhaustion the best plan so far
  /// is returned (or a failure with reason kBudget).
  int max_attempts = 1000;
  /// Alternatives kept per refine call among the refinements that do the
  /// action: the cheapest ones (>= 1). Those that replan (an object moved out
  /// of the way first) are all kept, each a branch of its own.
  int max_children = 3;
  /// The outer wall-clock limit and the caller's stop flag.
  Termination stop;
};

struct TraverseResult {
  bool solved = false;
  double cost = KTree<int>::kInf;  ///< c*: the effort of the plan found, from the start node
  int goal_node = -1;              ///< the node where it ends
  std::vector<int> edges;          ///< its refined edges, start to goal
  int attempts = 0;                ///< refine calls made
  int reused = 0;                  ///< refinements taken from edges already in the tree
  int pruned = 0;                  ///< edges pruned against c*
  bool exhausted = false;          ///< the budget ran out before the tree was searched
  /// When not solved: why (the last failure), and of what kind: kProven only
  /// when every failure met was proven, kBudget when any ran out of budget.
  std::string why;
  FailureReason reason = FailureReason::kProven;
  std::vector<std::string> failures;  ///< every distinct failure met, in order
};

/// Runs Traverse from `start` (a root, or an observed state added to the tree
/// to replan from: the nodes and edges already there are reused where keys
/// match). `incumbent` bounds the search from above (+inf: none yet).
template <class State>
TraverseResult traverse(KTree<State>& tree, int start, Refiner<State>& refiner, const TraverseOptions& options,
                        double incumbent = KTree<State>::kInf);

}  // namespace ctamp::tamp
