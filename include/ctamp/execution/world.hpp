#pragma once
/// What an executor runs a plan against: a World moves the robot in small
/// steps, grasps and releases, and reports what the robot perceives. A real
/// robot implements it with its controllers and perception; SimulatedWorld
/// (simulated_world.hpp) implements it on the collision world with faults.
/// Units: metres, radians, seconds.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "ctamp/io/scene.hpp"
#include "ctamp/tamp/plan_check.hpp"
#include "ctamp/tamp/solver.hpp"

namespace ctamp::execution {

/// What the robot perceives after a step.
struct Observation {
  Eigen::VectorXd q;                     ///< full robot configuration
  std::string held;                      ///< object in the gripper, empty when none
  std::vector<io::SceneObject> objects;  ///< objects within sensor range, at their perceived poses
};

/// The result of a step.
enum class StepStatus {
  kOk,
  kCollision,     ///< the step would hit something: the robot did not move
  kGraspFailed,   ///< the fingers closed on nothing (object slipped, not there, hand busy)
  kNotHolding,    ///< release with an empty hand
};

std::string to_string(StepStatus s);

class World {
 public:
  virtual ~World() = default;
  /// The executor commits to a plan (first plan, a branch, a replan): the
  /// actions it is about to run. Simulations time their faults on the first.
  virtual void on_plan(const std::vector<tamp::SolvedAction>& actions) { (void)actions; }
  /// Called before each action starts.
  virtual void begin_action(const tamp::SolvedAction& action) { (void)action; }
  /// Moves the robot to `q`, a small step from where it is, taking `dt` seconds.
  virtual StepStatus move_to(const Eigen::VectorXd& q, double dt) = 0;
  /// Moves the base to `q` (a small step) with `object` sliding along the
  /// floor in front of or behind it, rigidly with the base: a push or a pull.
  /// Default: not supported, the robot does not move (kCollision).
  virtual StepStatus slide_to(const Eigen::VectorXd& q, const std::string& object, double dt) {
    (void)q, (void)object, (void)dt;
    return StepStatus::kCollision;
  }
  /// True if slide_to is supported: the executor's plans push and pull only then.
  virtual bool can_slide() const { return false; }
  /// Closes the gripper on `object` (taking `duration` s).
  virtual StepStatus grasp(const std::string& object, double duration) = 0;
  /// Opens the gripper: the held object stays where it is.
  virtual StepStatus release(double duration) = 0;
  virtual Observation observe() const = 0;
};

// The hand's links (robot_model.hpp) and the grasp test (tamp/plan_check.hpp), shared with the engine.
using robot::touch_links;
using tamp::within_grasp;

}  // namespace ctamp::execution
