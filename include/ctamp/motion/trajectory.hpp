#pragma once
/// Time parameterisation of geometric paths: a path of waypoints becomes a
/// trajectory with time stamps under per-channel velocity and acceleration
/// limits. Every segment is a rest-to-rest trapezoidal (or triangular) profile
/// of a common path parameter, so all joints start and stop together and none
/// exceeds its limits. Units: seconds, metres and radians (per second, per second²).

#include <Eigen/Core>
#include <vector>

namespace ctamp::motion {

/// How configuration dimensions map to limited "channels". A channel's
/// displacement is the Euclidean norm of its dimensions' displacements, so a
/// planar base's x and y share one linear-speed channel while its yaw has an
/// angular one; each arm joint is a channel of its own.
struct TimingModel {
  std::vector<int> channel_of_dim;        ///< per dimension: its channel
  std::vector<bool> angular_dim;          ///< per dimension: displacement wrapped to [-pi, pi]
  std::vector<double> max_velocity;       ///< per channel (> 0)
  std::vector<double> max_acceleration;   ///< per channel (> 0)

  /// One channel per dimension.
  static TimingModel per_dimension(const Eigen::VectorXd& velocity, const Eigen::VectorXd& acceleration,
                                   const std::vector<bool>& angular = {});
  /// A planar base (x, y, yaw): a linear channel and an angular one.
  static TimingModel planar_base(double linear_velocity, double linear_acceleration, double angular_velocity,
                                 double angular_acceleration);
  /// Throws std::invalid_argument when sizes disagree or a limit is not positive.
  void check(int dims) const;
};

/// A time-parameterised path.
class Trajectory {
 public:
  Trajectory() = default;
  const std::vector<Eigen::VectorXd>& waypoints() const { return waypoints_; }
  /// Time stamp of each waypoint (s); times()[0] == 0.
  const std::vector<double>& times() const { return times_; }
  /// Total duration (s).
  double duration() const { return times_.empty() ? 0.0 : times_.back(); }
  /// Position at time t (clamped to [0, duration]).
  Eigen::VectorXd position(double t) const;
  /// Velocity at time t.
  Eigen::VectorXd velocity(double t) const;
  /// Per channel displacement of every segment, for effort models.
  const std::vector<Eigen::VectorXd>& channel_displacements() const { return channel_disp_; }

 private:
  friend Trajectory time_parameterize(const std::vector<Eigen::VectorXd>&, const TimingModel&);
  struct Segment {
    double duration = 0, accel_time = 0, peak = 0, accel = 0;  // of the path parameter s in [0, 1]
  };
  double s_at(const Segment& g, double tau) const;
  double sdot_at(const Segment& g, double tau) const;
  std::vector<Eigen::VectorXd> waypoints_;
  std::vector<double> times_;
  std::vector<Segment> segments_;
  std::vector<Eigen::VectorXd> delta_;  // wrapped displacement per segment
  std::vector<Eigen::VectorXd> channel_disp_;
};

/// Parameterises the piecewise-linear path through `waypoints` (at least one).
/// Angular dimensions move the short way round.
Trajectory time_parameterize(const std::vector<Eigen::VectorXd>& waypoints, const TimingModel& model);

/// Duration of a rest-to-rest trapezoidal motion over `distance` with limits v, a (s).
double trapezoid_duration(double distance, double max_velocity, double max_acceleration);

/// The physical lower bound of a base motion: the straight line from (x0, y0, yaw0)
/// to (x1, y1, yaw1) at top speed, every obstacle ignored, rotating while driving.
double base_motion_lower_bound(const Eigen::Vector3d& from, const Eigen::Vector3d& to, const TimingModel& base);

}  // namespace ctamp::motion
