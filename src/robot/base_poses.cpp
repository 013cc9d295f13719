// Base-pose sampling: bases from which IK reaches a grasp of an object, the
// robot collision free there and on the way in (the reachability map's
// proposals first, then samples round the object).

#include "ctamp/robot/kinematics.hpp"
#include "ctamp/robot/reachability.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

#include "kinematics_detail.hpp"

namespace ctamp::robot {

namespace {

using detail::check_groups;
using detail::kPi;
using detail::wrap_angle;

// The map's wider tolerance (m, rad): a grasp with no sample even this near is "unsupported".
constexpr double kLooseDz = 0.1, kLooseTilt = 0.6;
// Below this many strict proposals for a grasp, the loose ones join in, after
// every strict one (their key is offset by more than any arm change, in rad).
constexpr std::size_t kFewProposals = 8;
constexpr double kLoosePenalty = 1000.0;

void check_sampling_arguments(const RobotModel& model, const PlanningGroups& groups, const Eigen::VectorXd& seed,
                              double min_radius, double max_radius) {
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
}

// One sample_base_poses call: its worlds, frames and bounds, the map's
// proposals in the order they are tried, and one method per kind of attempt.
class BaseSampler {
 public:
  BaseSampler(const RobotModel& model, const PlanningGroups& groups, const geometry::CollisionWorld& world,
              const std::string& object_name, const Isometry& object_pose, const std::vector<Isometry>& grasps,
              const Eigen::VectorXd& seed, std::mt19937_64& rng, double min_radius, double max_radius)
      : model_(model), groups_(groups), object_pose_(object_pose), grasps_(grasps), seed_(seed), rng_(rng),
        min_radius_(min_radius), max_radius_(max_radius), ng_(static_cast<int>(grasps.size())) {
    make_worlds(world, object_name);
    locate_frames();
    ik_.restarts = 2;  // many bases are tried: a failed base is cheaper to replace than to retry
    // The base moves too: from a base a little out of reach (most random ones
    // near the edge of the arm's workspace) IK still converges.
    ik_.move_base = true;
    arm_qi_ = arm_q_indices(model, groups);
    wraps_.assign(arm_qi_.size(), 0);
    for (std::size_t c = 0; c < arm_qi_.size(); ++c) {
      wraps_[c] = model.joints()[groups.arm_joints[c]].type == Joint::Type::kContinuous;
    }
    map_ = reachability_map(model, groups, seed);
    propose_from_map();
    ik_near_.restarts = 0;  // a seed near the answer either converges or the base is not worth retrying
    ik_loose_ = ik_near_;
    ik_loose_.move_base = true;
  }

  // One try (the attempt-th); a base found is appended to `out`. Three
  // attempts in four take the map's next proposal while they last, the fourth
  // (and all once they run out) a base from the annulus, which needs no map.
  void attempt(int attempt, std::vector<BaseSample>& out) {
    if (attempt % 4 != 3 && next_proposed_ < proposed_.size()) {
      try_proposal(out);
    } else {
      try_annulus(attempt, out);
    }
  }

 private:
  // Bases the reachability map proposes: each puts a sampled tool pose on a
  // grasp, with the arm configuration that does as the IK seed, so IK only
  // corrects the map's tolerances. Postures near the seed's arm first (the
  // arm goes out to the grasp and back from it: a random posture cost up to
  // 2 s more each way than one near tucked), the order jittered by `rng` (a
  // caller asking again gets other bases, not the same ones).
  struct Proposed {
    ReachabilityMap::Proposal p;
    int grasp;
    double key;  // largest arm joint change from the seed (rad or m), plus the jitter
    bool loose;  // from the wider tolerance: IK moves the base to make up the difference
  };

