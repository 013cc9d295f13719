#pragma once
/// The motion layer on a robot and a collision world: state spaces for the
/// base, the arm and the whole body, validity in two modes (static only = the
/// lazy query of the paper, and full), the lazy query that also returns the
/// movable objects the optimistic path crosses in order, the full query, and
/// timed trajectories with their effort.
///
/// Lazy query choice: KPIECE1 (or any planner) run with a static-only validity
/// checker; walls and tables are respected, movable objects ignored.

#include <memory>
#include <string>
#include <vector>

#include "ctamp/geometry/collision_world.hpp"
#include "ctamp/motion/crossing_route.hpp"
#include "ctamp/motion/effort.hpp"
#include "ctamp/motion/planner.hpp"
#include "ctamp/motion/swept_check.hpp"
#include "ctamp/motion/trajectory.hpp"
#include "ctamp/robot/robot_model.hpp"

namespace ctamp::motion {

/// Which part of the robot a query moves; the rest stays where `q` has it.
enum class Group { kBase, kArm, kWholeBody };

/// Limits of the motions, from the URDF and overridable in the scene.
struct MotionLimits {
  double base_linear_velocity = 0.5, base_linear_acceleration = 0.5;    ///< m/s, m/s²
  double base_angular_velocity = 1.0, base_angular_acceleration = 1.0;  ///< rad/s, rad/s²
  double arm_acceleration_factor = 2.0;  ///< joint acceleration limit = factor * velocity limit (1/s)
  std::vector<double> arm_velocity_override;  ///< per arm joint; empty = URDF limits
};

/// The outcome of a query on the robot.
struct RobotMotionResult {
  MotionStatus status = MotionStatus::kFailed;
  std::vector<Eigen::VectorXd> path;  ///< full robot configurations
  Trajectory trajectory;              ///< of the group's coordinates
  double effort = 0.0;                ///< under the effort model; +inf without an exact path
  /// Lazy queries only: movable objects the path crosses, in the order met.
  std::vector<geometry::PathContact> blocking;
  /// kInvalidStart, kInvalidGoal: what collides there, e.g. "arm_link_5 and
  /// table, arm_link_2 and arm_link_4" (link and object, or two links).
  std::string collision;
  double planning_seconds = 0.0;
  std::uint64_t validity_checks = 0;  ///< including the swept check's clearance queries
  /// The swept check's clearance queries (MotionQuery::swept_contact).
  std::uint64_t swept_distances = 0;
  bool exact() const { return status == MotionStatus::kExact; }
};

class RobotMotion {
 public:
  /// `world` must already hold the robot's bodies (set_robot) or they are added here.
  RobotMotion(std::shared_ptr<const robot::RobotModel> model, robot::PlanningGroups groups,
              geometry::CollisionWorld world, MotionLimits limits = {});

  const robot::RobotModel& model() const { return *model_; }
  const robot::PlanningGroups& groups() const { return groups_; }
  geometry::CollisionWorld& world() { return world_; }
  const geometry::CollisionWorld& world() const { return world_; }

  /// Workspace bounds of the base (m).
  void set_base_bounds(double x_min, double x_max, double y_min, double y_max);
  /// Adds what a query's answer depends on besides the query itself (the
  /// model, the limits, the bounds, the grid, every object of the world) to `f`.
  void fingerprint(geometry::Fingerprint& f) const;
  /// The same without the world's objects (CollisionWorld::object_prints).
  void layer_fingerprint(geometry::Fingerprint& f) const;
  MotionSpace space(Group g) const;
  /// The group's coordinates of a full configuration, and back.
  Eigen::VectorXd extract(Group g, const Eigen::VectorXd& q) const;
  Eigen::VectorXd insert(Group g, const Eigen::VectorXd& sub, Eigen::VectorXd q) const;

  /// True if `q` is collision free against the objects of `mode`, without self
  /// collision, and carries what is attached in the world.
  bool valid(const Eigen::VectorXd& q, geometry::CheckMode mode) const;
  /// What collides at q (the objects of `mode`, and self collision), as
  /// RobotMotionResult::collision says it; empty when q is valid.
  std::string collision_at(const Eigen::VectorXd& q, geometry::CheckMode mode) const;
  /// The same, optionally without the self-collision test (it does not change while only the base moves).
  bool valid(const Eigen::VectorXd& q, geometry::CheckMode mode, bool check_self) const;

