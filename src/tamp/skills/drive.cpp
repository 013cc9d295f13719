// The move-base skill: the lazy query bounds the edge and names the movables
// in its way; the full query is the detour; each blocker opens relocation
// branches. A drive of the root plan (drive_step) hands them to Traverse as
// KTree edges of their own, each refined on from its state by the root search
// (Castaman et al., Algorithm 2: TP(v, s), TP(s, goal)); a drive inside a
// skill (to a stance, SkillContext::drive) refines them on itself (refine_move).
#include "../engine.hpp"

namespace ctamp::tamp::detail {

Branch Engine::refine_move(const State& s, const Eigen::VectorXd& target, int depth, double cost_so_far, int parent,
                           const std::string& target_name) {
  Branch best;
  const std::optional<motion::RobotMotionResult> lazy = direct_drive(s, target, depth, cost_so_far, parent, target_name, best);
  if (lazy) refine_routes(s, *lazy, target, parent, cost_so_far, depth, target_name, best, nullptr);
  return best;
}

Branch Engine::drive_step(const State& s, const Eigen::VectorXd& target, int depth, const std::string& target_name,
                          std::vector<Branch>& moves) {
  Branch best;
  // The moves are weighed against the whole plan's c*, not the detour: they
  // end elsewhere, with another plan after them (the object left moved may
  // shorten a later drive), which Traverse sees and this drive does not.
  const double budget = incumbent_;
  const std::optional<motion::RobotMotionResult> lazy = direct_drive(s, target, depth, 0.0, s.export_node, target_name, best);
  incumbent_ = budget;
  if (lazy) refine_routes(s, *lazy, target, s.export_node, 0.0, depth, target_name, best, &moves);
  return best;
}

std::optional<motion::RobotMotionResult> Engine::direct_drive(const State& s, const Eigen::VectorXd& target, int depth,
                                                              double cost_so_far, int parent, const std::string& target_name,
                                                              Branch& best) {
  std::string why;
  if (out_of_budget(why)) {
    failures_.push_back(why);
    return std::nullopt;
  }
  auto m = motion_for(s);
  const double carried = carried_mass(s);
  auto lazy = query(*m, motion::Group::kBase, s.q, target, CheckMode::kStaticOnly, carried);
  if (!lazy.exact()) {
    // Among the fixed objects alone, with nothing carried, no way exists: no
    // object moved can open one, so the step has none.
    if (lazy.status == motion::MotionStatus::kNoPath && s.held.empty()) best.failure = FailureReason::kProven;
    failures_.push_back("no path to " + target_name + " even ignoring movable objects (" + motion::to_string(lazy.status) + ")");
    return std::nullopt;
  }
  // Prune: even the optimistic path cannot beat the incumbent.
  if (cost_so_far + lazy.effort >= incumbent_) {
    trace("depth %d: prune edge (%.2f + lazy %.2f >= c* %.2f)", depth, cost_so_far, lazy.effort, incumbent_);
    ++sol_.stats.branches_pruned;
    return std::nullopt;
  }
  if (lazy.blocking.empty()) {
    // The lazy path touches no movable object: it is the real path.
    take_drive(lazy, s, cost_so_far, parent, "at " + target_name, target_name, best);
    return std::nullopt;
  }
  // The detour, with full collision checking. In effort mode one that cannot
  // beat c* is not wanted (the baseline needs to know whether one exists).
  auto full = query(*m, motion::Group::kBase, s.q, target, CheckMode::kAll, carried, -1.0,
                    opt_.mode == Mode::kBlockedOnly ? kInf : incumbent_ - cost_so_far);
  if (full.exact()) {
    take_drive(full, s, cost_so_far, parent, "at " + target_name + " (detour)", target_name, best);
  } else if (full.status == motion::MotionStatus::kTooLong) {
    trace("depth %d: prune the detour (every path is too long to beat c* %.2f)", depth, incumbent_);
    ++sol_.stats.branches_pruned;
  } else {
    failures_.push_back("no detour to " + target_name + " (" + motion::to_string(full.status) + ")");
  }
  // Manipulation branches: in effort mode always (the paper's point), in the
  // baseline only when the detour failed.
  if (opt_.mode == Mode::kBlockedOnly && full.exact()) return std::nullopt;
  if (depth >= opt_.max_relocations) return std::nullopt;
  if (!s.held.empty()) {
    // The hand is full: nothing in the way can be picked up.
    failures_.push_back("carrying " + s.held + " to " + target_name + ": no relocation of what is in the way with the hand full");
    return std::nullopt;
  }
  return lazy;
}

void Engine::take_drive(const motion::RobotMotionResult& path, const State& s, double cost_so_far, int parent,
                        const std::string& label, const std::string& target_name, Branch& best) {
  best.cost = path.effort;
  best.actions.push_back({"move-base", {"current", target_name}, path.trajectory.duration(), path.effort, path.path,
                          path.trajectory, {}, Isometry::Identity()});
  best.end = moved_to(s, path.path.back());
  best.node = add_node(label, cost_so_far + best.cost, parent, "move-base");
  incumbent_ = std::min(incumbent_, cost_so_far + best.cost);
}

bool Engine::worth_going_on(const Branch& moved, const Eigen::VectorXd& target, int depth, double cost_so_far) {
  const double bound = effort_bound(moved.end.q, target);
  if (cost_so_far + moved.cost + bound < incumbent_) return true;
  trace("depth %d: prune moving aside (%.2f + %.2f + bound %.2f >= c* %.2f)", depth, cost_so_far, moved.cost, bound, incumbent_);
  ++sol_.stats.branches_pruned;
  return false;
}

void Engine::refine_after_moves(std::vector<Branch> moves, const Eigen::VectorXd& target, int depth, double cost_so_far,
                                const std::string& target_name, Branch& best) {
  std::sort(moves.begin(), moves.end(), [&](const Branch& a, const Branch& b) {
    return a.cost + base_bound(a.end.q, target) < b.cost + base_bound(b.end.q, target);
  });
  for (Branch& moved : moves) {
    if (!worth_going_on(moved, target, depth, cost_so_far)) continue;
    Branch rest = refine_move(moved.end, target, depth + 1, cost_so_far + moved.cost, moved.node, target_name);
    trace("depth %d: moved aside for %.2f, then the rest %.2f (c* %.2f)", depth, moved.cost, rest.cost, incumbent_);
    if (rest.cost == kInf) continue;
    const double total = moved.cost + rest.cost;
    if (total < best.cost) {
      Branch b;
      b.cost = total;
      b.actions = moved.actions;
      b.actions.insert(b.actions.end(), rest.actions.begin(), rest.actions.end());
      b.end = rest.end;
      b.moved = moved.moved;
      add_moved(b.moved, rest.moved);
      b.node = rest.node;
      best = std::move(b);
    }
  }
}


std::vector<Branch> Engine::move_aside(const State& s, const Blocker& blocker, int parent, double budget) {
  std::vector<Branch> out;
  // A skill's clear may drive (SkillContext::drive), which searches with a c*
  // of its own: the outer search's c* and node are kept, and no second move
  // aside starts inside one.
  if (moving_aside_) return out;
  const std::size_t failures_before = failures_.size();
  const double incumbent = incumbent_;
  for (const std::string& name : skills_.actions()) {
    context_node = parent;
    SkillResult r;
    {
      const ScopedFlag inside(moving_aside_);
      r = skills_.find(name)->clear(*this, s, blocker, budget);
    }
    incumbent_ = incumbent;
    if (r.outcomes.empty() && !r.why.empty()) failures_.push_back(r.why);
    for (SkillOutcome& o : r.outcomes) {
      const int node = o.ktree_node >= 0 ? o.ktree_node
                                         : add_node("moved " + blocker.object, o.effort, parent, name + "(" + blocker.object + ")");
      Branch b;
      b.cost = o.effort;
      b.actions = std::move(o.actions);
      b.end = State(std::move(o.end), node);
      b.moved = std::move(o.moved);
      b.node = node;
      out.push_back(std::move(b));
    }
  }
  // Why an object stays where it is, also when the plan is found another way.
  for (std::size_t i = failures_before; i < failures_.size(); ++i) trace("not moved aside: %s", failures_[i].c_str());
  return out;
}

}  // namespace ctamp::tamp::detail
