// RobotModel queries, forward kinematics and planning groups. Everything here is
// index based: FK is one pass over joint_order with no maps, strings or
// std::function, because planners call it millions of times (and a naive version
// was 100x slower in Debug, see design/deps.md).

#include <algorithm>
#include <cmath>
#include <random>
#include <limits>
#include <sstream>

#include "ctamp/robot/robot_model.hpp"

namespace ctamp::robot {

namespace {

bool is_one_dof(Joint::Type t) {
  return t == Joint::Type::kRevolute || t == Joint::Type::kContinuous || t == Joint::Type::kPrismatic;
}

const char* type_name(Joint::Type t) {
  switch (t) {
    case Joint::Type::kFixed: return "fixed";
    case Joint::Type::kRevolute: return "revolute";
    case Joint::Type::kContinuous: return "continuous";
    case Joint::Type::kPrismatic: return "prismatic";
    case Joint::Type::kPlanar: return "planar";
    case Joint::Type::kFloating: return "floating";
  }
  return "unknown";
}

void check_size(const RobotModel& model, const Eigen::VectorXd& q, const char* where) {
  if (q.size() != model.nq()) {
    std::ostringstream os;
    os << where << ": configuration has size " << q.size() << " but robot '" << model.name() << "' has nq = "
       << model.nq();
    throw std::invalid_argument(os.str());
  }
}

}  // namespace

std::shared_ptr<const RobotModel> RobotModel::with_frame(const std::string& name, const std::string& parent_link,
                                                         const Isometry& origin) const {
  const int parent = link_index(parent_link);
  if (parent < 0) throw RobotModelError("no link '" + parent_link + "' in the robot '" + name_ + "'");
  if (link_index(name) >= 0) throw RobotModelError("the robot '" + name_ + "' already has a link '" + name + "'");
  std::shared_ptr<RobotModel> m(new RobotModel(*this));
  // Its own caches: the proofs and maps are per model, and this one has a link more.
  m->self_collision_ = make_self_collision_cache();
  m->reachability_ = make_reachability_cache();
  Joint j;
  j.name = name + "_joint";
  while (joint_index(j.name) >= 0) j.name = "ctamp_" + j.name;
  j.parent_link = parent;
  j.child_link = num_links();
  j.origin = origin;
  Link l;
  l.name = name;
  l.parent_joint = num_joints();
  m->links_.push_back(std::move(l));
  m->joints_.push_back(std::move(j));
  // Appended last: its parent link is posed by an earlier joint.
  m->joint_order_.push_back(num_joints());
  return m;
}

int RobotModel::link_index(const std::string& name) const {
  for (std::size_t i = 0; i < links_.size(); ++i) {
    if (links_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int RobotModel::joint_index(const std::string& name) const {
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    if (joints_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

Eigen::VectorXd RobotModel::neutral() const {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(nq_);
  for (const Joint& j : joints_) {
    for (int k = 0; k < j.nq; ++k) q[j.q_index + k] = std::clamp(0.0, j.lower[k], j.upper[k]);
  }
  return q;
}

Eigen::VectorXd RobotModel::lower_limits() const {
  Eigen::VectorXd v(nq_);
  for (const Joint& j : joints_) {
    for (int k = 0; k < j.nq; ++k) v[j.q_index + k] = j.lower[k];
  }
  return v;
}

Eigen::VectorXd RobotModel::upper_limits() const {
  Eigen::VectorXd v(nq_);
  for (const Joint& j : joints_) {
    for (int k = 0; k < j.nq; ++k) v[j.q_index + k] = j.upper[k];
  }
  return v;
}

Eigen::VectorXd RobotModel::velocity_limits() const {
  Eigen::VectorXd v(nq_);
  for (const Joint& j : joints_) {
    for (int k = 0; k < j.nq; ++k) v[j.q_index + k] = j.max_velocity[k];
  }
  return v;
}

bool RobotModel::within_limits(const Eigen::VectorXd& q, double tolerance) const {
  check_size(*this, q, "RobotModel::within_limits");
  for (const Joint& j : joints_) {
    for (int k = 0; k < j.nq; ++k) {
      const double v = q[j.q_index + k];
      // Written so that NaN fails.
      if (!(v >= j.lower[k] - tolerance && v <= j.upper[k] + tolerance)) return false;
    }
  }
  return true;
}

std::vector<geometry::RobotBody> RobotModel::collision_bodies() const {
  std::vector<geometry::RobotBody> bodies;
  for (std::size_t li = 0; li < links_.size(); ++li) {
    const Link& l = links_[li];
    for (std::size_t c = 0; c < l.collisions.size(); ++c) {
      geometry::RobotBody b;
      b.link = static_cast<int>(li);
      b.shape = l.collisions[c].first;
      b.origin = l.collisions[c].second;
      b.name = l.name + "/collision[" + std::to_string(c) + "]";
      bodies.push_back(std::move(b));
    }
  }
  return bodies;
}

std::vector<std::pair<int, int>> RobotModel::adjacent_links() const {
  std::vector<std::pair<int, int>> pairs;
  pairs.reserve(joints_.size());
  for (const Joint& j : joints_) pairs.emplace_back(j.parent_link, j.child_link);
  // Links welded together by fixed joints never move relative to each other:
  // checking them would only ever repeat the answer of the first check.
  std::vector<int> group(links_.size());
  for (std::size_t l = 0; l < links_.size(); ++l) group[l] = static_cast<int>(l);
  auto find = [&](int l) {
    while (group[static_cast<std::size_t>(l)] != l) l = group[static_cast<std::size_t>(l)] = group[static_cast<std::size_t>(group[static_cast<std::size_t>(l)])];
    return l;
  };
  for (const Joint& j : joints_) {
    if (j.type == Joint::Type::kFixed) group[static_cast<std::size_t>(find(j.child_link))] = find(j.parent_link);
  }
  for (int a = 0; a < static_cast<int>(links_.size()); ++a) {
    for (int b = a + 1; b < static_cast<int>(links_.size()); ++b) {
      if (find(a) == find(b)) pairs.emplace_back(a, b);
    }
  }
  return pairs;
}

KinematicsData RobotModel::make_data() const {
  KinematicsData d;
  d.link_poses.assign(links_.size(), Isometry::Identity());
  d.joint_values.assign(joints_.size(), 0.0);
  return d;
}

namespace {
// Places joint `ji`'s child link from its parent link's pose in data.
void apply_joint(const std::vector<Joint>& joints, int ji, const Eigen::VectorXd& q, KinematicsData& data) {
  const Joint& j = joints[ji];
  Isometry t = data.link_poses[j.parent_link] * j.origin;
  switch (j.type) {
    case Joint::Type::kFixed:
      break;
    case Joint::Type::kRevolute:
    case Joint::Type::kContinuous:
    case Joint::Type::kPrismatic: {
      const double v = j.mimic_of >= 0 ? j.mimic_multiplier * q[joints[j.mimic_of].q_index] + j.mimic_offset
                                       : q[j.q_index];
      data.joint_values[ji] = v;
      if (j.type == Joint::Type::kPrismatic) {
        t.translation() += t.linear() * (j.axis * v);
      } else {
        t.linear() = t.linear() * Eigen::AngleAxisd(v, j.axis).toRotationMatrix();
      }
      break;
    }
    case Joint::Type::kPlanar: {
      const int i = j.q_index;
      t.translation() += t.linear() * Eigen::Vector3d(q[i], q[i + 1], 0.0);
      t.linear() = t.linear() * Eigen::AngleAxisd(q[i + 2], Eigen::Vector3d::UnitZ()).toRotationMatrix();
      break;
    }
    case Joint::Type::kFloating: {
      const int i = j.q_index;
      t.translation() += t.linear() * Eigen::Vector3d(q[i], q[i + 1], q[i + 2]);
      // URDF rpy convention: R = Rz(yaw) Ry(pitch) Rx(roll).
      const Eigen::Matrix3d r = (Eigen::AngleAxisd(q[i + 5], Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(q[i + 4], Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(q[i + 3], Eigen::Vector3d::UnitX()))
                                    .toRotationMatrix();
      t.linear() = t.linear() * r;
      break;
    }
  }
  data.link_poses[j.child_link] = t;
}
}  // namespace

void forward_kinematics(const RobotModel& model, const Eigen::VectorXd& q, KinematicsData& data) {
  check_size(model, q, "forward_kinematics");
  const std::vector<Joint>& joints = model.joints();
  if (data.link_poses.size() != static_cast<std::size_t>(model.num_links())) {
    data.link_poses.assign(model.num_links(), Isometry::Identity());
  }
  if (data.joint_values.size() != joints.size()) data.joint_values.assign(joints.size(), 0.0);
  const std::vector<int>& order = model.joint_order();
  // The root is the only link without a parent joint; it sits at the world origin.
  if (!order.empty()) {
    data.link_poses[joints[order.front()].parent_link].setIdentity();
  } else if (!data.link_poses.empty()) {
    data.link_poses[0].setIdentity();
  }
  for (int ji : order) apply_joint(joints, ji, q, data);
}

void forward_kinematics_chain(const RobotModel& model, const Eigen::VectorXd& q, const std::vector<int>& chain,
                              KinematicsData& data) {
  const std::vector<Joint>& joints = model.joints();
  for (int ji : chain) apply_joint(joints, ji, q, data);
}

PlanningGroups make_groups(const RobotModel& model, const std::string& arm_root_link, const std::string& tool_link,
                           const std::vector<std::string>& gripper_joints) {
  const std::string who = "robot '" + model.name() + "': make_groups: ";
  PlanningGroups g;
  const std::vector<Joint>& joints = model.joints();
  for (int ji : model.joint_order()) {
    if (joints[ji].type == Joint::Type::kPlanar) {
      g.base_joint = ji;
      break;
    }
  }
  const int root = model.link_index(arm_root_link);
  if (root < 0) throw RobotModelError(who + "arm root link '" + arm_root_link + "' is not a link of the robot");
  const int tool = model.link_index(tool_link);
  if (tool < 0) throw RobotModelError(who + "tool link '" + tool_link + "' is not a link of the robot");
  g.tool_link = tool;

  // Walk up from the tool: the chain is the path to the root link, if it is an ancestor.
  std::vector<int> chain;
  int link = tool;
  while (link != root) {
    const int ji = model.links()[link].parent_joint;
    if (ji < 0) {
      throw RobotModelError(who + "arm root link '" + arm_root_link + "' is not an ancestor of tool link '" +
                            tool_link + "'");
    }
    chain.push_back(ji);
    link = joints[ji].parent_link;
  }
  for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
    const Joint& j = joints[*it];
    if (j.type == Joint::Type::kPlanar || j.type == Joint::Type::kFloating) {
      throw RobotModelError(who + "the chain from '" + arm_root_link + "' to '" + tool_link + "' crosses " +
                            type_name(j.type) + " joint '" + j.name + "': the arm may hold only 1-dof joints");
    }
    if (is_one_dof(j.type) && j.mimic_of < 0) g.arm_joints.push_back(*it);
  }
  if (g.arm_joints.empty()) {
    throw RobotModelError(who + "no active joint between arm root link '" + arm_root_link + "' and tool link '" +
                          tool_link + "'");
  }
  for (const std::string& name : gripper_joints) {
    const int ji = model.joint_index(name);
    if (ji < 0) throw RobotModelError(who + "gripper joint '" + name + "' is not a joint of the robot");
    const Joint& j = joints[ji];
    if (j.mimic_of >= 0) {
      throw RobotModelError(who + "gripper joint '" + name + "' mimics '" + joints[j.mimic_of].name +
                            "': list the joint it follows");
    }
    if (!is_one_dof(j.type)) {
      throw RobotModelError(who + "gripper joint '" + name + "' is " + type_name(j.type) + ", not a 1-dof joint");
    }
    g.gripper_joints.push_back(ji);
    // Fingers open towards the upper limit (the usual URDF convention: 0 = closed).
    g.gripper_open.push_back(j.upper[0]);
    g.gripper_closed.push_back(j.lower[0]);
  }
  // The arm's reach, sampled once here rather than at every base-pose sampling:
  // the farthest tool position from the arm's root over random configurations
  // (a fixed seed: the same model always gets the same figure).
  if (!g.arm_joints.empty()) {
    std::mt19937_64 rng(0x5eed);
    KinematicsData data = model.make_data();
    Eigen::VectorXd q = model.neutral();
    const int root = joints[static_cast<std::size_t>(g.arm_joints.front())].parent_link;
    for (int k = 0; k < 2000; ++k) {
      for (int ji : g.arm_joints) {
        const Joint& j = joints[static_cast<std::size_t>(ji)];
        const double lo = std::isfinite(j.lower[0]) ? j.lower[0] : -M_PI, hi = std::isfinite(j.upper[0]) ? j.upper[0] : M_PI;
        q[j.q_index] = std::uniform_real_distribution<double>(lo, hi)(rng);
      }
      forward_kinematics(model, q, data);
      g.sampled_reach = std::max(g.sampled_reach, (data.link_poses[static_cast<std::size_t>(g.tool_link)].translation() -
                                                   data.link_poses[static_cast<std::size_t>(root)].translation()).norm());
    }
  }
  return g;
}

std::vector<int> touch_links(const RobotModel& model, const PlanningGroups& groups) {
  if (groups.tool_link < 0) return {};
  std::vector<int> out{groups.tool_link};
  if (groups.arm_joints.empty()) return out;
  const auto& joints = model.joints();
  const auto& links = model.links();
  const int hand_root = joints[static_cast<std::size_t>(groups.arm_joints.back())].child_link;
  auto below = [&](int link, int root) {  // link is root or hangs under it
    for (int l = link; l >= 0;) {
      if (l == root) return true;
      const int pj = links[static_cast<std::size_t>(l)].parent_joint;
      l = pj < 0 ? -1 : joints[static_cast<std::size_t>(pj)].parent_link;
    }
    return false;
  };
  auto add = [&](int l) {
    if (std::find(out.begin(), out.end(), l) == out.end()) out.push_back(l);
  };
  // The gripper's joints and those that mimic them (a camera's pan below the
  // wrist is not the hand).
  auto gripper = [&](int ji) {
    for (int k = ji; k >= 0; k = joints[static_cast<std::size_t>(k)].mimic_of) {
      if (std::find(groups.gripper_joints.begin(), groups.gripper_joints.end(), k) != groups.gripper_joints.end()) return true;
      if (joints[static_cast<std::size_t>(k)].mimic_of == k) break;
    }
    return false;
  };
  bool moving = false;
  for (std::size_t ji = 0; ji < joints.size(); ++ji) {
    const Joint& j = joints[ji];
    if (!gripper(static_cast<int>(ji)) || !below(j.parent_link, hand_root)) continue;
    moving = true;
    add(j.parent_link);
    for (int l = 0; l < model.num_links(); ++l)
      if (below(l, j.child_link)) add(l);
  }
  const int tool_joint = links[static_cast<std::size_t>(groups.tool_link)].parent_joint;
  if (!moving && tool_joint >= 0 && joints[static_cast<std::size_t>(tool_joint)].type == Joint::Type::kFixed) {
    add(joints[static_cast<std::size_t>(tool_joint)].parent_link);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<int> arm_q_indices(const RobotModel& model, const PlanningGroups& groups) {
  std::vector<int> idx;
  idx.reserve(groups.arm_joints.size());
  for (int ji : groups.arm_joints) idx.push_back(model.joints()[ji].q_index);
  return idx;
}

}  // namespace ctamp::robot
