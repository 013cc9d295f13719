// Jacobian, damped least squares IK and grasp generation (base-pose sampling: base_poses.cpp).

#include "ctamp/robot/kinematics.hpp"

#include "kinematics_detail.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace ctamp::robot {

namespace {

using detail::check_groups;
using detail::kPi;
using detail::wrap_angle;

bool is_one_dof(Joint::Type t) {
  return t == Joint::Type::kRevolute || t == Joint::Type::kContinuous || t == Joint::Type::kPrismatic;
}

/// Position error, then rotation error as the angle-axis vector of R_target R^T (world frame).
Eigen::Matrix<double, 6, 1> pose_error(const Isometry& target, const Isometry& current) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = target.translation() - current.translation();
  const Eigen::AngleAxisd aa(target.linear() * current.linear().transpose());
  e.tail<3>() = aa.axis() * aa.angle();
  if (!e.tail<3>().allFinite()) e.tail<3>().setZero();
  return e;
}

Isometry make_frame(const Eigen::Vector3d& position, const Eigen::Vector3d& approach, const Eigen::Vector3d& closing) {
  Isometry t = Isometry::Identity();
  const Eigen::Vector3d z = approach.normalized();
  const Eigen::Vector3d y = closing.normalized();
  t.linear().col(0) = y.cross(z);
  t.linear().col(1) = y;
  t.linear().col(2) = z;
  t.translation() = position;
  return t;
}

}  // namespace

Eigen::MatrixXd tool_jacobian(const RobotModel& model, const PlanningGroups& groups, const KinematicsData& data) {
  check_groups(model, groups, "tool_jacobian");
  const int n = static_cast<int>(groups.arm_joints.size());
  Eigen::MatrixXd jac = Eigen::MatrixXd::Zero(6, n);
  const std::vector<Joint>& joints = model.joints();
  const Eigen::Vector3d tip = data.link_poses[groups.tool_link].translation();
  // Walk up from the tool: every 1-dof joint on the chain adds to the column of the
  // arm joint that drives it (itself, or the source of a mimic).
  int link = groups.tool_link;
  while (true) {
    const int ji = model.links()[link].parent_joint;
    if (ji < 0) break;
    const Joint& j = joints[ji];
    if (is_one_dof(j.type)) {
      const int src = j.mimic_of >= 0 ? j.mimic_of : ji;
      const double gain = j.mimic_of >= 0 ? j.mimic_multiplier : 1.0;
      int col = -1;
      for (int c = 0; c < n; ++c) {
        if (groups.arm_joints[c] == src) col = c;
      }
      if (col >= 0) {
        // The child link frame is the joint frame after its motion; the axis is fixed in it.
        const Isometry& frame = data.link_poses[j.child_link];
        const Eigen::Vector3d a = frame.linear() * j.axis;
        if (j.type == Joint::Type::kPrismatic) {
          jac.block<3, 1>(0, col) += gain * a;
        } else {
          jac.block<3, 1>(0, col) += gain * a.cross(tip - frame.translation());
          jac.block<3, 1>(3, col) += gain * a;
        }
      }
    }
    link = j.parent_link;
  }
  return jac;
}

namespace {

void check_ik_arguments(const RobotModel& model, const PlanningGroups& groups, const Eigen::VectorXd& seed,
                        const IkOptions& options) {
  check_groups(model, groups, "solve_ik");
  if (seed.size() != model.nq()) {
    std::ostringstream os;
    os << "solve_ik: seed has size " << seed.size() << " but robot '" << model.name() << "' has nq = " << model.nq();
    throw std::invalid_argument(os.str());
  }
  if (options.move_base && groups.base_joint < 0) {
    throw std::invalid_argument("solve_ik: move_base needs a planar base joint in the groups");
  }
  if (options.move_base && !(options.base_slack >= 0.0 && options.yaw_slack >= 0.0)) {
    throw std::invalid_argument("solve_ik: base_slack and yaw_slack must be >= 0");
  }
}

// One solve_ik call: the variables it moves (the arm joints, with move_base
// the base's x, y and yaw too), their bounds, and the chain of joints they move.
class IkSolver {
 public:
  IkSolver(const RobotModel& model, const PlanningGroups& groups, const Isometry& target, const Eigen::VectorXd& seed,
           const IkOptions& options)
      : model_(model), groups_(groups), target_(target), options_(options), data_(model.make_data()) {
    qi_ = arm_q_indices(model, groups);
    n_arm_ = static_cast<int>(qi_.size());
    base_ = options.move_base ? &model.joints()[groups.base_joint] : nullptr;
    if (base_) {
      for (int k = 0; k < 3; ++k) qi_.push_back(base_->q_index + k);
    }
    n_ = static_cast<int>(qi_.size());
    set_bounds(seed);
    set_chain();
    forward_kinematics(model, seed, data_);
  }

