#pragma once
/// From a scene file to the things the planners use: the robot model and its
/// groups, the start configuration and the collision world. Problems the
/// planners cannot recover from are SceneErrors naming the key; doubtful ones
/// (objects touching each other) are warnings.

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "ctamp/geometry/collision_world.hpp"
#include "ctamp/io/scene.hpp"
#include "ctamp/robot/robot_model.hpp"

namespace ctamp::io {

struct LoadedScene {
  Scene scene;
  std::shared_ptr<const robot::RobotModel> model;
  robot::PlanningGroups groups;
  Eigen::VectorXd q_start;          ///< base pose and arm values of the scene, the rest neutral
  /// Objects plus the robot's bodies (adjacent links disabled), and the
  /// workspace's edges as static walls ("workspace edge x_min", ...).
  geometry::CollisionWorld world;
  /// robot.poses as full configurations: q_start with the pose's joints set.
  std::map<std::string, Eigen::VectorXd> poses;
  std::vector<std::string> warnings;
};

/// The link build_scene adds for a `robot.tool` given as a map: the tool frame
/// on the named link, with the offset and axes of the scene.
inline constexpr const char* kToolFrame = "ctamp_tool";

/// Loads the URDF (a RobotModelError becomes a SceneError at robot.urdf), makes the
/// groups (robot.arm_root / robot.tool / robot.gripper), sets the start configuration
/// (unknown joints in robot.arm, values outside the limits and a base outside the
/// workspace are errors), builds the world, and refuses a robot that starts in
/// collision (naming the objects) or in self collision, and named poses with
/// unknown joints, values outside the limits or in self collision.
LoadedScene build_scene(const Scene& scene);

/// The workspace's four edges as static boxes just outside it (0.1 m thick,
/// 10 m high), so that no part of the robot or of what it moves leaves the
/// workspace: the base's bounds hold only its centre.
std::vector<SceneObject> workspace_edges(const Scene& scene);

}  // namespace ctamp::io
