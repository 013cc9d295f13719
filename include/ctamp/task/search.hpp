#pragma once
/// Heuristic search on a GroundTask: FF's enforced hill-climbing with helpful
/// actions (falling back to complete best-first search), greedy best-first,
/// weighted A*, an anytime mode and optimal A*. Every call is bounded by a
/// Termination and returns a status, never throws for search outcomes.

#include <cstdint>
#include <string>
#include <vector>

#include "ctamp/core/termination.hpp"
#include "ctamp/task/heuristics.hpp"
#include "ctamp/task/task.hpp"

namespace ctamp::task {

/// Search algorithms.
enum class SearchAlgorithm {
  kFF,       ///< EHC with helpful actions over FF's goal agenda, then a complete lazy greedy
             ///< best-first search from the start if EHC fails (FF's default)
  kGBFS,     ///< greedy best-first search, preferred-operator queue alternation
  kWAStar,   ///< weighted A*: f = g + w * h
  kAnytime,  ///< FF's mode with unit costs, then greedy, lazy and eager weighted A* rounds
             ///< (w = 5, 3, 2, 1) under the incumbent's cost and plan neighbourhood graph
             ///< search around the incumbent, until the time limit; best plan kept
  kAStar,    ///< A*; optimal when the heuristic is admissible (LM-cut, h_max)
};

/// The outcome of a search call, as in OMPL's PlannerStatus.
enum class SearchStatus {
  kSolved,        ///< a plan was found
  kUnsolvable,    ///< proven: no plan exists (relaxed reachability or exhausted search space)
  kLimitReached,  ///< time, expansion or memory limit reached, or stopped, without a plan
};

/// Options of a search call.
struct SearchOptions {
  SearchAlgorithm algorithm = SearchAlgorithm::kFF;
  HeuristicKind heuristic = HeuristicKind::kFF;
  /// Use action costs in the heuristic and in g (true) or count actions (false).
  /// Default: costs exactly when the task has a total-cost metric.
  enum class CostMode { kAuto, kUnit, kCosts } cost_mode = CostMode::kAuto;
  double weight = 5.0;  ///< for kWAStar and the FF fallback
  /// Use helpful actions / preferred operators where the algorithm can.
  bool helpful_actions = true;
  /// Greedy best-first search (kGBFS, the FF fallback, the anytime mode's first
  /// plan) also alternates with landmark-count queues, as lama-first does.
  bool landmarks = true;
  /// FF's goal agenda in enforced hill-climbing (kFF, the anytime mode's first
  /// plan): goals ordered by reasonable orderings, solved as growing goal sets.
  bool goal_agenda = true;
  /// Enforced hill-climbing expands each depth of its breadth-first search
  /// lowest h first (false: in generation order, as FF does). The improving
  /// state is found at the same depth either way, with fewer evaluations.
  bool ehc_layer_order = true;
  /// Bytes of search memory (state storage, node data and open lists); 0 = unlimited.
  std::size_t max_memory_bytes = std::size_t{4} << 30;
  /// Time, expansion and cancellation bound.
  Termination termination;
};

/// A plan found by the anytime mode: when (seconds since the search began) and its metric cost.
struct PlanImprovement {
  double seconds = 0.0;
  double cost = 0.0;
};

/// Per-call statistics.
struct SearchStats {
  std::uint64_t expansions = 0;  ///< the neighbourhood search's included (they count against the expansion limit)
  std::uint64_t evaluations = 0;
  std::uint64_t generated = 0;
  std::uint64_t plans_found = 0;  ///< anytime mode: improving plans found
  std::vector<PlanImprovement> improvements;  ///< anytime mode: each improving plan, costs strictly falling
  double seconds = 0.0;
  std::size_t search_memory_bytes = 0;  ///< peak bytes of the state registry, node data and open lists
  std::size_t peak_rss_bytes = 0;       ///< process peak resident set size
  bool ehc_failed = false;              ///< FF mode fell back to best-first search
  double initial_h = 0.0;
  int agenda_entries = 0;               ///< entries of the goal agenda EHC worked through (0: no EHC)
};

/// The result of a search call.
struct SearchResult {
  SearchStatus status = SearchStatus::kLimitReached;
  std::vector<OpId> plan;  ///< operator ids, artificial goal operators removed
  double cost = 0.0;       ///< under the task's metric (1 per action without one)
  SearchStats stats;
  std::string message;     ///< why: "goal unreachable in the delete relaxation", "time limit", ...
};

/// Searches from `init` to `goal` on `task`. Any init state and goal over the
/// task's facts may be given (views: no regrounding).
SearchResult search(const GroundTask& task, const State& init, const Goal& goal, const SearchOptions& options);

/// Searches from the task's own initial state to its own goal.
SearchResult search(const GroundTask& task, const SearchOptions& options);

/// FF's goal agenda for `goal` (its positive facts) from `init`: entries to be
/// achieved in order, each goal ordered after those it reasonably follows
/// (Koehler & Hoffmann 2000); goals with no ordering form the last entry.
/// Every positive goal fact appears in exactly one entry.
std::vector<std::vector<FactId>> goal_agenda(const GroundTask& task, const State& init, const Goal& goal);
/// The same with the negative goals ordered too, each as ~f for (not f)
/// (achieved by f's deleters, destroyed by f's adders); what EHC works through.
std::vector<std::vector<int>> agenda_literals(const GroundTask& task, const State& init, const Goal& goal);

/// Parses "ff", "gbfs", "wastar", "anytime", "astar"; throws std::invalid_argument otherwise.
SearchAlgorithm parse_search_algorithm(const std::string& s);
/// Parses "ff", "add", "max", "lmcut", "blind"; throws std::invalid_argument otherwise.
HeuristicKind parse_heuristic(const std::string& s);
std::string to_string(SearchStatus s);

/// The plan in IPC format, one "(action arg ...)" per line.
std::string format_plan(const GroundTask& task, const std::vector<OpId>& plan);

/// Greedy action elimination (after Nakhost & Mueller 2010): drops an action,
/// with the later actions left inapplicable without it, wherever the rest of
/// `plan` still reaches `goal` from `init` at a lower cost (action costs when
/// `use_costs`, else one per action; artificial operators cost nothing), until
/// no drop saves anything. The plan stays valid after every drop, so `stop`
/// may end it early. Returns the cost saved. The anytime mode applies it to
/// every plan it finds. Throws std::invalid_argument when `plan` is not valid;
/// where the goal was compiled into artificial operators (SearchResult::plan
/// leaves them out), pass them in too.
double eliminate_redundant_actions(const GroundTask& task, const State& init, const Goal& goal,
                                   std::vector<OpId>& plan, bool use_costs, const Termination* stop = nullptr);

/// What plan_neighbourhood_search found.
struct NeighbourhoodResult {
  /// The cheapest plan in the neighbourhood, artificial operators included;
  /// the input plan when none is cheaper.
  std::vector<OpId> plan;
  /// Its cost as the search counted it: action costs, or one per action, as
  /// SearchOptions::cost_mode says; artificial operators cost nothing.
  double cost = 0.0;
  bool improved = false;   ///< `plan` is strictly cheaper than the input
  bool complete = false;   ///< the neighbourhood was the whole reachable state space: `plan` is optimal
  /// The termination condition, the expansion limit or the memory limit cut
  /// the search short (`plan` is then the input).
  bool stopped = false;
  std::size_t states = 0;  ///< states in the neighbourhood (see max_states)
  SearchStats stats;
};

/// Plan neighbourhood graph search (after Nakhost & Mueller 2010): a
/// breadth-first search from every state of `plan` at once, until the
/// neighbourhood holds `max_states` states (checked before each expansion,
/// so it may hold one expansion's successors more; and always the plan's own
/// states, however many), then the cheapest plan from
/// `init` to `goal` over the edges within it. It finds the cheaper variants a
/// heuristic search under the incumbent's cost misses (another vehicle for
/// one leg, a shortcut between two states of the plan); the anytime mode runs
/// it on each incumbent with a growing limit. Costs and the termination
/// condition come from `options` (its cost mode as in the anytime mode).
/// Throws std::invalid_argument when `plan` is not valid (pass artificial
/// operators too, as for eliminate_redundant_actions).
NeighbourhoodResult plan_neighbourhood_search(const GroundTask& task, const State& init, const Goal& goal,
                                              const std::vector<OpId>& plan, std::size_t max_states,
                                              const SearchOptions& options);

}  // namespace ctamp::task
