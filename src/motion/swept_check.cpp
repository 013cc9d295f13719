// The swept check of a path (motion/swept_check.hpp): conservative
// advancement with the robot's levers.
#include "ctamp/motion/swept_check.hpp"

#include "ctamp/motion/robot_motion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace ctamp::motion {

namespace {

using robot::Joint;

constexpr double kInf = std::numeric_limits<double>::infinity();

double wrapped(double a) { return std::remainder(a, 2.0 * M_PI); }

// A lever times a change; an infinite lever counts only where its coordinate moves.
double moved(double lever, double delta) { return delta == 0.0 ? 0.0 : lever * std::abs(delta); }

// How far the joint's own motion can take its child frame from its origin:
// a mimic prismatic joint's by its source's range, its multiplier and offset.
double travel(const robot::RobotModel& m, const Joint& j) {
  if (j.type == Joint::Type::kPrismatic) {
    const Joint& source = j.mimic_of >= 0 ? m.joints()[static_cast<std::size_t>(j.mimic_of)] : j;
    if (source.lower.empty()) return kInf;
    const double range = std::max(std::abs(source.lower[0]), std::abs(source.upper[0]));
    return j.mimic_of >= 0 ? std::abs(j.mimic_multiplier) * range + std::abs(j.mimic_offset) : range;
  }
  return j.type == Joint::Type::kPlanar || j.type == Joint::Type::kFloating ? kInf : 0.0;
}

// The largest distance from each link's frame to any point of its bodies and of what it carries.
std::vector<double> link_radii(const robot::RobotModel& m, const std::vector<double>& carried) {
  std::vector<double> r(m.links().size(), 0.0);
  for (const auto& body : m.collision_bodies()) {
    const auto l = static_cast<std::size_t>(body.link);
    r[l] = std::max(r[l], body.origin.translation().norm() + body.shape.bounding_radius());
  }
  for (std::size_t l = 0; l < carried.size() && l < r.size(); ++l) r[l] = std::max(r[l], carried[l]);
  return r;
}

// Adds joint j's levers on a link whose points lie within `reach` of j's frame.
void add_levers(const robot::RobotModel& m, const Joint& j, double reach, std::vector<double>& lever) {
  const Joint* own = &j;
  double factor = 1.0;
  if (j.mimic_of >= 0) {  // moves with its source
    own = &m.joints()[static_cast<std::size_t>(j.mimic_of)];
    factor = std::abs(j.mimic_multiplier);
  }
  if (own->q_index < 0) return;
  const auto q = static_cast<std::size_t>(own->q_index);
  switch (j.type) {
    case Joint::Type::kRevolute:
    case Joint::Type::kContinuous: lever[q] += factor * reach; break;
    case Joint::Type::kPrismatic: lever[q] += factor; break;
    case Joint::Type::kPlanar:
      lever[q] = 1.0;  // x and y as one translation
      lever[q + 2] = reach;
      break;
    case Joint::Type::kFloating:
      lever[q] = 1.0;
      for (std::size_t k = 3; k < 6; ++k) lever[q + k] = reach;
      break;
    case Joint::Type::kFixed: break;
  }
}

Eigen::VectorXd lerp(const robot::RobotModel& m, const Eigen::VectorXd& a, const Eigen::VectorXd& b, double t) {
  Eigen::VectorXd q = a + t * (b - a);
  for (const Joint& j : m.joints()) {
    if (j.type != Joint::Type::kPlanar || j.q_index < 0) continue;
    const int yaw = j.q_index + 2;
    q[yaw] = a[yaw] + t * wrapped(b[yaw] - a[yaw]);
  }
  return q;
}

}  // namespace

Levers motion_levers(const robot::RobotModel& model, const std::vector<double>& carried) {
  const std::vector<double> radius = link_radii(model, carried);
  Levers out(model.links().size(), std::vector<double>(static_cast<std::size_t>(model.nq()), 0.0));
  for (std::size_t l = 0; l < model.links().size(); ++l) {
    // Up the chain: the link's points lie within `reach` of each joint's frame.
    // Past a joint of unbounded travel (a planar or floating one mid-chain)
    // the reach is infinite: the levers above it are too.
    double reach = radius[l];
    for (int j = model.links()[l].parent_joint; j >= 0;) {
      const Joint& joint = model.joints()[static_cast<std::size_t>(j)];
      add_levers(model, joint, reach, out[l]);
      reach += joint.origin.translation().norm() + travel(model, joint);
      j = model.links()[static_cast<std::size_t>(joint.parent_link)].parent_joint;
    }
  }
  return out;
}

double swept_bound(const robot::RobotModel& model, const std::vector<double>& levers, const Eigen::VectorXd& a,
                   const Eigen::VectorXd& b) {
  double bound = 0.0;
  for (const Joint& j : model.joints()) {
    if (j.q_index < 0 || j.nq == 0 || j.mimic_of >= 0) continue;
    const int q = j.q_index;
    const auto lq = static_cast<std::size_t>(q);
    if (j.type == Joint::Type::kPlanar) {
      bound += (b.segment<2>(q) - a.segment<2>(q)).norm() + moved(levers[lq + 2], wrapped(b[q + 2] - a[q + 2]));
    } else if (j.type == Joint::Type::kFloating) {
      bound += (b.segment<3>(q) - a.segment<3>(q)).norm();
      for (int k = 3; k < 6; ++k) bound += moved(levers[lq + static_cast<std::size_t>(k)], b[q + k] - a[q + k]);
    } else {
      bound += moved(levers[lq], b[q] - a[q]);
    }
  }
  return bound;
}

