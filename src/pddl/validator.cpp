#include "ctamp/pddl/validator.hpp"

#include <cctype>
#include <cstddef>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <unordered_set>
#include <utility>

#include "ctamp/pddl/parser.hpp"

namespace ctamp::pddl {

// ---------------------------------------------------------------- plan reading

namespace {

// Everything the PDDL lexer would accept inside a name; the plan reader does its
// own scanning because plan files are line-oriented and the lexer is not.
bool is_name_char(char c) {
  const auto u = static_cast<unsigned char>(c);
  return u > 0x20 && u != 0x7f && c != '(' && c != ')' && c != ';' && c != '[' && c != ']';
}

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string describe_char(char c) {
  const auto u = static_cast<unsigned char>(c);
  if (u >= 0x21 && u < 0x7f) return std::string("'") + c + "'";
  char buf[16];
  std::snprintf(buf, sizeof buf, "byte 0x%02x", u);
  return buf;
}

// Scans one line of a plan. `text` excludes the newline and the comment.
class LineScanner {
 public:
  LineScanner(const std::string& text, const std::string& file, int line) : s_(text), file_(file), line_(line) {}

  bool at_end() const { return i_ >= s_.size(); }
  char peek() const { return at_end() ? '\0' : s_[i_]; }
  void skip_blanks() {
    while (!at_end() && is_blank(s_[i_])) ++i_;
  }
  int column() const { return static_cast<int>(i_) + 1; }
  SourceLocation loc() const { return {file_, line_, column()}; }
  std::string found() const { return at_end() ? "end of line" : describe_char(peek()); }

  [[noreturn]] void fail(const std::string& expected) const {
    throw ParseError(loc(), "expected " + expected + ", found " + found(), expected, found());
  }

  // A number such as "12" or "12.5"; false if none starts here.
  bool number() {
    const std::size_t start = i_;
    while (!at_end() && std::isdigit(static_cast<unsigned char>(s_[i_]))) ++i_;
    if (peek() == '.') {
      ++i_;
      while (!at_end() && std::isdigit(static_cast<unsigned char>(s_[i_]))) ++i_;
    }
    if (i_ == start || (i_ == start + 1 && s_[start] == '.')) {
      i_ = start;
      return false;
    }
    return true;
  }

  std::string name() {
    const std::size_t start = i_;
    while (!at_end() && is_name_char(s_[i_])) ++i_;
    return lower(s_.substr(start, i_ - start));
  }

  void advance() { ++i_; }

 private:
  const std::string& s_;
  const std::string& file_;
  int line_;
  std::size_t i_ = 0;
};

}  // namespace

Plan read_plan_string(const std::string& text, const std::string& source_name) {
  Plan plan;
  std::size_t pos = 0;
  int line_no = 0;
  while (pos <= text.size()) {
    const std::size_t nl = text.find('\n', pos);
    const std::size_t end = nl == std::string::npos ? text.size() : nl;
    std::string line = text.substr(pos, end - pos);
    ++line_no;
    pos = end + 1;
    const std::size_t semi = line.find(';');
    if (semi != std::string::npos) line.erase(semi);

    LineScanner sc(line, source_name, line_no);
    sc.skip_blanks();
    if (sc.at_end()) continue;
    // Temporal planners and some IPC tools print "time: (action ...)".
    if (std::isdigit(static_cast<unsigned char>(sc.peek())) || sc.peek() == '.') {
      if (!sc.number()) sc.fail("a step number such as '0:'");
      sc.skip_blanks();
      if (sc.peek() != ':') sc.fail("':' after the step number");
      sc.advance();
      sc.skip_blanks();
    }
    if (sc.peek() != '(') sc.fail("'(' starting an action such as (move a b)");
    PlanStep step;
    step.loc = sc.loc();
    sc.advance();
    sc.skip_blanks();
    step.action = sc.name();
    if (step.action.empty()) sc.fail("an action name");
    for (;;) {
      sc.skip_blanks();
      if (sc.peek() == ')') break;
      if (sc.at_end()) sc.fail("')' closing the action (one action per line)");
      const std::string arg = sc.name();
      if (arg.empty()) sc.fail("an object name or ')'");
      step.args.push_back(arg);
    }
    sc.advance();
    sc.skip_blanks();
    // The duration suffix of temporal plans carries no meaning for sequential plans.
    if (sc.peek() == '[') {
      sc.advance();
      sc.skip_blanks();
      if (!sc.number()) sc.fail("a duration such as [1]");
      sc.skip_blanks();
      if (sc.peek() != ']') sc.fail("']' closing the duration");
      sc.advance();
      sc.skip_blanks();
    }
    if (!sc.at_end()) sc.fail("end of line after the action (one action per line)");
    plan.push_back(std::move(step));
  }
  return plan;
}

Plan read_plan_file(const std::string& path, const ParseLimits& limits) {
  return read_plan_string(read_text_file(path, limits.max_file_bytes), path);
}

// ---------------------------------------------------------------- validation

namespace {

struct GroundAtomHash {
  std::size_t operator()(const GroundAtom& a) const noexcept {
    std::size_t h = std::hash<int>()(a.predicate);
    for (int x : a.args) h = h * 1000003u ^ std::hash<int>()(x);
    return h;
  }
};

using State = std::unordered_set<GroundAtom, GroundAtomHash>;

// A failure found while executing a step; turned into the result's reason.
struct StepFailure {
  std::string what;
};

class Executor {
 public:
  Executor(const Domain& d, const Problem& p) : d_(d), p_(p), state_(p.init.begin(), p.init.end()) {
    for (const auto& fv : p.init_functions) {
      // The parser keeps duplicates; the first value is the one a reader sees first.
      functions_.emplace(std::make_pair(fv.function, fv.args), fv.value);
    }
  }

