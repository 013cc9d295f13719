#pragma once
/// The arm's inverse reachability map: tool poses of random arm configurations,
/// relative to the planar base, sampled once per arm. A grasp pose then
/// proposes the base poses (x, y, yaw) that put some sampled tool pose on it,
/// each with the arm configuration that does, an IK seed already near the
/// answer (the technique of Vahrenkamp, Asfour and Dillmann, "Robot placement
/// based on reachability inversion", ICRA 2013). Random bases round an object
/// reach a given grasp rarely (about 1 IK call in 100 succeeded on a board on
/// the floor), and a failed IK call costs all its restarts.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "ctamp/robot/robot_model.hpp"

namespace ctamp::robot {

/// Tool poses of the arm sampled once, relative to the planar base joint, and
/// the base poses that put one of them on a target (see the file comment).
class ReachabilityMap {
 public:
  struct Options {
    int samples = 20000;            ///< random arm configurations
    std::uint64_t seed = 0x5eed;    ///< a property of the arm, not of a run: fixed
  };
  /// Samples `groups`' arm with the other joints as in `seed` (the base joint's
  /// own values do not matter). Arm configurations in self collision are kept:
  /// the caller checks the final configuration anyway.
  ReachabilityMap(const RobotModel& model, const PlanningGroups& groups, const Eigen::VectorXd& seed,
                  const Options& options);
  ReachabilityMap(const RobotModel& model, const PlanningGroups& groups, const Eigen::VectorXd& seed)
      : ReachabilityMap(model, groups, seed, Options{}) {}

  /// A base pose proposed for a tool target, with the arm configuration of the
  /// sample it comes from (arm joints in group order).
  struct Proposal {
    double x = 0, y = 0, yaw = 0;  ///< base joint values (m, m, rad)
    int entry = -1;                ///< the sample it comes from, for arm()
  };
  /// Every sample whose tool height is within `dz` (m) of `target`'s and whose
  /// tilt (the up direction seen from the tool) is within `max_tilt` (rad),
  /// turned about the vertical and moved so that its tool lands on `target`'s
  /// position. `target` is in the frame of the planar joint (its parent link's
  /// frame times its origin), where the base pose (x, y, yaw) is expressed.
  std::vector<Proposal> propose(const Isometry& target, double dz = 0.04, double max_tilt = 0.3) const;
  /// The arm joint values of a sample, in group order (rad or m); throws
  /// std::out_of_range for an entry outside [0, size()).
  Eigen::VectorXd arm(int entry) const;
  /// The number of samples.
  int size() const { return static_cast<int>(z_.size()); }

 private:
  int n_arm_ = 0;
  // Sorted by tool height (z_), so that a target's height band is one range.
  std::vector<double> z_;
  std::vector<Eigen::Vector2d> xy_;     // tool position with the base at the origin
  std::vector<Eigen::Vector3d> up_;     // the vertical in the tool frame
  std::vector<Eigen::Matrix3d> rot_;    // tool orientation with the base at yaw 0
  std::vector<float> arm_;              // n_arm_ values per sample
};

/// The map of `groups` on `model` with the joints outside the arm as in
/// `seed`, built on first use (about 40 ms on a 7-joint arm) and kept with the
/// model: copies of the model share it, and a seed whose other chain joints
/// differ (a raised torso) gets a map of its own.
std::shared_ptr<const ReachabilityMap> reachability_map(const RobotModel& model, const PlanningGroups& groups,
                                                        const Eigen::VectorXd& seed);

}  // namespace ctamp::robot
