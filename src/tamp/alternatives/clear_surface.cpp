// Clearing an occluder off the arm's lazy path: pick it from where the robot
// stands and place it elsewhere on its surface.
#include "../engine.hpp"

namespace ctamp::tamp::detail {

namespace {

// The surface of the scene an object of `so`'s shape stands on at `pose`
// (the last listed, where several fit), or null.
const io::Surface* surface_under(const io::Scene& scene, const io::SceneObject& so, const Isometry& pose) {
  const io::Surface* surface = nullptr;
  for (const auto& sf : scene.surfaces) {
    const Eigen::Vector3d p = pose.translation();
    if (p.x() >= sf.x_min && p.x() <= sf.x_max && p.y() >= sf.y_min && p.y() <= sf.y_max &&
        std::fabs(p.z() - so.shape.half_extents().z() - sf.z) < 0.02) {
      surface = &sf;
    }
  }
  return surface;
}

}  // namespace

// One clearing (Engine::clear_on_surface): the occluder on its surface, the
// pick from where the robot stands, and where its places are drawn.
struct Engine::Clearing {
  const State& s;
  const std::string& blocker;
  const std::string& target;
  const std::vector<Eigen::VectorXd>& arm_path;
  const io::SceneObject& so;
  const io::Surface& surface;
  Isometry pose;  // the occluder where it is
  std::vector<Isometry> grasps;
  // The pick (surface_pick): its arm configuration and grasp.
  Eigen::VectorXd pick_q{};
  int grasp = -1;
  std::optional<motion::RobotMotionResult> pick_approach{};  // the refinements' arm motion out to the pick
  // Where places are drawn and kept from (place_region).
  std::vector<Eigen::Vector3d> swept{};  // tool positions along the lazy arm path: the volume to keep clear
  Eigen::Vector3d shoulder = Eigen::Vector3d::Zero();
  double radius = 0.0, reach = 0.0;
  double px_min = 0.0, px_max = 0.0, py_min = 0.0, py_max = 0.0;
};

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
  const io::Surface* surface = surface_under(sc_.scene, *so, pose);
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
  Clearing c{s, blocker, target, arm_path, *so, *surface, pose, std::move(grasps)};
  auto rm = motion_for(s);
  if (!surface_pick(c, *rm, approach_blocked_by) || !place_region(c)) return best;
  std::uniform_real_distribution<double> ux(c.px_min, c.px_max), uy(c.py_min, c.py_max);
  // Placements whose refinement fails (the arm finds no way there in time)
  // are replaced by others, up to three times as many as wanted.
  int found = 0, refined = 0;
  std::vector<SharedMotion> shared;  // the arm out to the pick: the same for every place
  if (c.pick_approach) {
    shared.push_back({motion::Group::kArm, s.q, rm->extract(motion::Group::kArm, c.pick_q), true, false, *c.pick_approach});
  }
  for (int attempt = 0; attempt < 120 && refined < opt_.placements_per_object && found < 3 * opt_.placements_per_object;
       ++attempt) {
    std::string why;
    if (out_of_budget(why)) break;
    Isometry place = pose;
    place.translation().x() = ux(rng_);
    place.translation().y() = uy(rng_);
    const std::optional<Eigen::VectorXd> place_q = free_place(c, place);
    if (!place_q) continue;
    ++found;
    Branch b;
    if (!refine_clearing(c, *place_q, parent, shared, b)) continue;
    ++refined;
    if (b.cost < best.cost) best = std::move(b);
  }
  if (found == 0) failures_.push_back(blocker + ": no free, reachable place on " + surface->name);
  return best;
}

