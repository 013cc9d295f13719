#pragma once
/// The TAMP engine (Castaman et al., Algorithms 1-3): a KTree of plans searched
/// by Traverse, a depth-first branch and bound. Every move-base edge is planned
/// lazily (movable objects ignored) for an admissible effort bound and the list
/// of movable objects in its way, and fully (the collision-free detour). For
/// each blocking object the engine also tries relocating it (pick it, carry it
/// to a sampled free placement away from the lazy path, place it), planning the
/// symbolic part with the task planner as TP(v, s) and TP(s, child). Both the
/// detour and every manipulation are costed by effort; the cheapest complete
/// plan wins. The baseline mode relocates an object only when no detour exists.

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "ctamp/core/termination.hpp"
#include "ctamp/io/world_builder.hpp"
#include "ctamp/motion/trajectory.hpp"

namespace ctamp::tamp {

/// Effort mode (the paper) or the "relocate only when blocked" baseline.
enum class Mode { kEffort, kBlockedOnly };

/// A placement an earlier plan used: where the object ended and how the robot stood.
struct PlacementHint {
  geometry::Isometry pose = geometry::Isometry::Identity();  ///< the object's; only floor position and yaw are kept
  /// Full configuration at the release (arm extended); reused when it still
  /// holds the object there in the new plan's grasp and is collision free,
  /// else a base pose is sampled. Empty: always sampled.
  Eigen::VectorXd robot;
};

class SkillRegistry;  // tamp/skill.hpp

struct SolverOptions {
  Mode mode = Mode::kEffort;
  std::string effort = "time";       ///< "time" or "energy"
  std::uint64_t seed = 1;
  double time_limit = 60.0;          ///< wall-clock budget of the whole solve (s)
  int max_attempts = 200;            ///< motion planner calls allowed per action of the root plan (a pick, a place, a drive to a location) before giving up; a query refused at once, its start or goal in collision, is not one
  /// Refinements of root-plan actions (a pick, a place, a drive to a location)
  /// that Traverse may make: MaxAttempts of the root search.
  int max_refinements = 100;
  /// Refinements kept per pick and per place of the root plan (other stances
  /// and placements): the branches Traverse weighs against each other, since
  /// the cheapest pick may stand far from what comes next. 1 by default: with
  /// 2, tamp_bench's rearrange plans were 0.2-1.4% cheaper at the median and
  /// took 3-6 times as long (2026-12-21).
  int root_alternatives = 1;
  /// Effort mode: first solve as the baseline (relocating only what blocks
  /// every way) with the same seed, and start the branch and bound with that
  /// plan's effort as c*. The plan is then never dearer than the baseline's,
  /// and branches that cannot beat it are pruned from the start; the cost is
  /// the baseline's planning time, less the motion queries both ask, which
  /// the effort search takes from the session's cache. False: c* starts at
  /// infinity (the paper's Traverse as written).
  bool baseline_first = true;
  /// Push and pull objects out of the way (the domain's push and pull). Off
  /// for a robot or a World that cannot (execute() turns it off for a World
  /// whose can_slide() is false).
  bool slides = true;
  int placements_per_object = 3;     ///< placement samples tried per blocking object
  int max_relocations = 3;           ///< depth: objects moved on one branch
  /// Other routes a drive tries where the objects in its lazy route's way can
  /// be moved, but no move refined beats c* (moved only dearly, or its moves
  /// lead nowhere): each the lazy query again with the objects tried as
  /// walls, past other movables (a light box in a side door where the crate
  /// on the direct line barely slides). Objects no skill can move at all are
  /// taken as walls whatever this says (up to three routes). 0 by default:
  /// with 2, tamp_bench's furniture and rooms found no cheaper plan on 5 seeds
  /// and took 2-5 times as long (furniture n=10 0.29 -> 1.35 s, rooms n=20
  /// 0.76 -> 2.29 s at the median; 2026-12-21), since every move aside on
  /// another route is sampled and refined. Tried at a drive's first level only.
  int other_routes = 0;
  /// Also the cheapest route through the movable objects (a floor grid on which
  /// crossing one costs a lower bound on moving it: a grasp and a release, or
  /// the time of a slide as deep as the route runs into it), where it passes
  /// other objects than the lazy route: a slightly longer way past one light
  /// box where the direct line crosses several, or one that barely slides.
  bool crossing_routes = true;
  std::string planner = "rrtconnect"; ///< motion planner for every query
  double query_time = 5.0;           ///< per motion query (s); exploratory queries get a fifth of it
  /// Validity checks per motion query (exploratory ones a fifth): the work
  /// budget that stops a query at the same point however loaded the machine,
  /// so that one seed gives one plan; query_time stays the outer limit. About
  /// 1-2 s of a query on a 2-core machine of 2026 (180 000 to 350 000 checks
  /// a second measured on the examples); 0: the wall clock alone.
  std::uint64_t query_checks = 300000;
  Termination stop;                  ///< shares a stop flag with the caller
  /// Replanning from an observed state: the scene object the gripper holds at
  /// the start (its scene pose is its pose in the hand). The plan then begins
  /// by putting it down on the floor beside the robot, unless it is the goal.
  std::string held_object;
  /// Placements worth trying first when an object must be moved, by object
  /// name: the states an earlier plan's place actions reached (a replan after
  /// an unexpected event reuses them). Each is checked like a fresh sample
  /// (inside the workspace, clear of the new path, free, reachable).
  std::map<std::string, std::vector<PlacementHint>> placement_hints;
  /// The arm's rest ("tucked") configuration, full robot vector; empty: the
  /// scene's start. A plan that starts with the arm elsewhere first tucks it.
  Eigen::VectorXd tucked;
  /// Receives one line per decision of the search (queries, branches, prunes),
  /// for debugging a scene; empty: nothing is formatted.
  std::function<void(const std::string&)> trace;
  /// Skills for actions of the scene's domain beyond the shipped ones (or
  /// replacing one of them), by action name; null: the engine's own only.
  std::shared_ptr<const SkillRegistry> skills;
};

/// One executed action of the solution.
struct SolvedAction {
  std::string name;                  ///< PDDL action, e.g. "move-base"
  std::vector<std::string> args;     ///< its arguments
  double duration = 0.0;             ///< s
  double effort = 0.0;               ///< under the effort model
  std::vector<Eigen::VectorXd> path; ///< full robot configurations (motions only)
  motion::Trajectory trajectory;     ///< motions only
  std::string object;                ///< pick/place: the object
  geometry::Isometry object_pose = geometry::Isometry::Identity();  ///< place, push, pull: where it ends
  /// A push or pull: `object` slides over the floor rigidly with the base
  /// along `path` (two base poses); the executor plays it with World::slide_to.
  bool slide = false;
};

struct SolverStats {
  int task_planner_calls = 0;
  int motion_queries = 0;
  int lazy_queries = 0;
  std::uint64_t collision_checks = 0;
  int ktree_nodes = 0;
  int branches_pruned = 0;
  /// Root-plan steps taken from an earlier solve's KTree edges, still valid,
  /// instead of being refined anew (a Session's replan; 0 in a first solve).
  int reused_edges = 0;
  /// Motion queries answered from the session's cache (asked before, by the
  /// baseline run or an earlier solve, in the same world): counted in
  /// motion_queries, not planned again.
  int cached_queries = 0;
  /// Symbolic problems grounded: a task planner call whose objects and
  /// static facts were grounded before (in this solve or, in a Session, an
  /// earlier one) searches that grounding from its own state, goal and
  /// costs instead, so this is at most task_planner_calls.
  int task_groundings = 0;
  /// Root-plan actions Traverse refined (SolverOptions::max_refinements
  /// bounds them): a pick, a place, a drive to a location; a move aside of
  /// what is in a drive's way is the drive's refinement, and the drive on
  /// from where it ends one more.
  int refinements = 0;
  /// Motions of the plan found that grazed something between their waypoints
  /// (the swept check) and were planned again clear of it.
  int reswept_motions = 0;
  double task_seconds = 0, motion_seconds = 0, total_seconds = 0;
};

enum class Status { kSolved, kUnsolvable, kLimitReached };

/// A KTree node as exported: state label, cost so far, parent ids.
struct KTreeNode {
  int id = 0;
  std::string label;
  double cost = 0.0;
  std::vector<int> parents;
  std::string edge;  ///< the action leading here from the first parent
  bool on_solution = false;
};

/// Where everything is when the plan ends, so that a reader can check the goal.
struct FinalState {
  double x = 0, y = 0, yaw = 0;                          ///< the base (m, rad)
  std::map<std::string, std::array<double, 4>> objects;  ///< every movable object: x, y, z (m), yaw (rad)
  std::string held;                                      ///< the object in the gripper; "" when empty
  Eigen::VectorXd q;                                     ///< the robot's full configuration
  std::vector<std::vector<std::string>> facts;           ///< atoms user skills made true: predicate, then arguments
};

/// A step of the root plan that was not carried out on some branch.
struct StepFailure {
  std::string step;  ///< the plan's step, e.g. "(pick can)" or "(move-base goal)"
  std::string why;   ///< what the skill found, or why it was not worth refining
  std::string kind;  ///< "proven" (no refinement exists), "sampling", "budget" or "pruned"
};

struct Solution {
  Status status = Status::kLimitReached;
  std::vector<SolvedAction> actions;
  double total_effort = std::numeric_limits<double>::infinity();
  std::vector<std::string> moved_objects;  ///< objects relocated by the plan
  SolverStats stats;
  std::string message;                     ///< why, when not solved; what was tried
  std::vector<KTreeNode> ktree;
  FinalState final_state;                  ///< set when solved
  /// The root search's dead ends, in the order met (also when solved: the
  /// branches the plan does not take).
  std::vector<StepFailure> failures;
};

/// Solves the scene's task: its goal (task.goal, a conjunction read by
/// parse_goal) from the scene's start. Throws io::SceneError for a goal with
/// a bad name, std::invalid_argument for a domain without the skills' actions.
Solution solve(const io::LoadedScene& scene, const SolverOptions& options);

std::string to_string(Status s);

/// The atoms of the scene's goal that a solved solution's final_state misses,
/// each with the reason (tamp::unmet); empty when the plan reaches the goal.
/// For checking a plan from outside the engine (tests, benchmarks, tools).
/// `skills`: the registry the solve had (its actions' atoms may be goals).
std::vector<std::string> unmet_goal(const io::LoadedScene& scene, const Solution& solution,
                                    const SkillRegistry* skills = nullptr);

}  // namespace ctamp::tamp
