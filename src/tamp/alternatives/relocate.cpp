// findPossibleActions / findEffectStates for an object on a base motion's
// lazy path: pick it, carry it to a sampled free placement, place it.
#include "../engine.hpp"

namespace ctamp::tamp::detail {

namespace {

double yaw_of(const Isometry& p) { return std::atan2(p.linear()(1, 0), p.linear()(0, 0)); }

// Each hint gets three tries: the drop base is sampled, and one on the far
// side of the object would find it in its own way on.
constexpr int kTriesPerHint = 3;

// Placements of `object` that an earlier plan used (SolverOptions::placement_hints),
// upright ones only: their floor position and yaw.
std::vector<PlacementHint> upright_hints(const SolverOptions& opt, const std::string& object) {
  std::vector<PlacementHint> hints;
  if (auto h = opt.placement_hints.find(object); h != opt.placement_hints.end()) {
    for (const PlacementHint& ph : h->second) {
      if (ph.pose.linear()(2, 2) < 0.999) continue;
      PlacementHint upright{Isometry::Identity(), ph.robot};
      upright.pose.translation() = ph.pose.translation();
      upright.pose.linear() = Eigen::AngleAxisd(yaw_of(ph.pose), Eigen::Vector3d::UnitZ()).toRotationMatrix();
      hints.push_back(std::move(upright));
    }
  }
  return hints;
}

// True if the base path `way` passes within `clear` of `c` once more than
// 0.8 m from `from` (where the robot stands beside the placement anyway).
bool in_way(const std::vector<Eigen::VectorXd>& way, const Eigen::Vector2d& from, const Eigen::Vector2d& c, double clear) {
  bool in_way = false;
  for (std::size_t w = 0; w + 1 < way.size() && !in_way; ++w) {
    const Eigen::Vector2d a = way[w].head<2>(), d = way[w + 1].head<2>() - a;
    const int n = std::max(1, static_cast<int>(std::ceil(d.norm() / 0.05)));
    for (int k = 0; k <= n && !in_way; ++k) {
      const Eigen::Vector2d p = a + d * (static_cast<double>(k) / n);
      in_way = (p - from).norm() > 0.8 && (p - c).norm() < clear;
    }
  }
  return in_way;
}

}  // namespace

// A sampled placement that passed every check, to be refined.
struct Engine::Placement {
  Isometry place;
  robot::BaseSample drop;
  bool hinted;        // an earlier plan's placement: always refined
  double way_on;      // lazy effort of the way on from the drop (or its straight line, if more)
  double bound;       // to rank, and compare with a refined relocation plus its way on
  double admissible;  // to prune against c*: the drive to the pick as planned (every refinement reuses it), straight lines on; `hand` added there
};

// One relocation (Engine::relocate): the object, the pick chosen, the
// placements sampled; what its steps share.
struct Engine::Relocation {
  const State& s;
  const std::string& object;
  const io::SceneObject& so;
  const std::vector<Eigen::VectorXd>& lazy_path;
  const Eigen::VectorXd& target;
  double budget;
  std::vector<Isometry> grasps;
  std::unique_ptr<motion::RobotMotion> m;  // the world as `s` has it
  Isometry pose;                           // the object where it is
  // The pick (choose_pick): its stance, the drive there as planned and its effort.
  robot::BaseSample pick{};
  double pick_effort = kInf;
  motion::RobotMotionResult pick_drive{};  // the refinements drive to the pick on it
  double grasp_release = 0.0;
  double hand = 0.0;  // what every placement adds at least: grasp, release, the arm out and back at the pick
  // The placements (sample_placements).
  std::vector<PlacementHint> hints{};
  std::vector<char> hint_taken{};
  std::vector<Placement> candidates{};
  int found = 0, attempts = 0, wanted = 0;
  std::map<std::string, int> dropped_for{};  // why sampled placements were dropped, for the failure message
};

// TP(v, s) for one blocking object: pick it from a sampled base pose, carry it
// to a sampled placement away from the lazy path, place it, tuck the arm.
std::vector<Branch> Engine::relocate(const State& s, const std::string& object,
                                     const std::vector<Eigen::VectorXd>& lazy_path, int parent,
                                     const Eigen::VectorXd& target, double budget) {
  std::vector<Branch> best;
  const io::SceneObject* so = sc_.scene.find_object(object);
  if (!so || !so->graspable) {
    failures_.push_back(object + ": not graspable");
    return best;
  }
  if (std::find(placed_for_goal_.begin(), placed_for_goal_.end(), object) != placed_for_goal_.end()) {
    failures_.push_back(object + ": rests where the goal wants it, not moved again");
    return best;
  }
  std::vector<Isometry> grasps;
  try {
    grasps = robot::grasps_for(so->shape);
  } catch (const std::exception& e) {
    failures_.push_back(object + ": " + e.what());
    return best;
  }
  if (grasps.empty()) {
    failures_.push_back(object + ": no grasp fits the gripper");
    return best;
  }
  Relocation r{s, object, *so, lazy_path, target, budget, std::move(grasps), motion_for(s), s.poses.at(object)};
  std::vector<robot::BaseSample> picks = pick_stances(r);
  if (picks.empty()) {
    failures_.push_back(object + ": no collision-free base pose reaches a grasp");
    return best;
  }
  if (!choose_pick(r, std::move(picks))) return best;
  sample_placements(r);
  refine_placements(r, parent, best);
  if (r.found == 0) {
    std::string tally;
    for (const auto& [why, n] : r.dropped_for) tally += (tally.empty() ? "" : ", ") + std::to_string(n) + " " + why;
    failures_.push_back(object + ": no free, reachable placement away from the path (" + std::to_string(r.attempts) +
                        " sampled" + (tally.empty() ? "" : ": " + tally) + ")");
  }
  return best;
}

std::vector<robot::BaseSample> Engine::pick_stances(const Relocation& r) {
  // Sibling branches (other placements of the object moved before) meet this
  // object where it was: its pick stances are sampled once and checked again
  // against the objects as they now stand.
  const Eigen::VectorXd arm_now = r.m->extract(motion::Group::kArm, r.s.q);
  std::vector<robot::BaseSample> picks;
  PickStances* cached = nullptr;
  for (PickStances& ps : pick_cache_) {
    if (ps.object == r.object && ps.pose.isApprox(r.pose, 1e-12) && ps.arm.size() == arm_now.size() &&
        (ps.arm - arm_now).norm() < 1e-12) {
      cached = &ps;
      break;
    }
  }
  if (cached) {
    motion::RobotMotion without(sc_.model, sc_.groups, r.m->world(), limits_);
    without.world().remove_object(r.object);
    for (const robot::BaseSample& b : cached->samples) {
      if (without.valid(b.q, CheckMode::kAll)) picks.push_back(b);
    }
  }
  if (picks.empty()) {
    picks = robot::sample_base_poses(*sc_.model, sc_.groups, r.m->world(), r.object, r.pose, r.grasps, r.s.q, rng_, 6,
                                     1200, 0.45, kPickRadius, &deadline_);
    if (cached) {
      cached->samples = picks;
    } else {
      pick_cache_.push_back({r.object, r.pose, arm_now, picks});
    }
  }
  return picks;
}

bool Engine::choose_pick(Relocation& r, std::vector<robot::BaseSample> picks) {
  const State& s = r.s;
  motion::RobotMotion& m = *r.m;
  std::sort(picks.begin(), picks.end(), [&](const robot::BaseSample& a, const robot::BaseSample& b) {
    return base_bound(s.q, a.q) < base_bound(s.q, b.q);
  });
  // Samples on the far side of a wall are as good geometrically but cost a
  // detour to get to: keep the one the robot drives to at the least effort
  // (full queries, nearest first, until the straight-line bound of the next
  // cannot beat the best so far).
  bool reachable = false;
  double pick_rank = kInf;
  int tried = 0, too_long = 0;
  r.grasp_release = effort_->action(motion::DiscreteAction::kGrasp) + effort_->action(motion::DiscreteAction::kRelease);
  for (const auto& cand : picks) {
    if (tried >= 4 || base_bound(s.q, cand.q) >= pick_rank) break;
    // The sampler ignores the target itself; the base must not stand on it.
    Eigen::VectorXd tucked_here = s.q;
    tucked_here.head<3>() = cand.q.head<3>();
    if (!m.valid(tucked_here, CheckMode::kAll) || !m.valid(cand.q, CheckMode::kStaticOnly)) continue;
    ++tried;
    // A short look each: the grid answers a reachable pick at once, and a pick
    // boxed in by other objects is not worth the planner's whole budget.
    // Ranked with the arm's way out to the grasp and back: a posture far from
    // tucked costs seconds each way, more than a few metres of driving.
    const double arm_there = arm_bound(m, s.q, cand.q) + arm_bound(m, cand.q, tucked_);
    // Wanted only if it could rank first, and the relocation through it still beat c*.
    const double useful = std::min(pick_rank - arm_there, r.budget - arm_there - r.grasp_release -
                                                              effort_bound(cand.q, r.target));
    auto q = query(m, motion::Group::kBase, s.q, cand.q.head<3>(), CheckMode::kAll, 0.0, kShortLook * opt_.query_time,
                   useful);
    if (q.status == motion::MotionStatus::kTooLong) ++too_long;
    if (q.exact() && q.effort + arm_there < pick_rank) {
      r.pick = cand;
      r.pick_effort = q.effort;
      r.pick_drive = q;
      pick_rank = q.effort + arm_there;
      reachable = true;
    }
  }
  if (!reachable) {
    if (too_long > 0 && too_long == tried) {
      trace("prune relocating %s: every drive to its picks is too long for the budget %.2f", r.object.c_str(), r.budget);
      ++sol_.stats.branches_pruned;
    } else {
      failures_.push_back(r.object + ": no reachable base pose to grasp it from");
    }
    return false;
  }
  // What every placement adds at least: the grasp and the release. With the
  // drive to the pick and the straight line on from it, already beaten?
  // And the arm: out to the grasp and back to tucked for the drive.
  r.hand = r.grasp_release + arm_bound(m, s.q, r.pick.q) + arm_bound(m, r.pick.q, tucked_);
  if (r.pick_effort + r.hand + effort_bound(r.pick.q, r.target) >= r.budget) {
    trace("prune relocating %s at its pick (%.2f + %.2f + bound %.2f >= budget %.2f)", r.object.c_str(), r.pick_effort,
          r.hand, effort_bound(r.pick.q, r.target), r.budget);
    ++sol_.stats.branches_pruned;
    return false;
  }
  return true;
}

void Engine::sample_placements(Relocation& r) {
  const Isometry& pose = r.pose;
  // Near the object first: far placements cost more carrying than they can save.
  std::uniform_real_distribution<double> ur(0.8, 2.5), uang(-M_PI, M_PI), uyaw(-M_PI, M_PI);
  // Placements of this object that an earlier plan used are tried first, each
  // under the same checks as a fresh sample.
  r.hints = upright_hints(opt_, r.object);
  r.hint_taken.assign(r.hints.size(), 0);
  const int hint_tries = kTriesPerHint * static_cast<int>(r.hints.size());
  const int max_attempts = 300 + hint_tries;
  // With a reused placement still valid, a few fresh samples beside it are
  // enough: that is where the replan saves its time.
  r.wanted = 6 * opt_.placements_per_object;
  for (int attempt = 0; attempt < max_attempts && r.found < r.wanted; ++attempt, ++r.attempts) {
    std::string why;
    if (out_of_budget(why)) break;
    Isometry place = Isometry::Identity();
    const bool hinted = attempt < hint_tries;
    const std::size_t hint = hinted ? static_cast<std::size_t>(attempt / kTriesPerHint) : 0;
    if (hinted && r.hint_taken[hint]) continue;
    if (hinted) {
      // An earlier plan's placement: only its floor position and yaw are
      // kept, at the object's current height (a dropped object lies lower).
      place = r.hints[hint].pose;
      place.translation().z() = pose.translation().z();
    } else {
      const double d = ur(rng_), ang = uang(rng_);
      place.translation() << pose.translation().x() + d * std::cos(ang), pose.translation().y() + d * std::sin(ang),
          pose.translation().z();
      place.linear() = Eigen::AngleAxisd(uyaw(rng_), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    }
    if (!try_placement(r, place, attempt, hinted ? &r.hints[hint] : nullptr)) continue;
    ++r.found;
    if (hinted) {
      r.hint_taken[hint] = 1;
      r.wanted = std::min(r.wanted, std::max(2 * opt_.placements_per_object, r.found));
    }
  }
}

void Engine::drop_placement(Relocation& r, const Isometry& place, bool hinted, const char* why) const {
  ++r.dropped_for[why];
  if (hinted) {
    trace("placement hint for %s at (%.2f, %.2f) dropped: %s", r.object.c_str(), place.translation().x(),
          place.translation().y(), why);
  }
}

bool Engine::try_placement(Relocation& r, Isometry& place, int attempt, const PlacementHint* hint) {
  const bool hinted = hint != nullptr;
  // Free floor away from the swept lazy path, reachable with the same grasp.
  const double keep_out = 0.5 + r.so.shape.half_extents().head<2>().norm();
  if (!in_workspace(place.translation(), 0.3)) {
    drop_placement(r, place, hinted, "outside the workspace");
    return false;
  }
  if (distance_to_path(r.lazy_path, place.translation().head<2>()) < keep_out) {
    drop_placement(r, place, hinted, "too near the path");
    return false;
  }
  // Before any IK: the drop stands within reach of the placement, so the
  // carry and the drive on are at least the straight lines less that reach.
  const Eigen::Vector2d at = place.translation().head<2>();
  const double carry_at_least = std::max(0.0, (at - r.pick.q.head<2>()).norm() - kPickRadius);
  const double on_at_least = std::max(0.0, (r.target.head<2>() - at).norm() - kPickRadius);
  if (r.pick_effort + r.hand + drive_bound(carry_at_least) + drive_bound(on_at_least) >= r.budget) {
    drop_placement(r, place, hinted, "cannot beat c*");
    return false;
  }
  State s2 = r.s;
  s2.poses[r.object] = place;
  auto m2 = motion_for(s2);
  if (!m2->world().objects_touching(r.object).empty()) {
    drop_placement(r, place, hinted, "not free");
    return false;
  }
  const std::vector<robot::BaseSample> places = drop_stances(r, place, *m2, attempt, hint);
  if (places.empty()) {
    drop_placement(r, place, hinted, "no base pose reaches it");
    return false;
  }
  const robot::BaseSample& drop = places.front();
  Eigen::VectorXd tucked_there = r.s.q;
  tucked_there.head<3>() = drop.q.head<3>();
  if (!m2->valid(tucked_there, CheckMode::kAll)) {
    drop_placement(r, place, hinted, "its base pose collides with the arm tucked");
    return false;
  }
  const double place_arm = arm_bound(*m2, tucked_, drop.q) + arm_bound(*m2, drop.q, tucked_);
  if (r.pick_effort + effort_bound(r.pick.q, drop.q) + place_arm + effort_bound(drop.q, r.target) + r.hand >= r.budget) {
    drop_placement(r, place, hinted, "cannot beat c*");
    return false;  // not worth the lazy query below
  }
  const std::optional<double> way_on_effort = clear_of_way_on(r, place, drop, *m2);
  if (!way_on_effort) {
    drop_placement(r, place, hinted, "in the way on from its drop");
    return false;
  }
  // The way on from the drop is known (the lazy path above): its effort is
  // a far better guess than the straight line when a wall stands between.
  // The drive to the pick is known too (its full query above).
  const double carry = base_bound(r.pick.q, drop.q);
  const double way_on = std::max(base_bound(drop.q, r.target), *way_on_effort);
  r.candidates.push_back({place, drop, hinted, way_on, r.pick_effort + r.hand + carry + place_arm + way_on,
                          r.pick_effort + effort_bound(r.pick.q, drop.q) + place_arm + effort_bound(drop.q, r.target)});
  return true;
}

std::vector<robot::BaseSample> Engine::drop_stances(const Relocation& r, Isometry& place, const motion::RobotMotion& m2,
                                                    int attempt, const PlacementHint* hint) {
  const State& s = r.s;
  const bool hinted = hint != nullptr;
  std::vector<robot::BaseSample> places;
  // The earlier plan's stance: the KTree state reused as it was. Only on a
  // hint's first try (the later ones look further), within the reach the
  // prunes assume.
  if (hinted && attempt % kTriesPerHint == 0 && hint->robot.size() == s.q.size() &&
      (hint->robot.head<2>() - place.translation().head<2>()).norm() <= kPickRadius &&
      reuse_stance(r, hint->robot, m2, place, places)) {
    trace("placement hint for %s at (%.2f, %.2f): the earlier stance still holds", r.object.c_str(),
          place.translation().x(), place.translation().y());
  }
  // The pick's stance carried along with the object (both upright on the
  // same floor): the arm holds it there exactly as it did at the pick, so
  // no IK is needed, only the collision check. Sampling with IK is the
  // fallback, and the most expensive step of a relocation.
  // A hint's later tries sample (a base elsewhere round the same placement).
  const bool object_upright = r.pose.linear()(2, 2) > 0.999;
  if (places.empty() && object_upright && (!hinted || attempt % kTriesPerHint == 0)) {
    const double turn = yaw_of(place) - yaw_of(r.pose);
    const Eigen::Rotation2Dd rot(turn);
    Eigen::VectorXd carried = r.pick.q;
    carried.head<2>() = place.translation().head<2>() + rot * (r.pick.q.head<2>() - r.pose.translation().head<2>());
    carried[2] = std::remainder(r.pick.q[2] + turn, 2.0 * M_PI);
    // The robot arrives with the arm tucked: a stance where that collides is left to the sampler.
    Eigen::VectorXd tucked_there = s.q;
    tucked_there.head<3>() = carried.head<3>();
    if (m2.valid(tucked_there, CheckMode::kAll)) reuse_stance(r, carried, m2, place, places);
  }
  if (places.empty()) {
    places = robot::sample_base_poses(*sc_.model, sc_.groups, m2.world(), r.object, place, {r.grasps[r.pick.grasp]}, s.q,
                                      rng_, 1, 40, 0.45, kPickRadius, &deadline_);
  }
  return places;
}

bool Engine::reuse_stance(const Relocation& r, const Eigen::VectorXd& stance, const motion::RobotMotion& m2, Isometry& place,
                          std::vector<robot::BaseSample>& places) const {
  Eigen::VectorXd q = r.s.q;
  q.head<3>() = stance.head<3>();
  for (int i : robot::arm_q_indices(*sc_.model, sc_.groups)) q[i] = stance[i];
  robot::KinematicsData data = sc_.model->make_data();
  robot::forward_kinematics(*sc_.model, q, data);
  const Isometry held = data.link_poses[sc_.groups.tool_link] * r.grasps[r.pick.grasp].inverse();
  // Held the other way round by a symmetric grasp (a box turned half a
  // turn fills the same space): the placement is taken as held.
  if ((held.translation() - place.translation()).norm() >= 1e-3) return false;
  const bool upright = held.linear()(2, 2) > 0.9999 && place.linear()(2, 2) > 0.9999;
  const double period = upright ? symmetry_period(r.so.shape) : 2.0 * M_PI;
  const double turn = upright ? std::remainder(yaw_of(held) - yaw_of(place), period > 0 ? period : 1.0)
                              : Eigen::AngleAxisd(held.linear().transpose() * place.linear()).angle();
  if (period > 0 && std::abs(turn) >= 1e-2) return false;
  place.linear() = held.linear();
  motion::RobotMotion without(sc_.model, sc_.groups, m2.world(), limits_);
  without.world().remove_object(r.object);
  if (!without.valid(q, CheckMode::kAll)) return false;
  places.push_back({q[0], q[1], q[2], q, r.pick.grasp});
  return true;
}

std::optional<double> Engine::clear_of_way_on(const Relocation& r, const Isometry& place, const robot::BaseSample& drop,
                                              const motion::RobotMotion& m2) {
  // The placement must also stay clear of the way on from where it is dropped
  // (the lazy path from there; past the first 0.8 m, where the robot stands
  // beside it anyway), or the next level finds it in the way again.
  Eigen::VectorXd tucked_there = r.s.q;
  tucked_there.head<3>() = drop.q.head<3>();
  auto on = query(m2, motion::Group::kBase, tucked_there, r.target, CheckMode::kStaticOnly, 0.0,
                  0.5 * kShortLook * opt_.query_time);
  const double way_on_effort = on.exact() ? on.effort : 0.0;
  const std::vector<Eigen::VectorXd> way = on.exact() ? on.path : std::vector<Eigen::VectorXd>{tucked_there, r.target};
  const double clear = 0.35 + r.so.shape.half_extents().head<2>().norm();
  if (in_way(way, drop.q.head<2>(), place.translation().head<2>(), clear)) return std::nullopt;
  return way_on_effort;
}

void Engine::refine_placements(Relocation& r, int parent, std::vector<Branch>& best) {
  // Refine the most promising placements first: the lazy bound of the whole
  // detour through each (drive to the pick, carry, drive on to the target).
  std::sort(r.candidates.begin(), r.candidates.end(),
            [](const Placement& x, const Placement& y) { return x.bound < y.bound; });
  // At least placements_per_object of them, and on while a candidate's bound
  // could still beat the best refined so far: a placement that looks close may
  // be dear to carry the object to (a narrow passage with a wide load).
  double best_refined = kInf;
  int refined = 0;
  // The drive to the pick, the arm out and back: the same for every placement.
  std::vector<SharedMotion> shared{{motion::Group::kBase, r.s.q, r.pick.q.head<3>(), false, false, r.pick_drive}};
  for (const Placement& cand : r.candidates) {
    // Sorted by bound: once one cannot beat the best refined, no later fresh one can.
    if (refined >= opt_.placements_per_object && cand.bound >= best_refined && !cand.hinted) continue;
    if (cand.admissible + r.hand >= r.budget) {
      ++sol_.stats.branches_pruned;
      continue;
    }
    ++refined;
    Branch b;
    if (!refine_placement(r, cand, parent, shared, b)) continue;
    best_refined = std::min(best_refined, b.cost + std::max(base_bound(b.end.q, r.target), cand.way_on));
    best.push_back(std::move(b));
  }
}

bool Engine::refine_placement(const Relocation& r, const Placement& cand, int parent, std::vector<SharedMotion>& shared,
                              Branch& b) {
  const State& s = r.s;
  const robot::BaseSample& drop = cand.drop;
  // The symbolic part: TP(v, s) on the generated problem.
  const pddl::Problem problem = relocation_problem(
      r.object, {{"bp-cur", s.q}, {"bp-pick", r.pick.q}, {"bp-place", drop.q}}, "bp-pick", "bp-place");
  const auto plan = task_plan(problem);
  if (plan.empty()) {
    failures_.push_back(r.object + ": the task planner found no relocation plan");
    return false;
  }
  // Refine every action of the symbolic plan geometrically.
  auto rm = motion_for(s);
  Eigen::VectorXd q = s.q;
  const std::map<std::string, Eigen::VectorXd> bases{{"bp-cur", s.q}, {"bp-pick", r.pick.q}, {"bp-place", drop.q}};
  // Stopped once it cannot beat c* with the arm's place and release, and the way on, still to come.
  const double tail = arm_bound(*rm, tucked_, drop.q) + arm_bound(*rm, drop.q, tucked_) +
                      effort_->action(motion::DiscreteAction::kRelease);
  // An arm motion the planner does not find at a short look is one of a
  // placement not worth the query time: there are others.
  const bool ok = refine_plan(plan, bases, r.pick.q, drop.q, r.object, *rm, q, b, &shared,
                              {r.budget - effort_bound(drop.q, r.target), tail, kShortLook * opt_.query_time});
  if (!ok) return false;
  b.end = s;
  b.end.q = q;
  b.end.poses[r.object] = rm->world().pose(r.object);
  b.moved.push_back(r.object);
  b.node = add_node("moved " + r.object, b.cost, parent, "relocate(" + r.object + ")");
  trace("relocation of %s to (%.2f, %.2f): cost %.2f, robot ends at (%.2f, %.2f)", r.object.c_str(),
        cand.place.translation().x(), cand.place.translation().y(), b.cost, q[0], q[1]);
  return true;
}

}  // namespace ctamp::tamp::detail
