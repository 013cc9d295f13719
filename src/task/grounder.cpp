// Grounding by relaxed reachability (a semi-naive fixpoint): an operator is
// instantiated when the last of its positive fluent preconditions becomes
// reachable, joined against the facts reached so far and the static facts.
// ADL is normalised on the way: negation pushed inward, universal quantifiers
// expanded over the objects, existential ones turned into extra schema
// variables, disjunction split into one schema per DNF disjunct.

#include <algorithm>
#include <chrono>
#include <cctype>
#include <deque>
#include <functional>
#include <iterator>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

#include "ctamp/task/task.hpp"
#include "ground_task_index.hpp"

namespace ctamp::task {

using pddl::Action;
using pddl::Effect;
using pddl::Formula;
using pddl::Term;

namespace {

// A literal of a normalised condition. For equality, args holds the two terms.
struct Lit {
  bool negated = false;
  bool equality = false;
  int predicate = -1;
  std::vector<Term> args;
};
using Conj = std::vector<Lit>;
using Dnf = std::vector<Conj>;

constexpr std::size_t kMaxDisjuncts = 100000;

}  // namespace

class Grounder {
 public:
  Grounder(const pddl::Domain& d, const pddl::Problem& p, const GroundingOptions& o) : d_(d), p_(p), opt_(o) {}
  std::shared_ptr<const GroundTask> run();

 private:
  struct Schema {
    int action = -1;  // -1: the artificial goal schema
    std::vector<std::vector<int>> slot_types;
    std::vector<Lit> pos_fluent, pos_static, others;  // others: negative literals and (in)equalities
    int num_params = 0;
    // Parts of the precondition that are not conjunctive literals (forall, or,
    // imply, ...): grounded per binding, after static simplification, as FF does.
    Formula residual;
    bool has_residual = false;
  };

  // ---- normalisation ----
  std::vector<Term> subst_args(const std::vector<Term>& args, const std::vector<Term>& sub) const {
    std::vector<Term> out = args;
    for (Term& t : out) {
      if (t.is_variable() && t.index < static_cast<int>(sub.size()) && !(sub[t.index].is_variable() && sub[t.index].index < 0)) {
        t = sub[t.index];
      }
    }
    return out;
  }
  // A disjunction with a true (empty) disjunct is true.
  static Dnf absorb(Dnf d) {
    for (const Conj& c : d) {
      if (c.empty()) return Dnf{Conj{}};
    }
    return d;
  }
  static Dnf product(const Dnf& a, const Dnf& b) {
    Dnf out;
    if (a.size() * b.size() > kMaxDisjuncts) throw GroundingError("condition too complex: its DNF exceeds 100000 disjuncts");
    out.reserve(a.size() * b.size());
    for (const Conj& x : a) {
      for (const Conj& y : b) {
        Conj c = x;
        c.insert(c.end(), y.begin(), y.end());
        out.push_back(std::move(c));
      }
    }
    return out;
  }
  // acc := acc AND x. A single conjunction is appended in place, so that long
  // conjunctions (forall expansions, big `and`s) are built in linear time.
  static void conjoin(Dnf& acc, const Dnf& x) {
    if (x.size() == 1) {
      for (Conj& c : acc) c.insert(c.end(), x[0].begin(), x[0].end());
    } else {
      acc = product(acc, x);
    }
  }
  Dnf dnf(const Formula& f, bool positive, std::vector<Term>& sub, std::vector<std::vector<int>>& slot_types);
  void expand_forall(const Formula& f, bool positive, std::size_t k, std::vector<Term>& sub,
                     std::vector<std::vector<int>>& slot_types, Dnf& acc);

  const std::vector<int>& objects_of(const std::vector<int>& types) {
    auto it = type_objects_.find(types);
    if (it != type_objects_.end()) return it->second;
    std::vector<int> objs;
    for (int o = 0; o < static_cast<int>(p_.objects.size()); ++o) {
      if (p_.object_has_type(d_, o, types)) objs.push_back(o);
    }
    return type_objects_.emplace(types, std::move(objs)).first->second;
  }

  void build_schema(int action, const Formula& pre, int num_params, const std::vector<pddl::TypedName>& vars);

  // One more candidate binding (see GroundingLimits::max_enumerations).
  void count_enumeration() {
    // A clock read per 4096 bindings: a few nanoseconds each, checked often enough for a 0.1 s deadline.
    if ((enumerations_ & 4095u) == 0 && opt_.termination.should_stop()) {
      throw GroundingStopped(opt_.termination.stop_requested() ? "grounding stopped on request"
                                                               : "time limit reached while grounding");
    }
    if (++enumerations_ > opt_.limits.max_enumerations) {
      throw GroundingError("grounding exceeded the limit of " + std::to_string(opt_.limits.max_enumerations) +
                           " enumerated bindings (quantified variables and parameters over the objects)");
    }
  }
  std::size_t enumerations_ = 0;

