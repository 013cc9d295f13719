// Reading the goal: a tiny s-expression reader (the goal is one line of a
// scene file), then every name checked against the scene and the domain, so
// that a typo is reported as bad input and never as an unsolvable task.
#include "ctamp/tamp/goal.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>
#include <sstream>

namespace ctamp::tamp {

namespace {

// An s-expression: a name (leaf) or a list; `offset` is its first character
// in the goal text, for messages.
struct Sexp {
  std::string name;
  std::vector<Sexp> items;
  bool list = false;
  std::size_t offset = 0;
};

class GoalReader {
 public:
  GoalReader(const io::Scene& scene) : scene_(scene), text_(scene.task.goal) {}

  [[noreturn]] void fail(std::size_t offset, const std::string& message) const {
    std::ostringstream m;
    m << message << " (at character " << offset + 1 << " of the goal '" << text_ << "')";
    throw io::SceneError(scene_.file, scene_.task.goal_line, scene_.task.goal_column, "task.goal", m.str());
  }

  Sexp read_all() {
    skip();
    if (pos_ >= text_.size()) fail(0, "the goal is empty");
    Sexp s = read();
    skip();
    if (pos_ < text_.size()) fail(pos_, "unexpected text after the goal's closing parenthesis");
    if (!s.list) fail(s.offset, "expected a parenthesised atom such as (robot-at LOCATION), got '" + s.name + "'");
    return s;
  }

 private:
  void skip() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
  }
  Sexp read() {
    skip();
    Sexp s;
    s.offset = pos_;
    if (pos_ >= text_.size()) fail(pos_, "unbalanced parentheses: a ')' is missing at the end");
    if (text_[pos_] == ')') fail(pos_, "unbalanced parentheses: unexpected ')'");
    if (text_[pos_] != '(') {
      while (pos_ < text_.size() && text_[pos_] != '(' && text_[pos_] != ')' &&
             !std::isspace(static_cast<unsigned char>(text_[pos_]))) {
        s.name += text_[pos_++];
      }
      return s;
    }
    s.list = true;
    ++pos_;
    for (skip(); pos_ < text_.size() && text_[pos_] != ')'; skip()) s.items.push_back(read());
    if (pos_ >= text_.size()) fail(s.offset, "unbalanced parentheses: this '(' is never closed");
    ++pos_;
    return s;
  }

