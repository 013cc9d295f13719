#pragma once
/// The task's goal as the engine reads it: a conjunction of the domain's goal
/// fluents over the scene's names. A scene's `task.goal` is one atom or
/// `(and ATOM...)`, each atom one of
///   (robot-at LOCATION)   the base at a scene location with a base pose
///   (holding OBJECT)      a movable, graspable object in the gripper
///   (on OBJECT SURFACE)   the object resting on a `surfaces:` entry (anywhere on its region)
///   (hand-empty)          nothing in the gripper at the end
///   (P ARG...)            any predicate that an action with a user skill adds
///                         (SolverOptions::skills), over scene names
/// Names that the scene does not have, predicates that the domain does not
/// declare (or with the wrong number of arguments) and fluents the engine has no
/// skill for are bad input: parse_goal throws io::SceneError with the scene
/// file, the goal's line and column, the key `task.goal` and the bad name.

#include <map>
#include <set>
#include <string>
#include <vector>

#include "ctamp/geometry/shapes.hpp"
#include "ctamp/io/scene.hpp"
#include "ctamp/pddl/ast.hpp"

namespace ctamp::tamp {

/// One fluent of the goal conjunction.
struct GoalAtom {
  enum class Kind { kRobotAt, kHolding, kOn, kHandEmpty, kFact };
  Kind kind = Kind::kHandEmpty;
  std::string object;    ///< kHolding, kOn: a movable object of the scene
  std::string location;  ///< kRobotAt: a location with a base pose
  std::string surface;   ///< kOn: a surface of the scene
  std::vector<std::string> fact;  ///< kFact: the predicate, then its arguments (scene names)
};

/// The goal: its atoms in the order written (duplicates removed).
struct Goal {
  std::vector<GoalAtom> atoms;

  bool has(GoalAtom::Kind k) const;
  /// The object named by a (holding O) atom, or "" when there is none.
  std::string held_object() const;
  /// Objects the goal places (the O of every (on O S)).
  std::vector<std::string> placed_objects() const;
};

/// Reads and checks `scene.task.goal` against the scene's names and the
/// domain's predicates. `skill_actions`: the domain's actions that user skills
/// refine; the predicates their effects add may be goal atoms (kFact).
/// Throws io::SceneError (key `task.goal`) on bad input.
Goal parse_goal(const io::Scene& scene, const pddl::Domain& domain, const std::vector<std::string>& skill_actions = {});

/// The atom as PDDL text, e.g. "(on can shelf)".
std::string to_string(const GoalAtom& atom);

/// True if an upright object of `shape` at `pose` rests on `surface`: its
/// centre over the surface's region and its bottom within `tolerance` (m) of
/// the surface's height.
bool rests_on(const geometry::Shape& shape, const geometry::Isometry& pose, const io::Surface& surface,
              double tolerance = 0.02);

/// A geometric state to check a goal against (metres, radians).
struct GoalCheckState {
  double x = 0, y = 0;                                  ///< the base
  std::map<std::string, geometry::Isometry> poses;      ///< movable objects by name
  std::string held;                                     ///< "" when the hand is empty
  std::set<std::vector<std::string>> facts;             ///< atoms user skills made true (kFact)
};

/// The atoms of `goal` that `state` does not satisfy, each with the reason,
/// e.g. "(on can shelf): can is 0.42 m from shelf's region". Empty: reached.
/// `position_tolerance` is how far (m) the base may stand from a goal location.
std::vector<std::string> unmet(const Goal& goal, const io::Scene& scene, const GoalCheckState& state,
                               double position_tolerance = 0.1);

}  // namespace ctamp::tamp
