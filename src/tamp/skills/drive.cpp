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


// The branches that move what is in the way: the first object along the
// lazy route that can be moved aside, each way found a branch refined on to
// the target. Where nothing could be moved, because some object in the way
// can be moved by no way at all (too heavy to slide, too wide to grasp),
// another route: the lazy query again with those objects as walls, up to
// kRoutes in all. SolverOptions::other_routes more where moves were found but
// none paid, with every object tried as a wall. A route past no other movable
// is the detour, planned by the caller. With `steps` (a drive that is a step
// of the root plan) the moves are not refined on here but handed back, each
// a KTree edge of its own; whether they pay is then Traverse's to find, so
// the other routes are tried whenever asked for.
void Engine::refine_routes(const State& s, const motion::RobotMotionResult& lazy, const Eigen::VectorXd& target,
                           int parent, double cost_so_far, int depth, const std::string& target_name, Branch& best,
                           std::vector<Branch>* steps) {
  // Moving anything costs at least a grasp and a release, or making and breaking contact.
  const double least_move = effort_->action(motion::DiscreteAction::kGrasp) + effort_->action(motion::DiscreteAction::kRelease);
  RouteWalls walls;
  motion::RobotMotionResult route = lazy;
  int others = depth == 0 ? opt_.other_routes : 0;
  for (int r = 0;; ++r) {
    const std::size_t stuck_before = walls.stuck.size(), tried_before = walls.tried.size();
    const double before = best.cost;
    std::vector<Branch> moves = blocker_moves(s, route, target, parent, cost_so_far, depth, walls);
    const bool none = moves.empty();
    if (steps) {
      // Each move a step of its own: the root search refines the drive on from where it ends.
      for (Branch& m : moves)
        if (worth_going_on(m, target, depth, cost_so_far)) steps->push_back(std::move(m));
    } else {
      refine_after_moves(std::move(moves), target, depth, cost_so_far, target_name, best);
    }
    if (best.cost < before) return;
    const bool past_stuck = none && walls.stuck.size() > stuck_before && r + 1 < kRoutes;
    const bool past_tried = others > 0 && walls.tried.size() > tried_before;
    if (!past_stuck && !past_tried) return;
    if (past_stuck) {
      walls.tried = walls.stuck;  // what can be moved is looked at again on the new route
    } else {
      --others;
    }
    route = walled_route(s, target, past_stuck ? walls.stuck : walls.tried);
    if (!route.exact() || route.blocking.empty()) return;
    // Another route past what can be moved: one whose lazy path cannot beat c*
    // with the least move is not worth sampling moves on.
    if (!past_stuck && cost_so_far + route.effort + least_move >= incumbent_) {
      trace("depth %d: prune another route (%.2f + lazy %.2f + %.2f >= c* %.2f)", depth, cost_so_far, route.effort,
            least_move, incumbent_);
      ++sol_.stats.branches_pruned;
      return;
    }
    trace("depth %d: another route, past %s (%zu objects in the way taken as walls)", depth,
          route.blocking.front().object.c_str(), (past_stuck ? walls.stuck : walls.tried).size());
  }
}

motion::RobotMotionResult Engine::walled_route(const State& s, const Eigen::VectorXd& target,
                                               const std::vector<std::string>& walls) {
  auto m = motion_for(s);
  for (const std::string& w : walls) {
    const geometry::Shape shape = m->world().shape(w);
    const Isometry at = m->world().pose(w);
    m->world().remove_object(w);
    m->world().add_object(w, shape, at, false);
  }
  return query(*m, motion::Group::kBase, s.q, target, CheckMode::kStaticOnly, carried_mass(s));
}

std::vector<Branch> Engine::blocker_moves(const State& s, const motion::RobotMotionResult& lazy, const Eigen::VectorXd& target,
                                          int parent, double cost_so_far, int depth, RouteWalls& walls) {
  for (const auto& contact : lazy.blocking) {
    if (std::find(walls.tried.begin(), walls.tried.end(), contact.object) != walls.tried.end()) continue;
    walls.tried.push_back(contact.object);
    // Before sampling anything: moving it aside costs at least a grasp and a
    // release (or making and breaking contact), and a drive that passes
    // within reach of it (1.1 m) on the way; a slid object may be wider than
    // that reach, so for one only the straight line counts.
    const io::SceneObject* so = sc_.scene.find_object(contact.object);
    const bool slid = so && (may_slide(*so, Slide::kPush) || may_slide(*so, Slide::kPull));
    const Eigen::Vector2d a = s.q.head<2>(), o = s.poses.at(contact.object).translation().head<2>(), t = target.head<2>();
    double bound = effort_->action(motion::DiscreteAction::kGrasp) + effort_->action(motion::DiscreteAction::kRelease);
    const double via = slid ? 0.0 : (o - a).norm() + (t - o).norm() - 2.0 * kPickRadius;
    bound += effort_->dwell(std::max(base_bound(s.q, target), via / limits_.base_linear_velocity));
    if (cost_so_far + bound >= incumbent_) {
      trace("depth %d: prune relocating %s before sampling (%.2f + bound %.2f >= c* %.2f)", depth, contact.object.c_str(),
            cost_so_far, bound, incumbent_);
      ++sol_.stats.branches_pruned;
      continue;
    }
    std::vector<Branch> moves = move_aside(s, {contact.object, lazy.path, target}, parent, incumbent_ - cost_so_far);
    if (!moves.empty()) return moves;
    if (!movable_at_all(s, contact.object)) walls.stuck.push_back(contact.object);
  }
  return {};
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
