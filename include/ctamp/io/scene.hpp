#pragma once
/// Scene files: a YAML description a person can write by hand of the robot,
/// the workspace, the objects, the surfaces, named locations and the task.
/// Paths inside a scene are relative to the scene file. Units: metres, radians.
///
/// Minimal example (every key is documented in docs/scene-format.md):
///   robot: {urdf: ../robots/mm.urdf, base: [0, 0, 0], arm: {joint_1: 0.3},
///           arm_root: arm_base_link, tool: tool_link, gripper: [finger_left_joint]}
///   workspace: {x: [-5, 5], y: [-5, 5]}
///   objects:
///     - {name: box1, shape: box, size: [0.4, 0.4, 0.4], pose: [1, 0, 0.2, 0], movable: true, mass: 2}
///   surfaces:
///     - {name: table_top, object: table}
///   locations:
///     - {name: kitchen, base: [2, 1, 1.57]}
///   task: {domain: ../../pddl/mobile_manipulator/domain.pddl, goal: "(robot-at kitchen)"}

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "ctamp/geometry/shapes.hpp"

namespace ctamp::io {

/// Thrown for a bad scene: the message reads "file:line:col: key.path: what is wrong".
class SceneError : public std::runtime_error {
 public:
  SceneError(std::string file, int line, int column, std::string key_path, std::string message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }          ///< 1-based; 0 when unknown
  int column() const { return column_; }      ///< 1-based; 0 when unknown
  const std::string& key_path() const { return key_path_; }  ///< e.g. "objects[2].size"
  const std::string& message() const { return message_; }

 private:
  std::string file_, key_path_, message_;
  int line_ = 0, column_ = 0;
};

/// A planar base pose: x, y (m), yaw (rad).
struct BasePose {
  double x = 0, y = 0, yaw = 0;
};

/// An object of the scene.
struct SceneObject {
  std::string name;
  geometry::Shape shape;
  geometry::Isometry pose = geometry::Isometry::Identity();  ///< [x, y, z, yaw] or {xyz, rpy} in the file
  bool movable = false;
  /// How the robot may move it (a movable object): pick it up, push it or
  /// pull it over the floor. `movable: true` allows all three and the engine
  /// keeps what the object's size allows (a grasp when one fits the gripper,
  /// else pushing and pulling); `movable: [grasp, push]` names exactly the
  /// ways (`ways_given`). See docs/scene-format.md.
  bool graspable = false;
  bool pushable = false;
  bool pullable = false;
  bool ways_given = false;
  double mass = 0.0;      ///< kg; 0: light (any push force suffices)
  double friction = 0.5;  ///< sliding friction coefficient with the floor (pushing, pulling)
  std::string mesh_file;  ///< resolved path for mesh shapes
};

/// A surface on which objects may be placed: the top face of an object, or an
/// explicit horizontal rectangle (centre, size, height).
struct Surface {
  std::string name;
  std::string object;  ///< empty when given as a region
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0, z = 0;
};

/// A named location: a base pose, or a rectangular region of the floor.
struct Location {
  std::string name;
  std::optional<BasePose> base;
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0;  ///< region, when no base pose is given
};

/// The robot section.
struct RobotSpec {
  std::string urdf;  ///< resolved path
  std::vector<std::string> package_paths;
  BasePose base;
  std::map<std::string, double> arm;  ///< start joint values by joint name
  /// Named arm poses (`robot.poses`), each joint values by joint name (rad or
  /// m); joints not named keep their start values. The planner drives with
  /// `tucked` while the hand is empty and with `carry` while holding (default:
  /// the start arm and `tucked`).
  std::map<std::string, std::map<std::string, double>> poses;
  /// Named poses given as the name of a group state of the SRDF.
  std::map<std::string, std::string> pose_states;
  /// MoveIt's SRDF of the robot (resolved path), or empty: the arm, gripper
  /// and disabled link pairs where the scene does not give them, and group
  /// states that `poses` may name.
  std::string srdf;
  std::string arm_root;
  /// The link the tool frame is on (`robot.tool`). The tool frame approaches
  /// along its z axis and closes the gripper along its y axis.
  std::string tool;
  /// Where on `tool` the tool frame sits, when `robot.tool` is a map
  /// ({link, approach, closing, xyz, rpy}); none: the link's own frame.
  std::optional<geometry::Isometry> tool_offset;
  std::vector<std::string> gripper;
  std::vector<std::pair<std::string, std::string>> disabled_collisions;  ///< link pairs
  std::map<std::string, double> velocity_limits;                       ///< per joint, overrides
  double base_linear_velocity = 0.5, base_angular_velocity = 1.0;      ///< m/s, rad/s
  double base_linear_acceleration = 0.5, base_angular_acceleration = 1.0;
  /// Pushing and pulling an object over the floor: the base's top speed (m/s)
  /// and the largest force it exerts (N); an object whose sliding friction
  /// (friction * mass * g) reaches the force cannot be pushed or pulled.
  double push_speed = 0.2, push_force = 200.0;
};

/// Fixed durations of discrete actions (s).
struct ActionDurations {
  double grasp = 2.0, release = 1.5;
};

/// The task: the PDDL domain and the goal (initial facts come from the geometry).
struct TaskSpec {
  std::string domain;  ///< resolved path
  std::string goal;    ///< a PDDL goal description
  int goal_line = 0, goal_column = 0;  ///< where the goal's value starts in the file (1-based; 0: unknown)
};

/// A contemplated event (the paper's conditional planning): the executor
/// observes it and takes a branch planned in advance, without replanning.
/// Scene key `contingencies` (docs/scene-format.md).
struct Contingency {
  enum class Type {
    kGripperNotEmpty,  ///< at a pick, the gripper already holds `object` (Figure 1 of the paper)
    kOccluded,         ///< `object` stands at its pose and hides `target`
  };
  Type type = Type::kGripperNotEmpty;
  double probability = 0.5;  ///< of the event, at each point where it can happen (for the expected effort)
  SceneObject object;        ///< the object in the hand (pose unused) or the occluder (with its pose)
  std::string target;        ///< kOccluded: the object it hides
};

struct Scene {
  std::string file;
  RobotSpec robot;
  double x_min = -5, x_max = 5, y_min = -5, y_max = 5;  ///< workspace bounds (m)
  std::vector<SceneObject> objects;
  std::vector<Surface> surfaces;
  std::vector<Location> locations;
  TaskSpec task;
  ActionDurations durations;
  /// Contemplated events, planned for as branches of a conditional plan.
  std::vector<Contingency> contingencies;

  const SceneObject* find_object(const std::string& name) const;
};

/// Loads and checks a scene file. Throws SceneError (file, line, key path) for
/// unknown keys, missing fields, wrong types, negative sizes, missing files,
/// duplicate names and references to undefined objects.
Scene load_scene(const std::string& path);
/// The same from text; `base_dir` resolves relative paths.
Scene load_scene_string(const std::string& yaml, const std::string& base_dir, const std::string& source_name = "<string>");

/// Pairs of scene objects that start in collision with each other (names), using FCL.
std::vector<std::pair<std::string, std::string>> overlapping_objects(const Scene& scene);

}  // namespace ctamp::io
