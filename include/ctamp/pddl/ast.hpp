#pragma once
/// The lifted PDDL abstract syntax tree produced by the parser.
///
/// Names are lower-cased (PDDL is case-insensitive). Every reference is resolved
/// to an integer index during parsing, so later stages never look names up:
/// types, predicates, functions and objects are indices into the Domain's and
/// Problem's tables. Variables are numbered per action: parameters first
/// (0..k-1), then every quantified variable of the action gets its own slot.

#include <cstdint>
#include <string>
#include <vector>

#include "ctamp/pddl/error.hpp"

namespace ctamp::pddl {

/// The requirement flags the front end understands. Anything else is refused.
enum Requirement : std::uint32_t {
  kStrips = 1u << 0,
  kTyping = 1u << 1,
  kNegativePreconditions = 1u << 2,
  kDisjunctivePreconditions = 1u << 3,
  kEquality = 1u << 4,
  kExistentialPreconditions = 1u << 5,
  kUniversalPreconditions = 1u << 6,
  kConditionalEffects = 1u << 7,
  kActionCosts = 1u << 8,
};

/// A type; `parents` has one entry except for `(either ...)` declarations.
/// Type 0 is always "object".
struct Type {
  std::string name;
  std::vector<int> parents;
};

/// A typed list entry: a parameter, a quantified variable, an object or a constant.
/// `types` has several entries for `(either t1 t2)`; membership in any suffices.
struct TypedName {
  std::string name;
  std::vector<int> types;
  SourceLocation loc;
};

/// A term: a variable slot of the enclosing action (or of the goal's quantifiers)
/// or an object (index into Problem::objects; domain constants come first).
struct Term {
  enum class Kind : std::uint8_t { kVariable, kObject };
  Kind kind = Kind::kObject;
  int index = 0;

  static Term variable(int slot) { return {Kind::kVariable, slot}; }
  static Term object(int id) { return {Kind::kObject, id}; }
  bool is_variable() const { return kind == Kind::kVariable; }
  bool operator==(const Term& o) const { return kind == o.kind && index == o.index; }
};

/// An atom: predicate index and argument terms.
struct Atom {
  int predicate = 0;
  std::vector<Term> args;
};

/// A goal description / precondition. `children` holds sub-formulas, `vars`
/// the variable slots bound by a quantifier (with their types in `var_types`).
struct Formula {
  enum class Kind : std::uint8_t { kTrue, kFalse, kAtom, kEquals, kNot, kAnd, kOr, kImply, kExists, kForall };
  Kind kind = Kind::kTrue;
  Atom atom;                 ///< kAtom; for kEquals args[0] = args[1]
  std::vector<Formula> children;
  std::vector<int> vars;     ///< quantified slots (kExists, kForall)
  SourceLocation loc;
};

/// A numeric expression for `increase (total-cost) ...`: a constant or a
/// static function term.
struct CostExpr {
  enum class Kind : std::uint8_t { kNumber, kFunction };
  Kind kind = Kind::kNumber;
  double value = 0.0;
  int function = -1;
  std::vector<Term> args;
};

/// An effect. kAnd groups, kForall quantifies over `vars`, kWhen has
/// `condition` and a single child, kIncrease adds `cost` to total-cost.
struct Effect {
  enum class Kind : std::uint8_t { kAnd, kAdd, kDelete, kForall, kWhen, kIncrease };
  Kind kind = Kind::kAnd;
  Atom atom;
  std::vector<Effect> children;
  std::vector<int> vars;
  Formula condition;
  CostExpr cost;
  SourceLocation loc;
};

/// A predicate or function declaration.
struct Signature {
  std::string name;
  std::vector<TypedName> params;
  SourceLocation loc;
};

/// An action schema. `variables` lists every slot (parameters first).
struct Action {
  std::string name;
  int num_params = 0;
  std::vector<TypedName> variables;
  Formula precondition;  ///< kTrue when absent
  Effect effect;
  SourceLocation loc;
};

/// A parsed domain file.
struct Domain {
  std::string name;
  std::string file;
  std::uint32_t requirements = 0;
  std::vector<Type> types;             ///< types[0] is "object"
  std::vector<TypedName> constants;    ///< objects 0..constants.size()-1 of every problem
  std::vector<Signature> predicates;   ///< "=" is not among them (Formula::kEquals)
  std::vector<Signature> functions;    ///< total-cost (if declared) and static cost functions
  std::vector<Action> actions;
  int total_cost_function = -1;        ///< index of total-cost in functions, or -1

  int find_type(const std::string& n) const;
  int find_predicate(const std::string& n) const;
  int find_function(const std::string& n) const;
  int find_action(const std::string& n) const;
  /// True if type `t` is `ancestor` or a descendant of it.
  bool is_subtype(int t, int ancestor) const;
};

/// A ground function value from the problem's :init, e.g. (= (road-length a b) 7).
struct FunctionValue {
  int function = 0;
  std::vector<int> args;
  double value = 0.0;
};

/// A ground atom over object ids.
struct GroundAtom {
  int predicate = 0;
  std::vector<int> args;
  bool operator==(const GroundAtom& o) const { return predicate == o.predicate && args == o.args; }
};

/// A parsed problem file, resolved against its Domain.
struct Problem {
  std::string name;
  std::string domain_name;
  std::string file;
  /// Every object of the task: the domain's constants first, then :objects.
  std::vector<TypedName> objects;
  std::vector<GroundAtom> init;
  std::vector<FunctionValue> init_functions;
  Formula goal;
  std::vector<TypedName> goal_variables;  ///< slots used by quantifiers in the goal
  bool minimize_total_cost = false;       ///< (:metric minimize (total-cost))

  int find_object(const std::string& n) const;
  /// True if object `o` belongs to any of `types` (under the domain's hierarchy).
  bool object_has_type(const Domain& d, int o, const std::vector<int>& types) const;
};

/// "(name arg ...)" of a ground atom, for messages and output.
std::string to_string(const Domain& d, const Problem& p, const GroundAtom& a);

}  // namespace ctamp::pddl