bool Engine::surface_pick(Clearing& c, const motion::RobotMotion& rm, std::vector<std::string>* approach_blocked_by) {
  const State& s = c.s;
  // Pick from here: an IK answer for a grasp whose arm pose is collision free
  // apart from the fingers touching the blocker.
  motion::RobotMotion without(sc_.model, sc_.groups, rm.world(), limits_);
  without.world().remove_object(c.blocker);
  // The arm must also get there: an IK answer in an awkward posture may have
  // no collision-free approach, and every placement would then fail alike.
  std::optional<Eigen::VectorXd> first_ik;
  std::optional<std::pair<Eigen::VectorXd, int>> fallback;
  // Each grasp gets a few IK answers: the first from the current arm, the
  // others from random ones, which end in other postures (elbow up or down,
  // wrist flipped). In clutter the first posture often sweeps through a
  // neighbour while another clears it.
  constexpr int kPosturesPerGrasp = 3;
  robot::IkOptions again;
  again.restarts = 3;
  const std::vector<int> arm_qi = robot::arm_q_indices(*sc_.model, sc_.groups);
  const Eigen::VectorXd lo = sc_.model->lower_limits(), hi = sc_.model->upper_limits();
  for (std::size_t gk = 0; gk < kPosturesPerGrasp * c.grasps.size() && c.grasp < 0; ++gk) {
    const std::size_t g = gk % c.grasps.size();
    Eigen::VectorXd seed = s.q;
    if (gk >= c.grasps.size()) {
      for (int i : arm_qi) {
        seed[i] = std::uniform_real_distribution<double>(std::isfinite(lo[i]) ? lo[i] : -M_PI,
                                                         std::isfinite(hi[i]) ? hi[i] : M_PI)(rng_);
      }
    }
    auto ik = robot::solve_ik(*sc_.model, sc_.groups, c.pose * c.grasps[g], seed, rng_,
                              gk < c.grasps.size() ? robot::IkOptions{} : again);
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
    if (approach.exact()) c.pick_q = *ik, c.grasp = static_cast<int>(g), c.pick_approach = approach;
  }
  // None with an approach found in time: the first collision-free one still
  // gets its chance in the refinement (with the planner's full budget).
  if (c.grasp < 0 && fallback) c.pick_q = fallback->first, c.grasp = fallback->second;
  if (c.grasp >= 0) return true;
  // Tell the caller what stands in the way of the approach: an occluder of
  // the occluder, to be cleared first.
  if (first_ik && approach_blocked_by) {
    auto lazy = query(without, motion::Group::kArm, s.q, without.extract(motion::Group::kArm, *first_ik), CheckMode::kStaticOnly);
    if (lazy.exact()) {
      for (const auto& b : lazy.blocking) approach_blocked_by->push_back(b.object);
    }
  }
  failures_.push_back(c.blocker + ": no collision-free grasp from this base pose" +
                      std::string(first_ik ? "" : " (no IK answer clear of the static objects)"));
  return false;
}

bool Engine::place_region(Clearing& c) {
  {
    robot::KinematicsData data = sc_.model->make_data();
    for (const auto& qa : c.arm_path) {
      robot::forward_kinematics(*sc_.model, qa, data);
      c.swept.push_back(data.link_poses[sc_.groups.tool_link].translation());
    }
  }
  c.radius = c.so.shape.half_extents().head<2>().norm();
  c.reach = robot::arm_reach(*sc_.model, sc_.groups);
  {
    robot::KinematicsData data = sc_.model->make_data();
    robot::forward_kinematics(*sc_.model, c.s.q, data);
    c.shoulder = data.link_poses[sc_.model->joints()[sc_.groups.arm_joints.front()].parent_link].translation();
  }
  // Places are drawn from the part of the surface the arm can reach from
  // here (the box round the reach's circle at the grasp's height): on a long
  // table most of a uniform draw over the whole top lies out of reach, and a
  // crowded one then ran out of attempts before finding a free place.
  // The reach test below is on the tool, a fixed offset from the object's
  // centre (the place keeps the object's orientation): the box follows it.
  const io::Surface& surface = c.surface;
  const Eigen::Vector3d grasp_offset = c.pose.linear() * c.grasps[c.grasp].translation();
  const double grasp_dz = c.pose.translation().z() + grasp_offset.z() - c.shoulder.z();
  const double horizontal = std::sqrt(std::max(0.0, c.reach * c.reach - grasp_dz * grasp_dz));
  const Eigen::Vector2d centre = c.shoulder.head<2>() - grasp_offset.head<2>();
  c.px_min = std::max(surface.x_min + c.radius, centre.x() - horizontal);
  c.px_max = std::min(surface.x_max - c.radius, centre.x() + horizontal);
  c.py_min = std::max(surface.y_min + c.radius, centre.y() - horizontal);
  c.py_max = std::min(surface.y_max - c.radius, centre.y() + horizontal);
  if (!(c.px_min < c.px_max && c.py_min < c.py_max)) {
    failures_.push_back(c.blocker + ": no part of " + surface.name + " within the arm's reach from this base pose");
    return false;
  }
  return true;
}

