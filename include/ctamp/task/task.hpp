#pragma once
/// The grounded planning task: facts and operators by integer id, packed
/// states, and views with another initial state or goal (no regrounding), as
/// the TAMP engine calls the planner from arbitrary states to arbitrary goals.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ctamp/core/termination.hpp"
#include "ctamp/pddl/ast.hpp"

namespace ctamp::task {

using FactId = int;
using OpId = int;

/// A ground fluent atom.
struct Fact {
  int predicate = 0;
  std::vector<int> args;  ///< object ids of the problem
};

/// An effect that fires when its condition holds in the state the operator is applied in.
struct ConditionalEffect {
  std::vector<FactId> pre_pos, pre_neg;
  std::vector<FactId> add, del;
};

/// One summand of an operator's cost under the metric: a cost function's
/// value at ground arguments (`function` >= 0), or the number `value`.
struct CostTerm {
  int function = -1;      ///< index into the domain's functions, -1 for a number
  std::vector<int> args;  ///< object ids
  double value = 0.0;
};

/// A ground operator. Static preconditions are already compiled away.
struct Operator {
  std::string name;       ///< "(action obj ...)", IPC plan syntax
  int action = -1;        ///< lifted action index, -1 for artificial operators
  std::vector<int> args;  ///< object ids of the action's parameters
  std::vector<FactId> pre_pos, pre_neg;
  std::vector<FactId> add, del;  ///< unconditional effects
  std::vector<ConditionalEffect> cond;
  double cost = 1.0;      ///< action cost under the metric, 1 without one
  bool artificial = false;  ///< compiles a complex goal; never printed in plans
};

/// A conjunctive goal over fluent facts. `impossible` marks a goal that the
/// grounder proved unreachable (a false static fact or an unreachable fact).
struct Goal {
  std::vector<FactId> pos, neg;
  bool impossible = false;
};

/// A set of true facts, one bit per fact. Plain value type.
class State {
 public:
  State() = default;
  explicit State(int num_facts) : words_(static_cast<std::size_t>((num_facts + 63) / 64), 0) {}
  bool test(FactId f) const { return (words_[static_cast<std::size_t>(f) >> 6] >> (f & 63)) & 1u; }
  void set(FactId f) { words_[static_cast<std::size_t>(f) >> 6] |= (std::uint64_t{1} << (f & 63)); }
  void reset(FactId f) { words_[static_cast<std::size_t>(f) >> 6] &= ~(std::uint64_t{1} << (f & 63)); }
  const std::vector<std::uint64_t>& words() const { return words_; }
  std::vector<std::uint64_t>& words() { return words_; }
  bool operator==(const State& o) const { return words_ == o.words_; }

 private:
  std::vector<std::uint64_t> words_;
};

/// Limits on grounding; exceeding one throws GroundingError.
struct GroundingLimits {
  std::size_t max_operators = 5'000'000;
  std::size_t max_facts = 5'000'000;
  /// Candidate bindings tried, summed over the whole grounding: objects put
  /// for universally quantified variables (forall in conditions and effects,
  /// existentials in conditional effects), for parameters that no positive
  /// precondition binds, and facts tried while joining preconditions. Bounds
  /// the work on tasks whose quantifiers or parameters explode with the number
  /// of objects even when few operators or facts come out of it.
  std::size_t max_enumerations = 500'000'000;
};

/// Options of the grounder.
struct GroundingOptions {
  /// Instantiate only operators reachable in the delete relaxation from the
  /// problem's initial state. Turn off when the task will be queried from
  /// initial states that the problem's own does not reach.
  bool prune_unreachable = true;
  GroundingLimits limits;
  /// Keep what each operator's cost sums (GroundTask::cost_terms), so that
  /// GroundTask::with_costs can evaluate it again; off, it is not stored
  /// (about 7 % of the peak memory on the largest IPC instance).
  bool keep_cost_terms = false;
  /// Wall-clock deadline and stop flag; checked every few thousand candidate
  /// bindings, so that a planner call's time limit also bounds its grounding.
  Termination termination;
};

/// Thrown when grounding fails (missing cost function value, a limit exceeded).
class GroundingError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Thrown when GroundingOptions::termination ends grounding (time limit or stop request).
class GroundingStopped : public GroundingError {
 public:
  using GroundingError::GroundingError;
};

/// The grounded task. Immutable after construction; cheap views share it.
class GroundTask {
 public:
  /// Grounds `problem` of `domain`. Keeps copies of both for naming and validation.
  static std::shared_ptr<const GroundTask> ground(const pddl::Domain& domain, const pddl::Problem& problem,
                                                  const GroundingOptions& options = {});

