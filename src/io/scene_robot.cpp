// The scene's robot section (docs/scene-format.md#robot).
#include "scene_sections.hpp"

namespace ctamp::io {

using namespace yaml;

namespace {

// "x", "-y", ... as a unit vector of the frame the axis is written in.
Eigen::Vector3d read_axis(const Reader& r, const YAML::Node& n, const std::string& path) {
  static const std::vector<std::string> names = {"x", "y", "z", "-x", "-y", "-z"};
  const std::string s = r.string(n, path);
  const auto it = std::find(names.begin(), names.end(), s);
  if (it == names.end()) r.fail(n, path, "unknown axis '" + s + "' (allowed: " + join(names) + ")");
  const auto i = static_cast<int>(it - names.begin());
  return (i < 3 ? 1.0 : -1.0) * Eigen::Vector3d::Unit(i % 3);
}

// `robot.tool`: a link name, whose frame approaches along z and closes along
// y, or a map that says where on the link that frame sits. The map becomes
// the offset from the link to that frame: translate and turn by xyz and rpy
// (as a URDF joint origin), then take approach as z and closing as y.
void read_tool(const Reader& r, const YAML::Node& n, const std::string& path, RobotSpec& robot) {
  if (!n.IsMap()) {
    robot.tool = r.string(n, path);
    return;
  }
  const MapView m(r, n, path, {"link", "approach", "closing", "xyz", "rpy"});
  robot.tool = r.string(m.need("link"), m.at("link"));
  const Eigen::Vector3d approach = m.has("approach") ? read_axis(r, *m.get("approach"), m.at("approach"))
                                                     : Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d closing = m.has("closing") ? read_axis(r, *m.get("closing"), m.at("closing"))
                                                   : Eigen::Vector3d::UnitY();
  if (std::abs(approach.dot(closing)) > 0.5) {
    r.fail(m.has("closing") ? *m.get("closing") : n, m.at("closing"),
           "the closing axis must be perpendicular to the approach axis");
  }
  std::vector<double> xyz{0, 0, 0}, rpy{0, 0, 0};
  if (auto a = m.get("xyz")) xyz = r.numbers(*a, m.at("xyz"), 3, "[x, y, z]");
  if (auto a = m.get("rpy")) rpy = r.numbers(*a, m.at("rpy"), 3, "[roll, pitch, yaw]");
  geometry::Isometry axes = geometry::Isometry::Identity();
  axes.linear().col(0) = closing.cross(approach);
  axes.linear().col(1) = closing;
  axes.linear().col(2) = approach;
  robot.tool_offset = make_pose(xyz[0], xyz[1], xyz[2], rpy[0], rpy[1], rpy[2]) * axes;
}

}  // namespace

RobotSpec read_robot(const Reader& r, const YAML::Node& node) {
  const MapView m(r, node, "robot",
                  {"urdf", "srdf", "package_paths", "base", "arm", "poses", "arm_root", "tool", "gripper", "disabled_collisions",
                   "velocity_limits", "base_velocity", "base_acceleration", "push_speed", "push_force"});
  RobotSpec robot;
  robot.urdf = r.existing_file(m.need("urdf"), m.at("urdf"));
  if (auto n = m.get("srdf")) robot.srdf = r.existing_file(*n, m.at("srdf"));
  if (auto n = m.get("package_paths")) {
    r.expect_list(*n, m.at("package_paths"), "a list of directories");
    for (std::size_t i = 0; i < n->size(); ++i)
      robot.package_paths.push_back(r.existing_directory((*n)[i], index_path(m.at("package_paths"), i)));
  }
  if (auto n = m.get("base")) robot.base = r.base_pose(*n, m.at("base"));
  if (auto n = m.get("arm")) {
    const MapView arm(r, *n, m.at("arm"), {});
    for (const auto& e : arm.entries()) robot.arm[e.key] = r.number(e.value, arm.at(e.key));
  }
  if (auto n = m.get("poses")) {
    const MapView poses(r, *n, m.at("poses"), {});
    for (const auto& p : poses.entries()) {
      if (p.value.IsScalar()) {  // an SRDF group state, resolved with the robot model
        if (robot.srdf.empty()) r.fail(p.value, poses.at(p.key), "names a group state, but robot.srdf is not given");
        robot.pose_states[p.key] = r.string(p.value, poses.at(p.key));
        continue;
      }
      const MapView joints(r, p.value, poses.at(p.key), {});
      auto& pose = robot.poses[p.key];
      for (const auto& e : joints.entries()) pose[e.key] = r.number(e.value, joints.at(e.key));
    }
  }
  if (auto n = m.get("arm_root")) robot.arm_root = r.string(*n, m.at("arm_root"));
  if (auto n = m.get("tool")) read_tool(r, *n, m.at("tool"), robot);
  if (auto n = m.get("gripper")) robot.gripper = r.strings(*n, m.at("gripper"));
  if (auto n = m.get("disabled_collisions")) {
    const std::string path = m.at("disabled_collisions");
    r.expect_list(*n, path, "a list of [link, link] pairs");
    for (std::size_t i = 0; i < n->size(); ++i) {
      const YAML::Node pair = (*n)[i];
      const std::string p = index_path(path, i);
      r.expect_list(pair, p, "a pair [link, link]");
      if (pair.size() != 2) r.fail(pair, p, "expected 2 link names, got " + std::to_string(pair.size()));
      robot.disabled_collisions.emplace_back(r.string(pair[0], index_path(p, 0)), r.string(pair[1], index_path(p, 1)));
    }
  }
  if (auto n = m.get("velocity_limits")) {
    const MapView limits(r, *n, m.at("velocity_limits"), {});
    for (const auto& e : limits.entries()) robot.velocity_limits[e.key] = r.positive(e.value, limits.at(e.key));
  }
  if (auto n = m.get("base_velocity")) {
    const MapView v(r, *n, m.at("base_velocity"), {"linear", "angular"});
    if (auto x = v.get("linear")) robot.base_linear_velocity = r.positive(*x, v.at("linear"));
    if (auto x = v.get("angular")) robot.base_angular_velocity = r.positive(*x, v.at("angular"));
  }
  if (auto n = m.get("base_acceleration")) {
    const MapView v(r, *n, m.at("base_acceleration"), {"linear", "angular"});
    if (auto x = v.get("linear")) robot.base_linear_acceleration = r.positive(*x, v.at("linear"));
    if (auto x = v.get("angular")) robot.base_angular_acceleration = r.positive(*x, v.at("angular"));
  }
  if (auto n = m.get("push_speed")) robot.push_speed = r.positive(*n, m.at("push_speed"));
  if (auto n = m.get("push_force")) robot.push_force = r.positive(*n, m.at("push_force"));
  return robot;
}

}  // namespace ctamp::io
