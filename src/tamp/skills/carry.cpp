// The skills of a carry: the arm back after a pick (stow), a place on a goal
// surface (place_on), and the drive to a goal location (drive_to: Traverse
// over the base motion, the detour against relocations).
#include "../engine.hpp"

namespace ctamp::tamp::detail {

// After a pick: the arm to the carry pose (robot.poses.carry, else tucked)
// with the object in the hand, for the drive. Where the object does not fit
// there (it would hit the robot), the robot drives with the arm as it is (no
// action, no cost).
Branch Engine::stow(const State& s, int parent) {
  Branch b;
  b.cost = 0.0;
  b.end = s;
  b.node = parent;
  auto rm = motion_for(s);
  Eigen::VectorXd goal_q = carry_;
  goal_q.head<3>() = s.q.head<3>();
  if ((rm->extract(motion::Group::kArm, s.q) - rm->extract(motion::Group::kArm, goal_q)).norm() < 1e-9) return b;
  if (!rm->valid(moved_to(s, goal_q).q, CheckMode::kAll)) {
    trace("stow %s: the carry pose would collide holding it; carried with the arm out", s.held.c_str());
    return b;
  }
  auto r = query(*rm, motion::Group::kArm, s.q, rm->extract(motion::Group::kArm, goal_q), CheckMode::kAll, carried_mass(s));
  if (!r.exact()) {
    trace("stow %s: no arm motion to the carry pose (%s); carried with the arm out", s.held.c_str(), motion::to_string(r.status).c_str());
    return b;
  }
  b.cost = r.effort;
  b.actions.push_back({"move-arm", {"extended", "carry"}, r.trajectory.duration(), r.effort, r.path, r.trajectory, {},
                       Isometry::Identity()});
  b.end = moved_to(s, r.path.back());
  b.node = add_node("holding " + s.held + ", arm tucked", r.effort, parent, "move-arm");
  return b;
}

Branch Engine::place_on(const State& s, const std::string& surface, int parent, std::vector<Branch>* alternatives,
                        double budget) {
  const io::Surface* sf = nullptr;
  for (const io::Surface& x : sc_.scene.surfaces) sf = x.name == surface ? &x : sf;
  robot::KinematicsData data = sc_.model->make_data();
  robot::forward_kinematics(*sc_.model, s.q, data);
  const Isometry obj_in_tool = data.link_poses[sc_.groups.tool_link].inverse() * s.poses.at(s.held);
  const std::string obj = s.held;
  Branch b = carry_and_put_down(s, obj_in_tool, sf, alternatives, budget);
  if (b.cost == kInf) return b;
  if (!alternatives) {
    b.node = add_node(obj + " on " + surface, b.cost, parent, "place(" + obj + ")");
    return b;
  }
  for (Branch& a : *alternatives) {
    a.node = add_node(obj + " on " + surface, a.cost, parent, "place(" + obj + ")");
    if (a.cost == b.cost) b.node = a.node;
  }
  return b;
}

Eigen::VectorXd Engine::location_pose(const std::string& location) const {
  Eigen::VectorXd target = Eigen::VectorXd::Zero(3);
  for (const io::Location& l : sc_.scene.locations) {
    if (l.name == location && l.base) target << l.base->x, l.base->y, std::remainder(l.base->yaw, 2.0 * M_PI);
  }
  return target;
}

Branch Engine::drive_to(const State& s, const std::string& location, int depth, double budget, std::vector<Branch>& moves) {
  incumbent_ = budget;
  return drive_step(s, location_pose(location), depth, location, moves);
}

}  // namespace ctamp::tamp::detail
