// Clearing an occluder off the arm's lazy path: pick it from where the robot
// stands and place it elsewhere on its surface.
#include "../engine.hpp"

namespace ctamp::tamp::detail {

// TP(v, s) for an occluding object at the current base pose: pick it and place
// it elsewhere on its surface, away from the arm's lazy path to the target.
Branch Engine::clear_on_surface(const State& s, const std::string& blocker, const std::string& target,
                                const std::vector<Eigen::VectorXd>& arm_path, int parent,
                                std::vector<std::string>* approach_blocked_by) {
  Branch best;
  const io::SceneObject* so = sc_.scene.find_object(blocker);
  if (!so || !so->graspable) {
    failures_.push_back(blocker + ": occludes " + target + " but is not graspable");
    return best;
  }
  if (std::find(placed_for_goal_.begin(), placed_for_goal_.end(), blocker) != placed_for_goal_.end()) {
    failures_.push_back(blocker + ": occludes " + target + " but rests where the goal wants it");
    return best;
  }
  const Isometry pose = s.poses.at(blocker);
  const io::Surface* surface = nullptr;
  for (const auto& sf : sc_.scene.surfaces) {
    const Eigen::Vector3d p = pose.translation();
    if (p.x() >= sf.x_min && p.x() <= sf.x_max && p.y() >= sf.y_min && p.y() <= sf.y_max &&
        std::fabs(p.z() - so->shape.half_extents().z() - sf.z) < 0.02) {
      surface = &sf;
    }
  }
  if (!surface) {
    failures_.push_back(blocker + ": not standing on a surface of the scene");
    return best;
  }
  robot::GraspOptions go;
  go.top = so->shape.type != geometry::Shape::Type::kCylinder;  // cans and cups: side grasps
  std::vector<Isometry> grasps;
  try {
    grasps = robot::grasps_for(so->shape, go);
  } catch (const std::exception& e) {
    failures_.push_back(blocker + ": " + e.what());
    return best;
  }
  auto rm = motion_for(s);
  // Pick from here: an IK answer for a grasp whose arm pose is collision free
  // apart from the fingers touching the blocker.
  motion::RobotMotion without(sc_.model, sc_.groups, rm->world(), limits_);
  without.world().remove_object(blocker);
  Eigen::VectorXd pick_q;
  int grasp = -1;
  // The arm must also get there: an IK answer in an awkward posture may have
  // no collision-free approach, and every placement would then fail alike.
  std::optional<Eigen::VectorXd> first_ik;
  std::optional<std::pair<Eigen::VectorXd, int>> fallback;
  std::optional<motion::RobotMotionResult> pick_approach;  // the refinements' arm motion out to the pick
  // Each grasp gets a few IK answers: the first from the current arm, the
  // others from random ones, which end in other postures (elbow up or down,
  // wrist flipped). In clutter the first posture often sweeps through a
  // neighbour while another clears it.
  constexpr int kPosturesPerGrasp = 3;
  robot::IkOptions again;
  again.restarts = 3;
  const std::vector<int> arm_qi = robot::arm_q_indices(*sc_.model, sc_.groups);
  const Eigen::VectorXd lo = sc_.model->lower_limits(), hi = sc_.model->upper_limits();
  for (std::size_t gk = 0; gk < kPosturesPerGrasp * grasps.size() && grasp < 0; ++gk) {
    const std::size_t g = gk % grasps.size();
    Eigen::VectorXd seed = s.q;
    if (gk >= grasps.size()) {
      for (int i : arm_qi) {
        seed[i] = std::uniform_real_distribution<double>(std::isfinite(lo[i]) ? lo[i] : -M_PI,
                                                         std::isfinite(hi[i]) ? hi[i] : M_PI)(rng_);
      }
    }
    auto ik = robot::solve_ik(*sc_.model, sc_.groups, pose * grasps[g], seed, rng_,
                              gk < grasps.size() ? robot::IkOptions{} : again);
    if (!ik || !without.valid(*ik, CheckMode::kStaticOnly)) continue;
    if (!first_ik) first_ik = ik;
    if (!without.valid(*ik, CheckMode::kAll)) {
      // The grasp pose itself touches another movable: clearing that one first may open it.
      if (approach_blocked_by) {
        robot::KinematicsData data = sc_.model->make_data();
        robot::forward_kinematics(*sc_.model, *ik, data);
        for (const auto& o : without.world().touching_movables(data.link_poses)) approach_blocked_by->push_back(o);
      }
      continue;
    }
    if (!fallback) fallback = std::make_pair(*ik, static_cast<int>(g));
    std::string why;
    if (out_of_budget(why)) break;
    // A short look only: the fallback below keeps the full budget for the refinement.
    auto approach =
        query(without, motion::Group::kArm, s.q, without.extract(motion::Group::kArm, *ik), CheckMode::kAll, 0.0,
              kShortLook * opt_.query_time);
    if (approach.exact()) pick_q = *ik, grasp = static_cast<int>(g), pick_approach = approach;
  }
  // None with an approach found in time: the first collision-free one still
  // gets its chance in the refinement (with the planner's full budget).
  if (grasp < 0 && fallback) pick_q = fallback->first, grasp = fallback->second;
  if (grasp < 0) {
    // Tell the caller what stands in the way of the approach: an occluder of
    // the occluder, to be cleared first.
    if (first_ik && approach_blocked_by) {
      auto lazy = query(without, motion::Group::kArm, s.q, without.extract(motion::Group::kArm, *first_ik), CheckMode::kStaticOnly);
      if (lazy.exact()) {
        for (const auto& c : lazy.blocking) approach_blocked_by->push_back(c.object);
      }

    }
    failures_.push_back(blocker + ": no collision-free grasp from this base pose" + std::string(first_ik ? "" : " (no IK answer clear of the static objects)"));
    return best;
  }
  // Tool positions along the lazy arm path: the volume to keep clear.
  std::vector<Eigen::Vector3d> swept;
  {
    robot::KinematicsData data = sc_.model->make_data();
    for (const auto& qa : arm_path) {
      robot::forward_kinematics(*sc_.model, qa, data);
      swept.push_back(data.link_poses[sc_.groups.tool_link].translation());
    }
  }
  const double radius = so->shape.half_extents().head<2>().norm();
  const double reach = robot::arm_reach(*sc_.model, sc_.groups);
  Eigen::Vector3d shoulder;
  {
    robot::KinematicsData data = sc_.model->make_data();
    robot::forward_kinematics(*sc_.model, s.q, data);
    shoulder = data.link_poses[sc_.model->joints()[sc_.groups.arm_joints.front()].parent_link].translation();
  }
  // Places are drawn from the part of the surface the arm can reach from
  // here (the box round the reach's circle at the grasp's height): on a long
  // table most of a uniform draw over the whole top lies out of reach, and a
  // crowded one then ran out of attempts before finding a free place.
  // The reach test below is on the tool, a fixed offset from the object's
  // centre (the place keeps the object's orientation): the box follows it.
  const Eigen::Vector3d grasp_offset = pose.linear() * grasps[grasp].translation();
  const double grasp_dz = pose.translation().z() + grasp_offset.z() - shoulder.z();
  const double horizontal = std::sqrt(std::max(0.0, reach * reach - grasp_dz * grasp_dz));
  const Eigen::Vector2d centre = shoulder.head<2>() - grasp_offset.head<2>();
  const double px_min = std::max(surface->x_min + radius, centre.x() - horizontal),
               px_max = std::min(surface->x_max - radius, centre.x() + horizontal);
  const double py_min = std::max(surface->y_min + radius, centre.y() - horizontal),
               py_max = std::min(surface->y_max - radius, centre.y() + horizontal);
  if (!(px_min < px_max && py_min < py_max)) {
    failures_.push_back(blocker + ": no part of " + surface->name + " within the arm's reach from this base pose");
    return best;
  }
  std::uniform_real_distribution<double> ux(px_min, px_max), uy(py_min, py_max);
  // Placements whose refinement fails (the arm finds no way there in time)
  // are replaced by others, up to three times as many as wanted.
  int found = 0, refined = 0;
  std::vector<SharedMotion> shared;  // the arm out to the pick: the same for every place
  if (pick_approach) {
    shared.push_back({motion::Group::kArm, s.q, rm->extract(motion::Group::kArm, pick_q), true, false, *pick_approach});
  }
  for (int attempt = 0; attempt < 120 && refined < opt_.placements_per_object && found < 3 * opt_.placements_per_object;
       ++attempt) {
    std::string why;
    if (out_of_budget(why)) break;
    Isometry place = pose;
    place.translation().x() = ux(rng_);
    place.translation().y() = uy(rng_);
    const Eigen::Vector3d c = place.translation();
    if (c.x() - radius < surface->x_min || c.x() + radius > surface->x_max || c.y() - radius < surface->y_min ||
        c.y() + radius > surface->y_max) {
      continue;
    }
    bool near = false;
    for (const auto& t : swept) near = near || (t.head<2>() - c.head<2>()).norm() < radius + 0.12;
    near = near || (s.poses.at(target).translation().head<2>() - c.head<2>()).norm() < radius + 0.15;
    if (near) continue;
    State s2 = s;
    s2.poses[blocker] = place;
    auto m2 = motion_for(s2);
    if (!m2->world().objects_touching(blocker).empty()) {
      // Resting on the surface touches it; only other movables and walls count.
      bool bad = false;
      for (const auto& o : m2->world().objects_touching(blocker)) bad = bad || o != surface->object;
      if (bad) continue;
    }
    // Out of reach from here, or hard to reach: cheaper to draw another place
    // than to restart IK many times (places are plenty, the reach is not).
    if (((place * grasps[grasp]).translation() - shoulder).norm() > reach) continue;
    robot::IkOptions few;
    few.restarts = 4;
    auto ik = robot::solve_ik(*sc_.model, sc_.groups, place * grasps[grasp], pick_q, rng_, few);
    if (!ik) continue;
    motion::RobotMotion w2(sc_.model, sc_.groups, m2->world(), limits_);
    w2.world().remove_object(blocker);
    if (!w2.valid(*ik, CheckMode::kAll)) continue;
    {
      // Nor where the whole arm passes on that path, not just the tool: the
      // elbow sweeps wider, and an occluder put there blocks it again. Only
      // the blocker counts here (the others were in the way already).
      motion::RobotMotion only(sc_.model, sc_.groups, geometry::CollisionWorld{}, limits_);
      only.world().add_object(blocker, so->shape, place, true);
      if (!only.movables_along(arm_path).empty()) continue;
    }
    ++found;
    const pddl::Problem problem = relocation_problem(blocker, {{"bp-cur", s.q}}, "bp-cur", "bp-cur");
    const auto plan = task_plan(problem);
    if (plan.empty()) continue;
    auto rm2 = motion_for(s);
    Branch b;
    Eigen::VectorXd q = s.q;
    if (!refine_plan(plan, {{"bp-cur", s.q}}, pick_q, *ik, blocker, *rm2, q, b, &shared)) continue;
    b.end = s;
    b.end.q = q;
    b.end.poses[blocker] = rm2->world().pose(blocker);
    b.moved.push_back(blocker);
    b.node = add_node("cleared " + blocker, b.cost, parent, "relocate(" + blocker + ")");
    ++refined;
    if (b.cost < best.cost) best = std::move(b);
  }
  if (found == 0) failures_.push_back(blocker + ": no free, reachable place on " + surface->name);
  return best;
}


}  // namespace ctamp::tamp::detail
