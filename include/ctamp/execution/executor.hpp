#pragma once
/// Runs a conditional plan against a World, action by action, in small steps,
/// and monitors it: after each step the observation updates the world model
/// (new objects are added, moved ones updated, none is ever dropped from it)
/// and the rest of the plan is checked against it (look-ahead for collisions,
/// picks that would miss, a hand that is not as expected). A contemplated
/// event takes its branch of the conditional plan; an unexpected one replans
/// from the observed state, up to `max_attempts` times, then fails clearly.

#include <string>
#include <vector>

#include "ctamp/execution/conditional.hpp"
#include "ctamp/execution/world.hpp"
#include "ctamp/io/world_builder.hpp"
#include "ctamp/tamp/solver.hpp"

namespace ctamp::execution {

struct ExecutionOptions {
  tamp::SolverOptions solver;   ///< every (re)plan; its stop flag cancels execution too
  int max_attempts = 5;         ///< replans allowed before giving up
  int max_depth = 2;            ///< levels of contingency branches
  double step = 0.05;           ///< m (base) and rad (joints) between monitored configurations
  double pose_tolerance = 0.03; ///< m: a known object seen further than this from its believed pose has moved
  /// A replan first tries the placements the plan it replaces chose (still
  /// checked against the new state): the part of the old KTree that usually
  /// stays valid after a drop or a new obstacle, and the dearest to sample.
  bool reuse_placements = true;
  /// A replan searches the KTree of the nominal plans before (a tamp::Session)
  /// and takes the edges that still run in the world as seen; false: every
  /// replan is a fresh solve.
  bool reuse_tree = true;
};

/// Something the monitor noticed.
struct ExecutionEvent {
  double time = 0.0;      ///< s of execution
  std::size_t action = 0; ///< index in the plan being run
  std::string kind;       ///< "contemplated", "unexpected", "branch", "replan", "seen"
  std::string what;
  double x = 0.0, y = 0.0; ///< where the base was (m)
};

struct ReplanRecord {
  double time = 0.0;      ///< when (s of execution)
  std::string reason;
  double seconds = 0.0;   ///< planning latency (wall clock)
  std::string status;     ///< of the new plan
  double planned_effort = 0.0;
  /// Steps of the new plan taken from the KTree of the plans before (still
  /// valid in the world as seen), not planned anew.
  int reused_edges = 0;
};

/// An action as it was executed (possibly cut short).
struct ExecutedAction {
  std::string name;
  std::vector<std::string> args;
  double start = 0.0, duration = 0.0;  ///< s
  double effort = 0.0;
  bool completed = false;
  std::vector<Eigen::Vector3d> base_trace;  ///< x, y, yaw actually visited
};

struct ExecutionReport {
  bool succeeded = false;
  std::string message;             ///< the outcome in words; why, when it failed
  int replans = 0;
  std::vector<ExecutionEvent> events;
  std::vector<ReplanRecord> replan_log;
  std::vector<std::string> branches_taken;  ///< conditions of the branches taken
  std::vector<ExecutedAction> executed;
  double executed_effort = 0.0;    ///< under the planner's effort model
  double executed_time = 0.0;      ///< s
  double planned_effort = 0.0;     ///< of the first nominal plan
  double expected_effort = 0.0, worst_effort = 0.0;  ///< of the first conditional plan
  ConditionalPlan first_plan;
  WorldState belief;               ///< the final world model
  std::vector<std::string> ever_seen;  ///< objects the sensor reported at least once
};

/// Plans for `scene` (the prior world model) and executes in `world`.
ExecutionReport execute(const io::LoadedScene& scene, World& world, const ExecutionOptions& options);

}  // namespace ctamp::execution
