#pragma once
/// Conditional plans (the paper's contemplated events, Figure 1): the nominal
/// plan of the TAMP engine plus, at each point where a declared contingency
/// can happen (before the arm approaches a pick: the gripper is not empty, the
/// target is occluded), a branch planned in advance from the state the event
/// would leave. The executor observes and takes the branch; no replanning.

#include <cstddef>
#include <string>
#include <vector>

#include "ctamp/io/world_builder.hpp"
#include "ctamp/tamp/session.hpp"
#include "ctamp/tamp/solver.hpp"

namespace ctamp::execution {

/// A snapshot of the world as believed: robot, every known object, the hand.
struct WorldState {
  Eigen::VectorXd q;                     ///< full robot configuration
  std::vector<io::SceneObject> objects;  ///< static and movable, with their poses
  std::string held;                      ///< object in the gripper (its pose is in the hand)

  const io::SceneObject* find(const std::string& name) const;
  io::SceneObject* find(const std::string& name);
};

/// The scene's start state.
WorldState initial_state(const io::LoadedScene& scene);
/// The scene to plan from `state`: `base`'s robot, surfaces and task, the state's objects and configuration.
io::LoadedScene rebase(const io::LoadedScene& base, const WorldState& state);
/// The state the first `count` actions of `actions` lead to from `start` (held objects follow the tool).
WorldState state_after(const io::LoadedScene& base, const WorldState& start,
                       const std::vector<tamp::SolvedAction>& actions, std::size_t count);

/// Where a contingency is checked in a branch.
struct Decision {
  std::size_t action = 0;  ///< checked before this action of the branch runs
  int contingency = 0;     ///< index into scene.contingencies
  int child = -1;          ///< the branch taken when it happens; -1 when none could be planned
  std::string condition;   ///< e.g. "gripper holds mug"
  double probability = 0;  ///< of the event there
};

struct PlanBranch {
  int id = 0;
  int parent = -1;
  std::string condition;         ///< "" for the nominal plan
  tamp::Solution plan;           ///< from the branch's start
  WorldState start;
  std::vector<Decision> decisions;  ///< in action order
  double expected_effort = 0.0;  ///< from this branch's start, over its decisions
  double worst_effort = 0.0;
};

struct ConditionalPlan {
  std::vector<PlanBranch> branches;  ///< [0] is the nominal plan
  double planning_seconds = 0.0;
  bool solved() const { return !branches.empty() && branches[0].plan.status == tamp::Status::kSolved; }
  double expected_effort() const { return branches.empty() ? 0.0 : branches[0].expected_effort; }
  double worst_effort() const { return branches.empty() ? 0.0 : branches[0].worst_effort; }
  /// Contingencies with no branch (planning failed): the plan does not cover them.
  int uncovered() const;
  /// The decision tree as Graphviz DOT: a node per branch, edges labelled with the condition.
  std::string to_dot() const;
};

/// Plans the nominal plan from `start` and a branch for every contingency of
/// the scene at every point where it applies, down to `max_depth` levels (a
/// contingency is not expanded again below a branch that already met it).
/// Contingencies whose object is already known in `start` are not events any more.
/// Every branch is a solve of `session` (if given, else of one made here): a
/// replan after an unexpected event then reuses the edges of the session's
/// earlier solves that still hold (tamp/session.hpp), and a contingency's
/// branch the nominal plan's motion answers that its object leaves standing.
/// The session then holds the branches' KTrees too (their edges are checked
/// against the world before any is reused).
ConditionalPlan plan_conditional(const io::LoadedScene& scene, const WorldState& start,
                                 const tamp::SolverOptions& options, int max_depth = 2,
                                 tamp::Session* session = nullptr);

}  // namespace ctamp::execution
