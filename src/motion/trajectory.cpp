#include "ctamp/motion/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace ctamp::motion {

namespace {
double wrap(double a) {
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a < 0) a += 2.0 * M_PI;
  return a - M_PI;
}
}  // namespace

TimingModel TimingModel::per_dimension(const Eigen::VectorXd& velocity, const Eigen::VectorXd& acceleration,
                                       const std::vector<bool>& angular) {
  TimingModel m;
  const int n = static_cast<int>(velocity.size());
  for (int i = 0; i < n; ++i) {
    m.channel_of_dim.push_back(i);
    m.angular_dim.push_back(i < static_cast<int>(angular.size()) && angular[i]);
    m.max_velocity.push_back(velocity[i]);
    m.max_acceleration.push_back(i < acceleration.size() ? acceleration[i] : 0.0);
  }
  return m;
}

TimingModel TimingModel::planar_base(double lv, double la, double av, double aa) {
  TimingModel m;
  m.channel_of_dim = {0, 0, 1};
  m.angular_dim = {false, false, true};
  m.max_velocity = {lv, av};
  m.max_acceleration = {la, aa};
  return m;
}

void TimingModel::check(int dims) const {
  if (static_cast<int>(channel_of_dim.size()) != dims || static_cast<int>(angular_dim.size()) != dims) {
    throw std::invalid_argument("timing model has " + std::to_string(channel_of_dim.size()) +
                                " dimensions, the path has " + std::to_string(dims));
  }
  if (max_velocity.size() != max_acceleration.size()) {
    throw std::invalid_argument("timing model: velocity and acceleration limits differ in number");
  }
  for (int c : channel_of_dim) {
    if (c < 0 || c >= static_cast<int>(max_velocity.size())) {
      throw std::invalid_argument("timing model: channel " + std::to_string(c) + " has no limits");
    }
  }
  for (std::size_t c = 0; c < max_velocity.size(); ++c) {
    if (!(max_velocity[c] > 0) || !(max_acceleration[c] > 0)) {
      throw std::invalid_argument("timing model: channel " + std::to_string(c) +
                                  " needs positive velocity and acceleration limits");
    }
  }
}

double trapezoid_duration(double distance, double v, double a) {
  distance = std::fabs(distance);
  if (distance == 0.0) return 0.0;
  if (v * v / a >= distance) return 2.0 * std::sqrt(distance / a);  // never reaches top speed
  return distance / v + v / a;
}

double base_motion_lower_bound(const Eigen::Vector3d& from, const Eigen::Vector3d& to, const TimingModel& base) {
  return time_parameterize({from, to}, base).duration();
}

Trajectory time_parameterize(const std::vector<Eigen::VectorXd>& waypoints, const TimingModel& model) {
  if (waypoints.empty()) throw std::invalid_argument("time_parameterize: a path needs at least one waypoint");
  const int dims = static_cast<int>(waypoints.front().size());
  model.check(dims);
  const int channels = static_cast<int>(model.max_velocity.size());
  Trajectory t;
  t.waypoints_ = waypoints;
  t.times_.push_back(0.0);
  for (std::size_t i = 0; i + 1 < waypoints.size(); ++i) {
    if (waypoints[i + 1].size() != dims) throw std::invalid_argument("time_parameterize: waypoints differ in size");
    Eigen::VectorXd d = waypoints[i + 1] - waypoints[i];
    for (int k = 0; k < dims; ++k) {
      if (model.angular_dim[k]) d[k] = wrap(d[k]);
    }
    Eigen::VectorXd disp = Eigen::VectorXd::Zero(channels);
    for (int k = 0; k < dims; ++k) disp[model.channel_of_dim[k]] += d[k] * d[k];
    disp = disp.cwiseSqrt();
    // The common path parameter s in [0, 1] moves every channel by s * disp_c:
    // its limits are the tightest ratio over channels.
    double v = std::numeric_limits<double>::infinity(), a = v;
    for (int c = 0; c < channels; ++c) {
      if (disp[c] <= 0) continue;
      v = std::min(v, model.max_velocity[c] / disp[c]);
      a = std::min(a, model.max_acceleration[c] / disp[c]);
    }
    Trajectory::Segment g;
    if (std::isfinite(v)) {
      if (v * v / a >= 1.0) {
        g.accel_time = std::sqrt(1.0 / a);
        g.duration = 2.0 * g.accel_time;
        g.peak = a * g.accel_time;
      } else {
        g.accel_time = v / a;
        g.duration = 1.0 / v + v / a;
        g.peak = v;
      }
      g.accel = a;
    }
    t.segments_.push_back(g);
    t.delta_.push_back(d);
    t.channel_disp_.push_back(disp);
    t.times_.push_back(t.times_.back() + g.duration);
  }
  return t;
}

double Trajectory::s_at(const Segment& g, double tau) const {
  if (g.duration <= 0) return 1.0;
  tau = std::clamp(tau, 0.0, g.duration);
  const double ta = g.accel_time;
  if (tau < ta) return 0.5 * g.accel * tau * tau;
  if (tau < g.duration - ta) return 0.5 * g.accel * ta * ta + g.peak * (tau - ta);
  const double r = g.duration - tau;
  return 1.0 - 0.5 * g.accel * r * r;
}

double Trajectory::sdot_at(const Segment& g, double tau) const {
  if (g.duration <= 0) return 0.0;
  tau = std::clamp(tau, 0.0, g.duration);
  if (tau < g.accel_time) return g.accel * tau;
  if (tau < g.duration - g.accel_time) return g.peak;
  return g.accel * (g.duration - tau);
}

Eigen::VectorXd Trajectory::position(double t) const {
  if (waypoints_.empty()) return {};
  if (segments_.empty() || t <= 0) return waypoints_.front();
  if (t >= duration()) return waypoints_.back();
  const std::size_t i = static_cast<std::size_t>(std::upper_bound(times_.begin(), times_.end(), t) - times_.begin()) - 1;
  return waypoints_[i] + delta_[i] * s_at(segments_[i], t - times_[i]);
}

Eigen::VectorXd Trajectory::velocity(double t) const {
  if (waypoints_.empty()) return {};
  if (segments_.empty() || t <= 0 || t >= duration()) return Eigen::VectorXd::Zero(waypoints_.front().size());
  const std::size_t i = static_cast<std::size_t>(std::upper_bound(times_.begin(), times_.end(), t) - times_.begin()) - 1;
  return delta_[i] * sdot_at(segments_[i], t - times_[i]);
}

}  // namespace ctamp::motion