SweptCheck swept_check(const robot::RobotModel& model, const Levers& levers, const std::vector<Eigen::VectorXd>& path,
                       const ClearanceFn& clearance, double contact, std::uint64_t max_distances) {
  if (!(contact > 0.0)) throw std::invalid_argument("swept_check: the contact depth must be positive (m)");
  SweptCheck out;
  std::vector<std::pair<int, double>> parts;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const Eigen::VectorXd& b = path[i + 1];
    // From where a part's clearance is d, a step that moves it at most d
    // reaches no obstacle; within `contact` of one (a start resting on a
    // table) the step is `contact`. The smallest step over the parts is taken.
    for (double t = 0.0;;) {
      if (max_distances > 0 && out.distances >= max_distances) {
        out.clear = false, out.gave_up = true, out.segment = static_cast<int>(i), out.at = t;
        out.where = lerp(model, path[i], b, t);
        return out;
      }
      const Eigen::VectorXd q = lerp(model, path[i], b, t);
      ++out.distances;
      if (!clearance(q, parts)) {
        out.clear = false, out.segment = static_cast<int>(i), out.at = t, out.where = q;
        return out;
      }
      double fraction = 1.0;  // of the rest of the segment that is clear
      for (const auto& [link, d] : parts) {
        const double rest = swept_bound(model, levers[static_cast<std::size_t>(link)], q, b);
        if (!std::isfinite(rest)) {  // no bound on how far the part moves: the samples' word stands
          out.clear = false, out.gave_up = true, out.segment = static_cast<int>(i), out.at = t, out.where = q;
          return out;
        }
        if (rest > 0.0) fraction = std::min(fraction, std::max(d, contact) / rest);
      }
      if (fraction >= 1.0) break;
      t += (1.0 - t) * fraction;
    }
  }
  return out;
}

}  // namespace ctamp::motion

namespace ctamp::motion {

SweptCheck RobotMotion::swept(const std::vector<Eigen::VectorXd>& path, geometry::CheckMode mode, double contact,
                              std::uint64_t max_distances) const {
  // What the robot carries reaches as far from its link as its offset and its size.
  std::vector<double> carried(static_cast<std::size_t>(model_->num_links()), 0.0);
  for (const std::string& name : world_.attached()) {
    const auto [link, offset] = world_.attachment(name);
    double& c = carried[static_cast<std::size_t>(link)];
    c = std::max(c, offset.translation().norm() + world_.shape(name).bounding_radius());
  }
  const Levers levers = motion_levers(*model_, carried);
  // Self collision changes only where more than the base moves.
  bool more_than_base = false;
  for (const Eigen::VectorXd& q : path) {
    Eigen::VectorXd d = q - path.front();
    for (int i : base_q_) d[i] = 0.0;
    more_than_base = more_than_base || d.cwiseAbs().maxCoeff() > 0.0;
  }
  robot::KinematicsData data = model_->make_data();
  const ClearanceFn clearance = [&](const Eigen::VectorXd& q, std::vector<std::pair<int, double>>& parts) {
    robot::forward_kinematics(*model_, q, data);
    world_.part_distances(data.link_poses, mode, parts);
    // Touching (a start resting on a table) is not colliding.
    const bool touching = std::any_of(parts.begin(), parts.end(), [](const auto& p) { return p.second <= 0.0; });
    if (touching && world_.robot_in_collision(data.link_poses, mode)) return false;
    return !(more_than_base && world_.robot_self_collision(data.link_poses));
  };
  return swept_check(*model_, levers, path, clearance, contact, max_distances);
}

void RobotMotion::sweep(RobotMotionResult& r, Group group, const Eigen::VectorXd& q_start, geometry::CheckMode mode,
                        const MotionQuery& q, const ValidityFn& fn, const EffortModel& effort,
                        const MotionContext& context, double contact_step) const {
  if (q.swept_contact <= 0.0) return;
  auto check = [&](geometry::CheckMode m) {
    const SweptCheck c = swept(r.path, m, q.swept_contact, q.swept_distances);
    r.swept_distances += c.distances;
    r.validity_checks += c.distances;
    return c;
  };
  SweptCheck c = check(mode);
  if (!c.clear && !c.gave_up) {
    // Between two samples the path grazes something: once more at a quarter
    // of the resolution, where a graze that deep is seen by the planner.
    MotionQuery finer = q;
    finer.start = extract(group, q_start);
    finer.resolution = q.resolution / 4.0;
    const MotionResult mr = plan_motion(space(group), fn, finer);
    r.validity_checks += mr.validity_checks;
    r.planning_seconds += mr.planning_seconds;
    if (mr.exact()) {
      take_path(r, group, mr.path, q_start, mode, effort, context, contact_step);
      c = check(mode);
    }
    if (!mr.exact() || (!c.clear && !c.gave_up)) {
      r.collision = "every path found grazes an obstacle between its waypoints (" + collision_at(c.where, mode) + ")";
      r.status = MotionStatus::kFailed;
      r.path.clear();
      r.blocking.clear();
      r.effort = std::numeric_limits<double>::infinity();
      return;
    }
  }
}

}  // namespace ctamp::motion