  // Levenberg-Marquardt from `q` (clamped to the bounds first); true when it converged, `q` the answer.
  bool attempt(Eigen::VectorXd& q);
  // A restart's start: `seed` with the arm joints drawn at random within their limits.
  void randomise_arm(Eigen::VectorXd& q, std::mt19937_64& rng) const {
    for (int c = 0; c < n_arm_; ++c) {
      // Unbounded joints are drawn over one turn.
      const double a = std::isfinite(lo_[c]) ? lo_[c] : -kPi;
      const double b = std::isfinite(hi_[c]) ? hi_[c] : kPi;
      q[qi_[c]] = std::uniform_real_distribution<double>(a, b)(rng);
    }
  }
  // The yaw was bounded round the seed's, not wrapped: wrapped on the way out.
  Eigen::VectorXd done(Eigen::VectorXd& q) const {
    if (base_) q[base_->q_index + 2] = wrap_angle(q[base_->q_index + 2]);
    return q;
  }

 private:
  void set_bounds(const Eigen::VectorXd& seed) {
    lo_.resize(n_);
    hi_.resize(n_);
    wraps_.resize(n_);
    for (int c = 0; c < n_arm_; ++c) {
      const Joint& j = model_.joints()[groups_.arm_joints[c]];
      lo_[c] = j.lower[0];
      hi_[c] = j.upper[0];
      wraps_[c] = j.type == Joint::Type::kContinuous;
    }
    for (int c = n_arm_; c < n_; ++c) {
      const double slack = c == n_arm_ + 2 ? options_.yaw_slack : options_.base_slack;
      lo_[c] = seed[qi_[c]] - slack;
      hi_[c] = seed[qi_[c]] + slack;
      wraps_[c] = false;  // the yaw too: bounded round the seed's
    }
  }
  // Only the joints from the first arm joint to the tool move: the attempts
  // update those links alone, on top of one full pass at the seed.
  void set_chain() {
    for (int link = groups_.tool_link; model_.links()[link].parent_joint >= 0;) {
      const int ji = model_.links()[link].parent_joint;
      chain_.push_back(ji);
      link = model_.joints()[ji].parent_link;
    }
    std::reverse(chain_.begin(), chain_.end());
    auto moves = [&](int ji) {
      const Joint& j = model_.joints()[ji];
      const int src = j.mimic_of >= 0 ? j.mimic_of : ji;
      return std::find(groups_.arm_joints.begin(), groups_.arm_joints.end(), src) != groups_.arm_joints.end();
    };
    const auto first = base_ ? std::find(chain_.begin(), chain_.end(), groups_.base_joint)
                             : std::find_if(chain_.begin(), chain_.end(), moves);
    chain_.erase(chain_.begin(), first);
  }
  void fk(const Eigen::VectorXd& v) { forward_kinematics_chain(model_, v, chain_, data_); }
  void clamp(Eigen::VectorXd& v) const {
    for (int c = 0; c < n_; ++c) v[qi_[c]] = wraps_[c] ? wrap_angle(v[qi_[c]]) : std::clamp(v[qi_[c]], lo_[c], hi_[c]);
  }
  bool converged(const Eigen::Matrix<double, 6, 1>& e) const {
    return e.head<3>().norm() <= options_.position_tolerance && e.tail<3>().norm() <= options_.orientation_tolerance;
  }
  Eigen::Matrix<double, 6, 1> error() const { return pose_error(target_, data_.link_poses[groups_.tool_link]); }
  // The Jacobian of the tool over the variables, at the current forward kinematics.
  Eigen::MatrixXd jacobian() const {
    Eigen::MatrixXd jac(6, n_);
    jac.leftCols(n_arm_) = tool_jacobian(model_, groups_, data_);
    if (base_) {
      // x and y move the tool along the joint frame's axes; the yaw turns it
      // about the vertical through the base.
      const Eigen::Matrix3d r = (data_.link_poses[base_->parent_link] * base_->origin).linear();
      const Eigen::Vector3d lever =
          data_.link_poses[groups_.tool_link].translation() - data_.link_poses[base_->child_link].translation();
      jac.col(n_arm_) << r.col(0), Eigen::Vector3d::Zero();
      jac.col(n_arm_ + 1) << r.col(1), Eigen::Vector3d::Zero();
      jac.col(n_arm_ + 2) << r.col(2).cross(lever), r.col(2);
    }
    return jac;
  }

