// The swept check of a plan found (motion/swept_check.hpp): each motion of
// it, in the world as the plan has it there, checked between its waypoints;
// one that grazes something there is planned again between its ends with the
// check on. Run on the plan only, not on every query's answer: a sweep costs
// a clearance query per step.
#include "engine.hpp"
#include "ctamp/tamp/plan_check.hpp"

namespace ctamp::tamp::detail {

std::string Engine::sweep_plan(const State& start, std::vector<SolvedAction>& actions, double& effort_change) {
  auto rm = motion_for(start);
  PlanCheck check;
  check.end = actions.size();
  effort_change = 0.0;
  return replay_plan(sc_, *rm, start.held, start.q, actions, check,
                     [&](std::size_t i, const motion::RobotMotion& m, Eigen::VectorXd& q) -> std::string {
                       SolvedAction& act = actions[i];
                       if (act.path.empty()) return "";
                       q = act.path.back();
                       // A slide's contact with what it pushes is its point.
                       if (act.slide || act.path.size() < 2) return "";
                       std::uint64_t key = 0;
                       if (queries_cache_) {
                         geometry::Fingerprint f;
                         m.fingerprint(f);
                         for (const Eigen::VectorXd& p : act.path) f.vector(p);
                         key = f.value();
                         if (queries_cache_->swept_clear.count(key)) return "";
                         if (const auto it = queries_cache_->reswept.find(key); it != queries_cache_->reswept.end()) {
                           mend(act, it->second, effort_change);
                           return "";
                         }
                       }
                       const motion::SweptCheck c = m.swept(act.path, CheckMode::kAll, kSweptContact, kSweptDistances);
                       sol_.stats.collision_checks += c.distances;
                       if (c.clear || c.gave_up) {
                         if (queries_cache_) queries_cache_->swept_clear.insert(key);
                         return "";
                       }
                       return resweep(i, m, act, c, key, effort_change);
                     });
}

std::string Engine::resweep(std::size_t i, const motion::RobotMotion& m, SolvedAction& act, const motion::SweptCheck& c,
                            std::uint64_t key, double& effort_change) {
  const std::string what = "action " + std::to_string(i) + " (" + act.name + ")";
  const std::string grazed = m.collision_at(c.where, CheckMode::kAll);
  trace("%s grazes %s between waypoints %d and %d: planned again with the swept check", what.c_str(), grazed.c_str(),
        c.segment, c.segment + 1);
  const motion::Group g = act.name == "move-base" ? motion::Group::kBase : motion::Group::kArm;
  double carried = 0.0;
  for (const std::string& name : m.world().attached()) {
    if (const io::SceneObject* o = sc_.scene.find_object(name)) carried += o->mass;
  }
  // A clock of its own (the search may have spent the solve's): the plan found
  // is not thrown away for want of time to mend one motion.
  motion::MotionQuery q = query_options(opt_.query_time);
  q.termination.set_time_limit(opt_.query_time);
  q.swept_contact = kSweptContact;
  q.swept_distances = kSweptDistances;
  ++sol_.stats.motion_queries;
  const motion::RobotMotionResult r =
      m.plan(g, act.path.front(), m.extract(g, act.path.back()), CheckMode::kAll, q, *effort_, {carried});
  sol_.stats.collision_checks += r.validity_checks;
  if (!r.exact()) {
    return what + " grazes " + grazed + " between its waypoints " + std::to_string(c.segment) + " and " +
           std::to_string(c.segment + 1) + ", and no path clear of it was found (" + motion::to_string(r.status) +
           (r.collision.empty() ? "" : ": " + r.collision) + ")";
  }
  if (queries_cache_) queries_cache_->reswept.emplace(key, r);
  mend(act, r, effort_change);
  return "";
}

void Engine::mend(SolvedAction& act, const motion::RobotMotionResult& r, double& effort_change) {
  ++sol_.stats.reswept_motions;
  effort_change += r.effort - act.effort;
  act.path = r.path;
  act.trajectory = r.trajectory;
  act.duration = r.trajectory.duration();
  act.effort = r.effort;
}

}  // namespace ctamp::tamp::detail