  const io::Scene& scene_;
  const std::string& text_;
  std::size_t pos_ = 0;
};

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// The names the scene offers for a role, for "did you mean" style messages.
template <typename List, typename Keep>
std::string names_of(const List& list, Keep keep) {
  std::string out;
  for (const auto& e : list) {
    if (keep(e)) out += (out.empty() ? "" : ", ") + e.name;
  }
  return out.empty() ? "none" : out;
}

// The predicates an effect adds, conditional and quantified effects included.
void added_predicates(const pddl::Effect& e, std::set<int>& out) {
  if (e.kind == pddl::Effect::Kind::kAdd) out.insert(e.atom.predicate);
  for (const pddl::Effect& c : e.children) added_predicates(c, out);
}

bool is_scene_name(const io::Scene& scene, const std::string& n) {
  return scene.find_object(n) || std::any_of(scene.surfaces.begin(), scene.surfaces.end(), [&](const io::Surface& s) { return s.name == n; }) ||
         std::any_of(scene.locations.begin(), scene.locations.end(), [&](const io::Location& l) { return l.name == n; });
}

GoalAtom read_atom(const GoalReader& r, const Sexp& a, const io::Scene& scene, const pddl::Domain& domain,
                   const std::set<int>& skill_predicates) {
  if (!a.list || a.items.empty() || a.items[0].list) r.fail(a.offset, "expected an atom (PREDICATE ARG...)");
  const std::string pred = lower(a.items[0].name);
  std::vector<std::string> args;
  for (std::size_t i = 1; i < a.items.size(); ++i) {
    if (a.items[i].list) r.fail(a.items[i].offset, "an argument of (" + pred + " ...) must be a name");
    args.push_back(a.items[i].name);
  }
  const int p = domain.find_predicate(pred);
  if (p < 0) r.fail(a.offset, "the domain " + domain.file + " has no predicate '" + pred + "'");
  const std::size_t arity = domain.predicates[static_cast<std::size_t>(p)].params.size();
  if (args.size() != arity) {
    r.fail(a.offset, "(" + pred + " ...) takes " + std::to_string(arity) + " argument(s), got " + std::to_string(args.size()));
  }
  // The engine's skills read these fluents with these arities, whatever a
  // user's domain declares.
  const std::map<std::string, std::size_t> engine_arity{{"robot-at", 1}, {"holding", 1}, {"on", 2}, {"hand-empty", 0}};
  if (const auto it = engine_arity.find(pred); it != engine_arity.end() && it->second != args.size()) {
    r.fail(a.offset, "the engine reads (" + pred + " ...) with " + std::to_string(it->second) + " argument(s), got " +
                         std::to_string(args.size()));
  }
  GoalAtom g;
  auto movable = [&](const std::string& name, std::size_t arg) {
    const io::SceneObject* o = scene.find_object(name);
    if (!o) {
      r.fail(a.items[arg].offset, "unknown object '" + name + "' (movable objects of the scene: " +
                                      names_of(scene.objects, [](const io::SceneObject& x) { return x.movable; }) + ")");
    }
    if (!o->movable) r.fail(a.items[arg].offset, "'" + name + "' is not movable (the scene does not mark it movable)");
    if (!o->graspable) r.fail(a.items[arg].offset, "'" + name + "' is not graspable (the scene marks it graspable: false)");
  };
  if (pred == "robot-at") {
    g.kind = GoalAtom::Kind::kRobotAt;
    g.location = args[0];
    const auto it = std::find_if(scene.locations.begin(), scene.locations.end(),
                                 [&](const io::Location& l) { return l.name == g.location; });
    if (it == scene.locations.end()) {
      r.fail(a.items[1].offset, "unknown location '" + g.location + "' (locations of the scene: " +
                                    names_of(scene.locations, [](const io::Location&) { return true; }) + ")");
    }
    if (!it->base) {
      r.fail(a.items[1].offset, "location '" + g.location +
                                    "' is a floor region; a goal (robot-at L) needs a location with a base pose");
    }
  } else if (pred == "holding") {
    g.kind = GoalAtom::Kind::kHolding;
    g.object = args[0];
    movable(g.object, 1);
  } else if (pred == "on") {
    g.kind = GoalAtom::Kind::kOn;
    g.object = args[0];
    g.surface = args[1];
    movable(g.object, 1);
    const bool known = std::any_of(scene.surfaces.begin(), scene.surfaces.end(),
                                   [&](const io::Surface& s) { return s.name == g.surface; });
    if (!known) {
      r.fail(a.items[2].offset, "unknown surface '" + g.surface + "' (surfaces of the scene: " +
                                    names_of(scene.surfaces, [](const io::Surface&) { return true; }) + ")");
    }
  } else if (pred == "hand-empty") {
    g.kind = GoalAtom::Kind::kHandEmpty;
  } else if (skill_predicates.count(p)) {
    g.kind = GoalAtom::Kind::kFact;
    g.fact.push_back(pred);
    for (std::size_t i = 0; i < args.size(); ++i) {
      if (!is_scene_name(scene, args[i])) {
        r.fail(a.items[i + 1].offset, "unknown name '" + args[i] + "' (not an object, surface or location of the scene)");
      }
      g.fact.push_back(args[i]);
    }
  } else {
    r.fail(a.offset, "the engine has no skill that reaches (" + pred +
                         " ...) yet; goals are conjunctions of (robot-at L), (holding O), (on O S), (hand-empty)"
                         " and the atoms that actions with a registered skill add");
  }
  return g;
}

bool same(const GoalAtom& a, const GoalAtom& b) {
  return a.kind == b.kind && a.object == b.object && a.location == b.location && a.surface == b.surface &&
         a.fact == b.fact;
}

// Pairs of atoms no state satisfies together: reported as bad input, since
// the goal can be read at once to be impossible.
void check_consistent(const GoalReader& r, const Goal& g) {
  std::map<std::string, std::string> where;  // object -> surface or "the gripper"
  std::string robot_at, held;
  for (const GoalAtom& a : g.atoms) {
    std::string at;
    if (a.kind == GoalAtom::Kind::kOn) at = a.surface;
    if (a.kind == GoalAtom::Kind::kHolding) at = "the gripper";
    if (!at.empty()) {
      const auto [it, fresh] = where.emplace(a.object, at);
      if (!fresh && it->second != at) r.fail(0, "the goal wants " + a.object + " both on " + it->second + " and on " + at);
    }
    if (a.kind == GoalAtom::Kind::kHolding) {
      if (!held.empty()) r.fail(0, "the goal wants both " + held + " and " + a.object + " in the one gripper");
      held = a.object;
    }
    if (a.kind == GoalAtom::Kind::kRobotAt) {
      if (!robot_at.empty()) r.fail(0, "the goal wants the robot both at " + robot_at + " and at " + a.location);
      robot_at = a.location;
    }
  }
  if (!held.empty() && g.has(GoalAtom::Kind::kHandEmpty)) {
    r.fail(0, "the goal wants " + held + " in the gripper and the hand empty");
  }
}

}  // namespace

bool Goal::has(GoalAtom::Kind k) const {
  return std::any_of(atoms.begin(), atoms.end(), [k](const GoalAtom& a) { return a.kind == k; });
}

std::string Goal::held_object() const {
  for (const GoalAtom& a : atoms) {
    if (a.kind == GoalAtom::Kind::kHolding) return a.object;
  }
  return "";
}

std::vector<std::string> Goal::placed_objects() const {
  std::vector<std::string> out;
  for (const GoalAtom& a : atoms) {
    if (a.kind == GoalAtom::Kind::kOn) out.push_back(a.object);
  }
  return out;
}

