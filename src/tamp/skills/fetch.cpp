// The pick skill: drive to a base pose that reaches a grasp, clear what
// occludes the arm's way there, grasp.
#include "../engine.hpp"

namespace ctamp::tamp::detail {

// From the base pose the drive in `total` reached: clear what occludes the
// arm's lazy path to `cand`'s grasp of the target, occluder after occluder,
// then grasp it, all appended to `total`. False when the grasp is not reached.
bool Engine::grasp_from(const std::string& target, const robot::BaseSample& cand, Branch& total) {
  State s = total.end;
  int node = total.node;
  bool ok = true;
  std::vector<Eigen::VectorXd> kept;  // the lazy arm path that the clearing so far made room along
  for (int depth = 0; ok; ++depth) {
    Eigen::VectorXd grasp_q = cand.q;
    grasp_q.head<3>() = s.q.head<3>();
    auto m = motion_for(s);
    motion::RobotMotion without(sc_.model, sc_.groups, m->world(), limits_);
    without.world().remove_object(target);
    // After a clearing, the same lazy path: its placements kept clear of
    // it, and a fresh one (another random tree) may run through them.
    motion::RobotMotionResult lazy;
    if (!kept.empty() && (kept.front() - s.q).norm() < 1e-9) {
      lazy.status = motion::MotionStatus::kExact;
      lazy.path = kept;
      lazy.blocking = without.movables_along(kept);
    } else {
      lazy = query(without, motion::Group::kArm, s.q, without.extract(motion::Group::kArm, grasp_q),
                   CheckMode::kStaticOnly);
    }
    if (lazy.exact()) kept = lazy.path;
    if (!lazy.exact()) {
      failures_.push_back("no arm path to the grasp of " + target + " even ignoring movables");
      ok = false;
      break;
    }
    auto full = query(without, motion::Group::kArm, s.q, without.extract(motion::Group::kArm, grasp_q), CheckMode::kAll);
    double direct = full.exact() ? full.effort : kInf;
    Branch cleared;
    if (!lazy.blocking.empty() && depth < opt_.max_relocations &&
        (opt_.mode == Mode::kEffort || !full.exact())) {
      // The first occluder that can be moved: one deeper in may only be
      // graspable once those in front of it are gone.
      // An occluder whose own approach is blocked puts its blockers on the
      // list: they are cleared first (objects deeper in are reached later).
      std::vector<std::string> candidates;
      for (const auto& contact : lazy.blocking) candidates.push_back(contact.object);
      for (std::size_t c = 0; c < candidates.size() && c < 8; ++c) {
        std::vector<std::string> behind;
        cleared = clear_on_surface(s, candidates[c], target, lazy.path, node, &behind);
        if (cleared.cost < kInf) break;
        for (const auto& o : behind) {
          if (o != target && std::find(candidates.begin(), candidates.end(), o) == candidates.end()) candidates.push_back(o);
        }
      }
    }
    if (direct <= cleared.cost || cleared.cost == kInf) {
      if (direct == kInf) {
        failures_.push_back("the arm cannot reach " + target + " past " +
                            (lazy.blocking.empty() ? std::string("the obstacles") : lazy.blocking.front().object));
        ok = false;
        break;
      }
      SolvedAction arm{"move-arm", {"tucked", "extended"}, full.trajectory.duration(), full.effort, full.path, full.trajectory, {}, Isometry::Identity()};
      SolvedAction pick;
      pick.name = "pick";
      pick.args = {target};
      pick.object = target;
      pick.duration = sc_.scene.durations.grasp;
      pick.effort = effort_->action(motion::DiscreteAction::kGrasp);
      total.cost += arm.effort + pick.effort;
      total.actions.push_back(std::move(arm));
      total.actions.push_back(std::move(pick));
      node = add_node("holding " + target, total.cost, node, "pick(" + target + ")");
      total.node = node;
      total.end = s;
      total.end.q = total.actions[total.actions.size() - 2].path.back();
      total.end.held = target;
      break;
    }
    total.cost += cleared.cost;
    total.actions.insert(total.actions.end(), cleared.actions.begin(), cleared.actions.end());
    add_moved(total.moved, cleared.moved);
    s = cleared.end;
    node = cleared.node;
  }
  return ok;
}

// The pick skill from state `s` (hand empty, arm tucked): drive to a base
// pose from which a grasp of the target is reachable (Traverse over the base
// motion), clear what occludes the arm's lazy path to the grasp, then grasp.
// The branch ends holding the target with the arm at the grasp.
Branch Engine::fetch(const State& s, const std::string& target, int parent, std::vector<Branch>* alternatives,
                     double budget) {
  Branch best;
  const io::SceneObject* to = sc_.scene.find_object(target);
  if (!to || !to->graspable) {
    failures_.push_back("'" + target + "' is not a graspable object of the scene");
    return best;
  }
  robot::GraspOptions go;
  go.top = to->shape.type != geometry::Shape::Type::kCylinder;
  std::vector<Isometry> grasps;
  try {
    grasps = robot::grasps_for(to->shape, go);
  } catch (const std::exception& e) {
    failures_.push_back(target + ": " + e.what());
    return best;
  }
  // Base poses from which a grasp is reachable when movables are ignored (lazy):
  // occluders are what the branches below deal with.
  geometry::CollisionWorld statics = sc_.world;
  for (const auto& [name, pose] : s.poses) {
    if (name != target) statics.remove_object(name);
  }
  statics.set_pose(target, s.poses.at(target));
  // Rounds of four base poses each, until one of them leads to a grasp: in
  // clutter whether the occluders can be cleared from a base depends on it
  // (which grasps and postures reach them, which free places are in reach),
  // and a budget left unused proves nothing.
  constexpr int kFetchRounds = 4;
  bool any_sampled = false;
  int pruned = 0;  // base poses too far to beat the best fetch or c*
  for (int round = 0; round < kFetchRounds && best.cost == kInf; ++round) {
    std::string why;
    if (out_of_budget(why)) break;
    auto bases = robot::sample_base_poses(*sc_.model, sc_.groups, statics, target, s.poses.at(target), grasps, s.q,
                                          rng_, 4, 2400, 0.45, kPickRadius, &deadline_);
    if (bases.empty()) {
      failures_.push_back("round " + std::to_string(round + 1) + ": no base pose sampled reaches a grasp of " + target);
      continue;
    }
    any_sampled = true;
    if (round > 0) trace("fetch round %d: %zu more base poses for %s", round + 1, bases.size(), target.c_str());
    std::sort(bases.begin(), bases.end(), [&](const robot::BaseSample& a, const robot::BaseSample& b) {
      return base_bound(s.q, a.q) < base_bound(s.q, b.q);
    });
    for (const auto& cand : bases) {
      if (out_of_budget(why)) break;
      // A grasp follows the drive: it must beat the best fetch, and c* by a grasp.
      const double beat = std::min(best.cost, budget - grasp_effort());
      if (beat < kInf && effort_bound(s.q, cand.q) >= beat) {
        ++sol_.stats.branches_pruned;
        ++pruned;
        continue;
      }
      incumbent_ = beat;
      Branch drive = refine_move(s, cand.q.head<3>(), 0, 0.0, parent, "grasp pose of " + target);
      if (drive.cost == kInf) continue;
      if (!grasp_from(target, cand, drive)) continue;
      if (alternatives) alternatives->push_back(drive);
      if (drive.cost < best.cost) best = std::move(drive);
    }
  }
  std::string why;
  if (best.cost == kInf && !any_sampled && !out_of_budget(why)) {
    failures_.push_back("no base pose reaches a grasp of " + target + " (none sampled in " + std::to_string(kFetchRounds) +
                        " rounds)");
  } else if (best.cost == kInf) {
    failures_.push_back("no way to grasp " + target +
                        (pruned > 0 ? " (" + std::to_string(pruned) + " base poses too far to beat c*)" : ""));
  }
  return best;
}

}  // namespace ctamp::tamp::detail
