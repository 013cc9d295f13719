// A planning session (tamp/session.hpp): the KTrees of its solves, kept for
// the next one, and the solve itself (the baseline first, then the effort
// search under its c*).
#include "ctamp/tamp/session.hpp"

#include <map>

#include "engine.hpp"

namespace ctamp::tamp {

struct Session::Trees {
  // By mode and effort model: a baseline's edges are not refinements the
  // effort search may take instead of its own.
  std::map<std::pair<Mode, std::string>, detail::Memory> by_mode;
  detail::QueryCache queries;  // every solve's, every mode's: the key holds what differs
};

Session::Session() : trees_(std::make_unique<Trees>()) {}
Session::~Session() = default;
Session::Session(Session&&) noexcept = default;
Session& Session::operator=(Session&&) noexcept = default;

int Session::nodes() const {
  int n = 0;
  for (const auto& [mode, m] : trees_->by_mode) n += m.tree.num_nodes();
  return n;
}

namespace {

Solution run_engine(const io::LoadedScene& scene, const SolverOptions& options, double incumbent, detail::Memory& memory,
                    detail::QueryCache& queries) {
  motion::seed_motion_planning(options.seed);
  detail::Engine e(scene, options);
  e.set_incumbent(incumbent);
  e.set_memory(&memory);
  e.set_query_cache(&queries);
  return e.run();
}

void add_stats(SolverStats& to, const SolverStats& from) {
  to.task_planner_calls += from.task_planner_calls;
  to.motion_queries += from.motion_queries;
  to.lazy_queries += from.lazy_queries;
  to.collision_checks += from.collision_checks;
  to.branches_pruned += from.branches_pruned;
  to.reused_edges += from.reused_edges;
  to.cached_queries += from.cached_queries;
  to.task_groundings += from.task_groundings;
  to.refinements += from.refinements;
  to.reswept_motions += from.reswept_motions;
  to.task_seconds += from.task_seconds;
  to.motion_seconds += from.motion_seconds;
}

}  // namespace

Solution Session::solve(const io::LoadedScene& scene, const SolverOptions& options) {
  auto memory = [&](Mode m) -> detail::Memory& { return trees_->by_mode[{m, options.effort}]; };
  if (options.mode != Mode::kEffort || !options.baseline_first)
    return run_engine(scene, options, detail::kInf, memory(options.mode), trees_->queries);
  const auto t0 = std::chrono::steady_clock::now();
  SolverOptions first = options;
  first.mode = Mode::kBlockedOnly;
  Solution base = run_engine(scene, first, detail::kInf, memory(Mode::kBlockedOnly), trees_->queries);
  const bool have = base.status == Status::kSolved;
  if (options.trace) options.trace(have ? "baseline first: c* = " + std::to_string(base.total_effort) : "baseline first: no plan");
  // Stopped, or the baseline spent the time: its answer is the solve's (a
  // time limit of 0 would mean none at all).
  const double left = options.time_limit - std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const bool limited = options.time_limit > 0.0 && options.time_limit < 1e9;  // as Termination reads it
  if ((limited && !(left > 0.0)) || options.stop.stop_requested()) return base;
  SolverOptions rest = options;
  if (limited) rest.time_limit = left;
  Solution best = run_engine(scene, rest, have ? base.total_effort : detail::kInf, memory(Mode::kEffort), trees_->queries);
  // Nothing cheaper than the baseline's plan: that plan is the answer (also
  // when the effort plan's motions, swept after it was found, came to more).
  if (have && (best.status != Status::kSolved || best.total_effort > base.total_effort)) std::swap(best, base);
  add_stats(best.stats, base.stats);
  best.stats.total_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return best;
}

}  // namespace ctamp::tamp
