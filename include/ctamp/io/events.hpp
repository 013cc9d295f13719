#pragma once
/// Unexpected events a plan must survive (contingencies, the contemplated
/// ones, are declared in the scene: io::Contingency). Faults are unexpected events a simulated world injects,
/// scripted in a faults file; the executor meets them with replanning.
/// Units: metres, radians, seconds.
///
/// Faults file (YAML), every key documented in docs/scene-format.md:
///   sensor_range: 3.0            # optional (m); default: unlimited
///   faults:
///     - {type: drop, at: 0.4}                                   # the held object falls
///     - {type: new_static, at: 0.5, size: [0.4, 0.4, 0.8]}      # appears on the path ahead
///     - {type: new_movable, at: 0.3, name: crate, size: [0.3, 0.3, 0.4], mass: 2}
///     - {type: grasp_fail, object: board, count: 2}
///     - {type: pose_noise, object: board, offset: [0.3, 0.0, 0.2]}  # dx, dy (m), dyaw (rad)
///     - {type: gripper_not_empty, object: {name: mug, shape: cylinder, radius: 0.04, length: 0.1}}

#include <optional>
#include <string>
#include <vector>

#include "ctamp/io/scene.hpp"

namespace ctamp::io {

/// An unexpected event of the simulated world.
struct FaultSpec {
  enum class Type {
    kDrop,             ///< the held object falls to the floor (waits until something is held)
    kNewStatic,        ///< a fixed obstacle appears (at `object.pose`, or on the path `ahead` of the robot)
    kNewMovable,       ///< a movable obstacle appears (the same)
    kGraspFail,        ///< the next `count` grasps (of `object`, or any) fail
    kPoseNoise,        ///< `object` is `offset` away from where it is believed to be
    kGripperNotEmpty,  ///< `object` is put in the hand before the next arm motion
  };
  Type type = Type::kDrop;
  double at = 0.0;             ///< when: a fraction of the first plan's duration, in [0, 1]
  std::string target;          ///< grasp_fail, pose_noise: the object concerned (empty: any, for grasp_fail)
  int count = 1;               ///< grasp_fail: failures in a row
  double dx = 0, dy = 0, dyaw = 0;  ///< pose_noise: the true pose minus the believed one (m, m, rad)
  std::optional<SceneObject> object;  ///< new_static, new_movable, gripper_not_empty: the object
  bool has_pose = false;       ///< new obstacles: `object->pose` was given; otherwise on the path ahead
  double ahead = 1.2;          ///< m along the remaining base path when no pose is given
  std::string file;            ///< where it was declared, for messages
  int line = 0;
};

struct FaultScript {
  std::optional<double> sensor_range;  ///< m
  std::vector<FaultSpec> faults;
};

/// Loads a faults file; SceneError (file:line:col: key.path: what) on bad input.
FaultScript load_faults(const std::string& path);
FaultScript load_faults_string(const std::string& yaml, const std::string& source_name = "<string>");

std::string to_string(FaultSpec::Type t);
std::string to_string(Contingency::Type t);

}  // namespace ctamp::io