Goal parse_goal(const io::Scene& scene, const pddl::Domain& domain, const std::vector<std::string>& skill_actions) {
  GoalReader r(scene);
  std::set<int> skill_predicates;
  for (const std::string& name : skill_actions) {
    const int i = domain.find_action(name);
    if (i >= 0) added_predicates(domain.actions[static_cast<std::size_t>(i)].effect, skill_predicates);
  }
  const Sexp top = r.read_all();
  std::vector<const Sexp*> atoms;
  if (!top.items.empty() && !top.items[0].list && lower(top.items[0].name) == "and") {
    for (std::size_t i = 1; i < top.items.size(); ++i) atoms.push_back(&top.items[i]);
    if (atoms.empty()) r.fail(top.offset, "(and) with no atom");
  } else if (!top.items.empty() && !top.items[0].list &&
             (lower(top.items[0].name) == "or" || lower(top.items[0].name) == "not" ||
              lower(top.items[0].name) == "exists" || lower(top.items[0].name) == "forall")) {
    r.fail(top.offset, "(" + lower(top.items[0].name) + " ...) goals are not supported; the goal is a conjunction of atoms");
  } else {
    atoms.push_back(&top);
  }
  Goal g;
  for (const Sexp* a : atoms) {
    GoalAtom atom = read_atom(r, *a, scene, domain, skill_predicates);
    const bool dup = std::any_of(g.atoms.begin(), g.atoms.end(), [&](const GoalAtom& x) { return same(x, atom); });
    if (!dup) g.atoms.push_back(std::move(atom));
  }
  check_consistent(r, g);
  return g;
}

std::string to_string(const GoalAtom& a) {
  switch (a.kind) {
    case GoalAtom::Kind::kRobotAt: return "(robot-at " + a.location + ")";
    case GoalAtom::Kind::kHolding: return "(holding " + a.object + ")";
    case GoalAtom::Kind::kOn: return "(on " + a.object + " " + a.surface + ")";
    case GoalAtom::Kind::kHandEmpty: return "(hand-empty)";
    case GoalAtom::Kind::kFact: {
      std::string t = "(";
      for (std::size_t i = 0; i < a.fact.size(); ++i) t += (i ? " " : "") + a.fact[i];
      return t + ")";
    }
  }
  return "?";
}

bool rests_on(const geometry::Shape& shape, const geometry::Isometry& pose, const io::Surface& surface,
              double tolerance) {
  const Eigen::Vector3d p = pose.translation();
  const double bottom = p.z() - shape.half_extents().z();
  return pose.linear()(2, 2) > 0.99 && p.x() >= surface.x_min && p.x() <= surface.x_max && p.y() >= surface.y_min &&
         p.y() <= surface.y_max && std::abs(bottom - surface.z) <= tolerance;
}

std::vector<std::string> unmet(const Goal& goal, const io::Scene& scene, const GoalCheckState& state,
                               double position_tolerance) {
  std::vector<std::string> out;
  auto num = [](double v) {
    std::ostringstream s;
    s.precision(2);
    s << std::fixed << v;
    return s.str();
  };
  for (const GoalAtom& a : goal.atoms) {
    const std::string atom = to_string(a);
    switch (a.kind) {
      case GoalAtom::Kind::kRobotAt:
        for (const io::Location& l : scene.locations) {
          if (l.name != a.location || !l.base) continue;
          const double d = std::hypot(state.x - l.base->x, state.y - l.base->y);
          if (d > position_tolerance) out.push_back(atom + ": the robot is " + num(d) + " m from " + a.location);
        }
        break;
      case GoalAtom::Kind::kHolding:
        if (state.held != a.object) {
          out.push_back(atom + ": the gripper holds " + (state.held.empty() ? std::string("nothing") : state.held));
        }
        break;
      case GoalAtom::Kind::kHandEmpty:
        if (!state.held.empty()) out.push_back(atom + ": the gripper holds " + state.held);
        break;
      case GoalAtom::Kind::kFact:
        if (!state.facts.count(a.fact)) out.push_back(atom + ": no skill made it true");
        break;
      case GoalAtom::Kind::kOn: {
        const io::SceneObject* o = scene.find_object(a.object);
        const auto it = state.poses.find(a.object);
        const io::Surface* sf = nullptr;
        for (const io::Surface& s : scene.surfaces) sf = s.name == a.surface ? &s : sf;
        if (!o || !sf || it == state.poses.end() || state.held == a.object) {
          out.push_back(atom + ": " + a.object + (state.held == a.object ? " is in the gripper" : " has no known pose"));
        } else if (!rests_on(o->shape, it->second, *sf)) {
          const Eigen::Vector3d p = it->second.translation();
          out.push_back(atom + ": " + a.object + " is at (" + num(p.x()) + ", " + num(p.y()) + ", " + num(p.z()) +
                        "), not resting on " + a.surface);
        }
        break;
      }
    }
  }
  return out;
}

}  // namespace ctamp::tamp