  const RobotModel& model_;
  const PlanningGroups& groups_;
  const Isometry& target_;
  const IkOptions& options_;
  KinematicsData data_;
  std::vector<int> qi_;
  int n_arm_ = 0, n_ = 0;
  const Joint* base_ = nullptr;
  std::vector<double> lo_, hi_;
  std::vector<bool> wraps_;
  std::vector<int> chain_;
};

// Levenberg-Marquardt style damping: `damping` is the starting value; it shrinks
// after a step that lowers the error (fast convergence near the goal, where a
// fixed damping only slows the last digits) and grows after one that does not
// (the step is undone), which keeps the step safe near singularities and limits.
bool IkSolver::attempt(Eigen::VectorXd& q) {
  // Steps are capped so that one iteration far from the goal cannot fling the arm
  // across its range (DLS steps grow near singularities).
  constexpr double kMaxStep = 0.4;  // rad or m per joint per iteration
  clamp(q);
  fk(q);
  Eigen::Matrix<double, 6, 1> e = error();
  double lambda = std::max(options_.damping, 1e-6);
  Eigen::VectorXd trial = q;
  // An attempt that stops making progress is abandoned early: from a bad
  // start LM creeps along a limit for its whole budget, and a restart from a
  // fresh random configuration is the cheaper way out.
  double checkpoint = e.squaredNorm();
  for (int it = 0; it < options_.max_iterations; ++it) {
    if (converged(e)) return true;
    if (it > 0 && it % 25 == 0) {
      if (e.squaredNorm() > 0.5 * checkpoint) break;
      checkpoint = e.squaredNorm();
    }
    const Eigen::MatrixXd jac = jacobian();
    Eigen::Matrix<double, 6, 6> a = jac * jac.transpose();
    a.diagonal().array() += lambda * lambda;
    Eigen::VectorXd dq = jac.transpose() * a.ldlt().solve(e);
    const double biggest = dq.cwiseAbs().maxCoeff();
    if (biggest > kMaxStep) dq *= kMaxStep / biggest;
    trial = q;
    for (int c = 0; c < n_; ++c) trial[qi_[c]] += dq[c];
    clamp(trial);
    fk(trial);
    const Eigen::Matrix<double, 6, 1> e_new = error();
    if (e_new.squaredNorm() < e.squaredNorm()) {
      q = trial;
      e = e_new;
      lambda = std::max(lambda * 0.5, 1e-6);
    } else {
      lambda *= 4.0;
      if (lambda > 1e3) break;  // no descent direction left within the limits: restart
      fk(q);
    }
  }
  return converged(e);
}

}  // namespace

std::optional<Eigen::VectorXd> solve_ik(const RobotModel& model, const PlanningGroups& groups,
                                        const Isometry& target, const Eigen::VectorXd& seed, std::mt19937_64& rng,
                                        const IkOptions& options) {
  check_ik_arguments(model, groups, seed, options);
  IkSolver solver(model, groups, target, seed, options);
  Eigen::VectorXd q = seed;
  if (solver.attempt(q)) return solver.done(q);
  for (int r = 0; r < options.restarts; ++r) {
    q = seed;
    solver.randomise_arm(q, rng);
    if (solver.attempt(q)) return solver.done(q);
  }
  return std::nullopt;
}