  // ---- reachability ----
  FactId intern(int pred, const std::vector<int>& args) {
    key_.assign(1, pred);
    key_.insert(key_.end(), args.begin(), args.end());
    auto it = index_->fact_ids.find(key_);
    if (it != index_->fact_ids.end()) return it->second;
    const FactId id = static_cast<FactId>(facts_.size());
    if (facts_.size() >= opt_.limits.max_facts) {
      throw GroundingError("grounding exceeded the limit of " + std::to_string(opt_.limits.max_facts) + " facts");
    }
    facts_.push_back({pred, args});
    reached_.push_back(0);
    index_->fact_ids.emplace(key_, id);
    return id;
  }
  void reach(FactId f) {
    if (!reached_[f]) {
      reached_[f] = 1;
      queue_.push_back(f);
      auto it = waiters_.find(f);
      if (it != waiters_.end()) {
        for (int pi : it->second) {
          if (--pending_[pi].missing == 0) ready_.push_back(pi);
        }
        waiters_.erase(it);
      }
    }
  }
  // An operator variant whose residual precondition needs facts not reached yet:
  // its effects are grounded (and reached) only once they all are.
  struct Pending {
    int schema;
    std::vector<int> binding;
    Operator op;
    int missing;
  };
  std::vector<Pending> pending_;
  std::unordered_map<FactId, std::vector<int>> waiters_;
  std::vector<int> ready_;
  void finish_operator(int si, const std::vector<int>& binding, Operator op);
  void flush_ready() {
    while (!ready_.empty()) {
      const int pi = ready_.back();
      ready_.pop_back();
      Pending p = std::move(pending_[pi]);
      finish_operator(p.schema, p.binding, std::move(p.op));
    }
  }
  bool is_static(int pred) const { return pred >= 0 && pred < static_cast<int>(fluent_.size()) && !fluent_[pred]; }
  bool static_true(int pred, const std::vector<int>& args) {
    key_.assign(1, pred);
    key_.insert(key_.end(), args.begin(), args.end());
    return index_->statics.count(key_) != 0;
  }
  void process(FactId f);
  bool unify(const Schema& s, const Lit& l, const std::vector<int>& tuple, std::vector<int>& binding,
             std::vector<int>& newly);
  void join(int schema, std::vector<int>& binding, std::vector<char>& done_fluent, std::vector<char>& done_static);
  void finish_binding(int schema, std::vector<int>& binding, std::size_t free_from, const std::vector<int>& free_slots);
  void emit(int schema, const std::vector<int>& binding);
  void emit_variant(int schema, const std::vector<int>& binding, const std::vector<int>& extra_pos,
                    const std::vector<int>& extra_neg);
  // `into`: the conditional effect being grounded, nullptr at the operator's top level.
  void ground_effect(const Effect& e, std::vector<int>& binding, Operator& op, ConditionalEffect* into);
  void ground_when(const Effect& e, std::vector<int>& binding, Operator& op, ConditionalEffect* outer);
  bool ground_condition(const Formula& cond, std::vector<int>& binding, std::vector<std::pair<std::vector<int>, std::vector<int>>>& out);
  double eval_cost(const pddl::CostExpr& c, const std::vector<int>& binding);
  bool lit_args(const Lit& l, const std::vector<int>& binding, std::vector<int>& out) const {
    out.clear();
    for (const Term& t : l.args) {
      const int v = t.is_variable() ? binding[t.index] : t.index;
      if (v < 0) return false;
      out.push_back(v);
    }
    return true;
  }

