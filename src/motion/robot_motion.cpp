#include "ctamp/motion/robot_motion.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include "ctamp/motion/base_grid.hpp"

namespace ctamp::motion {

namespace {

// How much floor the robot covers at a configuration, about its base centre.
struct BaseExtent {
  double inscribed = 0.0;      // the largest disc inside the base link's footprint (m)
  double circumscribed = 0.0;  // the smallest disc around everything, carried objects too (m)
  double base_z_min = 0.0, base_z_max = 0.0;  // height range of the base link (m)
  double z_min = 0.0, z_max = 0.0;            // of the whole robot (m)
};

BaseExtent base_extent(const robot::RobotModel& model, const robot::PlanningGroups& groups,
                       const geometry::CollisionWorld& world, const Eigen::VectorXd& q) {
  BaseExtent e;
  robot::KinematicsData data = model.make_data();
  robot::forward_kinematics(model, q, data);
  const int base_link = model.joints()[groups.base_joint].child_link;
  const Eigen::Vector2d c = data.link_poses[base_link].translation().head<2>();
  std::vector<Eigen::Vector2d> base_pts;
  e.base_z_min = e.z_min = std::numeric_limits<double>::infinity();
  e.base_z_max = e.z_max = -std::numeric_limits<double>::infinity();
  auto add = [&](const Footprint& f, bool base) {
    for (const auto& v : f.hull) {
      e.circumscribed = std::max(e.circumscribed, (v - c).norm());
      if (base) base_pts.push_back(v);
    }
    e.z_min = std::min(e.z_min, f.z_min);
    e.z_max = std::max(e.z_max, f.z_max);
    if (base) {
      e.base_z_min = std::min(e.base_z_min, f.z_min);
      e.base_z_max = std::max(e.base_z_max, f.z_max);
    }
  };
  for (const auto& b : world.robot_bodies()) {
    add(footprint_of(b.shape, data.link_poses[b.link] * b.origin), b.link == base_link);
  }
  for (const auto& name : world.attached()) add(footprint_of(world.shape(name), world.pose(name)), false);
  const std::vector<Eigen::Vector2d> hull = convex_hull(base_pts);
  if (hull.size() >= 3 && distance_to_polygon(hull, c) == 0.0) {
    double d = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < hull.size(); ++i) {
      const Eigen::Vector2d a = hull[i], b = hull[(i + 1) % hull.size()], ab = b - a;
      const double t = std::clamp((c - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      d = std::min(d, (c - (a + t * ab)).norm());
    }
    e.inscribed = d;
  }
  if (!std::isfinite(e.z_min)) e.z_min = e.z_max = 0.0;
  if (!std::isfinite(e.base_z_min)) e.base_z_min = e.base_z_max = 0.0;
  return e;
}

}  // namespace

bool polyline_valid(const std::vector<Eigen::VectorXd>& path, double resolution, int yaw_index, const ValidityFn& fn,
                    std::uint64_t& checks) {
  if (!(resolution > 0)) throw std::invalid_argument("polyline_valid: the resolution must be positive");
  struct Step {
    std::size_t seg;
    int k, n;
  };
  std::vector<Step> steps;
  std::vector<Eigen::VectorXd> deltas;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    Eigen::VectorXd d = path[i + 1] - path[i];
    if (yaw_index >= 0) d[yaw_index] = std::remainder(d[yaw_index], 2.0 * M_PI);
    const double parts = std::ceil(d.norm() / resolution);
    if (!(parts < 1e8)) throw std::invalid_argument("polyline_valid: a segment is not finite, or too long for the resolution");
    const int n = std::max(1, static_cast<int>(parts));
    deltas.push_back(std::move(d));
    for (int k = 1; k <= n; ++k) steps.push_back({i, k, n});
  }
  constexpr std::size_t kStrides[] = {64, 16, 4, 1};
  for (std::size_t pass = 0; pass < 4; ++pass) {
    const std::size_t stride = kStrides[pass];
    for (std::size_t j = stride - 1; j < steps.size(); j += stride) {
      if (pass > 0 && (j + 1) % kStrides[pass - 1] == 0) continue;  // checked in a coarser pass
      const Step& st = steps[j];
      ++checks;
      if (!fn(path[st.seg] + deltas[st.seg] * (static_cast<double>(st.k) / st.n))) return false;
    }
  }
  return true;
}

RobotMotion::RobotMotion(std::shared_ptr<const robot::RobotModel> model, robot::PlanningGroups groups,
                         geometry::CollisionWorld world, MotionLimits limits)
    : model_(std::move(model)), groups_(std::move(groups)), world_(std::move(world)), limits_(std::move(limits)) {
  if (!model_) throw std::invalid_argument("RobotMotion: no robot model");
  if (world_.robot_bodies().empty()) {
    world_.set_robot(model_->collision_bodies(), model_->num_links());
    model_->exempt_self_collision(world_);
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

void RobotMotion::fingerprint(geometry::Fingerprint& f) const {
  layer_fingerprint(f);
  world_.fingerprint(f);
}

void RobotMotion::layer_fingerprint(geometry::Fingerprint& f) const {
  // The model by address: the scenes a solve rebases share one model.
  f.number(static_cast<std::uint64_t>(reinterpret_cast<std::uintptr_t>(model_.get())));
  for (double v : {limits_.base_linear_velocity, limits_.base_linear_acceleration, limits_.base_angular_velocity,
                   limits_.base_angular_acceleration, limits_.arm_acceleration_factor, x_min_, x_max_, y_min_, y_max_,
                   grid_resolution_})
    f.number(v);
  for (double v : limits_.arm_velocity_override) f.number(v);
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
  return !world_.robot_collides(data.link_poses, mode, check_self);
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

namespace {

// The floor a base query's grids cover: the world, its bounds and the cell side.
struct GridArea {
  const geometry::CollisionWorld& world;
  geometry::CheckMode mode;
  double x_min, x_max, y_min, y_max;
  double res;
  std::shared_ptr<const BaseGrid> grid(const BaseGrid::Options& o) const {
    return BaseGrid::shared(world, mode, x_min, x_max, y_min, y_max, o);
  }
};

// The proof first: it is cheap, and a sampling planner would spend its whole
// budget. True when it settles the query (no path, or every path too long:
// mr.status says which).
bool proven_impossible(const GridArea& a, const BaseExtent& e, const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                       const MotionQuery& q, MotionResult& mr) {
  const double proof_radius = e.inscribed - 0.5 * std::sqrt(2.0) * a.res;
  if (!(proof_radius > 0.0)) return false;
  BaseGrid::Options o;
  o.resolution = a.res;
  o.radius = proof_radius;
  o.z_min = e.base_z_min;
  o.z_max = e.base_z_max;
  o.upright_primitives_only = true;
  const auto proof = a.grid(o);
  if (!(proof->free(from) && proof->free(to))) return false;
  if (!proof->connected(from, to)) {
    mr.status = MotionStatus::kNoPath;
    return true;
  }
  // Every path is at least the grid's step distance less one cell long.
  if (std::isfinite(q.max_length) && !std::isfinite(proof->step_distance(from, to, q.max_length + a.res))) {
    mr.status = MotionStatus::kTooLong;
    return true;
  }
  return false;
}

// A guide: a grid path's length and corners.
using Guide = std::pair<double, std::vector<Eigen::Vector2d>>;

// Guides at three radii, from the circumscribed one (any heading fits) down to
// the inscribed one (only some do), shortest first: the shortest taut path the
// exact checker accepts wins. A wide load may fit a gap only sideways, and the
// way round that the safe radius finds can be many times longer.
std::vector<Guide> base_guides(const GridArea& a, const BaseExtent& e, const Eigen::Vector2d& from,
                               const Eigen::Vector2d& to) {
  std::vector<Guide> guides;
  for (const double radius : {e.circumscribed, 0.5 * (e.circumscribed + e.inscribed), e.inscribed}) {
    if (!(radius > 0.0)) continue;
    BaseGrid::Options o;
    o.resolution = a.res;
    o.radius = radius;
    o.z_min = e.z_min;
    o.z_max = e.z_max;
    const auto guide = a.grid(o);
    std::vector<Eigen::Vector2d> corners = guide->shortest_path(from, to, radius + a.res);
    if (corners.size() < 2) continue;
    double length = 0.0;
    for (std::size_t i = 0; i + 1 < corners.size(); ++i) length += (corners[i + 1] - corners[i]).norm();
    // Hugging obstacles closer than a safer radius's path pays only when it
    // finds a much shorter way (another passage), not a few centimetres.
    if (!guides.empty() && length >= 0.9 * guides.back().first) continue;
    guides.emplace_back(length, std::move(corners));
  }
  std::reverse(guides.begin(), guides.end());  // shortest first
  return guides;
}

// The base path along `corners` (`cum`: the distance along them to each) with
// heading profile `profile`: 0, the heading turning evenly along the way (the
// base is holonomic); 1 to 4, for a wide robot or load in a narrow passage, a
// fixed heading per leg relative to its direction (ahead, sideways either way,
// backwards), turning on the spot at the corners.
std::vector<Eigen::VectorXd> heading_path(const std::vector<Eigen::Vector2d>& corners, const std::vector<double>& cum,
                                          int profile, const MotionQuery& q) {
  const double yaw_span = std::remainder(q.goal[2] - q.start[2], 2.0 * M_PI);
  std::vector<Eigen::VectorXd> path;
  Eigen::VectorXd w = q.start;
  path.push_back(w);
  if (profile == 0) {
    for (std::size_t i = 1; i < corners.size(); ++i) {
      w.head<2>() = corners[i];
      w[2] = q.start[2] + yaw_span * (cum.back() > 0 ? cum[i] / cum.back() : 1.0);
      path.push_back(w);
    }
  } else {
    const double offset = profile == 1 ? 0.0 : profile == 2 ? M_PI / 2 : profile == 3 ? -M_PI / 2 : M_PI;
    for (std::size_t i = 0; i + 1 < corners.size(); ++i) {
      const Eigen::Vector2d d = corners[i + 1] - corners[i];
      if (d.norm() < 1e-9) continue;
      // Turn the short way to the leg's heading, on the spot, then drive.
      w[2] = w[2] + std::remainder(std::atan2(d.y(), d.x()) + offset - w[2], 2.0 * M_PI);
      path.push_back(w);
      w.head<2>() = corners[i + 1];
      path.push_back(w);
    }
  }
  // The goal ends the path (profile 0: its heading equals the last one up to whole turns;
  // the others turn on the spot to it).
  if (profile == 0) {
    path.back() = q.goal;
  } else {
    path.push_back(q.goal);
  }
  return path;
}

}  // namespace

void RobotMotion::base_grid_plan(const Eigen::VectorXd& q_start, const MotionQuery& q, geometry::CheckMode mode,
                                 const ValidityFn& fn, MotionResult& mr) const {
  const BaseExtent e = base_extent(*model_, groups_, world_, q_start);
  const GridArea a{world_, mode, x_min_, x_max_, y_min_, y_max_, floor_cell()};
  const Eigen::Vector2d from = q.start.head<2>(), to = q.goal.head<2>();
  if (proven_impossible(a, e, from, to, q, mr)) return;
  for (const Guide& guide : base_guides(a, e, from, to)) {
    if (q.termination.should_stop()) return;
    const std::vector<Eigen::Vector2d>& corners = guide.second;
    std::vector<double> cum{0.0};
    for (std::size_t i = 0; i + 1 < corners.size(); ++i) cum.push_back(cum.back() + (corners[i + 1] - corners[i]).norm());
    for (int profile = 0; profile < 5; ++profile) {
      std::vector<Eigen::VectorXd> path = heading_path(corners, cum, profile, q);
      if (polyline_valid(path, q.resolution, 2, fn, mr.validity_checks)) {
        mr.status = MotionStatus::kExact;
        mr.path = std::move(path);
        return;
      }
      if (q.termination.should_stop()) return;
    }
  }
}

double RobotMotion::floor_cell() const {
  // At most about a million cells: a large workspace gets a coarser grid (the
  // proof then only gets weaker, the guide only less tight).
  const double area = (x_max_ - x_min_) * (y_max_ - y_min_);
  return std::max(grid_resolution_ > 0 ? grid_resolution_ : kDefaultCell, std::sqrt(area / 1e6));
}

CrossingQuery RobotMotion::crossing_query(const Eigen::VectorXd& q_from, double per_metre) const {
  const BaseExtent e = base_extent(*model_, groups_, world_, q_from);
  CrossingQuery q;
  q.grid.res = floor_cell();
  q.grid.x0 = x_min_;
  q.grid.y0 = y_min_;
  q.grid.nx = std::max(1, static_cast<int>(std::ceil((x_max_ - x_min_) / q.grid.res)));
  q.grid.ny = std::max(1, static_cast<int>(std::ceil((y_max_ - y_min_) / q.grid.res)));
  q.radius = std::max(0.0, e.inscribed - 0.5 * std::sqrt(2.0) * q.grid.res);
  q.z_min = e.z_min;
  q.z_max = e.z_max;
  q.per_metre = per_metre;
  q.from = extract(Group::kBase, q_from).head<2>();
  return q;
}

CrossingRoute RobotMotion::crossing_route(const Eigen::VectorXd& q_from, const Eigen::Vector2d& to, double per_metre,
                                          const CrossingCost& cost) const {
  CrossingQuery q = crossing_query(q_from, per_metre);
  q.to = to;
  return cheapest_crossing(world_, q, cost);
}

CrossingRoute RobotMotion::price_route(const std::vector<Eigen::VectorXd>& path, double per_metre,
                                       const CrossingCost& cost) const {
  if (path.empty()) return {};
  const CrossingQuery q = crossing_query(path.front(), per_metre);
  std::vector<Eigen::Vector2d> points;
  for (const Eigen::VectorXd& p : path) points.push_back(extract(Group::kBase, p).head<2>());
  return motion::price_route(world_, q, points, cost);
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
    bad.collision = collision_at(q_start, mode);
    return bad;
  }
  const ValidityFn fn = [this, group, &q_start, mode, base_only](const Eigen::VectorXd& sub) {
    return valid(insert(group, sub, q_start), mode, !base_only);
  };
  if (group == Group::kBase && (q.goal.head<2>() - q.start.head<2>()).norm() > q.max_length) {
    RobotMotionResult far;
    far.status = MotionStatus::kTooLong;
    far.effort = std::numeric_limits<double>::infinity();
    return far;
  }
  // The straight line, when it is free, is the shortest path: try it before sampling.
  MotionResult mr;
  if (fn(q.start) && fn(q.goal)) {
    if (polyline_valid({q.start, q.goal}, q.resolution, sp.has_base ? 2 : -1, fn, mr.validity_checks)) {
      mr.status = MotionStatus::kExact;
      mr.path = {q.start, q.goal};
    }
  }
  if (!mr.exact() && group == Group::kBase && grid_resolution_ > 0.0 && fn(q.start) && fn(q.goal)) {
    base_grid_plan(q_start, q, mode, fn, mr);
    if (mr.status == MotionStatus::kNoPath || mr.status == MotionStatus::kTooLong) {
      RobotMotionResult none;
      none.status = mr.status;
      none.validity_checks = mr.validity_checks;
      none.effort = std::numeric_limits<double>::infinity();
      return none;
    }
  }
  if (!mr.exact()) {
    const std::uint64_t earlier_checks = mr.validity_checks;
    mr = plan_motion(sp, fn, q);
    mr.validity_checks += earlier_checks;
  }
  RobotMotionResult r;
  r.status = mr.status;
  r.planning_seconds = mr.planning_seconds;
  r.validity_checks = mr.validity_checks;
  r.effort = std::numeric_limits<double>::infinity();
  if (mr.status == MotionStatus::kInvalidStart) r.collision = collision_at(q_start, mode);
  if (mr.status == MotionStatus::kInvalidGoal) r.collision = collision_at(insert(group, q.goal, q_start), mode);
  if (!mr.exact()) return r;
  take_path(r, group, mr.path, q_start, mode, effort, context, contact_step);
  sweep(r, group, q_start, mode, q, fn, effort, context, contact_step);
  return r;
}

void RobotMotion::take_path(RobotMotionResult& r, Group group, const std::vector<Eigen::VectorXd>& path,
                            const Eigen::VectorXd& q_start, geometry::CheckMode mode, const EffortModel& effort,
                            const MotionContext& context, double contact_step) const {
  r.path.clear();
  for (const Eigen::VectorXd& s : path) r.path.push_back(insert(group, s, q_start));
  r.trajectory = time_parameterize(path, timing(group));
  r.effort = effort.motion(r.trajectory, context);
  if (mode == geometry::CheckMode::kStaticOnly) r.blocking = movables_along(r.path, contact_step);
}

std::string RobotMotion::collision_at(const Eigen::VectorXd& q, geometry::CheckMode mode) const {
  robot::KinematicsData data = model_->make_data();
  robot::forward_kinematics(*model_, q, data);
  std::vector<std::string> parts;
  for (const auto& c : world_.robot_contacts(data.link_poses, mode)) {
    parts.push_back((c.link >= 0 ? model_->links()[static_cast<std::size_t>(c.link)].name : c.carried) + " and " + c.object);
  }
  for (const auto& [a, b] : world_.self_colliding_links(data.link_poses)) {
    parts.push_back(model_->links()[static_cast<std::size_t>(a)].name + " and " + model_->links()[static_cast<std::size_t>(b)].name);
  }
  // Duplicates: a link with two bodies against one object.
  std::vector<std::string> unique;
  for (auto& p : parts)
    if (std::find(unique.begin(), unique.end(), p) == unique.end()) unique.push_back(std::move(p));
  std::string out;
  for (const auto& p : unique) out += (out.empty() ? "" : ", ") + p;
  return out;
}

namespace {

// The samples movables_along takes of a path: by length, so that thin objects
// are not stepped over, the yaw the short way round between waypoints, as the
// trajectory and the validity checks take it (waypoints may differ by whole turns).
class PathSamples {
 public:
  PathSamples(const std::vector<Eigen::VectorXd>& path, int yaw, double contact_step) : path_(path), yaw_(yaw) {
    cum_.push_back(0.0);
    for (std::size_t i = 0; i + 1 < path.size(); ++i) cum_.push_back(cum_.back() + step(i).norm());
    steps_ = std::max(1, static_cast<int>(std::ceil(cum_.back() / contact_step)));
  }
  int steps() const { return steps_; }
  // The configuration at s in [0, 1] of the path's length.
  Eigen::VectorXd at(double s) const {
    const double target = s * cum_.back();
    std::size_t i = 0;
    while (i + 2 < cum_.size() && cum_[i + 1] < target) ++i;
    Eigen::VectorXd q = path_[i];
    if (path_.size() > 1) {
      const double seg = cum_[i + 1] - cum_[i];
      q += step(i) * (seg > 0 ? (target - cum_[i]) / seg : 0.0);
    }
    return q;
  }

 private:
  Eigen::VectorXd step(std::size_t i) const {
    Eigen::VectorXd d = path_[i + 1] - path_[i];
    if (yaw_ >= 0) d[yaw_] = std::remainder(d[yaw_], 2.0 * M_PI);
    return d;
  }
  const std::vector<Eigen::VectorXd>& path_;
  int yaw_;
  std::vector<double> cum_;
  int steps_ = 1;
};

}  // namespace

std::vector<geometry::PathContact> RobotMotion::movables_along(const std::vector<Eigen::VectorXd>& path,
                                                               double contact_step) const {
  if (path.empty()) return {};
  const int yaw = groups_.base_joint >= 0 ? model_->joints()[groups_.base_joint].q_index + 2 : -1;
  const PathSamples samples(path, yaw, contact_step);
  robot::KinematicsData data = model_->make_data();
  auto at = [&](double s, std::vector<geometry::Isometry>& poses) {
    robot::forward_kinematics(*model_, samples.at(s), data);
    poses = data.link_poses;
  };
  return world_.movables_along_path(at, samples.steps());
}

bool RobotMotion::touches_movables(const std::vector<Eigen::VectorXd>& path, double contact_step) const {
  if (path.empty()) return false;
  const int yaw = groups_.base_joint >= 0 ? model_->joints()[groups_.base_joint].q_index + 2 : -1;
  const PathSamples samples(path, yaw, contact_step);
  // A path that moves the base alone keeps the robot's shape: a sample whose
  // base is farther from every movable's footprint than the robot reaches
  // (its circumscribed radius about the base link, plus that link's offset
  // from the base coordinates, plus a step) touches none.
  bool base_only = true;
  for (const Eigen::VectorXd& q : path) {
    Eigen::VectorXd d = q - path.front();
    for (int i : base_q_) d[i] = 0.0;
    base_only = base_only && d.cwiseAbs().maxCoeff() == 0.0;
  }
  robot::KinematicsData data = model_->make_data();
  std::vector<std::vector<Eigen::Vector2d>> hulls;
  double reach = std::numeric_limits<double>::infinity();
  if (base_only && base_q_.size() >= 2) {
    robot::forward_kinematics(*model_, path.front(), data);
    const int base_link = model_->joints()[groups_.base_joint].child_link;
    const Eigen::Vector2d q_xy(path.front()[base_q_[0]], path.front()[base_q_[1]]);
    const double offset = (data.link_poses[base_link].translation().head<2>() - q_xy).norm();
    reach = base_extent(*model_, groups_, world_, path.front()).circumscribed + offset + contact_step;
    const std::vector<std::string> attached = world_.attached();
    for (const auto& name : world_.object_names()) {
      if (!world_.is_movable(name) || std::find(attached.begin(), attached.end(), name) != attached.end()) continue;
      hulls.push_back(footprint_of(world_.shape(name), world_.pose(name)).hull);
    }
  }
  for (int i = 0; i <= samples.steps(); ++i) {
    const Eigen::VectorXd q = samples.at(static_cast<double>(i) / samples.steps());
    if (std::isfinite(reach)) {
      const Eigen::Vector2d b(q[base_q_[0]], q[base_q_[1]]);
      const bool near = std::any_of(hulls.begin(), hulls.end(), [&](const auto& h) { return distance_to_polygon(h, b) <= reach; });
      if (!near) continue;
    }
    robot::forward_kinematics(*model_, q, data);
    if (!world_.touching_movables(data.link_poses).empty()) return true;
  }
  return false;
}

}  // namespace ctamp::motion
