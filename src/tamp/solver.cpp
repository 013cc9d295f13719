// Traverse on a KTree (Castaman et al., Alg. 1-3), for navigation among movable
// objects: each move-base edge is refined by a lazy query (its effort is the
// admissible bound, its contacts the candidate obstacles) and a full query
// (the detour); each blocking object spawns relocation branches whose symbolic
// part comes from the task planner (TP(v, s): pick it, carry it, place it) and
// whose remainder is Traverse again from the new state (TP(s, child)).
// The lazy bound prunes; the incumbent c* is the best complete plan found.
#include "ctamp/tamp/solver.hpp"

#include "engine.hpp"

namespace ctamp::tamp {

std::string to_string(Status s) {
  switch (s) {
    case Status::kSolved: return "solved";
    case Status::kUnsolvable: return "unsolvable";
    case Status::kLimitReached: return "limit reached";
  }
  return "?";
}

std::vector<std::string> unmet_goal(const io::LoadedScene& scene, const Solution& solution, const SkillRegistry* skills) {
  const Goal goal =
      parse_goal(scene.scene, pddl::parse_domain_file(scene.scene.task.domain), skills ? skills->actions() : std::vector<std::string>{});
  const FinalState& f = solution.final_state;
  GoalCheckState st{f.x, f.y, {}, f.held, {f.facts.begin(), f.facts.end()}};
  for (const auto& [name, p] : f.objects) {
    geometry::Isometry pose = geometry::Isometry::Identity();
    pose.translation() << p[0], p[1], p[2];
    pose.linear() = Eigen::AngleAxisd(p[3], Eigen::Vector3d::UnitZ()).toRotationMatrix();
    st.poses[name] = pose;
  }
  return unmet(goal, scene.scene, st);
}

namespace {

Solution run_engine(const io::LoadedScene& scene, const SolverOptions& options, double incumbent) {
  motion::seed_motion_planning(options.seed);
  detail::Engine e(scene, options);
  e.set_incumbent(incumbent);
  return e.run();
}

void add_stats(SolverStats& to, const SolverStats& from) {
  to.task_planner_calls += from.task_planner_calls;
  to.motion_queries += from.motion_queries;
  to.lazy_queries += from.lazy_queries;
  to.collision_checks += from.collision_checks;
  to.branches_pruned += from.branches_pruned;
  to.task_seconds += from.task_seconds;
  to.motion_seconds += from.motion_seconds;
}

}  // namespace

Solution solve(const io::LoadedScene& scene, const SolverOptions& options) {
  if (options.mode != Mode::kEffort || !options.baseline_first) return run_engine(scene, options, detail::kInf);
  const auto t0 = std::chrono::steady_clock::now();
  SolverOptions first = options;
  first.mode = Mode::kBlockedOnly;
  Solution base = run_engine(scene, first, detail::kInf);
  const bool have = base.status == Status::kSolved;
  if (options.trace) options.trace(have ? "baseline first: c* = " + std::to_string(base.total_effort) : "baseline first: no plan");
  // Stopped, or the baseline spent the time: its answer is the solve's (a
  // time limit of 0 would mean none at all).
  const double left = options.time_limit - std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const bool limited = options.time_limit > 0.0 && options.time_limit < 1e9;  // as Termination reads it
  if ((limited && !(left > 0.0)) || options.stop.stop_requested()) return base;
  SolverOptions rest = options;
  if (limited) rest.time_limit = left;
  Solution best = run_engine(scene, rest, have ? base.total_effort : detail::kInf);
  // Nothing cheaper than the baseline's plan: that plan is the answer.
  if (best.status != Status::kSolved && have) std::swap(best, base);
  add_stats(best.stats, base.stats);
  best.stats.total_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return best;
}

}  // namespace ctamp::tamp
