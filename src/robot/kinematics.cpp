// Jacobian, damped least squares IK, grasp generation and base-pose sampling.

#include "ctamp/robot/kinematics.hpp"
#include "ctamp/robot/reachability.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace ctamp::robot {

namespace {

constexpr double kPi = 3.14159265358979323846;

bool is_one_dof(Joint::Type t) {
  return t == Joint::Type::kRevolute || t == Joint::Type::kContinuous || t == Joint::Type::kPrismatic;
}

double wrap_angle(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a < 0) a += 2.0 * kPi;
  return a - kPi;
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

void check_groups(const RobotModel& model, const PlanningGroups& groups, const char* where) {
  if (groups.tool_link < 0 || groups.tool_link >= model.num_links() || groups.arm_joints.empty()) {
    throw std::invalid_argument(std::string(where) + ": groups have no arm (use make_groups)");
  }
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

namespace {
// The map's wider tolerance (m, rad): a grasp with no sample even this near is "unsupported".
constexpr double kLooseDz = 0.1, kLooseTilt = 0.6;
// Below this many strict proposals for a grasp, the loose ones join in, after
// every strict one (their key is offset by more than any arm change, in rad).
constexpr std::size_t kFewProposals = 8;
constexpr double kLoosePenalty = 1000.0;
}  // namespace

std::vector<BaseSample> sample_base_poses(const RobotModel& model, const PlanningGroups& groups,
                                          const geometry::CollisionWorld& world, const std::string& object_name,
                                          const Isometry& object_pose, const std::vector<Isometry>& grasps,
                                          const Eigen::VectorXd& seed, std::mt19937_64& rng, int count,
                                          int max_tries, double min_radius, double max_radius, const Termination* stop) {
  check_groups(model, groups, "sample_base_poses");
  if (groups.base_joint < 0) throw std::invalid_argument("sample_base_poses: the groups have no planar base joint");
  if (seed.size() != model.nq()) {
    std::ostringstream os;
    os << "sample_base_poses: seed has size " << seed.size() << " but robot '" << model.name()
       << "' has nq = " << model.nq();
    throw std::invalid_argument(os.str());
  }
  if (!(min_radius >= 0.0 && max_radius >= min_radius)) {
    throw std::invalid_argument("sample_base_poses: need 0 <= min_radius <= max_radius");
  }
  std::vector<BaseSample> out;
  if (count <= 0 || grasps.empty()) return out;

  // The robot drives to the base with the seed's arm, clear of everything,
  // the target too (`around`); at the grasp the arm may touch the target, so
  // the IK answer is checked without it (`w`).
  geometry::CollisionWorld around = world;
  if (around.robot_bodies().empty()) {
    around.set_robot(model.collision_bodies(), model.num_links());
    model.exempt_self_collision(around);
  }
  geometry::CollisionWorld w = around;
  if (!object_name.empty() && w.has_object(object_name)) w.remove_object(object_name);

  const Joint& base = model.joints()[groups.base_joint];
  const int bq = base.q_index;
  KinematicsData data = model.make_data();
  // x, y, yaw are in the planar joint's frame; find where that frame is (it does
  // not depend on the base's own values) and express the object in it.
  Eigen::VectorXd q0 = seed;
  forward_kinematics(model, q0, data);
  const Isometry joint_frame = data.link_poses[base.parent_link] * base.origin;
  const Eigen::Vector3d obj = joint_frame.inverse() * object_pose.translation();

  // A cheap reach bound prunes bases from which IK is hopeless.
  // Targets beyond the sampled reach (plus a margin) are not worth an IK solve.
  double reach = arm_reach(model, groups);
  if (groups.sampled_reach > 0.0) reach = std::min(reach, 1.05 * groups.sampled_reach + 0.02);
  const int arm_root_link = model.joints()[groups.arm_joints.front()].parent_link;
  // The shoulder's height does not depend on where the base stands.
  const double shoulder_z = (joint_frame.inverse() * data.link_poses[arm_root_link].translation()).z();

  IkOptions ik;
  ik.restarts = 2;  // many bases are tried: a failed base is cheaper to replace than to retry
  // The base moves too: from a base a little out of reach (most random ones
  // near the edge of the arm's workspace) IK still converges.
  ik.move_base = true;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> yaw_noise(0.0, 0.25);
  const int ng = static_cast<int>(grasps.size());

  // Bases the reachability map proposes: each puts a sampled tool pose on a
  // grasp, with the arm configuration that does as the IK seed, so IK only
  // corrects the map's tolerances. Postures near the seed's arm first (the
  // arm goes out to the grasp and back from it: a random posture cost up to
  // 2 s more each way than one near tucked), the order jittered by `rng` (a
  // caller asking again gets other bases, not the same ones); three attempts
  // in four while they last, the fourth (and all once they run out) from the
  // annulus below, which needs no map.
  struct Proposed {
    ReachabilityMap::Proposal p;
    int grasp;
    double key;  // largest arm joint change from the seed (rad or m), plus the jitter
    bool loose;  // from the wider tolerance: IK moves the base to make up the difference
  };
  std::vector<Proposed> proposed;
  const std::vector<int> arm_qi = arm_q_indices(model, groups);
  std::vector<char> wraps(arm_qi.size(), 0);
  for (std::size_t c = 0; c < arm_qi.size(); ++c) {
    wraps[c] = model.joints()[groups.arm_joints[c]].type == Joint::Type::kContinuous;
  }
  // The largest arm joint change from the seed, a continuous joint the short way round.
  auto arm_change = [&](auto&& value_of) {
    double m = 0.0;
    for (std::size_t c = 0; c < arm_qi.size(); ++c) {
      const double d = value_of(c) - seed[arm_qi[c]];
      m = std::max(m, std::abs(wraps[c] ? std::remainder(d, 2.0 * kPi) : d));
    }
    return m;
  };
  const auto map = reachability_map(model, groups, seed);
  // Grasps with no sample even near them (a side grasp below the arm's lowest
  // reach) get the annulus samples' IK only one attempt in eight (always, if
  // no grasp has any): most IK calls there failed on them, each after all its
  // restarts, yet a sliver of the workspace the map's samples miss may hold them.
  std::vector<char> supported(ng, 0);
  std::uniform_real_distribution<double> jitter(0.0, 0.3);
  for (int g = 0; g < ng; ++g) {
    const Isometry target = joint_frame.inverse() * (object_pose * grasps[g]);
    const auto loose = map->propose(target, kLooseDz, kLooseTilt);
    supported[g] = !loose.empty();
    auto add = [&](const std::vector<ReachabilityMap::Proposal>& ps, bool is_loose) {
      std::size_t added = 0;
      for (const auto& p : ps) {
        const double r = std::hypot(p.x - obj.x(), p.y - obj.y());
        if (r < min_radius || r > max_radius) continue;
        const Eigen::VectorXd a = map->arm(p.entry);
        const double change = arm_change([&](std::size_t c) { return a[static_cast<Eigen::Index>(c)]; });
        proposed.push_back({p, g, change + jitter(rng) + (is_loose ? kLoosePenalty : 0.0), is_loose});
        ++added;
      }
      return added;
    };
    const auto strict = map->propose(target);
    // Near the edge of the workspace (a board on the floor) few samples fall
    // within the strict tolerance and the annulus; the wider tolerance's seeds
    // are still far better than the annulus' random bases, and whole-body IK
    // closes the gap.
    if (add(strict, false) < kFewProposals) {
      std::vector<char> taken(static_cast<std::size_t>(map->size()), 0);
      for (const auto& p : strict) taken[static_cast<std::size_t>(p.entry)] = 1;
      std::vector<ReachabilityMap::Proposal> extra;
      for (const auto& p : loose) {
        if (!taken[static_cast<std::size_t>(p.entry)]) extra.push_back(p);
      }
      add(extra, true);
    }
  }
  std::sort(proposed.begin(), proposed.end(), [](const Proposed& a, const Proposed& b) { return a.key < b.key; });
  const bool none_supported = std::none_of(supported.begin(), supported.end(), [](char c) { return c != 0; });
  std::size_t next_proposed = 0;
  IkOptions ik_near;
  ik_near.restarts = 0;  // a seed near the answer either converges or the base is not worth retrying
  IkOptions ik_loose = ik_near;
  ik_loose.move_base = true;
  // Whole-body IK moved the base with the arm: is it still in the annulus, and
  // clear there with the seed's arm (the robot drives there with it)?
  auto moved_base_ok = [&](const Eigen::VectorXd& sol) {
    const double r_sol = std::hypot(sol[bq] - obj.x(), sol[bq + 1] - obj.y());
    if (r_sol < min_radius || r_sol > max_radius) return false;
    Eigen::VectorXd tucked = seed;
    tucked.segment<3>(bq) = sol.segment<3>(bq);
    forward_kinematics(model, tucked, data);
    return !around.robot_in_collision(data.link_poses, geometry::CheckMode::kAll);
  };
  for (int attempt = 0; attempt < max_tries && static_cast<int>(out.size()) < count; ++attempt) {
    if (stop && stop->should_stop()) break;  // the caller's budget or a cancellation
    if (attempt % 4 != 3 && next_proposed < proposed.size()) {
      // The next proposal whose base is clear with the seed's arm (a few
      // microseconds each, not an attempt: most stand in whatever holds the
      // object).
      Eigen::VectorXd q = seed;
      bool clear = false;
      while (!clear && next_proposed < proposed.size()) {
        const ReachabilityMap::Proposal& p = proposed[next_proposed++].p;
        // Neighbouring samples propose near-copies of a base already taken.
        const bool copy = std::any_of(out.begin(), out.end(), [&](const BaseSample& b) {
          return std::hypot(b.x - p.x, b.y - p.y) < 0.05 && std::abs(std::remainder(b.yaw - p.yaw, 2.0 * kPi)) < 0.1;
        });
        if (copy) continue;
        q[bq] = p.x;
        q[bq + 1] = p.y;
        q[bq + 2] = wrap_angle(p.yaw);
        forward_kinematics(model, q, data);
        clear = !around.robot_in_collision(data.link_poses, geometry::CheckMode::kAll);
      }
      if (!clear) continue;
      const Proposed& pr = proposed[next_proposed - 1];
      const Eigen::VectorXd a = map->arm(pr.p.entry);
      for (std::size_t c = 0; c < arm_qi.size(); ++c) q[arm_qi[c]] = a[static_cast<Eigen::Index>(c)];
      std::optional<Eigen::VectorXd> sol =
          solve_ik(model, groups, object_pose * grasps[pr.grasp], q, rng, pr.loose ? ik_loose : ik_near);
      if (!sol) continue;
      if (pr.loose) {
        if (!moved_base_ok(*sol)) continue;
        q.segment<3>(bq) = sol->segment<3>(bq);
      }
      // The map's posture is a random one; from the seed's arm, at the base now
      // known to reach, IK often lands nearer the seed (a shorter arm motion
      // there and back). The nearer of the two that is collision free, by the
      // largest joint change.
      Eigen::VectorXd from_seed = seed;
      from_seed.segment<3>(bq) = q.segment<3>(bq);
      const auto alt = solve_ik(model, groups, object_pose * grasps[pr.grasp], from_seed, rng, ik_near);
      auto change = [&](const Eigen::VectorXd& v) { return arm_change([&](std::size_t c) { return v[arm_qi[c]]; }); };
      auto free = [&](const Eigen::VectorXd& v) {
        forward_kinematics(model, v, data);
        return !w.robot_collides(data.link_poses, geometry::CheckMode::kAll, true);
      };
      std::optional<Eigen::VectorXd> chosen;
      const Eigen::VectorXd* answers[] = {&*sol, alt ? &*alt : nullptr};
      for (const Eigen::VectorXd* c : answers) {
        if (c && (!chosen || change(*c) < change(*chosen)) && free(*c)) chosen = *c;
      }
      if (!chosen) continue;
      sol = chosen;
      BaseSample s;
      s.x = q[bq];
      s.y = q[bq + 1];
      s.yaw = q[bq + 2];
      s.q = *sol;
      s.grasp = pr.grasp;
      out.push_back(std::move(s));
      continue;
    }
    // Uniform over the annulus' area, not its radius.
    const double r = std::sqrt(min_radius * min_radius + unit(rng) * (max_radius * max_radius - min_radius * min_radius));
    const double theta = 2.0 * kPi * unit(rng);
    double x = obj.x() + r * std::cos(theta);
    double y = obj.y() + r * std::sin(theta);
    // Of these (one attempt in four while the map's proposals last, then all),
    // three in four stand behind a side grasp, along its approach, near the
    // arm's reach: a grasp that reaches into a niche or between objects is
    // met from a narrow window, which uniform samples over the annulus rarely hit.
    int directed = -1;
    const int annulus_attempt = next_proposed < proposed.size() ? attempt / 4 : attempt;
    if (annulus_attempt % 4 != 0) {
      const int g = std::uniform_int_distribution<int>(0, ng - 1)(rng);
      const Isometry tool = joint_frame.inverse() * (object_pose * grasps[g]);
      const Eigen::Vector3d approach = tool.linear().col(2);
      const double dz = tool.translation().z() - shoulder_z;
      if (approach.head<2>().norm() > 0.5 && std::abs(dz) < reach) {
        directed = g;
        const Eigen::Vector2d dir = approach.head<2>().normalized(), side(-dir.y(), dir.x());
        const double horizontal = std::sqrt(reach * reach - dz * dz);
        const double lateral = 0.25 * (2.0 * unit(rng) - 1.0);
        // From a random distance, backed off until the robot is clear: near a
        // table this stands at its edge, as close to the object as it can.
        double back = horizontal * (0.3 + 0.6 * unit(rng));
        for (; back < horizontal; back += 0.03) {
          const Eigen::Vector2d b = tool.translation().head<2>() - dir * back + side * lateral;
          Eigen::VectorXd probe = seed;
          probe[bq] = b.x();
          probe[bq + 1] = b.y();
          probe[bq + 2] = std::atan2(obj.y() - b.y(), obj.x() - b.x());
          forward_kinematics(model, probe, data);
          if (!around.robot_in_collision(data.link_poses, geometry::CheckMode::kAll)) break;
        }
        const Eigen::Vector2d b = tool.translation().head<2>() - dir * back + side * lateral;
        // The caller's annulus still holds (its bounds prune on it).
        const double r_b = (b - obj.head<2>()).norm();
        if (r_b >= min_radius && r_b <= max_radius) {
          x = b.x();
          y = b.y();
        } else {
          directed = -1;
        }
      }
    }
    const double yaw = wrap_angle(std::atan2(obj.y() - y, obj.x() - x) + yaw_noise(rng));
    Eigen::VectorXd q = seed;
    q[bq] = x;
    q[bq + 1] = y;
    q[bq + 2] = yaw;
    forward_kinematics(model, q, data);
    // Unreachable by driving (the arm keeps the seed's posture on the way):
    // about two IK calls in five in a cluttered corridor, each costing more
    // than this check. Standing on the target itself counts: near a board in a
    // doorway most samples did, and every caller then dropped them.
    if (around.robot_in_collision(data.link_poses, geometry::CheckMode::kAll)) continue;
    const Eigen::Vector3d shoulder = data.link_poses[arm_root_link].translation();
    const int start = directed >= 0 ? directed : std::uniform_int_distribution<int>(0, ng - 1)(rng);
    for (int k = 0; k < ng; ++k) {
      const int gi = (start + k) % ng;
      const Isometry target = object_pose * grasps[gi];
      if (!supported[gi] && !none_supported && attempt % 8 != 7) continue;
      // The base may move by the IK's slack: so may the reach.
      if ((target.translation() - shoulder).norm() > reach + std::hypot(ik.base_slack, ik.base_slack)) continue;
      std::optional<Eigen::VectorXd> sol = solve_ik(model, groups, target, q, rng, ik);
      if (!sol) continue;
      if (!moved_base_ok(*sol)) continue;
      forward_kinematics(model, *sol, data);
      if (w.robot_in_collision(data.link_poses, geometry::CheckMode::kAll)) continue;
      if (w.robot_self_collision(data.link_poses)) continue;
      BaseSample s;
      s.x = (*sol)[bq];
      s.y = (*sol)[bq + 1];
      s.yaw = (*sol)[bq + 2];
      s.q = *sol;
      s.grasp = gi;
      out.push_back(std::move(s));
      break;
    }
  }
  return out;
}

}  // namespace ctamp::robot