  /// The movable objects that the robot, moving along `path` (full
  /// configurations, straight between them, the yaw the short way round),
  /// touches, in the order met, sampled every `contact_step` (m or rad): the
  /// lazy query's `blocking`, for a path known from elsewhere.
  std::vector<geometry::PathContact> movables_along(const std::vector<Eigen::VectorXd>& path,
                                                    double contact_step = 0.02) const;
  /// True when movables_along(path, contact_step) names some object; it stops
  /// at the first, and on a path that moves the base alone looks only where the
  /// robot comes within reach of a movable's footprint (a slide's test of
  /// whether the object is off a lazy path, asked at every step of the slide).
  bool touches_movables(const std::vector<Eigen::VectorXd>& path, double contact_step = 0.02) const;

  /// Plans `group` from `q_start` to `goal` (group coordinates), the rest of the
  /// robot fixed at q_start. A base query whose straight line is longer than
  /// options.max_length returns kTooLong before anything else. The straight
  /// line is tried first (when free it is the shortest path); base queries then consult the floor grid (a proof that
  /// no path exists: kNoPath, or that none is within options.max_length:
  /// kTooLong; or the shortest grid path, if the exact check accepts it);
  /// then the OMPL planner. kStaticOnly is the lazy query: its result lists the
  /// movable objects the path crosses, in order (path sampled every `contact_step` m or rad).
  RobotMotionResult plan(Group group, const Eigen::VectorXd& q_start, const Eigen::VectorXd& goal,
                         geometry::CheckMode mode, const MotionQuery& options, const EffortModel& effort,
                         const MotionContext& context = {}, double contact_step = 0.02) const;

  /// The swept check (swept_check.hpp) of `path` (full configurations) against
  /// the objects of `mode`, with what the world has attached to the robot.
  SweptCheck swept(const std::vector<Eigen::VectorXd>& path, geometry::CheckMode mode, double contact,
                   std::uint64_t max_distances) const;

  /// The cheapest route of the base centre from `q_from` (a full configuration)
  /// to `to` (x, y in m) through the
  /// world's movable objects (crossing_route.hpp), `per_metre` the effort of a
  /// metre of travel, on the floor grid of base queries, every footprint grown
  /// by the base's inscribed radius less half a cell's diagonal (the optimistic
  /// reading: a gap the robot passes only sideways is open).
  CrossingRoute crossing_route(const Eigen::VectorXd& q_from, const Eigen::Vector2d& to, double per_metre,
                               const CrossingCost& cost) const;
  /// A base path's price the same way (price_route): `path` full
  /// configurations from `path.front()`, as a lazy query returns them.
  CrossingRoute price_route(const std::vector<Eigen::VectorXd>& path, double per_metre, const CrossingCost& cost) const;

  /// The timing model of a group.
  TimingModel timing(Group g) const;
  /// Straight-line lower bound of a base motion (s).
  double base_lower_bound(const Eigen::VectorXd& q_from, const Eigen::VectorXd& q_to) const;
  /// Cell side (m) of the floor grid of base queries; 0 turns the grid off (OMPL alone).
  void set_grid_resolution(double metres) { grid_resolution_ = metres; }

 private:
  // Base queries between the straight line and OMPL: a proof that no path exists,
  // or the shortest grid path, validated (base_grid.hpp).
  void base_grid_plan(const Eigen::VectorXd& q_start, const MotionQuery& q, geometry::CheckMode mode,
                      const ValidityFn& fn, MotionResult& mr) const;
  // An exact path (group coordinates) as plan's answer: full configurations,
  // trajectory, effort and, for a lazy query, what it crosses.
  void take_path(RobotMotionResult& r, Group group, const std::vector<Eigen::VectorXd>& path,
                 const Eigen::VectorXd& q_start, geometry::CheckMode mode, const EffortModel& effort,
                 const MotionContext& context, double contact_step) const;
  // plan's swept check of r.path: a path that grazes an object of `mode` is
  // planned again at a finer resolution once, else fails naming what it grazes.
  void sweep(RobotMotionResult& r, Group group, const Eigen::VectorXd& q_start, geometry::CheckMode mode,
             const MotionQuery& q, const ValidityFn& fn, const EffortModel& effort, const MotionContext& context,
             double contact_step) const;
  // The floor grids' cell side (m): grid_resolution_, coarser on a large
  // workspace; kDefaultCell where the base queries' grid is off.
  double floor_cell() const;
  static constexpr double kDefaultCell = 0.05;
  // The floor grid and footprint radius of crossing routes from `q_from`.
  CrossingQuery crossing_query(const Eigen::VectorXd& q_from, double per_metre) const;
  std::shared_ptr<const robot::RobotModel> model_;
  robot::PlanningGroups groups_;
  geometry::CollisionWorld world_;
  MotionLimits limits_;
  std::vector<int> base_q_, arm_q_;
  double x_min_ = -5, x_max_ = 5, y_min_ = -5, y_max_ = 5;
  double grid_resolution_ = 0.05;
};

}  // namespace ctamp::motion