  void make_worlds(const geometry::CollisionWorld& world, const std::string& object_name);
  void locate_frames();
  void propose_from_map();
  std::size_t add_proposals(const std::vector<ReachabilityMap::Proposal>& ps, int g, bool is_loose,
                            std::uniform_real_distribution<double>& jitter);
  // The largest arm joint change from the seed, a continuous joint the short way round.
  template <class F>
  double arm_change(F&& value_of) const {
    double m = 0.0;
    for (std::size_t c = 0; c < arm_qi_.size(); ++c) {
      const double d = value_of(c) - seed_[arm_qi_[c]];
      m = std::max(m, std::abs(wraps_[c] ? std::remainder(d, 2.0 * kPi) : d));
    }
    return m;
  }
  bool moved_base_ok(const Eigen::VectorXd& sol);
  void try_proposal(std::vector<BaseSample>& out);
  bool next_clear_proposal(Eigen::VectorXd& q, const std::vector<BaseSample>& out);
  std::optional<Eigen::VectorXd> nearer_answer(const Eigen::VectorXd& sol, const Eigen::VectorXd& q, int grasp);
  void try_annulus(int attempt, std::vector<BaseSample>& out);
  int annulus_base(int attempt, double& x, double& y);
  bool behind_grasp(int g, double& x, double& y);
  void try_grasps(const Eigen::VectorXd& q, int start, int attempt, std::vector<BaseSample>& out);