std::optional<Eigen::VectorXd> Engine::free_place(const Clearing& c, const Isometry& place) {
  const double radius = c.radius;
  const io::Surface& surface = c.surface;
  const Eigen::Vector3d p = place.translation();
  if (p.x() - radius < surface.x_min || p.x() + radius > surface.x_max || p.y() - radius < surface.y_min ||
      p.y() + radius > surface.y_max) {
    return std::nullopt;
  }
  bool near = false;
  for (const auto& t : c.swept) near = near || (t.head<2>() - p.head<2>()).norm() < radius + 0.12;
  near = near || (c.s.poses.at(c.target).translation().head<2>() - p.head<2>()).norm() < radius + 0.15;
  if (near) return std::nullopt;
  State s2 = c.s;
  s2.poses[c.blocker] = place;
  auto m2 = motion_for(s2);
  if (!m2->world().objects_touching(c.blocker).empty()) {
    // Resting on the surface touches it; only other movables and walls count.
    bool bad = false;
    for (const auto& o : m2->world().objects_touching(c.blocker)) bad = bad || o != surface.object;
    if (bad) return std::nullopt;
  }
  // Out of reach from here, or hard to reach: cheaper to draw another place
  // than to restart IK many times (places are plenty, the reach is not).
  if (((place * c.grasps[c.grasp]).translation() - c.shoulder).norm() > c.reach) return std::nullopt;
  robot::IkOptions few;
  few.restarts = 4;
  auto ik = robot::solve_ik(*sc_.model, sc_.groups, place * c.grasps[c.grasp], c.pick_q, rng_, few);
  if (!ik) return std::nullopt;
  motion::RobotMotion w2(sc_.model, sc_.groups, m2->world(), limits_);
  w2.world().remove_object(c.blocker);
  if (!w2.valid(*ik, CheckMode::kAll)) return std::nullopt;
  // Nor where the whole arm passes on that path, not just the tool: the
  // elbow sweeps wider, and an occluder put there blocks it again. Only
  // the blocker counts here (the others were in the way already).
  motion::RobotMotion only(sc_.model, sc_.groups, geometry::CollisionWorld{}, limits_);
  only.world().add_object(c.blocker, c.so.shape, place, true);
  if (only.touches_movables(c.arm_path)) return std::nullopt;
  return ik;
}

bool Engine::refine_clearing(const Clearing& c, const Eigen::VectorXd& place_q, int parent,
                             std::vector<SharedMotion>& shared, Branch& b) {
  const State& s = c.s;
  const pddl::Problem problem = relocation_problem(c.blocker, {{"bp-cur", s.q}}, "bp-cur", "bp-cur");
  const auto plan = task_plan(problem);
  if (plan.empty()) return false;
  auto rm2 = motion_for(s);
  Eigen::VectorXd q = s.q;
  if (!refine_plan(plan, {{"bp-cur", s.q}}, c.pick_q, place_q, c.blocker, *rm2, q, b, &shared)) return false;
  b.end = s;
  b.end.q = q;
  b.end.poses[c.blocker] = rm2->world().pose(c.blocker);
  b.moved.push_back(c.blocker);
  b.node = add_node("cleared " + c.blocker, b.cost, parent, "relocate(" + c.blocker + ")");
  return true;
}

}  // namespace ctamp::tamp::detail
