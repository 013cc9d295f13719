// TP calls: every symbolic problem of one object set and static facts is
// grounded once (without reachability pruning, so that any initial state of
// it is answered); each call is a search over views of that grounding: its
// initial state, its goal and its action costs (the drive costs change with
// every state).
#include "engine.hpp"

namespace ctamp::tamp::detail {

namespace {

void mark_changed(const pddl::Effect& e, std::vector<char>& changed) {
  if (e.kind == pddl::Effect::Kind::kAdd || e.kind == pddl::Effect::Kind::kDelete) {
    changed[static_cast<std::size_t>(e.atom.predicate)] = 1;
  }
  for (const pddl::Effect& c : e.children) mark_changed(c, changed);
}

// 1 for the predicates no action changes: their facts are compiled into the grounding.
std::vector<char> static_predicates(const pddl::Domain& d) {
  std::vector<char> changed(d.predicates.size(), 0);
  for (const pddl::Action& a : d.actions) mark_changed(a.effect, changed);
  std::vector<char> out(changed.size());
  for (std::size_t i = 0; i < changed.size(); ++i) out[i] = !changed[i];
  return out;
}

// What a grounding depends on besides the domain: the objects with their
// types, in order (their ids), the static facts and the metric.
std::string grounding_key(const pddl::Problem& p, const std::vector<char>& is_static) {
  std::string k = p.minimize_total_cost ? "cost|" : "unit|";
  for (const pddl::TypedName& o : p.objects) {
    k += o.name + ":";
    for (int t : o.types) k += std::to_string(t) + ",";
    k += ";";
  }
  std::vector<std::string> statics;
  for (const pddl::GroundAtom& a : p.init) {
    if (!is_static[static_cast<std::size_t>(a.predicate)]) continue;
    std::string f = std::to_string(a.predicate);
    for (int x : a.args) f += " " + std::to_string(x);
    statics.push_back(std::move(f));
  }
  std::sort(statics.begin(), statics.end());
  for (const std::string& f : statics) k += "|" + f;
  return k;
}

// The fact ids of `atoms` (fluent ones only); false when one is not in the grounding.
bool fluent_facts(const task::GroundTask& t, const std::vector<pddl::GroundAtom>& atoms,
                  const std::vector<char>& is_static, std::vector<task::FactId>& out) {
  for (const pddl::GroundAtom& a : atoms) {
    if (is_static[static_cast<std::size_t>(a.predicate)]) continue;
    const task::FactId f = t.find_fact(a.predicate, a.args);
    if (f < 0) return false;
    out.push_back(f);
  }
  return true;
}

// The goal's atoms when it is a conjunction of ground atoms (the engine's goals are).
bool conjunction_of_atoms(const pddl::Formula& g, std::vector<pddl::GroundAtom>& out) {
  if (g.kind == pddl::Formula::Kind::kAtom) {
    pddl::GroundAtom a{g.atom.predicate, {}};
    for (const pddl::Term& x : g.atom.args) {
      if (x.is_variable()) return false;
      a.args.push_back(x.index);
    }
    out.push_back(std::move(a));
    return true;
  }
  if (g.kind != pddl::Formula::Kind::kAnd) return false;
  for (const pddl::Formula& c : g.children) {
    if (!conjunction_of_atoms(c, out)) return false;
  }
  return true;
}

}  // namespace

Engine::TaskView Engine::task_view(const pddl::Problem& p) {
  if (static_predicates_.empty()) static_predicates_ = static_predicates(domain_);
  task::GroundingOptions go;
  go.termination = deadline_.sub(kTaskCallSeconds);
  go.keep_cost_terms = true;
  std::vector<pddl::GroundAtom> goal_atoms;
  if (conjunction_of_atoms(p.goal, goal_atoms)) {
    if (const auto shared = shared_grounding(p, go)) {
      TaskView v;
      std::vector<task::FactId> init, goal;
      if (fluent_facts(*shared, p.init, static_predicates_, init) &&
          fluent_facts(*shared, goal_atoms, static_predicates_, goal)) {
        v.task = shared->with_costs(p.init_functions);
        v.init = shared->make_state(init);
        v.goal.pos = goal;
        std::sort(v.goal.pos.begin(), v.goal.pos.end());
        v.goal.pos.erase(std::unique(v.goal.pos.begin(), v.goal.pos.end()), v.goal.pos.end());
        for (const pddl::GroundAtom& a : goal_atoms) {
          // A static goal atom holds or never will.
          if (static_predicates_[static_cast<std::size_t>(a.predicate)] && !shared->static_holds(a.predicate, a.args)) {
            v.goal.impossible = true;
          }
        }
        return v;
      }
    }
  }
  // Not a conjunction of atoms, a fact the shared grounding never met (no
  // operator touches it), or no shared grounding: this problem grounded on
  // its own, as it says.
  go.prune_unreachable = true;
  TaskView v;
  v.task = task::GroundTask::ground(domain_, p, go);
  ++sol_.stats.task_groundings;
  v.init = v.task->initial_state();
  v.goal = v.task->goal();
  return v;
}

std::shared_ptr<const task::GroundTask> Engine::shared_grounding(const pddl::Problem& p, task::GroundingOptions go) {
  const std::string key = domain_.file + "|" + domain_.name + "|" + grounding_key(p, static_predicates_);
  auto& groundings = queries_cache_ ? queries_cache_->groundings : groundings_;
  const auto it = groundings.find(key);
  if (it != groundings.end()) return it->second;
  go.prune_unreachable = false;
  std::shared_ptr<const task::GroundTask> g;
  try {
    g = task::GroundTask::ground(domain_, p, go);
  } catch (const task::GroundingStopped&) {
    throw;
  } catch (const task::GroundingError& e) {
    // Without pruning, operators this state cannot reach are grounded too,
    // and one may need a cost value the problem does not give: not shared.
    trace("task planner: no shared grounding (%s)", e.what());
    return nullptr;
  }
  ++sol_.stats.task_groundings;
  trace("task planner: grounded a new object set (%d facts, %d operators)", g->num_facts(), g->num_operators());
  groundings.emplace(key, g);
  return g;
}

std::vector<std::pair<std::string, std::vector<std::string>>> Engine::task_plan(const pddl::Problem& p, bool optimal) {
  ++sol_.stats.task_planner_calls;
  task_limited_ = false;
  const auto t0 = Clock::now();
  TaskView view;
  try {
    view = task_view(p);
  } catch (const task::GroundingStopped&) {
    // The deadline, a stop request or this call's 5 s cap: no plan, as for a
    // search cut short (a caller that finds the budget left reports no plan).
    sol_.stats.task_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
    task_limited_ = true;
    return {};
  }
  // `optimal`: A* on LM-cut first (relocation problems are small), FF's search
  // when it runs out of expansions. Else FF's search alone (enforced
  // hill-climbing with helpful actions, best-first search when it fails): on
  // a root plan over eight objects A* spent 2.7 s where FF took 16 ms, and on
  // four objects both found plans of the same effort. Budgets in expansions,
  // so that a loaded machine gets the same plan; the wall clock is only the
  // outer limit.
  constexpr std::uint64_t kOptimalExpansions = 5000, kGreedyExpansions = 200000;
  task::SearchOptions so;
  so.algorithm = task::SearchAlgorithm::kAStar;
  so.heuristic = task::HeuristicKind::kLmCut;
  so.termination = deadline_.sub(kTaskCallSeconds);
  so.termination.set_max_expansions(kOptimalExpansions);
  task::SearchResult r;
  if (optimal) r = task::search(*view.task, view.init, view.goal, so);
  if (!optimal || (r.status == task::SearchStatus::kLimitReached && !deadline_.should_stop())) {
    so.algorithm = task::SearchAlgorithm::kFF;
    so.heuristic = task::HeuristicKind::kFF;
    so.termination = deadline_.sub(kTaskCallSeconds);
    so.termination.set_max_expansions(kGreedyExpansions);
    r = task::search(*view.task, view.init, view.goal, so);
    if (optimal) {
      trace("task plan: the optimum not found within %llu expansions; FF's search: %s",
            static_cast<unsigned long long>(kOptimalExpansions), r.status == task::SearchStatus::kSolved ? "solved" : "no plan");
    }
  }
  sol_.stats.task_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
  std::vector<std::pair<std::string, std::vector<std::string>>> out;
  task_limited_ = r.status == task::SearchStatus::kLimitReached;
  if (r.status != task::SearchStatus::kSolved) return out;
  for (task::OpId o : r.plan) {
    const auto& op = view.task->op(o);
    std::vector<std::string> args;
    for (int a : op.args) args.push_back(p.objects[a].name);
    out.emplace_back(domain_.actions[op.action].name, args);
  }
  return out;
}

}  // namespace ctamp::tamp::detail