  const pddl::Domain& d_;
  const pddl::Problem& p_;
  GroundingOptions opt_;
  std::shared_ptr<GroundTask::Index> index_ = std::make_shared<GroundTask::Index>();
  std::vector<char> fluent_;
  std::vector<Schema> schemas_;
  std::unordered_map<std::vector<int>, std::vector<int>, VecHash> type_objects_;
  std::vector<Fact> facts_;
  std::vector<char> reached_;
  std::deque<FactId> queue_;
  // Processed fluent facts per predicate, with an index (pred, position, object) -> tuples.
  std::vector<std::vector<FactId>> processed_by_pred_;
  std::unordered_map<std::vector<int>, std::vector<FactId>, VecHash> processed_index_;
  std::vector<std::vector<std::vector<int>>> static_by_pred_;
  std::unordered_map<std::vector<int>, std::vector<int>, VecHash> static_index_;  // (pred,pos,obj) -> tuple idx
  // Triggers: predicate -> (schema, atom index).
  std::vector<std::vector<std::pair<int, int>>> triggers_;
  std::unordered_set<std::vector<int>, VecHash> emitted_;
  std::vector<Operator> ops_;
  // GroundingOptions::keep_cost_terms: what each operator's cost sums, by
  // operator (the one being grounded last).
  std::vector<std::vector<CostTerm>> op_terms_;
  std::unordered_map<std::vector<int>, double, VecHash> function_values_;
  std::vector<int> key_;
  int goal_pred_ = -1;
  bool has_cond_ = false;
  const std::vector<pddl::TypedName>* var_types_ = nullptr;
};

Dnf Grounder::dnf(const Formula& f, bool positive, std::vector<Term>& sub, std::vector<std::vector<int>>& slot_types) {
  using FK = Formula::Kind;
  switch (f.kind) {
    case FK::kTrue: return positive ? Dnf{Conj{}} : Dnf{};
    case FK::kFalse: return positive ? Dnf{} : Dnf{Conj{}};
    case FK::kAtom:
    case FK::kEquals: {
      Lit l;
      l.negated = !positive;
      l.equality = f.kind == FK::kEquals;
      l.predicate = l.equality ? -1 : f.atom.predicate;
      l.args = subst_args(f.atom.args, sub);
      // Ground static literals are decided now: this keeps quantifier
      // expansions small once the parameters are bound.
      bool ground = true;
      for (const Term& t : l.args) ground = ground && !t.is_variable();
      if (ground && (l.equality || is_static(l.predicate))) {
        std::vector<int> objs;
        for (const Term& t : l.args) objs.push_back(t.index);
        const bool holds = l.equality ? objs[0] == objs[1] : static_true(l.predicate, objs);
        return holds != l.negated ? Dnf{Conj{}} : Dnf{};
      }
      return Dnf{Conj{l}};
    }
    case FK::kNot: return dnf(f.children[0], !positive, sub, slot_types);
    case FK::kAnd:
    case FK::kOr: {
      const bool conj = (f.kind == FK::kAnd) == positive;
      Dnf acc = conj ? Dnf{Conj{}} : Dnf{};
      for (const Formula& c : f.children) {
        if (conj && acc.empty()) break;  // already false
        Dnf x = dnf(c, positive, sub, slot_types);
        if (conj) {
          conjoin(acc, x);
        } else {
          if (acc.size() + x.size() > kMaxDisjuncts) throw GroundingError("condition too complex: its DNF exceeds 100000 disjuncts");
          acc.insert(acc.end(), x.begin(), x.end());
        }
      }
      return conj ? acc : absorb(std::move(acc));
    }
    case FK::kImply: {
      if (positive) {
        Dnf a = dnf(f.children[0], false, sub, slot_types);
        Dnf b = dnf(f.children[1], true, sub, slot_types);
        a.insert(a.end(), b.begin(), b.end());
        return absorb(std::move(a));
      }
      return product(dnf(f.children[0], true, sub, slot_types), dnf(f.children[1], false, sub, slot_types));
    }
    case FK::kExists:
    case FK::kForall: {
      const bool existential = (f.kind == FK::kExists) == positive;
      if (existential) {
        std::vector<Term> saved;
        for (int v : f.vars) {
          saved.push_back(sub[v]);
          sub[v] = Term::variable(static_cast<int>(slot_types.size()));
          slot_types.push_back(v < static_cast<int>(var_types_->size()) ? (*var_types_)[v].types : std::vector<int>{0});
        }
        Dnf r = dnf(f.children[0], positive, sub, slot_types);
        for (std::size_t i = 0; i < f.vars.size(); ++i) sub[f.vars[i]] = saved[i];
        return r;
      }
      Dnf acc{Conj{}};
      expand_forall(f, positive, 0, sub, slot_types, acc);
      return acc;
    }
  }
  return Dnf{};
}

void Grounder::expand_forall(const Formula& f, bool positive, std::size_t k, std::vector<Term>& sub,
                             std::vector<std::vector<int>>& slot_types, Dnf& acc) {
  if (k == f.vars.size()) {
    conjoin(acc, dnf(f.children[0], positive, sub, slot_types));
    return;
  }
  const int v = f.vars[k];
  const Term saved = sub[v];
  const std::vector<int> objs = objects_of((*var_types_)[v].types);
  for (int o : objs) {
    count_enumeration();
    sub[v] = Term::object(o);
    expand_forall(f, positive, k + 1, sub, slot_types, acc);
    if (acc.empty()) break;  // the conjunction is already false
  }
  sub[v] = saved;
}

void Grounder::build_schema(int action, const Formula& pre, int num_params, const std::vector<pddl::TypedName>& vars) {
  var_types_ = &vars;
  std::vector<Term> sub;
  std::vector<std::vector<int>> slot_types;
  for (std::size_t i = 0; i < vars.size(); ++i) {
    sub.push_back(Term::variable(static_cast<int>(i)));
    slot_types.push_back(vars[i].types);
  }
  // Split the top-level conjunction: literals (and existentials over literals)
  // drive the join; everything else becomes the residual.
  std::function<bool(const Formula&)> simple = [&](const Formula& f) {
    using FK = Formula::Kind;
    switch (f.kind) {
      case FK::kTrue: case FK::kAtom: case FK::kEquals: return true;
      case FK::kNot: return f.children[0].kind == FK::kAtom || f.children[0].kind == FK::kEquals;
      case FK::kAnd: case FK::kExists:
        for (const Formula& c : f.children) {
          if (!simple(c)) return false;
        }
        return true;
      default: return false;
    }
  };
  Formula lifted, residual;
  lifted.kind = residual.kind = Formula::Kind::kAnd;
  std::function<void(const Formula&)> split = [&](const Formula& f) {
    if (f.kind == Formula::Kind::kAnd) {
      for (const Formula& c : f.children) split(c);
    } else if (simple(f)) {
      lifted.children.push_back(f);
    } else {
      residual.children.push_back(f);
    }
  };
  split(pre);
  const Dnf disjuncts = dnf(lifted, true, sub, slot_types);
  for (const Conj& c : disjuncts) {
    Schema s;
    s.action = action;
    s.num_params = num_params;
    s.slot_types = slot_types;
    s.has_residual = !residual.children.empty();
    if (s.has_residual) s.residual = residual;
    // dnf() has already decided every ground static literal and equality.
    for (const Lit& l : c) {
      if (l.equality || l.negated) {
        s.others.push_back(l);
      } else if (is_static(l.predicate)) {
        s.pos_static.push_back(l);
      } else {
        s.pos_fluent.push_back(l);
      }
    }
    schemas_.push_back(std::move(s));
  }
}

// Matches literal `l` against a ground tuple, extending `binding` (type-checked);
// the slots it binds are appended to `newly` so the caller can undo them.
bool Grounder::unify(const Schema& s, const Lit& l, const std::vector<int>& tuple, std::vector<int>& binding,
                     std::vector<int>& newly) {
  for (std::size_t i = 0; i < l.args.size(); ++i) {
    const Term& t = l.args[i];
    const int o = tuple[i];
    if (!t.is_variable()) {
      if (t.index != o) return false;
    } else if (binding[t.index] < 0) {
      binding[t.index] = o;
      newly.push_back(t.index);
      const std::vector<int>& allowed = objects_of(s.slot_types[t.index]);
      if (!std::binary_search(allowed.begin(), allowed.end(), o)) return false;
    } else if (binding[t.index] != o) {
      return false;
    }
  }
  return true;
}

void Grounder::process(FactId f) {
  const Fact fact = facts_[f];  // a copy: emitting operators interns new facts
  processed_by_pred_[fact.predicate].push_back(f);
  std::vector<int> k(3);
  for (std::size_t i = 0; i < fact.args.size(); ++i) {
    k[0] = fact.predicate;
    k[1] = static_cast<int>(i);
    k[2] = fact.args[i];
    processed_index_[k].push_back(f);
  }
  for (const auto& [si, ai] : triggers_[fact.predicate]) {
    const Schema& s = schemas_[si];
    std::vector<int> binding(s.slot_types.size(), -1);
    std::vector<int> newly;
    if (!unify(s, s.pos_fluent[ai], fact.args, binding, newly)) continue;
    std::vector<char> done_f(s.pos_fluent.size(), 0), done_s(s.pos_static.size(), 0);
    done_f[ai] = 1;
    join(si, binding, done_f, done_s);
  }
}

// Binds the remaining positive atoms one at a time, most-bound atom first.
void Grounder::join(int si, std::vector<int>& binding, std::vector<char>& done_f, std::vector<char>& done_s) {
  const Schema& s = schemas_[si];
  int best = -1, best_bound = -1;
  bool best_static = false;
  auto score = [&](const Lit& l) {
    int b = 0;
    for (const Term& t : l.args) b += (!t.is_variable() || binding[t.index] >= 0) ? 1 : 0;
    return b;
  };
  for (std::size_t i = 0; i < s.pos_static.size(); ++i) {
    if (done_s[i]) continue;
    const int b = score(s.pos_static[i]) * 2 + 1;  // statics are cheap filters: prefer them on ties
    if (b > best_bound) best = static_cast<int>(i), best_bound = b, best_static = true;
  }
  if (opt_.prune_unreachable) {
    for (std::size_t i = 0; i < s.pos_fluent.size(); ++i) {
      if (done_f[i]) continue;
      const int b = score(s.pos_fluent[i]) * 2;
      if (b > best_bound) best = static_cast<int>(i), best_bound = b, best_static = false;
    }
  }
  if (best < 0) {
    std::vector<int> free_slots;
    std::vector<char> used(s.slot_types.size(), 0);
    for (int i = 0; i < s.num_params; ++i) used[i] = 1;
    auto mark = [&](const std::vector<Lit>& ls) {
      for (const Lit& l : ls) {
        for (const Term& t : l.args) {
          if (t.is_variable()) used[t.index] = 1;
        }
      }
    };
    mark(s.others);
    mark(s.pos_fluent);
    for (std::size_t i = 0; i < used.size(); ++i) {
      if (used[i] && binding[i] < 0) free_slots.push_back(static_cast<int>(i));
    }
    finish_binding(si, binding, 0, free_slots);
    return;
  }
  const Lit& l = best_static ? s.pos_static[best] : s.pos_fluent[best];
  (best_static ? done_s : done_f)[best] = 1;
  // Candidate tuples: the shortest index list among the bound positions.
  const std::vector<int>* cand = nullptr;
  std::vector<int> k(3);
  for (std::size_t i = 0; i < l.args.size(); ++i) {
    const int v = l.args[i].is_variable() ? binding[l.args[i].index] : l.args[i].index;
    if (v < 0) continue;
    k[0] = l.predicate;
    k[1] = static_cast<int>(i);
    k[2] = v;
    const auto& idx = best_static ? static_index_ : processed_index_;
    auto it = idx.find(k);
    if (it == idx.end()) {
      (best_static ? done_s : done_f)[best] = 0;
      return;  // nothing matches
    }
    if (!cand || it->second.size() < cand->size()) cand = &it->second;
  }
  std::vector<int> all;
  if (!cand) {
    if (best_static) {
      all.resize(static_by_pred_[l.predicate].size());
      for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
      cand = &all;
    } else {
      cand = &processed_by_pred_[l.predicate];
    }
  }
  std::vector<int> newly;
  // The indexes are not modified while a fact is being processed, so `cand` stays valid.
  for (int c : *cand) {
    count_enumeration();
    const std::vector<int>& tuple = best_static ? static_by_pred_[l.predicate][c] : facts_[c].args;
    newly.clear();
    if (unify(s, l, tuple, binding, newly)) join(si, binding, done_f, done_s);
    for (int v : newly) binding[v] = -1;
  }
  (best_static ? done_s : done_f)[best] = 0;
}

void Grounder::finish_binding(int si, std::vector<int>& binding, std::size_t k, const std::vector<int>& free_slots) {
  const Schema& s = schemas_[si];
  if (k < free_slots.size()) {
    const int v = free_slots[k];
    for (int o : objects_of(s.slot_types[v])) {
      count_enumeration();
      binding[v] = o;
      finish_binding(si, binding, k + 1, free_slots);
    }
    binding[v] = -1;
    return;
  }
  std::vector<int> args;
  for (const Lit& l : s.others) {
    lit_args(l, binding, args);
    if (l.equality) {
      if ((args[0] == args[1]) == l.negated) return;
    } else if (is_static(l.predicate) && static_true(l.predicate, args)) {
      return;  // a negative static literal that is true
    }
  }
  emit(si, binding);
}

double Grounder::eval_cost(const pddl::CostExpr& c, const std::vector<int>& binding) {
  if (c.kind == pddl::CostExpr::Kind::kNumber) return c.value;
  std::vector<int> k{c.function};
  for (const Term& t : c.args) k.push_back(t.is_variable() ? binding[t.index] : t.index);
  auto it = function_values_.find(k);
  if (it == function_values_.end()) {
    std::string n = "(" + d_.functions[c.function].name;
    for (std::size_t i = 1; i < k.size(); ++i) n += " " + p_.objects[k[i]].name;
    throw GroundingError(p_.file + ": the cost function value " + n + ") is not defined in :init");
  }
  if (it->second < 0) throw GroundingError(p_.file + ": negative action cost from a cost function");
  return it->second;
}

// Grounds a `when` condition under the binding: each DNF disjunct, with its
// existential variables enumerated, becomes one (pos, neg) fact-list pair.
bool Grounder::ground_condition(const Formula& cond, std::vector<int>& binding,
                                std::vector<std::pair<std::vector<int>, std::vector<int>>>& out) {
  std::vector<Term> sub;
  std::vector<std::vector<int>> slot_types;
  for (std::size_t i = 0; i < binding.size(); ++i) {
    sub.push_back(binding[i] >= 0 ? Term::object(binding[i]) : Term::variable(static_cast<int>(i)));
    slot_types.push_back((*var_types_)[i].types);
  }
  const Dnf disj = dnf(cond, true, sub, slot_types);
  for (const Conj& c : disj) {
    std::vector<int> free;
    std::vector<char> seen(slot_types.size(), 0);
    for (const Lit& l : c) {
      for (const Term& t : l.args) {
        if (t.is_variable() && !seen[t.index]) seen[t.index] = 1, free.push_back(t.index);
      }
    }
    std::vector<int> b(slot_types.size(), -1);
    // Enumerate the free variables (existentials inside a when-condition act universally).
    std::function<void(std::size_t)> rec = [&](std::size_t k) {
      if (k < free.size()) {
        for (int o : objects_of(slot_types[free[k]])) {
          count_enumeration();
          b[free[k]] = o;
          rec(k + 1);
        }
        b[free[k]] = -1;
        return;
      }
      std::vector<int> pos, neg, args;
      for (const Lit& l : c) {
        lit_args(l, b, args);
        if (l.equality) {
          if ((args[0] == args[1]) == l.negated) return;
        } else if (is_static(l.predicate)) {
          if (static_true(l.predicate, args) == l.negated) return;
        } else {
          (l.negated ? neg : pos).push_back(intern(l.predicate, args));
        }
      }
      out.emplace_back(std::move(pos), std::move(neg));
    };
    rec(0);
  }
  return !out.empty();
}

void Grounder::ground_effect(const Effect& e, std::vector<int>& binding, Operator& op, ConditionalEffect* into) {
  using EK = Effect::Kind;
  switch (e.kind) {
    case EK::kAnd:
      for (const Effect& c : e.children) ground_effect(c, binding, op, into);
      return;
    case EK::kAdd:
    case EK::kDelete: {
      std::vector<int> args;
      for (const Term& t : e.atom.args) args.push_back(t.is_variable() ? binding[t.index] : t.index);
      const FactId f = intern(e.atom.predicate, args);
      const bool add = e.kind == EK::kAdd;
      if (add) reach(f);
      if (into) {
        (add ? into->add : into->del).push_back(f);
      } else {
        (add ? op.add : op.del).push_back(f);
      }
      return;
    }
    case EK::kForall: {
      std::function<void(std::size_t)> rec = [&](std::size_t k) {
        if (k == e.vars.size()) {
          ground_effect(e.children[0], binding, op, into);
          return;
        }
        for (int o : objects_of((*var_types_)[e.vars[k]].types)) {
          count_enumeration();
          binding[e.vars[k]] = o;
          rec(k + 1);
        }
        binding[e.vars[k]] = -1;
      };
      rec(0);
      return;
    }
    case EK::kWhen:
      ground_when(e, binding, op, into);
      return;
    case EK::kIncrease:
      if (p_.minimize_total_cost) {
        op.cost += eval_cost(e.cost, binding);
        if (!opt_.keep_cost_terms) return;
        if (op_terms_.size() <= ops_.size()) op_terms_.resize(ops_.size() + 1);
        CostTerm t;
        t.function = e.cost.kind == pddl::CostExpr::Kind::kFunction ? e.cost.function : -1;
        t.value = e.cost.value;
        for (const Term& a : e.cost.args) t.args.push_back(a.is_variable() ? binding[a.index] : a.index);
        op_terms_[ops_.size()].push_back(std::move(t));
      }
      return;
  }
}

// One conditional effect per binding and disjunct of the condition, holding
// every literal of the `when`'s effect (one condition test per firing, not one
// per literal); static conditions are already decided by ground_condition, and
// a condition false in every binding drops the effect.
void Grounder::ground_when(const Effect& e, std::vector<int>& binding, Operator& op, ConditionalEffect* outer) {
  std::vector<std::pair<std::vector<int>, std::vector<int>>> conds;
  if (!ground_condition(e.condition, binding, conds)) return;
  has_cond_ = true;
  for (auto& [pos, neg] : conds) {
    ConditionalEffect ce;
    if (outer) ce.pre_pos = outer->pre_pos, ce.pre_neg = outer->pre_neg;
    ce.pre_pos.insert(ce.pre_pos.end(), pos.begin(), pos.end());
    ce.pre_neg.insert(ce.pre_neg.end(), neg.begin(), neg.end());
    ground_effect(e.children[0], binding, op, &ce);
    if (!ce.add.empty() || !ce.del.empty()) op.cond.push_back(std::move(ce));
  }
}

void Grounder::emit(int si, const std::vector<int>& binding) {
  std::vector<int> key(binding);
  key.push_back(si);
  if (!emitted_.insert(std::move(key)).second) return;
  const Schema& s = schemas_[si];
  std::vector<std::pair<std::vector<int>, std::vector<int>>> alts;
  if (s.has_residual) {
    var_types_ = s.action >= 0 ? &d_.actions[s.action].variables : &p_.goal_variables;
    std::vector<int> b(var_types_->size(), -1);
    for (int i = 0; i < s.num_params; ++i) b[i] = binding[i];
    if (!ground_condition(s.residual, b, alts)) return;
  } else {
    alts.emplace_back();
  }
  for (auto& alt : alts) emit_variant(si, binding, alt.first, alt.second);
}

void Grounder::emit_variant(int si, const std::vector<int>& binding, const std::vector<int>& extra_pos,
                            const std::vector<int>& extra_neg) {
  const Schema& s = schemas_[si];
  Operator op;
  op.action = s.action;
  op.pre_pos = extra_pos;
  op.pre_neg = extra_neg;
  std::vector<int> args;
  for (const Lit& l : s.pos_fluent) {
    lit_args(l, binding, args);
    op.pre_pos.push_back(intern(l.predicate, args));
  }
  for (const Lit& l : s.others) {
    if (l.equality || is_static(l.predicate)) continue;
    lit_args(l, binding, args);
    op.pre_neg.push_back(intern(l.predicate, args));
  }
  if (opt_.prune_unreachable) {
    int missing = 0;
    const int pi = static_cast<int>(pending_.size());
    for (FactId f : extra_pos) {
      if (!reached_[f]) {
        ++missing;
        waiters_[f].push_back(pi);
      }
    }
    if (missing > 0) {
      pending_.push_back({si, binding, std::move(op), missing});
      return;
    }
  }
  finish_operator(si, binding, std::move(op));
}

void Grounder::finish_operator(int si, const std::vector<int>& binding, Operator op) {
  const Schema& s = schemas_[si];
  if (s.action < 0) {
    op.name = "(ctamp-goal-reached)";
    op.artificial = true;
    op.cost = 0.0;
    const FactId g = intern(goal_pred_, {});
    op.add.push_back(g);
    reach(g);
  } else {
    const Action& a = d_.actions[s.action];
    var_types_ = &a.variables;
    op.name = "(" + a.name;
    for (int i = 0; i < a.num_params; ++i) {
      op.args.push_back(binding[i]);
      op.name += " " + p_.objects[binding[i]].name;
    }
    op.name += ")";
    op.cost = p_.minimize_total_cost ? 0.0 : 1.0;
    std::vector<int> b(a.variables.size(), -1);
    for (int i = 0; i < a.num_params; ++i) b[i] = binding[i];
    ground_effect(a.effect, b, op, nullptr);
  }
  if (ops_.size() >= opt_.limits.max_operators) {
    throw GroundingError("grounding exceeded the limit of " + std::to_string(opt_.limits.max_operators) + " operators");
  }
  ops_.push_back(std::move(op));
}

namespace {
void sort_unique(std::vector<int>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}
}  // namespace

std::shared_ptr<const GroundTask> Grounder::run() {
  const auto t0 = std::chrono::steady_clock::now();
  const int np = static_cast<int>(d_.predicates.size());
  goal_pred_ = np;  // a synthetic predicate for compiled goals
  fluent_.assign(static_cast<std::size_t>(np) + 1, 0);
  fluent_[np] = 1;
  std::function<void(const Effect&)> mark = [&](const Effect& e) {
    if (e.kind == Effect::Kind::kAdd || e.kind == Effect::Kind::kDelete) fluent_[e.atom.predicate] = 1;
    for (const Effect& c : e.children) mark(c);
  };
  for (const Action& a : d_.actions) mark(a.effect);

  static_by_pred_.assign(static_cast<std::size_t>(np) + 1, {});
  std::size_t num_static = 0;
  for (const auto& g : p_.init) {
    if (fluent_[g.predicate]) continue;
    std::vector<int> k{g.predicate};
    k.insert(k.end(), g.args.begin(), g.args.end());
    if (!index_->statics.insert(k).second) continue;
    const int idx = static_cast<int>(static_by_pred_[g.predicate].size());
    static_by_pred_[g.predicate].push_back(g.args);
    for (std::size_t i = 0; i < g.args.size(); ++i) static_index_[{g.predicate, static_cast<int>(i), g.args[i]}].push_back(idx);
    ++num_static;
  }
  for (const auto& fv : p_.init_functions) {
    std::vector<int> k{fv.function};
    k.insert(k.end(), fv.args.begin(), fv.args.end());
    function_values_[k] = fv.value;
  }

  for (int a = 0; a < static_cast<int>(d_.actions.size()); ++a) {
    build_schema(a, d_.actions[a].precondition, d_.actions[a].num_params, d_.actions[a].variables);
  }
  // The goal: a plain conjunction of ground literals stays a Goal; anything
  // else (disjunction, quantifiers over free variables) becomes an artificial schema.
  Goal goal;
  {
    var_types_ = &p_.goal_variables;
    std::vector<Term> sub;
    std::vector<std::vector<int>> slot_types;
    for (std::size_t i = 0; i < p_.goal_variables.size(); ++i) {
      sub.push_back(Term::variable(static_cast<int>(i)));
      slot_types.push_back(p_.goal_variables[i].types);
    }
    const Dnf g = dnf(p_.goal, true, sub, slot_types);
    bool simple = g.size() == 1;
    if (simple) {
      for (const Lit& l : g[0]) {
        for (const Term& t : l.args) simple = simple && !t.is_variable();
      }
    }
    if (g.empty()) {
      goal.impossible = true;
    } else if (simple) {
      std::vector<int> args;
      for (const Lit& l : g[0]) {
        args.clear();
        for (const Term& t : l.args) args.push_back(t.index);
        if (l.equality) {
          if ((args[0] == args[1]) == l.negated) goal.impossible = true;
        } else if (is_static(l.predicate)) {
          if (static_true(l.predicate, args) == l.negated) goal.impossible = true;
        } else {
          (l.negated ? goal.neg : goal.pos).push_back(intern(l.predicate, args));
        }
      }
    } else {
      build_schema(-1, p_.goal, 0, p_.goal_variables);
      goal.pos.push_back(intern(goal_pred_, {}));
    }
  }

  processed_by_pred_.assign(static_cast<std::size_t>(np) + 1, {});
  triggers_.assign(static_cast<std::size_t>(np) + 1, {});
  for (int si = 0; si < static_cast<int>(schemas_.size()); ++si) {
    for (int ai = 0; ai < static_cast<int>(schemas_[si].pos_fluent.size()); ++ai) {
      triggers_[schemas_[si].pos_fluent[ai].predicate].emplace_back(si, ai);
    }
  }
  for (const auto& g : p_.init) {
    if (fluent_[g.predicate]) reach(intern(g.predicate, g.args));
  }
  std::vector<FactId> init_facts(queue_.begin(), queue_.end());
  // Schemas with no positive fluent precondition (or all of them when not pruning).
  for (int si = 0; si < static_cast<int>(schemas_.size()); ++si) {
    if (opt_.prune_unreachable && !schemas_[si].pos_fluent.empty()) continue;
    std::vector<int> binding(schemas_[si].slot_types.size(), -1);
    std::vector<char> df(schemas_[si].pos_fluent.size(), 0), ds(schemas_[si].pos_static.size(), 0);
    var_types_ = schemas_[si].action >= 0 ? &d_.actions[schemas_[si].action].variables : &p_.goal_variables;
    join(si, binding, df, ds);
  }
  if (opt_.prune_unreachable) {
    flush_ready();
    while (!queue_.empty()) {
      const FactId f = queue_.front();
      queue_.pop_front();
      process(f);
      flush_ready();
    }
  } else {
    for (auto& r : reached_) r = 1;
  }

  // Keep only reached facts; renumber.
  auto task = std::shared_ptr<GroundTask>(new GroundTask());
  std::vector<FactId> remap(facts_.size(), -1);
  for (std::size_t f = 0; f < facts_.size(); ++f) {
    if (!reached_[f]) continue;
    remap[f] = static_cast<FactId>(task->facts_.size());
    task->facts_.push_back(facts_[f]);
  }
  auto map_keep = [&](std::vector<int>& v) {
    std::vector<int> out;
    for (int f : v) {
      if (remap[f] >= 0) out.push_back(remap[f]);
    }
    sort_unique(out);
    v.swap(out);
  };
  bool unit = true, neg = false, cond = false;
  if (opt_.keep_cost_terms) op_terms_.resize(ops_.size());
  for (std::size_t oi = 0; oi < ops_.size(); ++oi) {
    Operator& op = ops_[oi];
    bool reachable = true;
    for (int f : op.pre_pos) reachable = reachable && remap[f] >= 0;
    if (!reachable) continue;  // a residual precondition that never became reachable
    map_keep(op.pre_pos);
    map_keep(op.pre_neg);  // unreached facts are never true: trivially satisfied
    map_keep(op.add);
    map_keep(op.del);
    std::vector<ConditionalEffect> kept;
    for (ConditionalEffect& ce : op.cond) {
      bool possible = true;
      for (int f : ce.pre_pos) possible = possible && remap[f] >= 0;
      if (!possible) continue;
      map_keep(ce.pre_pos);
      map_keep(ce.pre_neg);
      map_keep(ce.add);
      map_keep(ce.del);
      // Conditions implied by the operator's precondition are dropped.
      std::vector<int> rest;
      std::set_difference(ce.pre_pos.begin(), ce.pre_pos.end(), op.pre_pos.begin(), op.pre_pos.end(),
                          std::back_inserter(rest));
      ce.pre_pos.swap(rest);
      bool contradicts = false;
      for (int f : ce.pre_neg) contradicts = contradicts || std::binary_search(op.pre_pos.begin(), op.pre_pos.end(), f);
      for (int f : ce.pre_pos) contradicts = contradicts || std::binary_search(op.pre_neg.begin(), op.pre_neg.end(), f);
      if (contradicts || (ce.add.empty() && ce.del.empty())) continue;
      std::vector<int> rest_neg;
      std::set_difference(ce.pre_neg.begin(), ce.pre_neg.end(), op.pre_neg.begin(), op.pre_neg.end(),
                          std::back_inserter(rest_neg));
      ce.pre_neg.swap(rest_neg);
      if (ce.pre_pos.empty() && ce.pre_neg.empty()) {
        op.add.insert(op.add.end(), ce.add.begin(), ce.add.end());
        op.del.insert(op.del.end(), ce.del.begin(), ce.del.end());
        continue;
      }
      kept.push_back(std::move(ce));
    }
    op.cond.swap(kept);
    sort_unique(op.add);
    sort_unique(op.del);
    bool ok = true;
    for (int f : op.pre_neg) ok = ok && !std::binary_search(op.pre_pos.begin(), op.pre_pos.end(), f);
    if (!ok) continue;
    unit = unit && (op.cost == 1.0 || op.artificial);
    neg = neg || !op.pre_neg.empty();
    cond = cond || !op.cond.empty();
    for (const auto& ce : op.cond) neg = neg || !ce.pre_neg.empty();
    task->ops_.push_back(std::move(op));
    if (opt_.keep_cost_terms) task->cost_terms_.push_back(std::move(op_terms_[oi]));
  }
  auto idx = std::make_shared<GroundTask::Index>();
  idx->statics = std::move(index_->statics);
  for (std::size_t f = 0; f < task->facts_.size(); ++f) {
    std::vector<int> k{task->facts_[f].predicate};
    k.insert(k.end(), task->facts_[f].args.begin(), task->facts_[f].args.end());
    idx->fact_ids.emplace(std::move(k), static_cast<FactId>(f));
  }
  task->index_ = idx;
  task->init_ = State(static_cast<int>(task->facts_.size()));
  for (FactId f : init_facts) task->init_.set(remap[f]);
  for (FactId f : goal.pos) {
    if (remap[f] < 0) goal.impossible = true; else task->goal_.pos.push_back(remap[f]);
  }
  for (FactId f : goal.neg) {
    if (remap[f] >= 0) task->goal_.neg.push_back(remap[f]);
  }
  task->goal_.impossible = goal.impossible;
  sort_unique(task->goal_.pos);
  sort_unique(task->goal_.neg);
  for (FactId f : task->goal_.neg) {
    if (std::binary_search(task->goal_.pos.begin(), task->goal_.pos.end(), f)) task->goal_.impossible = true;
  }
  task->has_cond_ = cond;
  task->has_neg_ = neg || !task->goal_.neg.empty();
  task->uses_costs_ = p_.minimize_total_cost;
  task->kept_cost_terms_ = opt_.keep_cost_terms;
  task->unit_cost_ = unit;
  task->domain_ = d_;
  task->problem_ = p_;
  task->stats_.static_facts = num_static;
  task->stats_.schemas = schemas_.size();
  task->stats_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return task;
}

// ------------------------------------------------------------------ GroundTask

std::shared_ptr<const GroundTask> GroundTask::ground(const pddl::Domain& domain, const pddl::Problem& problem,
                                                     const GroundingOptions& options) {
  Grounder g(domain, problem, options);
  return g.run();
}

}  // namespace ctamp::task
