// The arm's inverse reachability map (see the header).

#include "ctamp/robot/reachability.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <numeric>
#include <random>
#include <stdexcept>

#include <Eigen/Geometry>

namespace ctamp::robot {

struct RobotModel::ReachabilityCache {
  struct Item {
    std::vector<int> arm_joints;
    int tool_link = -1, base_joint = -1;
    std::vector<double> fixed;  // the other chain joints' values the map was built with
    std::shared_ptr<const ReachabilityMap> map;
  };
  std::mutex mutex;
  std::vector<Item> items;
};

std::shared_ptr<RobotModel::ReachabilityCache> RobotModel::make_reachability_cache() {
  return std::make_shared<ReachabilityCache>();
}

namespace {

constexpr double kPi = 3.14159265358979323846;

const Joint& checked_base(const RobotModel& model, const PlanningGroups& groups) {
  if (groups.base_joint < 0 || groups.tool_link < 0 || groups.arm_joints.empty()) {
    throw std::invalid_argument("ReachabilityMap: the groups need a planar base joint, an arm and a tool link");
  }
  return model.joints()[groups.base_joint];
}

// Values in `seed` of the joints between the base and the tool that are not
// the arm's: the map holds only for these.
std::vector<double> other_chain_values(const RobotModel& model, const PlanningGroups& groups,
                                       const Eigen::VectorXd& seed) {
  std::vector<double> v;
  for (int link = groups.tool_link; model.links()[link].parent_joint >= 0;) {
    const int ji = model.links()[link].parent_joint;
    const Joint& j = model.joints()[ji];
    if (ji == groups.base_joint) break;
    // A mimic joint follows its source, which may sit off the chain.
    const int src = j.mimic_of >= 0 ? j.mimic_of : ji;
    const bool arm = std::find(groups.arm_joints.begin(), groups.arm_joints.end(), src) != groups.arm_joints.end();
    if (!arm) {
      const Joint& sj = model.joints()[src];
      for (int k = 0; k < sj.nq; ++k) v.push_back(seed[sj.q_index + k]);
    }
    link = j.parent_link;
  }
  return v;
}

}  // namespace

ReachabilityMap::ReachabilityMap(const RobotModel& model, const PlanningGroups& groups, const Eigen::VectorXd& seed,
                                 const Options& options) {
  const Joint& base = checked_base(model, groups);
  if (seed.size() != model.nq()) throw std::invalid_argument("ReachabilityMap: seed has the wrong size");
  const std::vector<int> qi = arm_q_indices(model, groups);
  n_arm_ = static_cast<int>(qi.size());
  std::vector<double> lo(n_arm_), hi(n_arm_);
  for (int c = 0; c < n_arm_; ++c) {
    const Joint& j = model.joints()[groups.arm_joints[c]];
    lo[c] = std::isfinite(j.lower[0]) ? j.lower[0] : -kPi;
    hi[c] = std::isfinite(j.upper[0]) ? j.upper[0] : kPi;
  }
  Eigen::VectorXd q = seed;
  q.segment<3>(base.q_index).setZero();
  KinematicsData data = model.make_data();
  forward_kinematics(model, q, data);
  const Isometry to_joint = (data.link_poses[base.parent_link] * base.origin).inverse();
  std::vector<int> chain;
  for (int link = groups.tool_link; model.links()[link].parent_joint >= 0;) {
    const int ji = model.links()[link].parent_joint;
    if (ji == groups.base_joint) break;
    chain.push_back(ji);
    link = model.joints()[ji].parent_link;
  }
  std::reverse(chain.begin(), chain.end());

  const int n = std::max(0, options.samples);
  std::vector<double> z(n);
  std::vector<Eigen::Vector2d> xy(n);
  std::vector<Eigen::Matrix3d> rot(n);
  std::vector<float> arm(static_cast<std::size_t>(n) * n_arm_);
  std::mt19937_64 rng(options.seed);
  for (int s = 0; s < n; ++s) {
    for (int c = 0; c < n_arm_; ++c) {
      const double v = std::uniform_real_distribution<double>(lo[c], hi[c])(rng);
      // Stored as float: the proposal only seeds IK.
      arm[static_cast<std::size_t>(s) * n_arm_ + c] = static_cast<float>(v);
      q[qi[c]] = static_cast<double>(static_cast<float>(v));
    }
    forward_kinematics_chain(model, q, chain, data);
    const Isometry tool = to_joint * data.link_poses[groups.tool_link];
    z[s] = tool.translation().z();
    xy[s] = tool.translation().head<2>();
    rot[s] = tool.linear();
  }
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return z[a] < z[b]; });
  z_.reserve(n);
  xy_.reserve(n);
  up_.reserve(n);
  rot_.reserve(n);
  arm_.reserve(arm.size());
  for (int s : order) {
    z_.push_back(z[s]);
    xy_.push_back(xy[s]);
    rot_.push_back(rot[s]);
    up_.push_back(rot[s].transpose() * Eigen::Vector3d::UnitZ());
    arm_.insert(arm_.end(), arm.begin() + static_cast<std::ptrdiff_t>(s) * n_arm_,
                arm.begin() + static_cast<std::ptrdiff_t>(s + 1) * n_arm_);
  }
}

