#pragma once
/// Checking a refined plan against a world it was not planned in: the
/// executor's look-ahead (can the rest of the plan run in the world as now
/// seen?) and a replan's reuse of KTree edges (is an edge refined in an
/// earlier solve still valid?) ask the same question, here.

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "ctamp/io/world_builder.hpp"
#include "ctamp/motion/robot_motion.hpp"
#include "ctamp/tamp/solver.hpp"

namespace ctamp::tamp {

/// True when a tool frame at `tool` can close the fingers on an object of
/// `shape` at `pose`: the tool point lies within the object's box grown by `margin` (m).
bool within_grasp(const geometry::Isometry& tool, const geometry::Shape& shape, const geometry::Isometry& pose,
                  double margin = 0.04);

/// Configurations from `a` (exclusive) to `b` (inclusive), no two further
/// apart than `step` in the base position (m), the base yaw or any joint (rad).
std::vector<Eigen::VectorXd> densify(const Eigen::VectorXd& a, const Eigen::VectorXd& b, double step);

/// Where a check of a plan starts and how finely it looks.
struct PlanCheck {
  std::size_t begin = 0;          ///< the first action checked
  std::size_t end = 0;            ///< one past the last
  std::size_t next_waypoint = 1;  ///< of the first action's path: the one the robot heads for
  double step = 0.05;             ///< m (base) and rad (joints) between checked configurations
};

/// Whether `actions[check.begin, check.end)` can run from `q` in `rm`'s world
/// (its objects where the plan starts, `held` attached to the tool): every
/// motion collision free, checked every `step`, allowing what the planner
/// allowed (the approach to a pick and the retreat from a place may touch that
/// object, a slide its own); each pick finds its object under the tool, each
/// place has something to release. "" when it can, else what stops it
/// ("action 3 (move-base) would collide with box2"). The world's poses follow
/// the plan (picks attach, places detach, slides move their object).
std::string plan_conflict(const io::LoadedScene& scene, motion::RobotMotion& rm, std::string held, Eigen::VectorXd q,
                          const std::vector<SolvedAction>& actions, const PlanCheck& check);

/// Called for each motion of a replayed plan: its index, the motion layer in
/// the world as the plan has it there (the contacts the planner allowed
/// removed), and the robot's configuration, which it leaves where the motion
/// ends. A non-empty answer stops the replay and is its answer.
using MotionVisit = std::function<std::string(std::size_t, const motion::RobotMotion&, Eigen::VectorXd&)>;

/// The walk of plan_conflict with `visit` at each motion: picks attach, places
/// detach, slides move their object, each pick checked to find its object
/// under the tool. `actions` may be changed by `visit` at the index it is given.
std::string replay_plan(const io::LoadedScene& scene, motion::RobotMotion& rm, std::string held, Eigen::VectorXd q,
                        const std::vector<SolvedAction>& actions, const PlanCheck& check, const MotionVisit& visit);

}  // namespace ctamp::tamp
