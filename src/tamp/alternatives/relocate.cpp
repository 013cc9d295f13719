// findPossibleActions / findEffectStates for an object on a base motion's
// lazy path: pick it, carry it to a sampled free placement, place it.
#include "../engine.hpp"

namespace ctamp::tamp::detail {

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
  auto m = motion_for(s);
  const Isometry pose = s.poses.at(object);
  // Sibling branches (other placements of the object moved before) meet this
  // object where it was: its pick stances are sampled once and checked again
  // against the objects as they now stand.
  const Eigen::VectorXd arm_now = m->extract(motion::Group::kArm, s.q);
  std::vector<robot::BaseSample> picks;
  PickStances* cached = nullptr;
  for (PickStances& ps : pick_cache_) {
    if (ps.object == object && ps.pose.isApprox(pose, 1e-12) && ps.arm.size() == arm_now.size() &&
        (ps.arm - arm_now).norm() < 1e-12) {
      cached = &ps;
      break;
    }
  }
  if (cached) {
    motion::RobotMotion without(sc_.model, sc_.groups, m->world(), limits_);
    without.world().remove_object(object);
    for (const robot::BaseSample& b : cached->samples) {
      if (without.valid(b.q, CheckMode::kAll)) picks.push_back(b);
    }
  }
  if (picks.empty()) {
    picks = robot::sample_base_poses(*sc_.model, sc_.groups, m->world(), object, pose, grasps, s.q, rng_, 6, 1200, 0.45,
                                     kPickRadius, &deadline_);
    if (cached) {
      cached->samples = picks;
    } else {
      pick_cache_.push_back({object, pose, arm_now, picks});
    }
  }
  if (picks.empty()) {
    failures_.push_back(object + ": no collision-free base pose reaches a grasp");
    return best;
  }
  std::sort(picks.begin(), picks.end(), [&](const robot::BaseSample& a, const robot::BaseSample& b) {
    return base_bound(s.q, a.q) < base_bound(s.q, b.q);
  });
  // Samples on the far side of a wall are as good geometrically but cost a
  // detour to get to: keep the one the robot drives to at the least effort
  // (full queries, nearest first, until the straight-line bound of the next
  // cannot beat the best so far).
  robot::BaseSample pick;
  bool reachable = false;
  double pick_effort = kInf, pick_rank = kInf;
  motion::RobotMotionResult pick_drive;  // the refinements drive to the pick on it
  int tried = 0, too_long = 0;
  const double grasp_release =
      effort_->action(motion::DiscreteAction::kGrasp) + effort_->action(motion::DiscreteAction::kRelease);
  for (const auto& cand : picks) {
    if (tried >= 4 || base_bound(s.q, cand.q) >= pick_rank) break;
    // The sampler ignores the target itself; the base must not stand on it.
    Eigen::VectorXd tucked_here = s.q;
    tucked_here.head<3>() = cand.q.head<3>();
    if (!m->valid(tucked_here, CheckMode::kAll) || !m->valid(cand.q, CheckMode::kStaticOnly)) continue;
    ++tried;
    // A short look each: the grid answers a reachable pick at once, and a pick
    // boxed in by other objects is not worth the planner's whole budget.
    // Ranked with the arm's way out to the grasp and back: a posture far from
    // tucked costs seconds each way, more than a few metres of driving.
    const double arm_there = arm_bound(*m, s.q, cand.q) + arm_bound(*m, cand.q, tucked_);
    // Wanted only if it could rank first, and the relocation through it still beat c*.
    const double useful = std::min(pick_rank - arm_there, budget - arm_there - grasp_release -
                                                             effort_bound(cand.q, target));
    auto r = query(*m, motion::Group::kBase, s.q, cand.q.head<3>(), CheckMode::kAll, 0.0, kShortLook * opt_.query_time,
                   useful);
    if (r.status == motion::MotionStatus::kTooLong) ++too_long;
    if (r.exact() && r.effort + arm_there < pick_rank) {
      pick = cand;
      pick_effort = r.effort;
      pick_drive = r;
      pick_rank = r.effort + arm_there;
      reachable = true;
    }
  }
  if (!reachable) {
    if (too_long > 0 && too_long == tried) {
      trace("prune relocating %s: every drive to its picks is too long for the budget %.2f", object.c_str(), budget);
      ++sol_.stats.branches_pruned;
    } else {
      failures_.push_back(object + ": no reachable base pose to grasp it from");
    }
    return best;
  }
  // What every placement adds at least: the grasp and the release. With the
  // drive to the pick and the straight line on from it, already beaten?
  // And the arm: out to the grasp and back to tucked for the drive.
  const double hand = grasp_release + arm_bound(*m, s.q, pick.q) + arm_bound(*m, pick.q, tucked_);
  if (pick_effort + hand + effort_bound(pick.q, target) >= budget) {
    trace("prune relocating %s at its pick (%.2f + %.2f + bound %.2f >= budget %.2f)", object.c_str(), pick_effort, hand,
          effort_bound(pick.q, target), budget);
    ++sol_.stats.branches_pruned;
    return best;
  }
  // Placements: free floor away from the swept lazy path, reachable with the same grasp.
  const double keep_out = 0.5 + so->shape.half_extents().head<2>().norm();
  // Near the object first: far placements cost more carrying than they can save.
  std::uniform_real_distribution<double> ur(0.8, 2.5), uang(-M_PI, M_PI), uyaw(-M_PI, M_PI);
  struct Candidate {
    Isometry place;
    robot::BaseSample drop;
    bool hinted;        // an earlier plan's placement: always refined
    double way_on;      // lazy effort of the way on from the drop (or its straight line, if more)
    double bound;       // to rank, and compare with a refined relocation plus its way on
    double admissible;  // to prune against c*: the drive to the pick as planned (every refinement reuses it), straight lines on; `hand` added there
  };
  std::vector<Candidate> candidates;
  int found = 0;
  // Placements of this object that an earlier plan used (SolverOptions::placement_hints)
  // are tried first, each under the same checks as a fresh sample; upright ones only.
  // Each gets three tries: the drop base is sampled, and one on the far side
  // of the object would find it in its own way on.
  auto yaw_of = [](const Isometry& p) { return std::atan2(p.linear()(1, 0), p.linear()(0, 0)); };
  std::vector<PlacementHint> hints;
  if (auto h = opt_.placement_hints.find(object); h != opt_.placement_hints.end()) {
    for (const PlacementHint& ph : h->second) {
      if (ph.pose.linear()(2, 2) < 0.999) continue;
      PlacementHint upright{Isometry::Identity(), ph.robot};
      upright.pose.translation() = ph.pose.translation();
      upright.pose.linear() = Eigen::AngleAxisd(yaw_of(ph.pose), Eigen::Vector3d::UnitZ()).toRotationMatrix();
      hints.push_back(std::move(upright));
    }
  }
  const bool object_upright = pose.linear()(2, 2) > 0.999;
  constexpr int kTriesPerHint = 3;
  std::vector<char> hint_taken(hints.size(), 0);
  const int hint_tries = kTriesPerHint * static_cast<int>(hints.size());
  const int max_attempts = 300 + hint_tries;
  // With a reused placement still valid, a few fresh samples beside it are
  // enough: that is where the replan saves its time.
  int wanted = 6 * opt_.placements_per_object;
  std::map<std::string, int> dropped_for;  // why sampled placements were dropped, for the failure message
  int attempts = 0;
  for (int attempt = 0; attempt < max_attempts && found < wanted; ++attempt, ++attempts) {
    std::string why;
    if (out_of_budget(why)) break;
    Isometry place = Isometry::Identity();
    const bool hinted = attempt < hint_tries;
    const std::size_t hint = hinted ? static_cast<std::size_t>(attempt / kTriesPerHint) : 0;
    auto dropped = [&](const char* why) {
      ++dropped_for[why];
      if (hinted) {
        trace("placement hint for %s at (%.2f, %.2f) dropped: %s", object.c_str(), place.translation().x(),
              place.translation().y(), why);
      }
    };
    if (hinted && hint_taken[hint]) continue;
    if (hinted) {
      // An earlier plan's placement: only its floor position and yaw are
      // kept, at the object's current height (a dropped object lies lower).
      place = hints[hint].pose;
      place.translation().z() = pose.translation().z();
    } else {
      const double r = ur(rng_), ang = uang(rng_);
      place.translation() << pose.translation().x() + r * std::cos(ang), pose.translation().y() + r * std::sin(ang),
          pose.translation().z();
      place.linear() = Eigen::AngleAxisd(uyaw(rng_), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    }
    if (!in_workspace(place.translation(), 0.3)) {
      dropped("outside the workspace");
      continue;
    }
    if (distance_to_path(lazy_path, place.translation().head<2>()) < keep_out) {
      dropped("too near the path");
      continue;
    }
    // Before any IK: the drop stands within reach of the placement, so the
    // carry and the drive on are at least the straight lines less that reach.
    {
      const Eigen::Vector2d at = place.translation().head<2>();
      const double carry = std::max(0.0, (at - pick.q.head<2>()).norm() - kPickRadius);
      const double on = std::max(0.0, (target.head<2>() - at).norm() - kPickRadius);
      if (pick_effort + hand + drive_bound(carry) + drive_bound(on) >= budget) {
        dropped("cannot beat c*");
        continue;
      }
    }
    State s2 = s;
    s2.poses[object] = place;
    auto m2 = motion_for(s2);
    if (!m2->world().objects_touching(object).empty()) {
      dropped("not free");
      continue;
    }
    std::vector<robot::BaseSample> places;
    // A stance (base and arm taken from `stance`, the other joints as they are
    // now) is reused when it holds the object at `place` in the pick's grasp
    // and is free; the fingers touch the object at the release, so it is left
    // out, as the sampler does.
    auto reuse_stance = [&](const Eigen::VectorXd& stance) {
      Eigen::VectorXd q = s.q;
      q.head<3>() = stance.head<3>();
      for (int i : robot::arm_q_indices(*sc_.model, sc_.groups)) q[i] = stance[i];
      robot::KinematicsData data = sc_.model->make_data();
      robot::forward_kinematics(*sc_.model, q, data);
      const Isometry held = data.link_poses[sc_.groups.tool_link] * grasps[pick.grasp].inverse();
      // Held the other way round by a symmetric grasp (a box turned half a
      // turn fills the same space): the placement is taken as held.
      if ((held.translation() - place.translation()).norm() >= 1e-3) return false;
      const bool upright = held.linear()(2, 2) > 0.9999 && place.linear()(2, 2) > 0.9999;
      const double period = upright ? symmetry_period(so->shape) : 2.0 * M_PI;
      const double turn = upright ? std::remainder(yaw_of(held) - yaw_of(place), period > 0 ? period : 1.0)
                                  : Eigen::AngleAxisd(held.linear().transpose() * place.linear()).angle();
      if (period > 0 && std::abs(turn) >= 1e-2) return false;
      place.linear() = held.linear();
      motion::RobotMotion without(sc_.model, sc_.groups, m2->world(), limits_);
      without.world().remove_object(object);
      if (!without.valid(q, CheckMode::kAll)) return false;
      places.push_back({q[0], q[1], q[2], q, pick.grasp});
      return true;
    };
    // The earlier plan's stance: the KTree state reused as it was. Only on a
    // hint's first try (the later ones look further), within the reach the
    // prunes assume.
    if (hinted && attempt % kTriesPerHint == 0 && hints[hint].robot.size() == s.q.size() &&
        (hints[hint].robot.head<2>() - place.translation().head<2>()).norm() <= kPickRadius &&
        reuse_stance(hints[hint].robot)) {
      trace("placement hint for %s at (%.2f, %.2f): the earlier stance still holds", object.c_str(),
            place.translation().x(), place.translation().y());
    }
    // The pick's stance carried along with the object (both upright on the
    // same floor): the arm holds it there exactly as it did at the pick, so
    // no IK is needed, only the collision check. Sampling with IK is the
    // fallback, and the most expensive step of a relocation.
    // A hint's later tries sample (a base elsewhere round the same placement).
    if (places.empty() && object_upright && (!hinted || attempt % kTriesPerHint == 0)) {
      const double turn = yaw_of(place) - yaw_of(pose);
      const Eigen::Rotation2Dd rot(turn);
      Eigen::VectorXd carried = pick.q;
      carried.head<2>() = place.translation().head<2>() + rot * (pick.q.head<2>() - pose.translation().head<2>());
      carried[2] = std::remainder(pick.q[2] + turn, 2.0 * M_PI);
      // The robot arrives with the arm tucked: a stance where that collides is left to the sampler.
      Eigen::VectorXd tucked_there = s.q;
      tucked_there.head<3>() = carried.head<3>();
      if (m2->valid(tucked_there, CheckMode::kAll)) reuse_stance(carried);
    }
    if (places.empty()) {
      places = robot::sample_base_poses(*sc_.model, sc_.groups, m2->world(), object, place, {grasps[pick.grasp]}, s.q,
                                        rng_, 1, 40, 0.45, kPickRadius, &deadline_);
    }
    if (places.empty()) {
      dropped("no base pose reaches it");
      continue;
    }
    {
      Eigen::VectorXd tucked_there = s.q;
      tucked_there.head<3>() = places.front().q.head<3>();
      if (!m2->valid(tucked_there, CheckMode::kAll)) {
        dropped("its base pose collides with the arm tucked");
        continue;
      }
    }
    const double place_arm = arm_bound(*m2, tucked_, places.front().q) + arm_bound(*m2, places.front().q, tucked_);
    if (pick_effort + effort_bound(pick.q, places.front().q) + place_arm + effort_bound(places.front().q, target) + hand >=
        budget) {
      dropped("cannot beat c*");
      continue;  // not worth the lazy query below
    }
    double way_on_effort = 0.0;
    // The placement must also stay clear of the way on from where it is dropped
    // (the lazy path from there; past the first 0.8 m, where the robot stands
    // beside it anyway), or the next level finds it in the way again.
    {
      Eigen::VectorXd tucked_there = s.q;
      tucked_there.head<3>() = places.front().q.head<3>();
      auto on = query(*m2, motion::Group::kBase, tucked_there, target, CheckMode::kStaticOnly, 0.0,
                      0.5 * kShortLook * opt_.query_time);
      way_on_effort = on.exact() ? on.effort : 0.0;
      std::vector<Eigen::VectorXd> way = on.exact() ? on.path : std::vector<Eigen::VectorXd>{tucked_there, target};
      const double clear = 0.35 + so->shape.half_extents().head<2>().norm();
      const Eigen::Vector2d from = places.front().q.head<2>(), c = place.translation().head<2>();
      bool in_way = false;
      for (std::size_t w = 0; w + 1 < way.size() && !in_way; ++w) {
        const Eigen::Vector2d a = way[w].head<2>(), d = way[w + 1].head<2>() - a;
        const int n = std::max(1, static_cast<int>(std::ceil(d.norm() / 0.05)));
        for (int k = 0; k <= n && !in_way; ++k) {
          const Eigen::Vector2d p = a + d * (static_cast<double>(k) / n);
          in_way = (p - from).norm() > 0.8 && (p - c).norm() < clear;
        }
      }
      if (in_way) {
        dropped("in the way on from its drop");
        continue;
      }
    }
    ++found;
    if (hinted) {
      hint_taken[hint] = 1;
      wanted = std::min(wanted, std::max(2 * opt_.placements_per_object, found));
    }
    // The way on from the drop is known (the lazy path above): its effort is
    // a far better guess than the straight line when a wall stands between.
    // The drive to the pick is known too (its full query above).
    const double carry = base_bound(pick.q, places.front().q);
    const double way_on = std::max(base_bound(places.front().q, target), way_on_effort);
    candidates.push_back({place, places.front(), hinted, way_on, pick_effort + hand + carry + place_arm + way_on,
                          pick_effort + effort_bound(pick.q, places.front().q) + place_arm +
                              effort_bound(places.front().q, target)});
  }
  // Refine the most promising placements first: the lazy bound of the whole
  // detour through each (drive to the pick, carry, drive on to the target).
  std::sort(candidates.begin(), candidates.end(),
            [](const Candidate& x, const Candidate& y) { return x.bound < y.bound; });
  // At least placements_per_object of them, and on while a candidate's bound
  // could still beat the best refined so far: a placement that looks close may
  // be dear to carry the object to (a narrow passage with a wide load).
  double best_refined = kInf;
  int refined = 0;
  // The drive to the pick, the arm out and back: the same for every placement.
  std::vector<SharedMotion> shared{{motion::Group::kBase, s.q, pick.q.head<3>(), false, false, pick_drive}};
  for (const Candidate& cand : candidates) {
    // Sorted by bound: once one cannot beat the best refined, no later fresh one can.
    if (refined >= opt_.placements_per_object && cand.bound >= best_refined && !cand.hinted) continue;
    if (cand.admissible + hand >= budget) {
      ++sol_.stats.branches_pruned;
      continue;
    }
    ++refined;
    const robot::BaseSample& drop = cand.drop;
    // The symbolic part: TP(v, s) on the generated problem.
    const pddl::Problem problem =
        relocation_problem(object, {{"bp-cur", s.q}, {"bp-pick", pick.q}, {"bp-place", drop.q}}, "bp-pick", "bp-place");
    const auto plan = task_plan(problem);
    if (plan.empty()) {
      failures_.push_back(object + ": the task planner found no relocation plan");
      continue;
    }
    // Refine every action of the symbolic plan geometrically.
    auto rm = motion_for(s);
    Branch b;
    Eigen::VectorXd q = s.q;
    const std::map<std::string, Eigen::VectorXd> bases{{"bp-cur", s.q}, {"bp-pick", pick.q}, {"bp-place", drop.q}};
    // Stopped once it cannot beat c* with the arm's place and release, and the way on, still to come.
    const double tail = arm_bound(*rm, tucked_, drop.q) + arm_bound(*rm, drop.q, tucked_) +
                        effort_->action(motion::DiscreteAction::kRelease);
    // An arm motion the planner does not find at a short look is one of a
    // placement not worth the query time: there are others.
    const bool ok = refine_plan(plan, bases, pick.q, drop.q, object, *rm, q, b, &shared,
                                {budget - effort_bound(drop.q, target), tail,
                                 kShortLook * opt_.query_time});
    if (!ok) continue;
    b.end = s;
    b.end.q = q;
    b.end.poses[object] = rm->world().pose(object);
    b.moved.push_back(object);
    b.node = add_node("moved " + object, b.cost, parent, "relocate(" + object + ")");
    trace("relocation of %s to (%.2f, %.2f): cost %.2f, robot ends at (%.2f, %.2f)", object.c_str(),
          cand.place.translation().x(), cand.place.translation().y(), b.cost, q[0], q[1]);
    best_refined = std::min(best_refined, b.cost + std::max(base_bound(b.end.q, target), cand.way_on));
    best.push_back(std::move(b));
  }
  if (found == 0) {
    std::string tally;
    for (const auto& [why, n] : dropped_for) tally += (tally.empty() ? "" : ", ") + std::to_string(n) + " " + why;
    failures_.push_back(object + ": no free, reachable placement away from the path (" + std::to_string(attempts) +
                        " sampled" + (tally.empty() ? "" : ": " + tally) + ")");
  }
  return best;
}


}  // namespace ctamp::tamp::detail
