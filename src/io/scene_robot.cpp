// The scene's robot section (docs/scene-format.md#robot).
#include "scene_sections.hpp"

namespace ctamp::io {

using namespace yaml;

RobotSpec read_robot(const Reader& r, const YAML::Node& node) {
  const MapView m(r, node, "robot",
                  {"urdf", "package_paths", "base", "arm", "poses", "arm_root", "tool", "gripper", "disabled_collisions",
                   "velocity_limits", "base_velocity", "base_acceleration", "push_speed", "push_force"});
  RobotSpec robot;
  robot.urdf = r.existing_file(m.need("urdf"), m.at("urdf"));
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
      const MapView joints(r, p.value, poses.at(p.key), {});
      auto& pose = robot.poses[p.key];
      for (const auto& e : joints.entries()) pose[e.key] = r.number(e.value, joints.at(e.key));
    }
  }
  if (auto n = m.get("arm_root")) robot.arm_root = r.string(*n, m.at("arm_root"));
  if (auto n = m.get("tool")) robot.tool = r.string(*n, m.at("tool"));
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