  int num_facts() const { return static_cast<int>(facts_.size()); }
  int num_operators() const { return static_cast<int>(ops_.size()); }
  const std::vector<Fact>& facts() const { return facts_; }
  const std::vector<Operator>& operators() const { return ops_; }
  const Fact& fact(FactId f) const { return facts_[static_cast<std::size_t>(f)]; }
  const Operator& op(OpId o) const { return ops_[static_cast<std::size_t>(o)]; }

  /// The same task with every operator's cost evaluated under `values`
  /// instead of the problem's :init function values: a cost view, for a
  /// caller whose action costs change between calls while the objects and
  /// static facts stay (the TAMP engine's drive costs). Copies the operators;
  /// facts, index and grounding are shared in meaning, not regrounded. Throws
  /// GroundingError naming the function when a value an operator needs is
  /// missing or negative, std::logic_error for a task with action costs
  /// grounded without GroundingOptions::keep_cost_terms.
  std::shared_ptr<const GroundTask> with_costs(const std::vector<pddl::FunctionValue>& values) const;
  /// What operator `o`'s cost sums under the metric, when grounded with
  /// GroundingOptions::keep_cost_terms (else, and without a metric, nothing).
  const std::vector<CostTerm>& cost_terms(OpId o) const;

  /// The initial state of the problem.
  const State& initial_state() const { return init_; }
  /// The goal of the problem.
  const Goal& goal() const { return goal_; }

  /// The id of a fluent fact, or -1 if it is not a reachable fluent fact.
  FactId find_fact(int predicate, const std::vector<int>& args) const;
  /// The id of a fact by name, e.g. find_fact("(at robot kitchen)"); -1 if unknown.
  FactId find_fact(const std::string& text) const;
  /// "(pred a b)".
  std::string fact_name(FactId f) const;

  /// A state in which exactly `facts` hold (facts of static predicates are ignored:
  /// statics are fixed by the problem).
  State make_state(const std::vector<FactId>& facts) const;
  /// True if the static facts of the problem contain this ground atom.
  bool static_holds(int predicate, const std::vector<int>& args) const;

  bool applicable(const State& s, OpId o) const { return applicable(s.words().data(), o); }
  /// Applies `o` to `s` (conditions of conditional effects read the old state).
  State apply(const State& s, OpId o) const;
  bool satisfies(const State& s, const Goal& g) const { return satisfies(s.words().data(), g); }

  /// The same on packed words, as a search stores states; these never allocate
  /// once `out` has its size. `words` must not alias `out`.
  bool applicable(const std::uint64_t* words, OpId o) const;
  void apply(const std::uint64_t* words, OpId o, State& out) const;
  bool satisfies(const std::uint64_t* words, const Goal& g) const;

  bool has_conditional_effects() const { return has_cond_; }
  bool has_negative_conditions() const { return has_neg_; }
  /// True when every operator costs 1 (no metric, or all costs equal 1).
  bool unit_cost() const { return unit_cost_; }
  /// True when the problem minimises total-cost.
  bool uses_action_costs() const { return uses_costs_; }

  const pddl::Domain& domain() const { return domain_; }
  const pddl::Problem& problem() const { return problem_; }

  /// Statistics of grounding.
  struct Stats {
    double seconds = 0.0;
    std::size_t static_facts = 0;
    std::size_t schemas = 0;  ///< normalised action schemas (one per DNF disjunct)
  };
  const Stats& stats() const { return stats_; }

 private:
  friend class Grounder;
  GroundTask() = default;

  pddl::Domain domain_;
  pddl::Problem problem_;
  std::vector<Fact> facts_;
  std::vector<Operator> ops_;
  State init_;
  Goal goal_;
  bool has_cond_ = false, has_neg_ = false, unit_cost_ = true, uses_costs_ = false, kept_cost_terms_ = false;
  std::vector<std::vector<CostTerm>> cost_terms_;  // by operator, with GroundingOptions::keep_cost_terms
  Stats stats_;
  struct Index;
  std::shared_ptr<const Index> index_;
};

}  // namespace ctamp::task
