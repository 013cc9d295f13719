// Putting down a held object: beside the robot, or carried to a surface or
// the floor elsewhere; place_held is the arm out, the release, the arm back.
#include "../engine.hpp"

namespace ctamp::tamp::detail {

// The gripper holds an object at the start (Figure 1 of the paper, "gripper not
// empty", or a replan while carrying): put it down upright beside the robot
// (the free floor, or a surface where the spot is over one), moving the arm
// only, then tuck the arm; where none of those is in the arm's reach,
// carry_and_put_down drives it elsewhere.
Branch Engine::put_down(const State& s, std::vector<Branch>* alternatives) {
  Branch best;
  const std::string obj = s.held;
  const io::SceneObject* so = sc_.scene.find_object(obj);
  robot::KinematicsData data = sc_.model->make_data();
  robot::forward_kinematics(*sc_.model, s.q, data);
  const Isometry tool = data.link_poses[sc_.groups.tool_link];
  const Isometry held = s.poses.at(obj);
  const Isometry obj_in_tool = tool.inverse() * held;
  const double half_z = so->shape.half_extents().z();
  std::uniform_real_distribution<double> ur(0.35, 0.95), uang(-M_PI / 2, M_PI / 2), uyaw(-M_PI, M_PI);
  const double heading = s.q[2];
  const std::vector<std::pair<Isometry, Eigen::VectorXd>> postures = release_postures(s, obj_in_tool, half_z);
  int tried = 0, no_ik = 0, in_collision = 0, no_motion = 0, found = 0;
  std::string last_motion;
  for (int attempt = 0; attempt < 300 && found < opt_.placements_per_object && tried < 3 * opt_.placements_per_object;
       ++attempt) {
    std::string why;
    if (out_of_budget(why)) break;
    const bool posed = attempt < static_cast<int>(postures.size());
    const double r = ur(rng_), a = heading + uang(rng_);
    Isometry place = Isometry::Identity();
    // Upright (objects stand on their z axis), any yaw; the grasp stays as it is.
    place.linear() = Eigen::AngleAxisd(uyaw(rng_), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    place.translation() << s.q[0] + r * std::cos(a), s.q[1] + r * std::sin(a), half_z;
    std::string on = onto_surface(*so, place);
    if (posed) place = postures[static_cast<std::size_t>(attempt)].first;
    if (!in_workspace(place.translation(), 0.0)) {
      continue;
    }
    const auto ik = posed ? std::optional<Eigen::VectorXd>(postures[static_cast<std::size_t>(attempt)].second)
                          : robot::solve_ik(*sc_.model, sc_.groups, place * obj_in_tool.inverse(), s.q, rng_);
    if (!ik) {
      ++no_ik;
      continue;
    }
    auto rm = motion_for(s);
    if (!rm->valid(*ik, CheckMode::kAll)) {
      ++in_collision;
      continue;
    }
    ++tried;
    Branch b;
    b.cost = 0.0;
    b.end = s;
    if (!place_held(*rm, obj, s.q, *ik, posed ? "floor" : on, b, why)) {
      ++no_motion;
      last_motion = why;
      continue;
    }
    ++found;
    if (alternatives) alternatives->push_back(b);
    if (b.cost < best.cost) best = std::move(b);
  }
  if (best.cost == kInf) {
    std::string why;
    if (!out_of_budget(why)) best = carry_and_put_down(s, obj_in_tool, nullptr, alternatives);
    if (best.cost == kInf) {
      failures_.push_back("no place beside the robot to put " + obj + " down (" + std::to_string(no_ik) +
                          " out of the arm's reach, " + std::to_string(in_collision) + " in collision, " +
                          std::to_string(no_motion) + " with no arm motion there or back" +
                          (last_motion.empty() ? "" : ", last " + last_motion) + ")");
    }
  }
  return best;
}

std::vector<std::pair<Isometry, Eigen::VectorXd>> Engine::release_postures(const State& s, const Isometry& obj_in_tool,
                                                                           double half_z) const {
  // First the arm postures of the replaced plan's releases of this object
  // (SolverOptions::placement_hints), here where the robot stands: in the same
  // grasp they hold it at the floor beside the robot, where sampled places
  // with any yaw are mostly out of the arm's reach.
  std::vector<std::pair<Isometry, Eigen::VectorXd>> postures;
  auto h = opt_.placement_hints.find(s.held);
  if (h == opt_.placement_hints.end()) return postures;
  robot::KinematicsData data = sc_.model->make_data();
  const std::vector<int> arm = robot::arm_q_indices(*sc_.model, sc_.groups);
  const robot::Joint& first = sc_.model->joints()[sc_.groups.arm_joints.front()];
  for (const PlacementHint& ph : h->second) {
    if (ph.robot.size() != s.q.size() || arm.empty()) continue;
    // The same posture swung round the first arm joint (a vertical axis
    // keeps the object upright, the check below says whether it is): spots
    // all round the robot at the same reach.
    for (int k = 0; k < 8; ++k) {
      Eigen::VectorXd q = s.q;
      for (int i : arm) q[i] = ph.robot[i];
      q[arm.front()] = std::remainder(ph.robot[arm.front()] + k * M_PI / 4, 2.0 * M_PI);
      if (q[arm.front()] < first.lower[0] || q[arm.front()] > first.upper[0]) continue;
      robot::forward_kinematics(*sc_.model, q, data);
      const Isometry at = data.link_poses[sc_.groups.tool_link] * obj_in_tool;
      if (at.linear()(2, 2) > 0.999 && std::abs(at.translation().z() - half_z) < 0.02) postures.emplace_back(at, q);
    }
  }
  return postures;
}

std::string Engine::onto_surface(const io::SceneObject& so, Isometry& place) const {
  // On a surface when the spot is over one (a small object may be out of the
  // arm's reach on the floor but not on a table), else on the floor.
  const double half_z = so.shape.half_extents().z();
  std::string on = "floor";
  for (const auto& sf : sc_.scene.surfaces) {
    const Eigen::Vector3d c = place.translation();
    const double m = so.shape.half_extents().head<2>().norm();
    if (c.x() - m >= sf.x_min && c.x() + m <= sf.x_max && c.y() - m >= sf.y_min && c.y() + m <= sf.y_max &&
        sf.z + half_z + 1e-3 > place.translation().z()) {
      place.translation().z() = sf.z + half_z + 1e-3;
      on = sf.name;
    }
  }
  return on;
}

bool Engine::place_held(motion::RobotMotion& rm, const std::string& obj, const Eigen::VectorXd& q,
                        const Eigen::VectorXd& place_q, const std::string& on, Branch& b, std::string& why) {
  const io::SceneObject* so = sc_.scene.find_object(obj);
  auto to_place = query(rm, motion::Group::kArm, q, rm.extract(motion::Group::kArm, place_q), CheckMode::kAll,
                        so ? so->mass : 0.0);
  if (!to_place.exact()) {
    why = "there: " + motion::to_string(to_place.status);
    return false;
  }
  b.cost += to_place.effort;
  b.actions.push_back({"move-arm", {"current", "extended"}, to_place.trajectory.duration(), to_place.effort, to_place.path,
                       to_place.trajectory, {}, Isometry::Identity()});
  robot::KinematicsData data = sc_.model->make_data();
  robot::forward_kinematics(*sc_.model, to_place.path.back(), data);
  rm.world().detach(obj, data.link_poses);
  SolvedAction rel;
  rel.name = "place";
  rel.args = {obj, on, "current"};
  rel.object = obj;
  rel.object_pose = rm.world().pose(obj);
  rel.duration = sc_.scene.durations.release;
  rel.effort = effort_->action(motion::DiscreteAction::kRelease);
  b.cost += rel.effort;
  b.actions.push_back(rel);
  // The retreat starts with the fingers around the object: it may touch it.
  motion::RobotMotion without(sc_.model, sc_.groups, rm.world(), limits_);
  without.world().remove_object(obj);
  Eigen::VectorXd goal_q = tucked_;
  goal_q.head<3>() = q.head<3>();
  auto back = query(without, motion::Group::kArm, to_place.path.back(), without.extract(motion::Group::kArm, goal_q),
                    CheckMode::kAll);
  if (!back.exact()) {
    why = "back: " + motion::to_string(back.status);
    return false;
  }
  b.cost += back.effort;
  b.actions.push_back({"move-arm", {"extended", "tucked"}, back.trajectory.duration(), back.effort, back.path, back.trajectory,
                       {}, Isometry::Identity()});
  b.end.held.clear();
  b.end.q = back.path.back();
  b.end.poses[obj] = rel.object_pose;
  b.moved.push_back(obj);
  return true;
}

// A place to carry the held object to and the stance that holds it there.
struct Engine::CarryStance {
  Isometry place;
  robot::BaseSample base;
  std::string on;  // the surface's name, or "floor"
};

// put_down's fallback, where nothing beside the robot is in the arm's reach
// (it holds the object mid-drive, away from the surfaces): places on the
// scene's surfaces and on the floor round the robot, each with a stance that
// holds it in the same grasp; the robot drives there carrying it, places it
// and tucks. The nearest stances are refined; the cheapest plan wins.
Branch Engine::carry_and_put_down(const State& s, const Isometry& obj_in_tool, const io::Surface* only,
                                  std::vector<Branch>* alternatives, double budget) {
  Branch best;
  const std::string obj = s.held;
  const io::SceneObject* so = sc_.scene.find_object(obj);
  int sampled = 0, no_stance = 0;
  std::vector<CarryStance> stances = carry_stances(s, obj_in_tool, only, sampled, no_stance);
  std::sort(stances.begin(), stances.end(), [&](const CarryStance& a, const CarryStance& b) {
    return base_bound(s.q, a.base.q) < base_bound(s.q, b.base.q);
  });
  int refined = 0;
  std::string last;
  // A put-down costs at least its release: the drive there must beat c* by that.
  const double cap = budget - release_effort();
  for (const CarryStance& st : stances) {
    const double beat = std::min(best.cost, cap);
    if (refined >= 3 || (beat < kInf && effort_bound(s.q, st.base.q) >= beat)) break;
    std::string why;
    if (out_of_budget(why)) break;
    ++refined;
    auto rm = motion_for(s);
    auto drive = query(*rm, motion::Group::kBase, s.q, st.base.q.head<3>(), CheckMode::kAll, so->mass, -1.0, cap);
    if (!drive.exact()) {
      last = "no drive there carrying it (" + motion::to_string(drive.status) + ")";
      continue;
    }
    Branch b;
    b.cost = drive.effort;
    b.end = s;
    b.actions.push_back({"move-base", {"current", "bp-place"}, drive.trajectory.duration(), drive.effort, drive.path,
                         drive.trajectory, {}, Isometry::Identity()});
    if (!place_held(*rm, obj, drive.path.back(), st.base.q, st.on, b, why)) {
      last = "no arm motion " + why;
      continue;
    }
    trace("carrying %s to (%.2f, %.2f, %.2f) to put it down: cost %.2f", obj.c_str(), st.place.translation().x(),
          st.place.translation().y(), st.place.translation().z(), b.cost);
    if (alternatives) alternatives->push_back(b);
    if (b.cost < best.cost) best = std::move(b);
  }
  if (best.cost == kInf) {
    failures_.push_back("no place to carry " + obj + " to and put it down (" + std::to_string(sampled) + " free places, " +
                        std::to_string(no_stance) + " with no stance that holds them in the grasp" +
                        (last.empty() ? "" : ", last: " + last) + ")");
  }
  return best;
}

std::vector<Engine::CarryStance> Engine::carry_stances(const State& s, const Isometry& obj_in_tool, const io::Surface* only,
                                                       int& sampled, int& no_stance) {
  const std::string obj = s.held;
  const io::SceneObject* so = sc_.scene.find_object(obj);
  const double half_z = so->shape.half_extents().z();
  const double margin = so->shape.half_extents().head<2>().norm();
  const Isometry grasp = obj_in_tool.inverse();  // the tool in the object's frame
  std::uniform_real_distribution<double> u01(0.0, 1.0), ur(0.6, 2.5), uang(-M_PI, M_PI);
  auto carrying = motion_for(s);
  std::vector<CarryStance> stances;
  for (int attempt = 0; attempt < 120 && stances.size() < 6; ++attempt) {
    std::string why;
    if (out_of_budget(why)) break;
    Isometry place = Isometry::Identity();
    place.linear() = Eigen::AngleAxisd(uang(rng_), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    std::string on = "floor";
    // Every other try on a surface (the object stood on one before), else the floor.
    const std::size_t n_surfaces = sc_.scene.surfaces.size();
    // With `only`, every try is on that surface.
    if (only || (n_surfaces > 0 && attempt % 2 == 0)) {
      const auto& sf = only ? *only : sc_.scene.surfaces[static_cast<std::size_t>(attempt / 2) % n_surfaces];
      on = sf.name;
      if (sf.x_max - sf.x_min <= 2 * margin || sf.y_max - sf.y_min <= 2 * margin) continue;
      place.translation() << sf.x_min + margin + u01(rng_) * (sf.x_max - sf.x_min - 2 * margin),
          sf.y_min + margin + u01(rng_) * (sf.y_max - sf.y_min - 2 * margin), sf.z + half_z + 1e-3;
    } else {
      const double r = ur(rng_), a = uang(rng_);
      place.translation() << s.q[0] + r * std::cos(a), s.q[1] + r * std::sin(a), half_z;
    }
    if (!in_workspace(place.translation(), 0.3)) {
      continue;
    }
    State s2 = s;
    s2.held.clear();
    s2.poses[obj] = place;
    auto m2 = motion_for(s2);
    if (!m2->world().objects_touching(obj).empty()) continue;
    ++sampled;
    auto found = robot::sample_base_poses(*sc_.model, sc_.groups, m2->world(), obj, place, {grasp}, s.q, rng_, 1, 40, 0.45,
                                          kPickRadius, &deadline_);
    if (found.empty()) {
      ++no_stance;
      continue;
    }
    // The robot arrives carrying the object with the arm as it is now.
    Eigen::VectorXd there = s.q;
    there.head<3>() = found.front().q.head<3>();
    if (!carrying->valid(there, CheckMode::kAll)) {
      ++no_stance;
      continue;
    }
    stances.push_back({place, found.front(), on});
  }
  return stances;
}

}  // namespace ctamp::tamp::detail
