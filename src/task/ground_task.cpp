// The grounded task's queries (facts by name, states, applying operators) and
// its cost view.
#include <cctype>
#include <map>
#include <sstream>
#include <stdexcept>

#include "ctamp/task/task.hpp"
#include "ground_task_index.hpp"

namespace ctamp::task {

const std::vector<CostTerm>& GroundTask::cost_terms(OpId o) const {
  static const std::vector<CostTerm> none;
  return kept_cost_terms_ && o >= 0 && o < num_operators() ? cost_terms_[static_cast<std::size_t>(o)] : none;
}

namespace {

// The sum of `terms` under `table` ([function, args...] -> value); names the
// function whose value is missing or negative.
double recost(const pddl::Domain& domain, const pddl::Problem& problem, const Operator& op,
              const std::vector<CostTerm>& terms, const std::map<std::vector<int>, double>& table) {
  double cost = 0.0;
  for (const CostTerm& t : terms) {
    if (t.function < 0) {
      cost += t.value;
      continue;
    }
    std::vector<int> k{t.function};
    k.insert(k.end(), t.args.begin(), t.args.end());
    const auto it = table.find(k);
    if (it != table.end() && it->second >= 0) {
      cost += it->second;
      continue;
    }
    std::string name = "(" + domain.functions[static_cast<std::size_t>(t.function)].name;
    for (int a : t.args) name += " " + problem.objects[static_cast<std::size_t>(a)].name;
    name += ")";
    if (it == table.end()) throw GroundingError("the cost view has no value of " + name + ", which " + op.name + " needs");
    throw GroundingError("the cost view gives " + name + " a negative value");
  }
  return cost;
}

}  // namespace

std::shared_ptr<const GroundTask> GroundTask::with_costs(const std::vector<pddl::FunctionValue>& values) const {
  if (uses_costs_ && !kept_cost_terms_) {
    throw std::logic_error("GroundTask::with_costs: the task was grounded without GroundingOptions::keep_cost_terms");
  }
  std::map<std::vector<int>, double> table;
  for (const pddl::FunctionValue& v : values) {
    std::vector<int> k{v.function};
    k.insert(k.end(), v.args.begin(), v.args.end());
    table[k] = v.value;
  }
  auto out = std::shared_ptr<GroundTask>(new GroundTask(*this));
  out->problem_.init_functions = values;
  bool unit = true;
  for (std::size_t o = 0; o < out->ops_.size(); ++o) {
    Operator& op = out->ops_[o];
    if (!op.artificial && kept_cost_terms_ && !cost_terms_[o].empty()) op.cost = recost(domain_, problem_, op, cost_terms_[o], table);
    unit = unit && (op.artificial || op.cost == 1.0);
  }
  out->unit_cost_ = unit;
  return out;
}

FactId GroundTask::find_fact(int predicate, const std::vector<int>& args) const {
  std::vector<int> k{predicate};
  k.insert(k.end(), args.begin(), args.end());
  auto it = index_->fact_ids.find(k);
  return it == index_->fact_ids.end() ? -1 : it->second;
}

FactId GroundTask::find_fact(const std::string& text) const {
  std::string t;
  for (char c : text) t += (c == '(' || c == ')') ? ' ' : static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  std::istringstream ss(t);
  std::string pred, arg;
  if (!(ss >> pred)) return -1;
  const int p = domain_.find_predicate(pred);
  if (p < 0) return pred == "ctamp-goal-reached" ? find_fact(static_cast<int>(domain_.predicates.size()), {}) : -1;
  std::vector<int> args;
  while (ss >> arg) {
    const int o = problem_.find_object(arg);
    if (o < 0) return -1;
    args.push_back(o);
  }
  return find_fact(p, args);
}

bool GroundTask::static_holds(int predicate, const std::vector<int>& args) const {
  std::vector<int> k{predicate};
  k.insert(k.end(), args.begin(), args.end());
  return index_->statics.count(k) != 0;
}

std::string GroundTask::fact_name(FactId f) const {
  const Fact& x = facts_[static_cast<std::size_t>(f)];
  if (x.predicate >= static_cast<int>(domain_.predicates.size())) return "(ctamp-goal-reached)";
  std::string s = "(" + domain_.predicates[x.predicate].name;
  for (int o : x.args) s += " " + problem_.objects[o].name;
  return s + ")";
}

State GroundTask::make_state(const std::vector<FactId>& facts) const {
  State s(num_facts());
  for (FactId f : facts) {
    if (f >= 0 && f < num_facts()) s.set(f);
  }
  return s;
}

namespace {
inline bool test_word(const std::uint64_t* w, FactId f) { return (w[f >> 6] >> (f & 63)) & 1u; }
}  // namespace

bool GroundTask::applicable(const std::uint64_t* w, OpId o) const {
  const Operator& op = ops_[static_cast<std::size_t>(o)];
  for (FactId f : op.pre_pos) {
    if (!test_word(w, f)) return false;
  }
  for (FactId f : op.pre_neg) {
    if (test_word(w, f)) return false;
  }
  return true;
}

void GroundTask::apply(const std::uint64_t* w, OpId o, State& out) const {
  const Operator& op = ops_[static_cast<std::size_t>(o)];
  out.words().assign(w, w + (facts_.size() + 63) / 64);
  // Conditions read the old state; every delete goes before every add so that adds win.
  thread_local std::vector<const ConditionalEffect*> fired;
  fired.clear();
  for (const ConditionalEffect& ce : op.cond) {
    bool ok = true;
    for (FactId f : ce.pre_pos) ok = ok && test_word(w, f);
    for (FactId f : ce.pre_neg) ok = ok && !test_word(w, f);
    if (ok) fired.push_back(&ce);
  }
  for (FactId f : op.del) out.reset(f);
  for (const auto* ce : fired) {
    for (FactId f : ce->del) out.reset(f);
  }
  for (FactId f : op.add) out.set(f);
  for (const auto* ce : fired) {
    for (FactId f : ce->add) out.set(f);
  }
}

State GroundTask::apply(const State& s, OpId o) const {
  State r;
  apply(s.words().data(), o, r);
  return r;
}

bool GroundTask::satisfies(const std::uint64_t* w, const Goal& g) const {
  if (g.impossible) return false;
  for (FactId f : g.pos) {
    if (!test_word(w, f)) return false;
  }
  for (FactId f : g.neg) {
    if (test_word(w, f)) return false;
  }
  return true;
}

}  // namespace ctamp::task
