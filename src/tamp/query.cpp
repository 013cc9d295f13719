// The engine's motion queries: budgets, the work bound, the trace line and
// the session's cache of answers.
#include "engine.hpp"

namespace ctamp::tamp::detail {

std::uint64_t Engine::query_key(const motion::RobotMotion& m, motion::Group g, const Eigen::VectorXd& from,
                                 const Eigen::VectorXd& goal, CheckMode mode, double carried, double share,
                                 double max_effort, bool with_world) const {
  geometry::Fingerprint f;
  if (with_world) {
    m.fingerprint(f);
  } else {
    m.layer_fingerprint(f);
  }
  f.number(static_cast<int>(g)), f.number(static_cast<int>(mode));
  f.vector(from), f.vector(goal);
  f.number(carried), f.number(share), f.number(max_effort);
  f.text(opt_.planner), f.text(opt_.effort);
  f.number(opt_.query_time), f.number(opt_.query_checks);
  return f.value();
}

motion::MotionQuery Engine::query_options(double share) const {
  motion::MotionQuery q;
  q.planner = opt_.planner;
  q.termination = deadline_.sub(share);
  // The work budget binds first on an idle machine; the clock is the outer limit.
  const double work = static_cast<double>(opt_.query_checks) * (opt_.query_time > 0 ? share / opt_.query_time : 1.0);
  q.termination.set_max_expansions(opt_.query_checks ? std::max<std::uint64_t>(1, static_cast<std::uint64_t>(work)) : 0);
  return q;
}

motion::RobotMotionResult Engine::query(const motion::RobotMotion& m, motion::Group g, const Eigen::VectorXd& from,
                                        const Eigen::VectorXd& goal, CheckMode mode, double carried, double seconds,
                                        double max_effort) {
  ++queries_;
  ++sol_.stats.motion_queries;
  if (mode == CheckMode::kStaticOnly) ++sol_.stats.lazy_queries;
  const double share = seconds > 0 ? std::min(seconds, opt_.query_time) : opt_.query_time;
  motion::MotionQuery q = query_options(share);
  // A base motion of length L lasts at least L over the top speed, and costs
  // at least the effort of that long in place (EffortModel::dwell): one longer
  // than `max_effort` allows is not wanted, and the grid may prove every path so.
  const double per_second = effort_->dwell(1.0);
  if (g == motion::Group::kBase && max_effort < kInf && per_second > 0) {
    q.max_length = std::max(0.0, max_effort) / per_second * limits_.base_linear_velocity;
  }
  const auto t0 = Clock::now();
  const std::uint64_t key = queries_cache_ ? query_key(m, g, from, goal, mode, carried, share, max_effort) : 0;
  const motion::RobotMotionResult* known = nullptr;
  if (queries_cache_) {
    const auto it = queries_cache_->results.find(key);
    if (it != queries_cache_->results.end()) known = &it->second;
  }
  std::uint64_t layer_key = 0;
  std::vector<std::uint64_t> objects;
  motion::RobotMotionResult still;
  bool smaller = false;  // answered in a world with fewer objects
  if (queries_cache_ && !known) {
    layer_key = query_key(m, g, from, goal, mode, carried, share, max_effort, false);
    objects = m.world().object_prints();
    std::sort(objects.begin(), objects.end());
    if (from_smaller_world(m, layer_key, objects, mode, q.resolution, still)) {
      known = &still;
      smaller = true;
    }
  }
  const bool cached = known != nullptr;
  auto r = cached ? *known : m.plan(g, from, goal, mode, q, *effort_, {carried});
  // Not kept when a stop request may have cut it short.
  if (queries_cache_ && !opt_.stop.stop_requested() && queries_cache_->results.emplace(key, r).second && !cached) {
    queries_cache_->by_layer[layer_key].push_back({std::move(objects), key});
  }
  sol_.stats.cached_queries += cached ? 1 : 0;
  sol_.stats.motion_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
  trace("query %s %s: %s%s, effort %.2f, %.2f s%s%s", g == motion::Group::kBase ? "base" : g == motion::Group::kArm ? "arm" : "body",
        mode == CheckMode::kAll ? "full" : "lazy", motion::to_string(r.status).c_str(),
        r.collision.empty() ? "" : (" (" + r.collision + ")").c_str(), r.effort,
        std::chrono::duration<double>(Clock::now() - t0).count(),
        g == motion::Group::kBase ? (" (" + xy(from) + " to " + xy(goal) + ")").c_str() : "",
        smaller ? " (answered before, in a world with fewer objects)" : cached ? " (answered before)" : "");
  if (!cached) sol_.stats.collision_checks += r.validity_checks;
  // Refused before any planning (a start or goal in collision, found by two
  // checks): not an attempt. In clutter most grasps are first tried this
  // way, and 20 cups round a can spent an eighth of the attempts on them.
  if (r.status == motion::MotionStatus::kInvalidStart || r.status == motion::MotionStatus::kInvalidGoal) --queries_;
  return r;
}

bool Engine::from_smaller_world(const motion::RobotMotion& m, std::uint64_t layer_key,
                                const std::vector<std::uint64_t>& objects, CheckMode mode, double resolution,
                                motion::RobotMotionResult& out) {
  const auto it = queries_cache_->by_layer.find(layer_key);
  if (it == queries_cache_->by_layer.end()) return false;
  const int yaw = m.groups().base_joint >= 0 ? m.model().joints()[m.groups().base_joint].q_index + 2 : -1;
  for (auto k = it->second.rbegin(); k != it->second.rend(); ++k) {
    if (k->objects.size() >= objects.size() ||
        !std::includes(objects.begin(), objects.end(), k->objects.begin(), k->objects.end())) {
      continue;
    }
    const motion::RobotMotionResult& r = queries_cache_->results.at(k->key);
    // Fewer ways with more objects: a proof of none still holds.
    if (r.status == motion::MotionStatus::kNoPath || r.status == motion::MotionStatus::kTooLong) {
      out = r;
      return true;
    }
    if (!r.exact()) continue;  // a search that gave up might not give up again
    std::uint64_t checks = 0;
    const bool clear = motion::polyline_valid(r.path, resolution, yaw,
                                              [&](const Eigen::VectorXd& q) { return m.valid(q, mode); }, checks);
    sol_.stats.collision_checks += checks;
    if (!clear) continue;
    out = r;
    // The new objects may be in the way of a lazy path: it names them.
    if (mode == CheckMode::kStaticOnly) out.blocking = m.movables_along(r.path);
    return true;
  }
  return false;
}

}  // namespace ctamp::tamp::detail