  const RobotModel& model_;
  const PlanningGroups& groups_;
  const Isometry& object_pose_;
  const std::vector<Isometry>& grasps_;
  const Eigen::VectorXd& seed_;
  std::mt19937_64& rng_;
  const double min_radius_, max_radius_;
  const int ng_;
  // The robot drives with the seed's arm in `around_` (the target too); `w_` is without the target.
  geometry::CollisionWorld around_, w_;
  int bq_ = 0;  // the base joint's first q index (x, y, yaw)
  KinematicsData data_;
  Isometry joint_frame_ = Isometry::Identity();
  Eigen::Vector3d obj_ = Eigen::Vector3d::Zero();  // the object in the base joint's frame
  double reach_ = 0.0, shoulder_z_ = 0.0;
  int arm_root_link_ = -1;
  IkOptions ik_, ik_near_, ik_loose_;
  std::uniform_real_distribution<double> unit_{0.0, 1.0};
  std::normal_distribution<double> yaw_noise_{0.0, 0.25};
  std::vector<int> arm_qi_;
  std::vector<char> wraps_;
  std::shared_ptr<const ReachabilityMap> map_;
  std::vector<Proposed> proposed_;
  std::size_t next_proposed_ = 0;
  std::vector<char> supported_;
  bool none_supported_ = false;
};

// The robot drives to the base with the seed's arm, clear of everything,
// the target too (`around`); at the grasp the arm may touch the target, so
// the IK answer is checked without it (`w`).
void BaseSampler::make_worlds(const geometry::CollisionWorld& world, const std::string& object_name) {
  around_ = world;
  if (around_.robot_bodies().empty()) {
    around_.set_robot(model_.collision_bodies(), model_.num_links());
    model_.exempt_self_collision(around_);
  }
  w_ = around_;
  if (!object_name.empty() && w_.has_object(object_name)) w_.remove_object(object_name);
}

void BaseSampler::locate_frames() {
  const Joint& base = model_.joints()[groups_.base_joint];
  bq_ = base.q_index;
  data_ = model_.make_data();
  // x, y, yaw are in the planar joint's frame; find where that frame is (it does
  // not depend on the base's own values) and express the object in it.
  Eigen::VectorXd q0 = seed_;
  forward_kinematics(model_, q0, data_);
  joint_frame_ = data_.link_poses[base.parent_link] * base.origin;
  obj_ = joint_frame_.inverse() * object_pose_.translation();
  // A cheap reach bound prunes bases from which IK is hopeless.
  // Targets beyond the sampled reach (plus a margin) are not worth an IK solve.
  reach_ = arm_reach(model_, groups_);
  if (groups_.sampled_reach > 0.0) reach_ = std::min(reach_, 1.05 * groups_.sampled_reach + 0.02);
  arm_root_link_ = model_.joints()[groups_.arm_joints.front()].parent_link;
  // The shoulder's height does not depend on where the base stands.
  shoulder_z_ = (joint_frame_.inverse() * data_.link_poses[arm_root_link_].translation()).z();
}

// Grasps with no sample even near them (a side grasp below the arm's lowest
// reach) get the annulus samples' IK only one attempt in eight (always, if
// no grasp has any): most IK calls there failed on them, each after all its
// restarts, yet a sliver of the workspace the map's samples miss may hold them.
void BaseSampler::propose_from_map() {
  supported_.assign(static_cast<std::size_t>(ng_), 0);
  std::uniform_real_distribution<double> jitter(0.0, 0.3);
  for (int g = 0; g < ng_; ++g) {
    const Isometry target = joint_frame_.inverse() * (object_pose_ * grasps_[g]);
    const auto loose = map_->propose(target, kLooseDz, kLooseTilt);
    supported_[g] = !loose.empty();
    const auto strict = map_->propose(target);
    // Near the edge of the workspace (a board on the floor) few samples fall
    // within the strict tolerance and the annulus; the wider tolerance's seeds
    // are still far better than the annulus' random bases, and whole-body IK
    // closes the gap.
    if (add_proposals(strict, g, false, jitter) < kFewProposals) {
      std::vector<char> taken(static_cast<std::size_t>(map_->size()), 0);
      for (const auto& p : strict) taken[static_cast<std::size_t>(p.entry)] = 1;
      std::vector<ReachabilityMap::Proposal> extra;
      for (const auto& p : loose) {
        if (!taken[static_cast<std::size_t>(p.entry)]) extra.push_back(p);
      }
      add_proposals(extra, g, true, jitter);
    }
  }
  std::sort(proposed_.begin(), proposed_.end(), [](const Proposed& a, const Proposed& b) { return a.key < b.key; });
  none_supported_ = std::none_of(supported_.begin(), supported_.end(), [](char c) { return c != 0; });
}

// The proposals of `ps` for grasp `g` whose base lies in the annulus; how many.
std::size_t BaseSampler::add_proposals(const std::vector<ReachabilityMap::Proposal>& ps, int g, bool is_loose,
                                       std::uniform_real_distribution<double>& jitter) {
  std::size_t added = 0;
  for (const auto& p : ps) {
    const double r = std::hypot(p.x - obj_.x(), p.y - obj_.y());
    if (r < min_radius_ || r > max_radius_) continue;
    const Eigen::VectorXd a = map_->arm(p.entry);
    const double change = arm_change([&](std::size_t c) { return a[static_cast<Eigen::Index>(c)]; });
    proposed_.push_back({p, g, change + jitter(rng_) + (is_loose ? kLoosePenalty : 0.0), is_loose});
    ++added;
  }
  return added;
}

// Whole-body IK moved the base with the arm: is it still in the annulus, and
// clear there with the seed's arm (the robot drives there with it)?
bool BaseSampler::moved_base_ok(const Eigen::VectorXd& sol) {
  const double r_sol = std::hypot(sol[bq_] - obj_.x(), sol[bq_ + 1] - obj_.y());
  if (r_sol < min_radius_ || r_sol > max_radius_) return false;
  Eigen::VectorXd tucked = seed_;
  tucked.segment<3>(bq_) = sol.segment<3>(bq_);
  forward_kinematics(model_, tucked, data_);
  return !around_.robot_in_collision(data_.link_poses, geometry::CheckMode::kAll);
}

void BaseSampler::try_proposal(std::vector<BaseSample>& out) {
  Eigen::VectorXd q = seed_;
  if (!next_clear_proposal(q, out)) return;
  const Proposed& pr = proposed_[next_proposed_ - 1];
  const Eigen::VectorXd a = map_->arm(pr.p.entry);
  for (std::size_t c = 0; c < arm_qi_.size(); ++c) q[arm_qi_[c]] = a[static_cast<Eigen::Index>(c)];
  std::optional<Eigen::VectorXd> sol =
      solve_ik(model_, groups_, object_pose_ * grasps_[pr.grasp], q, rng_, pr.loose ? ik_loose_ : ik_near_);
  if (!sol) return;
  if (pr.loose) {
    if (!moved_base_ok(*sol)) return;
    q.segment<3>(bq_) = sol->segment<3>(bq_);
  }
  std::optional<Eigen::VectorXd> chosen = nearer_answer(*sol, q, pr.grasp);
  if (!chosen) return;
  sol = chosen;
  BaseSample s;
  s.x = q[bq_];
  s.y = q[bq_ + 1];
  s.yaw = q[bq_ + 2];
  s.q = *sol;
  s.grasp = pr.grasp;
  out.push_back(std::move(s));
}

// The next proposal whose base is clear with the seed's arm (a few
// microseconds each, not an attempt: most stand in whatever holds the
// object), its base into `q`; false when none is left.
bool BaseSampler::next_clear_proposal(Eigen::VectorXd& q, const std::vector<BaseSample>& out) {
  bool clear = false;
  while (!clear && next_proposed_ < proposed_.size()) {
    const ReachabilityMap::Proposal& p = proposed_[next_proposed_++].p;
    // Neighbouring samples propose near-copies of a base already taken.
    const bool copy = std::any_of(out.begin(), out.end(), [&](const BaseSample& b) {
      return std::hypot(b.x - p.x, b.y - p.y) < 0.05 && std::abs(std::remainder(b.yaw - p.yaw, 2.0 * kPi)) < 0.1;
    });
    if (copy) continue;
    q[bq_] = p.x;
    q[bq_ + 1] = p.y;
    q[bq_ + 2] = wrap_angle(p.yaw);
    forward_kinematics(model_, q, data_);
    clear = !around_.robot_in_collision(data_.link_poses, geometry::CheckMode::kAll);
  }
  return clear;
}

// The map's posture is a random one; from the seed's arm, at the base now
// known to reach, IK often lands nearer the seed (a shorter arm motion
// there and back). The nearer of the two that is collision free, by the
// largest joint change; none when neither is.
std::optional<Eigen::VectorXd> BaseSampler::nearer_answer(const Eigen::VectorXd& sol, const Eigen::VectorXd& q,
                                                          int grasp) {
  Eigen::VectorXd from_seed = seed_;
  from_seed.segment<3>(bq_) = q.segment<3>(bq_);
  const auto alt = solve_ik(model_, groups_, object_pose_ * grasps_[grasp], from_seed, rng_, ik_near_);
  auto change = [&](const Eigen::VectorXd& v) { return arm_change([&](std::size_t c) { return v[arm_qi_[c]]; }); };
  auto free = [&](const Eigen::VectorXd& v) {
    forward_kinematics(model_, v, data_);
    return !w_.robot_collides(data_.link_poses, geometry::CheckMode::kAll, true);
  };
  std::optional<Eigen::VectorXd> chosen;
  const Eigen::VectorXd* answers[] = {&sol, alt ? &*alt : nullptr};
  for (const Eigen::VectorXd* c : answers) {
    if (c && (!chosen || change(*c) < change(*chosen)) && free(*c)) chosen = *c;
  }
  return chosen;
}

void BaseSampler::try_annulus(int attempt, std::vector<BaseSample>& out) {
  double x = 0.0, y = 0.0;
  const int directed = annulus_base(attempt, x, y);
  const double yaw = wrap_angle(std::atan2(obj_.y() - y, obj_.x() - x) + yaw_noise_(rng_));
  Eigen::VectorXd q = seed_;
  q[bq_] = x;
  q[bq_ + 1] = y;
  q[bq_ + 2] = yaw;
  forward_kinematics(model_, q, data_);
  // Unreachable by driving (the arm keeps the seed's posture on the way):
  // about two IK calls in five in a cluttered corridor, each costing more
  // than this check. Standing on the target itself counts: near a board in a
  // doorway most samples did, and every caller then dropped them.
  if (around_.robot_in_collision(data_.link_poses, geometry::CheckMode::kAll)) return;
  const int start = directed >= 0 ? directed : std::uniform_int_distribution<int>(0, ng_ - 1)(rng_);
  try_grasps(q, start, attempt, out);
}

// A base from the annulus (into x, y); the grasp it stands behind, or -1.
// Uniform over the annulus' area, not its radius. Of these (one attempt in
// four while the map's proposals last, then all), three in four stand behind
// a side grasp, along its approach, near the arm's reach: a grasp that
// reaches into a niche or between objects is met from a narrow window, which
// uniform samples over the annulus rarely hit.
int BaseSampler::annulus_base(int attempt, double& x, double& y) {
  const double r =
      std::sqrt(min_radius_ * min_radius_ + unit_(rng_) * (max_radius_ * max_radius_ - min_radius_ * min_radius_));
  const double theta = 2.0 * kPi * unit_(rng_);
  x = obj_.x() + r * std::cos(theta);
  y = obj_.y() + r * std::sin(theta);
  const int annulus_attempt = next_proposed_ < proposed_.size() ? attempt / 4 : attempt;
  if (annulus_attempt % 4 == 0) return -1;
  const int g = std::uniform_int_distribution<int>(0, ng_ - 1)(rng_);
  return behind_grasp(g, x, y) ? g : -1;
}

// A base behind side grasp `g`, along its approach, into x, y when it lies in
// the annulus; false (x, y untouched) when `g` is no side grasp within reach
// or the base falls outside the annulus.
bool BaseSampler::behind_grasp(int g, double& x, double& y) {
  const Isometry tool = joint_frame_.inverse() * (object_pose_ * grasps_[g]);
  const Eigen::Vector3d approach = tool.linear().col(2);
  const double dz = tool.translation().z() - shoulder_z_;
  if (!(approach.head<2>().norm() > 0.5 && std::abs(dz) < reach_)) return false;
  const Eigen::Vector2d dir = approach.head<2>().normalized(), side(-dir.y(), dir.x());
  const double horizontal = std::sqrt(reach_ * reach_ - dz * dz);
  const double lateral = 0.25 * (2.0 * unit_(rng_) - 1.0);
  // From a random distance, backed off until the robot is clear: near a
  // table this stands at its edge, as close to the object as it can.
  double back = horizontal * (0.3 + 0.6 * unit_(rng_));
  for (; back < horizontal; back += 0.03) {
    const Eigen::Vector2d b = tool.translation().head<2>() - dir * back + side * lateral;
    Eigen::VectorXd probe = seed_;
    probe[bq_] = b.x();
    probe[bq_ + 1] = b.y();
    probe[bq_ + 2] = std::atan2(obj_.y() - b.y(), obj_.x() - b.x());
    forward_kinematics(model_, probe, data_);
    if (!around_.robot_in_collision(data_.link_poses, geometry::CheckMode::kAll)) break;
  }
  const Eigen::Vector2d b = tool.translation().head<2>() - dir * back + side * lateral;
  // The caller's annulus still holds (its bounds prune on it).
  const double r_b = (b - obj_.head<2>()).norm();
  if (!(r_b >= min_radius_ && r_b <= max_radius_)) return false;
  x = b.x();
  y = b.y();
  return true;
}

// Whole-body IK from the annulus base `q` (its forward kinematics in data_)
// to the grasps in turn from `start`; the first collision-free answer joins `out`.
void BaseSampler::try_grasps(const Eigen::VectorXd& q, int start, int attempt, std::vector<BaseSample>& out) {
  const Eigen::Vector3d shoulder = data_.link_poses[arm_root_link_].translation();
  for (int k = 0; k < ng_; ++k) {
    const int gi = (start + k) % ng_;
    const Isometry target = object_pose_ * grasps_[gi];
    if (!supported_[gi] && !none_supported_ && attempt % 8 != 7) continue;
    // The base may move by the IK's slack: so may the reach.
    if ((target.translation() - shoulder).norm() > reach_ + std::hypot(ik_.base_slack, ik_.base_slack)) continue;
    std::optional<Eigen::VectorXd> sol = solve_ik(model_, groups_, target, q, rng_, ik_);
    if (!sol) continue;
    if (!moved_base_ok(*sol)) continue;
    forward_kinematics(model_, *sol, data_);
    if (w_.robot_in_collision(data_.link_poses, geometry::CheckMode::kAll)) continue;
    if (w_.robot_self_collision(data_.link_poses)) continue;
    BaseSample s;
    s.x = (*sol)[bq_];
    s.y = (*sol)[bq_ + 1];
    s.yaw = (*sol)[bq_ + 2];
    s.q = *sol;
    s.grasp = gi;
    out.push_back(std::move(s));
    break;
  }
}

}  // namespace

std::vector<BaseSample> sample_base_poses(const RobotModel& model, const PlanningGroups& groups,
                                          const geometry::CollisionWorld& world, const std::string& object_name,
                                          const Isometry& object_pose, const std::vector<Isometry>& grasps,
                                          const Eigen::VectorXd& seed, std::mt19937_64& rng, int count,
                                          int max_tries, double min_radius, double max_radius, const Termination* stop) {
  check_sampling_arguments(model, groups, seed, min_radius, max_radius);
  std::vector<BaseSample> out;
  if (count <= 0 || grasps.empty()) return out;
  BaseSampler sampler(model, groups, world, object_name, object_pose, grasps, seed, rng, min_radius, max_radius);
  for (int attempt = 0; attempt < max_tries && static_cast<int>(out.size()) < count; ++attempt) {
    if (stop && stop->should_stop()) break;  // the caller's budget or a cancellation
    sampler.attempt(attempt, out);
  }
  return out;
}

}  // namespace ctamp::robot
