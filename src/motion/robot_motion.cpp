#include "ctamp/motion/robot_motion.hpp"

#include <cmath>
#include <stdexcept>

namespace ctamp::motion {

RobotMotion::RobotMotion(std::shared_ptr<const robot::RobotModel> model, robot::PlanningGroups groups,
                         geometry::CollisionWorld world, MotionLimits limits)
    : model_(std::move(model)), groups_(std::move(groups)), world_(std::move(world)), limits_(std::move(limits)) {
  if (!model_) throw std::invalid_argument("RobotMotion: no robot model");
  if (world_.robot_bodies().empty()) {
    world_.set_robot(model_->collision_bodies(), model_->num_links());
    for (const auto& [a, b] : model_->adjacent_links()) world_.disable_self_collision(a, b);
  }
  if (groups_.base_joint >= 0) {
    const robot::Joint& j = model_->joints()[groups_.base_joint];
    for (int k = 0; k < 3; ++k) base_q_.push_back(j.q_index + k);
  }
  arm_q_ = robot::arm_q_indices(*model_, groups_);
  if (!limits_.arm_velocity_override.empty() && limits_.arm_velocity_override.size() != arm_q_.size()) {
    throw std::invalid_argument("RobotMotion: " + std::to_string(limits_.arm_velocity_override.size()) +
                                " arm velocity overrides for " + std::to_string(arm_q_.size()) + " arm joints");
  }
}

void RobotMotion::set_base_bounds(double x_min, double x_max, double y_min, double y_max) {
  x_min_ = x_min;
  x_max_ = x_max;
  y_min_ = y_min;
  y_max_ = y_max;
}

MotionSpace RobotMotion::space(Group g) const {
  MotionSpace m;
  if (g != Group::kArm) {
    if (base_q_.empty()) throw std::invalid_argument("RobotMotion: the robot has no base joint");
    m.has_base = true;
    m.x_min = x_min_;
    m.x_max = x_max_;
    m.y_min = y_min_;
    m.y_max = y_max_;
    m.base_linear_velocity = limits_.base_linear_velocity;
    m.base_angular_velocity = limits_.base_angular_velocity;
  }
  if (g != Group::kBase) {
    const Eigen::VectorXd lo = model_->lower_limits(), hi = model_->upper_limits();
    for (int i : arm_q_) {
      m.joint_lower.push_back(lo[i]);
      m.joint_upper.push_back(hi[i]);
    }
  }
  return m;
}

Eigen::VectorXd RobotMotion::extract(Group g, const Eigen::VectorXd& q) const {
  std::vector<int> idx;
  if (g != Group::kArm) idx.insert(idx.end(), base_q_.begin(), base_q_.end());
  if (g != Group::kBase) idx.insert(idx.end(), arm_q_.begin(), arm_q_.end());
  Eigen::VectorXd s(static_cast<Eigen::Index>(idx.size()));
  for (std::size_t k = 0; k < idx.size(); ++k) s[static_cast<Eigen::Index>(k)] = q[idx[k]];
  return s;
}

Eigen::VectorXd RobotMotion::insert(Group g, const Eigen::VectorXd& sub, Eigen::VectorXd q) const {
  int k = 0;
  if (g != Group::kArm) {
    for (int i : base_q_) q[i] = sub[k++];
  }
  if (g != Group::kBase) {
    for (int i : arm_q_) q[i] = sub[k++];
  }
  return q;
}

bool RobotMotion::valid(const Eigen::VectorXd& q, geometry::CheckMode mode) const { return valid(q, mode, true); }

bool RobotMotion::valid(const Eigen::VectorXd& q, geometry::CheckMode mode, bool check_self) const {
  // One workspace per call keeps this safe to call from planners without shared state.
  thread_local robot::KinematicsData data;
  if (static_cast<int>(data.link_poses.size()) != model_->num_links()) data = model_->make_data();
  robot::forward_kinematics(*model_, q, data);
  return !world_.robot_in_collision(data.link_poses, mode) && (!check_self || !world_.robot_self_collision(data.link_poses));
}

TimingModel RobotMotion::timing(Group g) const {
  TimingModel m;
  if (g != Group::kArm) {
    m = TimingModel::planar_base(limits_.base_linear_velocity, limits_.base_linear_acceleration,
                                 limits_.base_angular_velocity, limits_.base_angular_acceleration);
  }
  if (g != Group::kBase) {
    const Eigen::VectorXd vel = model_->velocity_limits();
    for (std::size_t k = 0; k < arm_q_.size(); ++k) {
      double v = limits_.arm_velocity_override.empty() ? vel[arm_q_[k]] : limits_.arm_velocity_override[k];
      if (!std::isfinite(v) || v <= 0) v = 1.0;  // URDF without a limit: a conservative default
      m.channel_of_dim.push_back(static_cast<int>(m.max_velocity.size()));
      m.angular_dim.push_back(false);
      m.max_velocity.push_back(v);
      m.max_acceleration.push_back(limits_.arm_acceleration_factor * v);
    }
  }
  return m;
}

double RobotMotion::base_lower_bound(const Eigen::VectorXd& q_from, const Eigen::VectorXd& q_to) const {
  const Eigen::VectorXd a = extract(Group::kBase, q_from), b = extract(Group::kBase, q_to);
  return base_motion_lower_bound(a.head<3>(), b.head<3>(), timing(Group::kBase));
}

RobotMotionResult RobotMotion::plan(Group group, const Eigen::VectorXd& q_start, const Eigen::VectorXd& goal,
                                    geometry::CheckMode mode, const MotionQuery& options, const EffortModel& effort,
                                    const MotionContext& context, double contact_step) const {
  if (q_start.size() != model_->nq()) {
    throw std::invalid_argument("RobotMotion::plan: start has " + std::to_string(q_start.size()) +
                                " entries, the robot " + std::to_string(model_->nq()));
  }
  const MotionSpace sp = space(group);
  MotionQuery q = options;
  q.start = extract(group, q_start);
  q.goal = goal;
  // Moving the base alone never changes self collision: check it once, not per state.
  const bool base_only = group == Group::kBase;
  if (base_only && !valid(q_start, mode, true) && valid(q_start, mode, false)) {
    RobotMotionResult bad;
    bad.status = MotionStatus::kInvalidStart;
    bad.effort = std::numeric_limits<double>::infinity();
    return bad;
  }
  const ValidityFn fn = [this, group, &q_start, mode, base_only](const Eigen::VectorXd& sub) {
    return valid(insert(group, sub, q_start), mode, !base_only);
  };
  // The straight line, when it is free, is the shortest path: try it before sampling.
  MotionResult mr;
  if (fn(q.start) && fn(q.goal)) {
    const Eigen::VectorXd d = q.goal - q.start;
    double yaw_wrap = 0.0;
    Eigen::VectorXd step_d = d;
    if (sp.has_base) {
      yaw_wrap = std::remainder(d[2], 2.0 * M_PI);
      step_d[2] = yaw_wrap;
    }
    const int n = std::max(1, static_cast<int>(std::ceil(step_d.norm() / q.resolution)));
    bool free = true;
    for (int k = 1; k < n && free; ++k) {
      Eigen::VectorXd x = q.start + step_d * (static_cast<double>(k) / n);
      free = fn(x);
      ++mr.validity_checks;
    }
    if (free) {
      mr.status = MotionStatus::kExact;
      mr.path = {q.start, q.goal};
    }
  }
  if (!mr.exact()) {
    const std::uint64_t straight_checks = mr.validity_checks;
    mr = plan_motion(sp, fn, q);
    mr.validity_checks += straight_checks;
  }
  RobotMotionResult r;
  r.status = mr.status;
  r.planning_seconds = mr.planning_seconds;
  r.validity_checks = mr.validity_checks;
  r.effort = std::numeric_limits<double>::infinity();
  if (!mr.exact()) return r;
  for (const Eigen::VectorXd& s : mr.path) r.path.push_back(insert(group, s, q_start));
  r.trajectory = time_parameterize(mr.path, timing(group));
  r.effort = effort.motion(r.trajectory, context);
  if (mode == geometry::CheckMode::kStaticOnly) {
    // Sample the path by length so that thin objects are not stepped over.
    double length = 0.0;
    for (std::size_t i = 0; i + 1 < mr.path.size(); ++i) length += (mr.path[i + 1] - mr.path[i]).norm();
    const int steps = std::max(1, static_cast<int>(std::ceil(length / contact_step)));
    // Cumulative lengths map s in [0, 1] onto the waypoints.
    std::vector<double> cum{0.0};
    for (std::size_t i = 0; i + 1 < mr.path.size(); ++i) cum.push_back(cum.back() + (mr.path[i + 1] - mr.path[i]).norm());
    robot::KinematicsData data = model_->make_data();
    auto at = [&](double s, std::vector<geometry::Isometry>& poses) {
      const double target = s * length;
      std::size_t i = 0;
      while (i + 2 < cum.size() && cum[i + 1] < target) ++i;
      const double seg = cum[i + 1] - cum[i];
      const double u = seg > 0 ? (target - cum[i]) / seg : 0.0;
      Eigen::VectorXd sub = mr.path[i];
      if (mr.path.size() > 1) sub += (mr.path[i + 1] - mr.path[i]) * u;
      robot::forward_kinematics(*model_, insert(group, sub, q_start), data);
      poses = data.link_poses;
    };
    r.blocking = world_.movables_along_path(at, steps);
  }
  return r;
}

}  // namespace ctamp::motion
