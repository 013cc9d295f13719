#pragma once
/// Motion planning with OMPL on a configuration space described without OMPL
/// types: an optional planar base (x, y, yaw) followed by bounded joints.
/// Planners by name: "kpiece" (geometric KPIECE1), "lbkpiece" (lazy
/// bi-directional KPIECE1), "rrtconnect", "prm", and "control-kpiece" (control
/// KPIECE1 driving the base as a unicycle; base-only spaces). Every query is
/// bounded by a ctamp::Termination and returns a status; only exact solutions count.
///
/// Configuration layout: [x, y, yaw, q_1 ... q_n] with a base, [q_1 ... q_n] without.
/// Units: metres and radians.

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <functional>
#include <string>
#include <vector>

#include "ctamp/core/termination.hpp"

namespace ctamp::motion {

/// The space to plan in.
struct MotionSpace {
  bool has_base = false;
  double x_min = -5, x_max = 5, y_min = -5, y_max = 5;  ///< base bounds (m)
  std::vector<double> joint_lower, joint_upper;         ///< per joint (rad or m)
  /// Base speed limits for control-kpiece (m/s, rad/s) and its control step (s).
  double base_linear_velocity = 0.5, base_angular_velocity = 1.0, control_step = 0.1;
  int dimension() const { return (has_base ? 3 : 0) + static_cast<int>(joint_lower.size()); }
};

/// Validity of a configuration: true when it may be visited.
using ValidityFn = std::function<bool(const Eigen::VectorXd&)>;

/// The outcome of a query, as OMPL's PlannerStatus but only exact paths are solutions.
/// kNoPath: proven that no path exists (the floor grid of a base query shows
/// start and goal disconnected); kFailed: the planner gave up without a proof;
/// kTooLong: proven that every path is longer than MotionQuery::max_length.
enum class MotionStatus { kExact, kApproximate, kTimeout, kInvalidStart, kInvalidGoal, kFailed, kNoPath, kTooLong };
std::string to_string(MotionStatus s);

struct MotionQuery {
  Eigen::VectorXd start, goal;
  std::string planner = "kpiece";
  /// Wall clock, stop flag, and a work budget: max_expansions() is the number
  /// of validity checks the query may make (0: none), the limit that makes a
  /// query stop at the same point on a loaded machine.
  Termination termination = Termination::after_seconds(5.0);
  bool simplify = true;
  /// Edge validation step in state-space distance (m, rad): edges are checked at
  /// least this densely. Obstacles thinner than it, or corners clipped by less,
  /// can be missed: pad the geometry when that matters.
  double resolution = 0.01;
  double goal_tolerance = 1e-3;  ///< for control-kpiece (distance in the state space)
  /// Base motions only: a path longer than this (m, in the plane) is not
  /// wanted. Where the floor grid proves every path longer, the query returns
  /// kTooLong at once; otherwise it plans as usual. A caller with a cost
  /// bound (a time budget times the top speed) saves the search for detours
  /// that could not pay.
  double max_length = std::numeric_limits<double>::infinity();
  /// RobotMotion queries: the swept check of an exact path (swept_check.hpp)
  /// lets no penetration deeper than this through between its waypoints (m);
  /// 0: off, the samples at `resolution` alone. Off by default: it costs a
  /// clearance query per step (about 170 per arm motion beside a table, which
  /// made tamp_bench's table and transport solves 3-4 times as long when every
  /// query had it), so the engine sweeps the motions of the plan it found
  /// (tamp::sweep_plan) rather than every answer.
  double swept_contact = 0.0;
  /// Clearance queries the swept check may make per path before it takes
  /// the samples' word for the rest (the work budget).
  std::uint64_t swept_distances = 20000;
};

struct MotionResult {
  MotionStatus status = MotionStatus::kFailed;
  std::vector<Eigen::VectorXd> path;  ///< start ... goal when exact
  double planning_seconds = 0.0;
  std::uint64_t validity_checks = 0;
  /// control-kpiece only: the sum of control durations (s), the unicycle's execution time.
  double control_duration = 0.0;
  bool exact() const { return status == MotionStatus::kExact; }
};

/// True if every state of the polyline `path` at `resolution` (state-space
/// distance: each segment split into ceil(length / resolution) equal steps,
/// its end included, its start not) satisfies `valid`; the coordinate at
/// `yaw_index` (-1: none) is taken the short way round. States are checked in
/// strides of 64, 16, 4 and 1 steps, each once: a colliding path usually
/// fails at one spot, found after a few dozen checks instead of a walk up to
/// it. `checks` is increased by the number of calls to `valid`. Throws
/// std::invalid_argument for a resolution that is not positive, or a segment
/// that is not finite or needs 10^8 steps or more.
bool polyline_valid(const std::vector<Eigen::VectorXd>& path, double resolution, int yaw_index, const ValidityFn& valid,
                    std::uint64_t& checks);

/// Plans one query. Throws std::invalid_argument for a bad space, sizes that do not
/// match, or an unknown planner name (naming the known ones).
MotionResult plan_motion(const MotionSpace& space, const ValidityFn& valid, const MotionQuery& query);

/// Seeds OMPL and every sampler ctamp makes, and restarts OMPL's stream of
/// seeds: the queries planned after it, in the same order, give the same
/// paths, however many were planned before in the process. tamp::solve calls
/// it at its start. The stream is process-wide: solves that run at the same
/// time in several threads draw from it in the order the threads get there,
/// so only solves run one after the other are reproducible.
void seed_motion_planning(std::uint64_t seed);

/// Figures of one planner in benchmark_motion.
struct BenchmarkRow {
  std::string planner;
  int runs = 0, exact = 0;
  std::vector<double> times, efforts;  ///< of the exact runs (s, effort units)
};

/// Runs the geometric `planners` `runs` times each on one query through OMPL's
/// tools::Benchmark, writing its log to `log_file` (plannerarena reads it; empty:
/// no log). `effort` turns an exact, shortcut path into its effort.
std::vector<BenchmarkRow> benchmark_motion(const MotionSpace& space, const ValidityFn& valid, const MotionQuery& query,
                                           const std::vector<std::string>& planners, int runs, double seconds,
                                           const std::string& log_file, const std::string& experiment,
                                           const std::function<double(const std::vector<Eigen::VectorXd>&)>& effort);

/// The known planner names.
std::vector<std::string> planner_names();

}  // namespace ctamp::motion