  const State& state() const { return state_; }

  // The objects a quantified variable of `types` ranges over. std::map keeps the
  // returned reference valid while nested quantifiers add entries.
  const std::vector<int>& objects_of(const std::vector<int>& types) {
    auto it = domains_.find(types);
    if (it != domains_.end()) return it->second;
    std::vector<int> objs;
    for (int o = 0; o < static_cast<int>(p_.objects.size()); ++o) {
      if (p_.object_has_type(d_, o, types)) objs.push_back(o);
    }
    return domains_.emplace(types, std::move(objs)).first->second;
  }

  int resolve(const Term& t, const std::vector<int>& b) const {
    if (!t.is_variable()) return t.index;
    const int o = b.at(static_cast<std::size_t>(t.index));
    // Every slot is bound by its parameter list or quantifier before use; an
    // unbound one means the AST is inconsistent, not that the plan is wrong.
    if (o < 0) throw std::logic_error("validator: unbound variable slot " + std::to_string(t.index));
    return o;
  }

  GroundAtom ground(const Atom& a, const std::vector<int>& b) const {
    GroundAtom g{a.predicate, {}};
    g.args.reserve(a.args.size());
    for (const auto& t : a.args) g.args.push_back(resolve(t, b));
    return g;
  }

  // Calls `visit` for every assignment of `vars` (from index k on) until it
  // returns true; the binding is restored afterwards either way.
  template <class F>
  bool any_binding(const std::vector<int>& vars, std::size_t k, const std::vector<TypedName>& slots,
                   std::vector<int>& b, F&& visit) {
    if (k == vars.size()) return visit();
    const int slot = vars[k];
    const int saved = b[static_cast<std::size_t>(slot)];
    const std::vector<int>& objs = objects_of(slots[static_cast<std::size_t>(slot)].types);
    bool stopped = false;
    for (int o : objs) {
      b[static_cast<std::size_t>(slot)] = o;
      if (any_binding(vars, k + 1, slots, b, visit)) {
        stopped = true;
        break;
      }
    }
    b[static_cast<std::size_t>(slot)] = saved;
    return stopped;
  }

  bool holds(const Formula& f, const std::vector<TypedName>& slots, std::vector<int>& b) {
    using FK = Formula::Kind;
    switch (f.kind) {
      case FK::kTrue: return true;
      case FK::kFalse: return false;
      case FK::kAtom: return state_.count(ground(f.atom, b)) > 0;
      case FK::kEquals: return resolve(f.atom.args[0], b) == resolve(f.atom.args[1], b);
      case FK::kNot: return !holds(f.children[0], slots, b);
      case FK::kAnd:
        for (const auto& c : f.children) {
          if (!holds(c, slots, b)) return false;
        }
        return true;
      case FK::kOr:
        for (const auto& c : f.children) {
          if (holds(c, slots, b)) return true;
        }
        return false;
      case FK::kImply: return !holds(f.children[0], slots, b) || holds(f.children[1], slots, b);
      case FK::kExists:
        return any_binding(f.vars, 0, slots, b, [&] { return holds(f.children[0], slots, b); });
      case FK::kForall:
        return !any_binding(f.vars, 0, slots, b, [&] { return !holds(f.children[0], slots, b); });
    }
    return false;
  }

