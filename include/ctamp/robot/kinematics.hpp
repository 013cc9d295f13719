#pragma once
/// Inverse kinematics of the arm's tool frame, grasps for boxes and cylinders,
/// and sampling of base poses from which an object can be grasped.

#include <optional>
#include <random>
#include <vector>

#include "ctamp/core/termination.hpp"
#include "ctamp/robot/robot_model.hpp"

namespace ctamp::robot {

/// The 6 x n geometric Jacobian (linear rows first, world frame) of the tool link
/// with respect to the arm joints of `groups`, at the configuration in `data`
/// (forward_kinematics must have been called).
Eigen::MatrixXd tool_jacobian(const RobotModel& model, const PlanningGroups& groups, const KinematicsData& data);

/// Options of the damped least squares IK.
struct IkOptions {
  double position_tolerance = 1e-4;    ///< m
  double orientation_tolerance = 1e-3; ///< rad
  int max_iterations = 200;            ///< per attempt
  int restarts = 20;                   ///< random restarts after the seeded attempt
  double damping = 0.05;
  /// Whole-body IK: the planar base joint moves too, within `base_slack` of
  /// the seed's base along x and along y and within `yaw_slack` of its yaw, so
  /// a base that stands a little off reach still converges; restarts keep the
  /// seed's base. Needs groups.base_joint; negative slacks are refused.
  bool move_base = false;
  double base_slack = 0.2;  ///< m, per axis
  double yaw_slack = 0.5;   ///< rad
};

/// Moves only the arm joints of `seed` (and the base, with
/// IkOptions::move_base) so that the tool link reaches `target` (world frame),
/// within joint limits. The first attempt starts at the seed,
/// restarts from random arm configurations drawn from `rng`. Returns the full
/// configuration, or nothing when no attempt converged: never a wrong answer.
std::optional<Eigen::VectorXd> solve_ik(const RobotModel& model, const PlanningGroups& groups,
                                        const Isometry& target, const Eigen::VectorXd& seed, std::mt19937_64& rng,
                                        const IkOptions& options = {});

/// Options of grasp generation.
struct GraspOptions {
  bool side = true;             ///< approach horizontally
  bool top = true;              ///< approach from above
  int samples_around = 8;       ///< side grasps around a cylinder's axis (a continuous family, sampled)
  double standoff = 0.0;        ///< extra distance between the tool frame and the surface (m)
  double max_width = 0.10;      ///< widest the gripper opens (m); wider faces are not grasped
};

/// Tool poses relative to the object frame for a box or cylinder (z up). The tool
/// frame's z axis is the approach direction and its y axis the closing direction.
/// Throws geometry::GeometryError for spheres and meshes (not supported yet).
std::vector<Isometry> grasps_for(const geometry::Shape& object, const GraspOptions& options = {});

/// An upper bound (m) on the distance from the arm's root link (the parent of
/// its first joint) to the tool: the chain's joint offsets plus prismatic
/// travel. Targets farther from the root than this are out of reach.
double arm_reach(const RobotModel& model, const PlanningGroups& groups);

/// Samples base poses (x, y, yaw) around `object_pose` from which some grasp of
/// `grasps` (object frame) is reachable by IK and the whole robot is collision
/// free in `world` (all objects except `object_name` itself, which the hand may touch). Returns up to
/// `count` base poses with the arm configuration found for each. The robot
/// drives to a base with its arm as in `seed`, so a base where that
/// configuration collides with anything, `object_name` included, is skipped
/// before any IK. Bases come mostly from the arm's reachability map
/// (reachability.hpp), postures near the seed's arm first (where fewer than 8
/// match a grasp within the map's tolerance, those within a wider one, 0.1 m
/// and 0.6 rad, follow, solved by whole-body IK); the others from
/// the annulus [min_radius, max_radius] (m) round the object, where whole-body
/// IK may move the base by up to 0.2 m per axis and 0.5 rad (the result stays
/// in the annulus). Grasps no map sample comes near get few of those tries.
struct BaseSample {
  double x = 0, y = 0, yaw = 0;
  Eigen::VectorXd q;     ///< full configuration (base and arm)
  int grasp = -1;        ///< index into grasps
};
std::vector<BaseSample> sample_base_poses(const RobotModel& model, const PlanningGroups& groups,
                                          const geometry::CollisionWorld& world, const std::string& object_name,
                                          const Isometry& object_pose, const std::vector<Isometry>& grasps,
                                          const Eigen::VectorXd& seed, std::mt19937_64& rng, int count,
                                          int max_tries = 400, double min_radius = 0.3, double max_radius = 1.2,
                                          const Termination* stop = nullptr);

}  // namespace ctamp::robot
