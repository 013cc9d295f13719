// Link pairs that can never collide, proven on a grid of the joints between
// them. Self collision is most of the cost of a collision check on an arm in
// clutter, and most of it goes to neighbours one joint apart whose boxes
// always overlap and whose shapes never meet (the torso and the first arm
// link, the two fingers, the wrist and the palm).

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <chrono>
#include <sstream>

#include "ctamp/robot/robot_model.hpp"
#include "proof_cache.hpp"

namespace ctamp::robot {

struct RobotModel::SelfCollisionCache {
  std::once_flag once;
  std::vector<std::pair<int, int>> never;
  SelfCollisionProof proof;
};

std::shared_ptr<RobotModel::SelfCollisionCache> RobotModel::make_self_collision_cache() {
  return std::make_shared<SelfCollisionCache>();
}

namespace {

constexpr double kMargin = 1e-3;   // m: pairs closer than this anywhere on the grid are kept
constexpr long kMaxSamples = 4096;  // grid points per pair before giving up
constexpr int kMaxFreedom = 2;

bool one_dof(Joint::Type t) {
  return t == Joint::Type::kRevolute || t == Joint::Type::kContinuous || t == Joint::Type::kPrismatic;
}

// Joints on the tree path between links a and b.
std::vector<int> path_joints(const RobotModel& m, int a, int b) {
  std::map<int, int> depth_of;  // link -> steps up from a
  std::vector<int> up_a;        // joints from a upwards
  for (int l = a, d = 0;; ++d) {
    depth_of[l] = d;
    const int j = m.links()[l].parent_joint;
    if (j < 0) break;
    up_a.push_back(j);
    l = m.joints()[j].parent_link;
  }
  std::vector<int> path;
  int l = b;
  while (!depth_of.count(l)) {
    const int j = m.links()[l].parent_joint;
    if (j < 0) return {};  // not in one tree
    path.push_back(j);
    l = m.joints()[j].parent_link;
  }
  path.insert(path.end(), up_a.begin(), up_a.begin() + depth_of[l]);
  return path;
}

// Largest distance from a link's frame to any point of its bodies.
std::vector<double> link_radii(const RobotModel& m, const std::vector<geometry::RobotBody>& bodies) {
  std::vector<double> r(m.links().size(), -1.0);
  for (const auto& body : bodies) {
    const double reach = body.origin.translation().norm() + body.shape.bounding_radius();
    r[body.link] = std::max(r[body.link], reach);
  }
  return r;
}

struct Freedom {
  int q_index = 0;
  double lo = 0, hi = 0;
  double lever = 0;  // m per unit of the joint: how far any point of the pair moves at most
};

bool proven_apart(const RobotModel& m, const geometry::CollisionWorld& w, int a, int b, std::vector<Freedom> dofs) {
  KinematicsData data = m.make_data();
  const Eigen::VectorXd q0 = m.neutral();
  std::vector<int> n(dofs.size(), 17);
  for (int round = 0; round < 4; ++round) {
    long total = 1;
    for (int k : n) total *= k;
    if (total > kMaxSamples) return false;
    double d_min = std::numeric_limits<double>::infinity();
    std::vector<int> at(dofs.size(), 0);
    for (long s = 0; s < total; ++s) {
      Eigen::VectorXd q = q0;
      long rest = s;
      for (std::size_t k = 0; k < dofs.size(); ++k) {
        at[k] = static_cast<int>(rest % n[k]);
        rest /= n[k];
        q[dofs[k].q_index] = dofs[k].lo + (dofs[k].hi - dofs[k].lo) * at[k] / (n[k] - 1);
      }
      forward_kinematics(m, q, data);
      d_min = std::min(d_min, w.link_distance(data.link_poses, a, b));
      if (d_min <= kMargin) return false;
    }
    // Every configuration is within half a grid step of a grid point in each
    // joint, so no point of the pair moves more than `moved` from there.
    double moved = 0.0;
    for (std::size_t k = 0; k < dofs.size(); ++k) moved += 0.5 * (dofs[k].hi - dofs[k].lo) / (n[k] - 1) * dofs[k].lever;
    if (moved + kMargin < d_min) return true;
    // A finer grid, with an equal share of the clearance per joint.
    for (std::size_t k = 0; k < dofs.size(); ++k) {
      const double step = 0.9 * 2.0 * (d_min - kMargin) / (static_cast<double>(dofs.size()) * dofs[k].lever);
      const double wanted = std::ceil((dofs[k].hi - dofs[k].lo) / step) + 1.0;  // huge when barely apart
      n[k] = std::max(n[k] + 1, static_cast<int>(std::min(wanted, static_cast<double>(kMaxSamples) + 1.0)));
    }
  }
  return false;
}

std::vector<std::pair<int, int>> find_never_colliding(const RobotModel& m) {
  const std::vector<geometry::RobotBody> bodies = m.collision_bodies();
  std::vector<std::pair<int, int>> out;
  if (bodies.empty()) return out;
  const std::vector<double> radius = link_radii(m, bodies);
  std::set<std::pair<int, int>> exempt;
  for (auto [a, b] : m.adjacent_links()) exempt.insert({std::min(a, b), std::max(a, b)});
  geometry::CollisionWorld w;
  w.set_robot(bodies, m.num_links());
  for (int a = 0; a < m.num_links(); ++a) {
    for (int b = a + 1; b < m.num_links(); ++b) {
      if (radius[a] < 0 || radius[b] < 0 || exempt.count({a, b})) continue;
      const std::vector<int> path = path_joints(m, a, b);
      // The lever of a revolute joint: no point of the pair is farther from
      // its axis than the whole path's length (prismatic travel included)
      // plus the larger link's radius.
      double length = std::max(radius[a], radius[b]);
      std::map<int, double> lever_rev, lever_pri;  // source joint -> sum of |multiplier|
      bool ok = !path.empty();
      for (int ji : path) {
        const Joint& j = m.joints()[ji];
        length += j.origin.translation().norm();
        if (j.type == Joint::Type::kFixed) continue;
        if (!one_dof(j.type)) {
          ok = false;
          break;
        }
        const int src = j.mimic_of >= 0 ? j.mimic_of : ji;
        const double mult = j.mimic_of >= 0 ? std::abs(j.mimic_multiplier) : 1.0;
        if (j.type == Joint::Type::kPrismatic) {
          lever_pri[src] += mult;
          length += mult * std::max(std::abs(m.joints()[src].lower[0]), std::abs(m.joints()[src].upper[0])) +
                    (j.mimic_of >= 0 ? std::abs(j.mimic_offset) : 0.0);
        } else {
          lever_rev[src] += mult;
        }
      }
      std::set<int> sources;
      for (const auto& e : lever_rev) sources.insert(e.first);
      for (const auto& e : lever_pri) sources.insert(e.first);
      if (!ok || sources.empty() || static_cast<int>(sources.size()) > kMaxFreedom || !std::isfinite(length)) continue;
      std::vector<Freedom> dofs;
      for (int src : sources) {
        const Joint& j = m.joints()[src];
        Freedom f;
        f.q_index = j.q_index;
        f.lo = j.type == Joint::Type::kContinuous ? -M_PI : j.lower[0];
        f.hi = j.type == Joint::Type::kContinuous ? M_PI : j.upper[0];
        f.lever = (lever_rev.count(src) ? lever_rev[src] : 0.0) * length + (lever_pri.count(src) ? lever_pri[src] : 0.0);
        if (!std::isfinite(f.lo) || !std::isfinite(f.hi) || !(f.hi > f.lo) || !(f.lever > 0)) {
          ok = false;
          break;
        }
        dofs.push_back(f);
      }
      if (ok && proven_apart(m, w, a, b, dofs)) out.emplace_back(a, b);
    }
  }
  return out;
}

}  // namespace

namespace {
// Everything the proof's answer depends on besides the model.
std::string proof_parameters() {
  std::ostringstream os;
  os << "margin " << kMargin << " samples " << kMaxSamples << " freedom " << kMaxFreedom;
  return os.str();
}
}  // namespace

// Read from the cache folder when this very model (fingerprint) was proven
// before, else proven and stored: a robot with many links takes seconds.
void RobotModel::prove_never_colliding() const {
  const auto start = std::chrono::steady_clock::now();
  SelfCollisionCache& c = *self_collision_;
  const std::string dir = detail::cache_dir();
  const std::string key = detail::model_fingerprint(*this, proof_parameters());
  if (!dir.empty()) c.proof.cache_file = dir + "/never_colliding_" + key + ".txt";
  if (auto cached = c.proof.cache_file.empty() ? std::nullopt : detail::load_pairs(c.proof.cache_file, key, *this)) {
    c.never = std::move(*cached);
    c.proof.from_cache = true;
  } else {
    c.never = find_never_colliding(*this);
    if (!c.proof.cache_file.empty() && !detail::store_pairs(c.proof.cache_file, key, *this, c.never)) {
      c.proof.cache_file.clear();
    }
  }
  c.proof.pairs = c.never.size();
  c.proof.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::vector<std::pair<int, int>> RobotModel::never_colliding_links() const {
  if (!self_collision_) return {};  // a moved-from model
  std::call_once(self_collision_->once, [this] { prove_never_colliding(); });
  return self_collision_->never;
}

SelfCollisionProof RobotModel::self_collision_proof() const {
  never_colliding_links();
  return self_collision_ ? self_collision_->proof : SelfCollisionProof{};
}

void RobotModel::exempt_self_collision(geometry::CollisionWorld& world) const {
  for (const auto& [a, b] : adjacent_links()) world.disable_self_collision(a, b);
  for (const auto& [a, b] : never_colliding_links()) world.skip_body_pair(a, b);
}

}  // namespace ctamp::robot