std::vector<Isometry> grasps_for(const geometry::Shape& object, const GraspOptions& options) {
  std::vector<Isometry> grasps;
  const Eigen::Vector3d ez = Eigen::Vector3d::UnitZ();
  switch (object.type) {
    case geometry::Shape::Type::kBox: {
      const Eigen::Vector3d h = object.box_size / 2.0;
      if (options.side) {
        // Vertical faces +x, -x, +y, -y. The fingers close across the face, along
        // its horizontal edge, so the face's width is what must fit.
        for (int axis = 0; axis < 2; ++axis) {
          const int across = 1 - axis;
          if (object.box_size[across] > options.max_width) continue;
          for (double sign : {1.0, -1.0}) {
            Eigen::Vector3d n = Eigen::Vector3d::Zero();
            n[axis] = sign;
            Eigen::Vector3d closing = Eigen::Vector3d::Zero();
            closing[across] = 1.0;
            const Eigen::Vector3d p = n * (h[axis] + options.standoff);
            // Both roll angles about the approach axis: same contact, different arm poses.
            grasps.push_back(make_frame(p, -n, closing));
            grasps.push_back(make_frame(p, -n, -closing));
          }
        }
      }
      if (options.top) {
        const Eigen::Vector3d p = ez * (h.z() + options.standoff);
        for (int across = 0; across < 2; ++across) {
          if (object.box_size[across] > options.max_width) continue;
          Eigen::Vector3d closing = Eigen::Vector3d::Zero();
          closing[across] = 1.0;
          grasps.push_back(make_frame(p, -ez, closing));
          grasps.push_back(make_frame(p, -ez, -closing));
        }
      }
      break;
    }
    case geometry::Shape::Type::kCylinder: {
      if (2.0 * object.radius > options.max_width || options.samples_around <= 0) break;
      const int k = options.samples_around;
      if (options.side) {
        for (int i = 0; i < k; ++i) {
          const double t = 2.0 * kPi * i / k;
          const Eigen::Vector3d n(std::cos(t), std::sin(t), 0.0);
          const Eigen::Vector3d tangent(-std::sin(t), std::cos(t), 0.0);
          grasps.push_back(make_frame(n * (object.radius + options.standoff), -n, tangent));
        }
      }
      if (options.top) {
        const Eigen::Vector3d p = ez * (object.length / 2.0 + options.standoff);
        for (int i = 0; i < k; ++i) {
          const double t = 2.0 * kPi * i / k;
          grasps.push_back(make_frame(p, -ez, Eigen::Vector3d(std::cos(t), std::sin(t), 0.0)));
        }
      }
      break;
    }
    case geometry::Shape::Type::kSphere:
      throw geometry::GeometryError("grasps_for: sphere objects are not supported yet (only boxes and cylinders)");
    case geometry::Shape::Type::kMesh:
      throw geometry::GeometryError(
          "grasps_for: mesh objects" + (object.mesh ? " ('" + object.mesh->source + "')" : std::string()) +
          " are not supported yet (only boxes and cylinders)");
  }
  return grasps;
}

double arm_reach(const RobotModel& model, const PlanningGroups& groups) {
  check_groups(model, groups, "arm_reach");
  double reach = 0.0;
  int link = groups.tool_link;
  const int first_parent = model.joints()[groups.arm_joints.front()].parent_link;
  while (link != first_parent && model.links()[link].parent_joint >= 0) {
    const Joint& j = model.joints()[model.links()[link].parent_joint];
    reach += j.origin.translation().norm();
    if (j.type == Joint::Type::kPrismatic) reach += std::max(std::abs(j.lower[0]), std::abs(j.upper[0]));
    link = j.parent_link;
  }
  return reach + 0.05;  // slack for rounding in the bound
}

}  // namespace ctamp::robot