  // Finds an assignment of `vars` for which `child` evaluates to `want` and
  // leaves it in `b`; false (and `b` unchanged) if there is none.
  bool find_witness(const Formula& f, bool want, const std::vector<TypedName>& slots, std::vector<int>& b) {
    std::vector<int> found;
    const bool ok = any_binding(f.vars, 0, slots, b, [&] {
      if (holds(f.children[0], slots, b) != want) return false;
      found = b;
      return true;
    });
    if (ok) b = found;
    return ok;
  }

  std::string term_str(const Term& t, const std::vector<TypedName>& slots, const std::vector<int>& b) const {
    if (!t.is_variable()) return p_.objects[static_cast<std::size_t>(t.index)].name;
    const int o = b[static_cast<std::size_t>(t.index)];
    return o >= 0 ? p_.objects[static_cast<std::size_t>(o)].name : slots[static_cast<std::size_t>(t.index)].name;
  }

  std::string types_str(const std::vector<int>& types) const {
    if (types.size() == 1) return d_.types[static_cast<std::size_t>(types[0])].name;
    std::string s = "(either";
    for (int t : types) s += " " + d_.types[static_cast<std::size_t>(t)].name;
    return s + ")";
  }

  // PDDL text of `f` with bound variables replaced by their objects.
  std::string render(const Formula& f, const std::vector<TypedName>& slots, const std::vector<int>& b) const {
    using FK = Formula::Kind;
    auto list = [&](const char* head) {
      std::string s = std::string("(") + head;
      for (const auto& c : f.children) s += " " + render(c, slots, b);
      return s + ")";
    };
    switch (f.kind) {
      case FK::kTrue: return "(and)";
      case FK::kFalse: return "(or)";
      case FK::kAtom: {
        std::string s = "(" + d_.predicates[static_cast<std::size_t>(f.atom.predicate)].name;
        for (const auto& t : f.atom.args) s += " " + term_str(t, slots, b);
        return s + ")";
      }
      case FK::kEquals:
        return "(= " + term_str(f.atom.args[0], slots, b) + " " + term_str(f.atom.args[1], slots, b) + ")";
      case FK::kNot: return list("not");
      case FK::kAnd: return list("and");
      case FK::kOr: return list("or");
      case FK::kImply: return list("imply");
      case FK::kExists:
      case FK::kForall: {
        std::string s = f.kind == FK::kExists ? "(exists (" : "(forall (";
        for (std::size_t i = 0; i < f.vars.size(); ++i) {
          const TypedName& v = slots[static_cast<std::size_t>(f.vars[i])];
          if (i > 0) s += " ";
          s += v.name + " - " + types_str(v.types);
        }
        return s + ") " + render(f.children[0], slots, b) + ")";
      }
    }
    return "?";
  }

  // `f` evaluates to !want. Returns the text of the innermost sub-formula we can
  // blame, phrased so that "<text> is false" is true: for want=false that is a
  // negated sub-formula. Where no single part is to blame (a false `or`, a
  // false `exists`) the whole sub-formula is reported.
  std::string blame(const Formula& f, bool want, const std::vector<TypedName>& slots, std::vector<int>& b) {
    using FK = Formula::Kind;
    auto whole = [&] { return want ? render(f, slots, b) : "(not " + render(f, slots, b) + ")"; };
    switch (f.kind) {
      case FK::kNot: return blame(f.children[0], !want, slots, b);
      case FK::kAnd:
        if (!want) return whole();
        for (const auto& c : f.children) {
          if (!holds(c, slots, b)) return blame(c, true, slots, b);
        }
        return whole();
      case FK::kOr:
        if (want) return whole();
        for (const auto& c : f.children) {
          if (holds(c, slots, b)) return blame(c, false, slots, b);
        }
        return whole();
      case FK::kImply:
        if (!want) return whole();
        return blame(f.children[1], true, slots, b);
      case FK::kExists:
      case FK::kForall: {
        // A false forall has a counterexample, a true exists (wanted false) a witness.
        const bool has_culprit = (f.kind == FK::kForall) == want;
        if (!has_culprit) return whole();
        std::vector<int> w = b;
        if (!find_witness(f, !want, slots, w)) return whole();
        return blame(f.children[0], want, slots, w);
      }
      default: return whole();
    }
  }

  // Gathers the effects of `e` under `b`, evaluating every condition in the
  // current (pre-step) state.
  void collect(const Effect& e, const std::vector<TypedName>& slots, std::vector<int>& b, std::vector<GroundAtom>& adds,
               std::vector<GroundAtom>& dels, double& cost, bool want_cost) {
    using EK = Effect::Kind;
    switch (e.kind) {
      case EK::kAnd:
        for (const auto& c : e.children) collect(c, slots, b, adds, dels, cost, want_cost);
        return;
      case EK::kAdd: adds.push_back(ground(e.atom, b)); return;
      case EK::kDelete: dels.push_back(ground(e.atom, b)); return;
      case EK::kForall:
        any_binding(e.vars, 0, slots, b, [&] {
          collect(e.children[0], slots, b, adds, dels, cost, want_cost);
          return false;
        });
        return;
      case EK::kWhen:
        if (holds(e.condition, slots, b)) collect(e.children[0], slots, b, adds, dels, cost, want_cost);
        return;
      case EK::kIncrease:
        if (want_cost) cost += cost_value(e.cost, slots, b);
        return;
    }
  }