std::vector<ReachabilityMap::Proposal> ReachabilityMap::propose(const Isometry& target, double dz,
                                                                double max_tilt) const {
  std::vector<Proposal> out;
  const double tz = target.translation().z();
  const Eigen::Vector3d up = target.linear().transpose() * Eigen::Vector3d::UnitZ();
  const double min_cos = std::cos(max_tilt);
  const auto first = std::lower_bound(z_.begin(), z_.end(), tz - dz);
  const auto last = std::upper_bound(z_.begin(), z_.end(), tz + dz);
  for (auto it = first; it != last; ++it) {
    const int e = static_cast<int>(it - z_.begin());
    if (up_[e].dot(up) < min_cos) continue;
    // The turn about the vertical that best takes the sample's tool frame to
    // the target's (exact when the tilts agree).
    const Eigen::Matrix3d m = target.linear() * rot_[e].transpose();
    const double yaw = std::atan2(m(1, 0) - m(0, 1), m(0, 0) + m(1, 1));
    const Eigen::Vector2d at = target.translation().head<2>() - Eigen::Rotation2Dd(yaw) * xy_[e];
    out.push_back({at.x(), at.y(), yaw, e});
  }
  return out;
}

Eigen::VectorXd ReachabilityMap::arm(int entry) const {
  if (entry < 0 || entry >= size()) throw std::out_of_range("ReachabilityMap::arm: no such entry");
  Eigen::VectorXd a(n_arm_);
  for (int c = 0; c < n_arm_; ++c) a[c] = arm_[static_cast<std::size_t>(entry) * n_arm_ + c];
  return a;
}

std::shared_ptr<const ReachabilityMap> reachability_map(const RobotModel& model, const PlanningGroups& groups,
                                                        const Eigen::VectorXd& seed) {
  checked_base(model, groups);
  if (seed.size() != model.nq()) throw std::invalid_argument("reachability_map: seed has the wrong size");
  const std::vector<double> fixed = other_chain_values(model, groups, seed);
  auto& cache = model.reachability_;
  if (!cache) return std::make_shared<const ReachabilityMap>(model, groups, seed);  // a moved-from model
  std::lock_guard<std::mutex> lock(cache->mutex);
  for (const auto& item : cache->items) {
    if (item.arm_joints == groups.arm_joints && item.tool_link == groups.tool_link &&
        item.base_joint == groups.base_joint && item.fixed == fixed) {
      return item.map;
    }
  }
  // A few arms or torso heights per model at most; beyond that the oldest goes.
  if (cache->items.size() >= 8) cache->items.erase(cache->items.begin());
  auto map = std::make_shared<const ReachabilityMap>(model, groups, seed);
  cache->items.push_back({groups.arm_joints, groups.tool_link, groups.base_joint, fixed, map});
  return map;
}

}  // namespace ctamp::robot
