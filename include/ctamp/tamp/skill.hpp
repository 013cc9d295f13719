#pragma once
/// Skills: what refines an action of the task plan into motions. A
/// SkillRegistry binds a PDDL action schema of the domain, by name, to a
/// Skill; the engine reads every plan TP(s, goal) through it. The shipped
/// domain's actions (move-base, move-arm, pick, place, push, pull) have the engine's own
/// skills; a user's domain may add actions and bring a skill for each
/// (examples/custom_skill/): the skill tells the symbolic problem what its
/// action needs (SymbolicProblem), which ground actions of a plan are steps of
/// the KTree, an admissible bound of a step's effort, and how to refine it,
/// with the engine's drives and arm motions at hand (SkillContext).
///
/// A goal may then name the predicates such an action adds, e.g.
/// "(and (wiped table2) (robot-at start))": the state carries them as facts.

#include <map>
#include <memory>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "ctamp/tamp/ktree.hpp"
#include "ctamp/tamp/solver.hpp"
#include "ctamp/tamp/traverse.hpp"

namespace ctamp::motion {
class EffortModel;
}

namespace ctamp::tamp {

/// A ground atom a skill made true: the predicate, then its arguments (scene names).
using Fact = std::vector<std::string>;

/// The world where a step of the plan starts or ends: what a KTree node holds.
struct WorldState {
  Eigen::VectorXd q;                                ///< the robot's full configuration (m, rad)
  std::map<std::string, geometry::Isometry> poses;  ///< every movable object, world frame (m)
  std::string held;                                 ///< the object in the gripper; "" when empty
  std::set<Fact> facts;                             ///< atoms set by skills of a user's actions
};

/// One way a skill found to do a step.
struct SkillOutcome {
  double effort = KTree<int>::kInf;   ///< under the solve's effort model
  std::vector<SolvedAction> actions;  ///< what the robot does, in order
  WorldState end;
  std::vector<std::string> moved;  ///< objects moved out of the way on the way
  /// The exported KTree node (Solution::ktree) where it ends; -1: the engine adds one.
  int ktree_node = -1;
  /// True when the outcome does something else than the step and ends short
  /// of it (an object in the way moved aside): a KTree edge of its own, after
  /// which the plan on, the step again among it, is asked for anew from `end`.
  bool replan = false;
};

/// A skill's answer for one step: its outcomes, or why there is none.
struct SkillResult {
  std::vector<SkillOutcome> outcomes;
  FailureReason reason = FailureReason::kSampling;
  std::string why;
};

/// An axis-aligned area of the floor (m) within `slack` of which the robot
/// stands to do a step: for the admissible drive bound between steps.
struct StandArea {
  Eigen::Vector2d lo = Eigen::Vector2d::Zero(), hi = Eigen::Vector2d::Zero();
  double slack = 0.0;
};

/// An admissible bound of a step: the effort of its own work (not its drive),
/// and where the robot stands for it (nullopt: where it already is).
struct StepBound {
  double effort = 0.0;
  std::optional<StandArea> stand;
};

/// A ground action of a task plan as a skill reads it.
struct PlanStep {
  std::string action;                  ///< the schema's name
  std::vector<std::string> symbols;    ///< its arguments as the symbolic problem names them
  std::vector<std::string> scene;      ///< the scene name behind each symbol; "" for none
};

/// What the reading of a plan into steps tracks from action to action.
struct PlanReading {
  bool holding = false;  ///< the symbolic state after the actions read so far has an object in hand
};

/// The symbolic problem of TP(s, goal) as a skill adds to it. Scene names
/// become symbols through `symbol`; a stance gets drive costs to every other
/// base pose of the problem (straight-line bounds less the slacks).
class SymbolicProblem {
 public:
  virtual ~SymbolicProblem() = default;
  /// The symbol of a scene object, surface or location (declared with its type on first use).
  virtual std::string symbol(const std::string& scene_name) = 0;
  /// Declares a base pose `name` at `at` (m) from which the robot may stand
  /// up to `slack` (m) away, with drive costs.
  virtual void stance(const std::string& name, const Eigen::Vector2d& at, double slack) = 0;
  virtual void object(const std::string& name, const std::string& type) = 0;
  virtual void fact(const std::string& predicate, const std::vector<std::string>& args) = 0;
  /// A static cost of the domain, e.g. ("wipe-cost", {surface symbol}, seconds).
  virtual void cost(const std::string& function, const std::vector<std::string>& args, double value) = 0;
};

/// The engine as a skill uses it while refining a step.
class SkillContext {
 public:
  virtual ~SkillContext() = default;
  virtual const io::LoadedScene& scene() const = 0;
  virtual const motion::EffortModel& effort_model() const = 0;
  /// The arm's rest for driving (full configuration; robot.poses.tucked or the start).
  virtual const Eigen::VectorXd& tucked() const = 0;
  /// The base from `s` to `base` (x, y, yaw; m, rad) with the arm as it is:
  /// the detour or relocations of what is in the way, whichever is cheaper;
  /// none dearer than `budget`. Empty outcomes: no way found (with why).
  virtual SkillResult drive(const WorldState& s, const Eigen::Vector3d& base, const std::string& label,
                            double budget) = 0;
  /// The arm from `s` to the arm joints of `q` (full configuration), every collision checked.
  virtual SkillResult move_arm(const WorldState& s, const Eigen::VectorXd& q, const std::string& label) = 0;
  /// Admissible: the effort of driving `metres` in a straight line at the base's limits.
  virtual double drive_bound(double metres) const = 0;
  /// The solve's random source (seeded by SolverOptions::seed).
  virtual std::mt19937_64& rng() = 0;
  /// One line of the solve's trace (SolverOptions::trace).
  virtual void trace(const std::string& line) = 0;
};

/// A movable object in the way of a motion (the lazy query met it on the path
/// that ignores movable objects): what a skill may move aside.
struct Blocker {
  std::string object;
  std::vector<Eigen::VectorXd> path;  ///< the motion's lazy path, full configurations
  Eigen::VectorXd target;             ///< where the motion goes (full configuration)
};

/// Refines the ground actions of one PDDL action schema.
class Skill {
 public:
  virtual ~Skill() = default;
  /// Adds what the action needs to TP(s, goal)'s problem (objects, facts,
  /// costs). Called for every root plan; default: nothing.
  virtual void contribute(SymbolicProblem& problem, const WorldState& s) const {
    (void)problem, (void)s;
  }
  /// The KTree step of a ground action of the plan (its arguments as scene
  /// names, say), or nullopt when it is no step of its own (the neighbouring
  /// steps' skills plan it). May update `reading`. Default: the action with
  /// its scene arguments (symbols where there is no scene name).
  virtual std::optional<TreeAction> step(const PlanStep& a, PlanReading& reading) const;
  /// True for a drive to a waypoint: dropped from the plan when a later step
  /// drives itself to where it works. Default: false.
  virtual bool waypoint() const { return false; }
  /// True when the skill drives the robot to where it works (a drive before it
  /// is then a waypoint). Default: true.
  virtual bool drives_itself() const { return true; }
  /// An admissible bound of the step from `s` (`first`: the plan's next step,
  /// the objects still where `s` has them). Default: 0 effort, standing still.
  virtual StepBound bound(const SkillContext& c, const WorldState& s, const TreeAction& a, bool first) const {
    (void)c, (void)s, (void)a, (void)first;
    return {};
  }
  /// The ways to do step `a` from `s`, none dearer than `budget` wanted.
  virtual SkillResult refine(SkillContext& c, const WorldState& s, const TreeAction& a, double budget) = 0;
  /// The paper's findPossibleActions / findEffectStates for `b.object` in the
  /// way of a motion from `s`: the ways this skill moves it so that the
  /// motion can go on (each outcome ends where the robot stands after it),
  /// none dearer than `budget`. The engine weighs them, after every skill's,
  /// against the detour; it asks only while moving an object aside could beat
  /// c*, counting at least a grasp and a release for it. Default: none, with
  /// an empty `why` (the skill moves nothing aside).
  virtual SkillResult clear(SkillContext& c, const WorldState& s, const Blocker& b, double budget) {
    (void)c, (void)s, (void)b, (void)budget;
    return {};
  }
};

inline std::optional<TreeAction> Skill::step(const PlanStep& a, PlanReading& reading) const {
  (void)reading;
  TreeAction t{a.action, {}};
  for (std::size_t i = 0; i < a.symbols.size(); ++i) {
    t.args.push_back(i < a.scene.size() && !a.scene[i].empty() ? a.scene[i] : a.symbols[i]);
  }
  return t;
}

/// Skills by the PDDL action schema they refine.
class SkillRegistry {
 public:
  /// Binds `action` (a schema of the scene's domain) to `skill`; replaces an earlier binding.
  void add(const std::string& action, std::shared_ptr<Skill> skill) { skills_[action] = std::move(skill); }
  /// The skill of `action`, or nullptr.
  Skill* find(const std::string& action) const {
    const auto it = skills_.find(action);
    return it == skills_.end() ? nullptr : it->second.get();
  }
  /// Adds every binding of `other`, replacing those of the same actions.
  void merge(const SkillRegistry& other) {
    for (const auto& [name, skill] : other.skills_) skills_[name] = skill;
  }
  std::vector<std::string> actions() const {
    std::vector<std::string> out;
    for (const auto& [name, skill] : skills_) out.push_back(name);
    return out;
  }

 private:
  std::map<std::string, std::shared_ptr<Skill>> skills_;
};

}  // namespace ctamp::tamp