  double cost_value(const CostExpr& c, const std::vector<TypedName>& slots, const std::vector<int>& b) const {
    if (c.kind == CostExpr::Kind::kNumber) return c.value;
    std::vector<int> args;
    for (const auto& t : c.args) args.push_back(resolve(t, b));
    auto it = functions_.find({c.function, args});
    if (it == functions_.end()) {
      std::string s = "(" + d_.functions[static_cast<std::size_t>(c.function)].name;
      for (const auto& t : c.args) s += " " + term_str(t, slots, b);
      throw StepFailure{"cost " + s + ") has no value in the problem's :init"};
    }
    return it->second;
  }

  void apply(const std::vector<GroundAtom>& adds, const std::vector<GroundAtom>& dels) {
    // Deletes first so that an atom both added and deleted ends up true.
    for (const auto& a : dels) state_.erase(a);
    for (const auto& a : adds) state_.insert(a);
  }

 private:
  const Domain& d_;
  const Problem& p_;
  State state_;
  std::map<std::pair<int, std::vector<int>>, double> functions_;
  std::map<std::vector<int>, std::vector<int>> domains_;
};

std::string step_str(const PlanStep& s) {
  std::string out = "(" + s.action;
  for (const auto& a : s.args) out += " " + a;
  return out + ")";
}

}  // namespace

ValidationResult validate_plan(const Domain& domain, const Problem& problem, const Plan& plan) {
  ValidationResult r;
  Executor ex(domain, problem);
  const bool metric = problem.minimize_total_cost;
  double cost = 0.0;

  for (std::size_t i = 0; i < plan.size(); ++i) {
    const PlanStep& step = plan[i];
    const std::string prefix = "step " + std::to_string(i + 1) + " " + step_str(step) + ": ";
    auto fail = [&](const std::string& why) {
      r.valid = false;
      r.failed_step = static_cast<int>(i);
      r.reason = prefix + why;
      r.cost = metric ? cost : static_cast<double>(i);
      return r;
    };

    const int ai = domain.find_action(step.action);
    if (ai < 0) return fail("unknown action '" + step.action + "'");
    const Action& act = domain.actions[static_cast<std::size_t>(ai)];
    if (step.args.size() != static_cast<std::size_t>(act.num_params)) {
      return fail("action '" + act.name + "' takes " + std::to_string(act.num_params) + " argument" +
                  (act.num_params == 1 ? "" : "s") + ", " + std::to_string(step.args.size()) + " given");
    }
    std::vector<int> binding(act.variables.size(), -1);
    for (std::size_t k = 0; k < step.args.size(); ++k) {
      const int o = problem.find_object(step.args[k]);
      if (o < 0) return fail("unknown object '" + step.args[k] + "'");
      const TypedName& param = act.variables[k];
      if (!problem.object_has_type(domain, o, param.types)) {
        return fail("argument " + std::to_string(k + 1) + " '" + step.args[k] + "' is not of type " +
                    ex.types_str(param.types) + " (parameter " + param.name + ")");
      }
      binding[k] = o;
    }
    if (!ex.holds(act.precondition, act.variables, binding)) {
      return fail("precondition " + ex.blame(act.precondition, true, act.variables, binding) + " is false");
    }
    std::vector<GroundAtom> adds, dels;
    double step_cost = 0.0;
    try {
      ex.collect(act.effect, act.variables, binding, adds, dels, step_cost, metric);
    } catch (const StepFailure& f) {
      return fail(f.what);
    }
    ex.apply(adds, dels);
    cost += step_cost;
  }

  r.cost = metric ? cost : static_cast<double>(plan.size());
  std::vector<int> gb(problem.goal_variables.size(), -1);
  if (!ex.holds(problem.goal, problem.goal_variables, gb)) {
    r.valid = false;
    r.failed_step = static_cast<int>(plan.size());
    r.reason = "goal not satisfied: " + ex.blame(problem.goal, true, problem.goal_variables, gb) + " is false";
    return r;
  }
  r.valid = true;
  r.failed_step = -1;
  return r;
}

}  // namespace ctamp::pddl
