#include "ctamp/io/world_builder.hpp"

#include "ctamp/robot/robot_model.hpp"
#include "ctamp/robot/srdf.hpp"

namespace ctamp::io {

namespace {
[[noreturn]] void fail(const Scene& s, const std::string& key, const std::string& msg) {
  throw SceneError(s.file, 0, 0, key, msg);
}
}  // namespace

// The workspace's edges as walls just outside it: the base bounds hold only
// the base's centre, and every part of the robot, and of what it carries or
// pushes, must stay inside too. Named so that no scene object can be.
std::vector<SceneObject> workspace_edges(const Scene& scene) {
  constexpr double kThick = 0.1, kHigh = 10.0;  // m: any height the robot reaches
  const double w = scene.x_max - scene.x_min + 2 * kThick, h = scene.y_max - scene.y_min + 2 * kThick;
  const double cx = 0.5 * (scene.x_min + scene.x_max), cy = 0.5 * (scene.y_min + scene.y_max);
  auto edge = [&](const std::string& side, double x, double y, double sx, double sy) {
    SceneObject e;
    e.name = "workspace edge " + side;
    e.shape = geometry::Shape::box(sx, sy, kHigh);
    e.pose.translation() << x, y, 0.5 * kHigh;
    return e;
  };
  return {edge("x_min", scene.x_min - 0.5 * kThick, cy, kThick, h), edge("x_max", scene.x_max + 0.5 * kThick, cy, kThick, h),
          edge("y_min", cx, scene.y_min - 0.5 * kThick, w, kThick), edge("y_max", cx, scene.y_max + 0.5 * kThick, w, kThick)};
}

namespace {
// The objects of `objects` the robot at `link_poses` collides with, each
// checked alone ("" when none; `statics_only`: only the fixed ones).
std::string colliding(const robot::RobotModel& m, const std::vector<SceneObject>& objects,
                      const std::vector<geometry::Isometry>& link_poses, bool statics_only) {
  std::string names;
  for (const auto& o : objects) {
    if (statics_only && o.movable) continue;
    geometry::CollisionWorld one;
    one.add_object(o.name, o.shape, o.pose, o.movable);
    one.set_robot(m.collision_bodies(), m.num_links());
    if (one.robot_in_collision(link_poses, geometry::CheckMode::kAll)) names += (names.empty() ? "" : ", ") + o.name;
  }
  return names;
}

// A location the robot cannot stand at (a wall, a table, outside the
// workspace) is a mistake of the scene, not a task that has no plan.
void check_locations(const Scene& scene, const LoadedScene& out, const std::vector<SceneObject>& edges) {
  const robot::RobotModel& m = *out.model;
  // Base poses are the first three coordinates, as the engine reads them.
  if (out.groups.base_joint < 0 || m.joints()[static_cast<std::size_t>(out.groups.base_joint)].q_index != 0) return;
  const auto tucked = out.poses.find("tucked");
  std::vector<SceneObject> fixed = edges;
  for (const auto& o : scene.objects) {
    if (!o.movable) fixed.push_back(o);
  }
  robot::KinematicsData data = m.make_data();
  for (std::size_t i = 0; i < scene.locations.size(); ++i) {
    const Location& l = scene.locations[i];
    if (!l.base) continue;
    Eigen::VectorXd q = tucked != out.poses.end() ? tucked->second : out.q_start;
    q[0] = l.base->x, q[1] = l.base->y, q[2] = l.base->yaw;
    robot::forward_kinematics(m, q, data);
    const std::string names = colliding(m, fixed, data.link_poses, true);
    if (!names.empty()) {
      fail(scene, "locations[" + std::to_string(i) + "].base", "the robot standing at '" + l.name + "' collides with " + names);
    }
  }
}
}  // namespace

namespace {
// The robot model and its groups: the URDF, the tool frame the scene puts on
// a link, and from the SRDF what the scene leaves out (arm root, tool,
// gripper, disabled pairs, group states named by robot.poses).
void load_robot(const Scene& scene, LoadedScene& out, std::vector<std::pair<std::string, std::string>>& disabled) {
  const RobotSpec& r = scene.robot;
  try {
    robot::UrdfOptions opt;
    opt.package_paths = r.package_paths;
    out.model = robot::RobotModel::load_urdf(r.urdf, opt);
  } catch (const robot::RobotModelError& e) {
    fail(scene, "robot.urdf", e.what());
  }
  std::string arm_root = r.arm_root, tool = r.tool;
  std::vector<std::string> gripper = r.gripper;
  disabled = r.disabled_collisions;
  if (!r.srdf.empty()) {
    try {
      const robot::Srdf srdf = robot::read_srdf(r.srdf);
      robot::check_srdf(srdf, *out.model);
      for (const auto& p : srdf.disabled_pairs) disabled.emplace_back(p.link1, p.link2);
      if (arm_root.empty() || tool.empty() || gripper.empty()) {
        const robot::SrdfArm arm = robot::srdf_arm(srdf, *out.model);
        if (arm_root.empty()) arm_root = arm.arm_root;
        if (tool.empty()) tool = arm.tool;
        if (gripper.empty()) gripper = arm.gripper_joints;
      }
      for (const auto& [name, state] : r.pose_states) {
        const robot::SrdfGroupState* s = srdf.group_state(state);
        if (!s) fail(scene, "robot.poses." + name, "no group state '" + state + "' in " + r.srdf);
        out.scene.robot.poses[name] = s->values;
      }
    } catch (const robot::SrdfError& e) {
      fail(scene, "robot.srdf", e.what());
    }
  }
  if (arm_root.empty() || tool.empty()) fail(scene, "robot", "arm_root and tool are needed to plan the arm (or robot.srdf)");
  // What was taken from the SRDF is the scene's from here on (a rebuild of
  // out.scene reads the SRDF again and finds the same).
  out.scene.robot.arm_root = arm_root, out.scene.robot.tool = tool, out.scene.robot.gripper = gripper;
  if (r.tool_offset) {
    try {
      out.model = out.model->with_frame(kToolFrame, tool, *r.tool_offset);
    } catch (const robot::RobotModelError& e) {
      fail(scene, "robot.tool.link", e.what());
    }
    tool = kToolFrame;
  }
  try {
    out.groups = robot::make_groups(*out.model, arm_root, tool, gripper);
  } catch (const robot::RobotModelError& e) {
    fail(scene, "robot.arm_root", e.what());
  }
}
}  // namespace

LoadedScene build_scene(const Scene& scene) {
  LoadedScene out;
  out.scene = scene;
  std::vector<std::pair<std::string, std::string>> disabled;
  load_robot(scene, out, disabled);
  const RobotSpec& r = out.scene.robot;
  const robot::RobotModel& m = *out.model;
  for (const auto& [a, b] : disabled) {
    if (m.link_index(a) < 0 || m.link_index(b) < 0) {
      fail(scene, "robot.disabled_collisions", "unknown link in the pair (" + a + ", " + b + ")");
    }
  }
  for (const auto& [name, v] : r.velocity_limits) {
    (void)v;
    if (m.joint_index(name) < 0) fail(scene, "robot.velocity_limits." + name, "no joint '" + name + "' in the URDF");
  }
  out.q_start = m.neutral();
  if (out.groups.base_joint >= 0) {
    const int k = m.joints()[out.groups.base_joint].q_index;
    out.q_start[k] = r.base.x;
    out.q_start[k + 1] = r.base.y;
    out.q_start[k + 2] = r.base.yaw;
    if (r.base.x < scene.x_min || r.base.x > scene.x_max || r.base.y < scene.y_min || r.base.y > scene.y_max) {
      fail(scene, "robot.base", "the start base pose is outside the workspace");
    }
  }
  // Joint values by name into q, each a 1-dof joint of the URDF within its limits.
  auto set_joints = [&](const std::map<std::string, double>& values, const std::string& path, Eigen::VectorXd& q) {
    for (const auto& [name, value] : values) {
      const int j = m.joint_index(name);
      if (j < 0 || m.joints()[j].nq != 1) fail(scene, path + "." + name, "no 1-dof joint '" + name + "' in the URDF");
      const robot::Joint& joint = m.joints()[j];
      if (value < joint.lower[0] || value > joint.upper[0]) {
        fail(scene, path + "." + name,
             "value " + std::to_string(value) + " is outside the joint limits [" + std::to_string(joint.lower[0]) +
                 ", " + std::to_string(joint.upper[0]) + "]");
      }
      q[joint.q_index] = value;
    }
  };
  set_joints(r.arm, "robot.arm", out.q_start);
  for (const auto& [name, values] : r.poses) {
    Eigen::VectorXd q = out.q_start;
    set_joints(values, "robot.poses." + name, q);
    out.poses[name] = q;
  }
  for (const auto& o : scene.objects) out.world.add_object(o.name, o.shape, o.pose, o.movable);
  const auto edges = workspace_edges(scene);
  for (const auto& e : edges) out.world.add_object(e.name, e.shape, e.pose, false);
  out.world.set_robot(m.collision_bodies(), m.num_links());
  m.exempt_self_collision(out.world);
  for (const auto& [a, b] : disabled) out.world.disable_self_collision(m.link_index(a), m.link_index(b));
  robot::KinematicsData data = m.make_data();
  robot::forward_kinematics(m, out.q_start, data);
  if (out.world.robot_in_collision(data.link_poses, geometry::CheckMode::kAll)) {
    std::string names;
    std::vector<SceneObject> all = scene.objects;
    all.insert(all.end(), edges.begin(), edges.end());
    fail(scene, "robot.base", "the robot starts in collision with " + colliding(m, all, data.link_poses, false));
  }
  check_locations(scene, out, edges);
  // The colliding link pairs, for the message: a user with a robot of their
  // own learns which pair to disable or which joint value to change.
  auto pairs = [&]() {
    std::string out_pairs;
    for (const auto& [a, b] : out.world.self_colliding_links(data.link_poses)) {
      out_pairs += (out_pairs.empty() ? "" : ", ") + m.links()[a].name + " and " + m.links()[b].name;
    }
    return out_pairs;
  };
  if (out.world.robot_self_collision(data.link_poses)) {
    fail(scene, "robot.arm", "the robot starts in self collision: " + pairs() +
                                 " (disable the pair in robot.disabled_collisions if intended)");
  }
  for (const auto& [name, q] : out.poses) {
    robot::forward_kinematics(m, q, data);
    if (out.world.robot_self_collision(data.link_poses)) {
      fail(scene, "robot.poses." + name,
           "the pose is in self collision: " + pairs() + " (disable the pair in robot.disabled_collisions if intended)");
    }
  }
  for (const auto& [a, b] : overlapping_objects(scene)) {
    out.warnings.push_back(scene.file + ": objects '" + a + "' and '" + b + "' start in contact or overlap");
  }
  return out;
}

}  // namespace ctamp::io
