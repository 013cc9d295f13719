// The engine's root search: Traverse (tamp/traverse.hpp) over the root plan
// TP(s, goal), with a refiner that reads each ground action of the plan
// through the skill registry: the skill says whether it is a step of the
// KTree, bounds it and refines it (skills/builtin.cpp for the shipped
// domain's actions, SolverOptions::skills for a user's).
#include "engine.hpp"
#include "ctamp/tamp/plan_check.hpp"

namespace ctamp::tamp::detail {

std::string state_key(const State& s) {
  std::ostringstream k;
  k.precision(4);
  k << std::fixed << "q";
  for (Eigen::Index i = 0; i < s.q.size(); ++i) k << " " << s.q[i];
  for (const auto& [name, pose] : s.poses) {
    const Eigen::Vector3d p = pose.translation();
    k << " " << name << " " << p.x() << " " << p.y() << " " << p.z() << " "
      << std::atan2(pose.linear()(1, 0), pose.linear()(0, 0));
  }
  for (const Fact& f : s.facts) {
    k << " (";
    for (const std::string& x : f) k << x << " ";
    k << ")";
  }
  return k.str() + " held " + s.held;
}

class RootRefiner : public Refiner<State> {
 public:
  RootRefiner(Engine& e, Memory& mem)
      : done(mem.done), e_(e), first_of_this_solve_(done.size()), step_queries_(mem.step_queries),
        first_step_(step_queries_.size()) {}

  std::vector<Branch>& done;  // Refinement::tag -> the skill's branch (its actions)
  int reused_from_earlier = 0;  // edges of earlier solves taken again

  std::optional<std::vector<TreeAction>> plan(const State& s) override {
    if (reached(s)) return std::vector<TreeAction>{};
    std::map<std::string, std::string> names;
    const auto p = e_.task_plan(e_.goal_problem(s, names), false);
    if (p.empty()) return std::nullopt;
    std::vector<TreeAction> out;
    std::vector<const Skill*> by;
    PlanReading reading{!s.held.empty()};
    for (const auto& [name, args] : p) {
      PlanStep step{name, args, {}};
      for (const std::string& a : args) step.scene.push_back(names.count(a) ? names.at(a) : "");
      const Skill* skill = e_.skills_.find(name);
      std::optional<TreeAction> t = skill->step(step, reading);
      if (!t) continue;
      t->name = name;  // the registry's key
      out.push_back(std::move(*t));
      by.push_back(skill);
    }
    // A drive to a waypoint before a step that drives itself is that step's own.
    for (std::size_t k = out.size(); k-- > 0;) {
      const bool later = std::any_of(by.begin() + static_cast<std::ptrdiff_t>(k) + 1, by.end(),
                                     [](const Skill* x) { return x->drives_itself(); });
      if (by[k]->waypoint() && later) {
        out.erase(out.begin() + static_cast<std::ptrdiff_t>(k));
        by.erase(by.begin() + static_cast<std::ptrdiff_t>(k));
      }
    }
    return out;
  }

  // An edge of an earlier solve (Castaman et al., Fig. 2: a replan meets a
  // state explored before): taken again when its branch still runs in the
  // world as this solve sees it, else refined anew.
  bool reusable(const State& from, const TreeAction& a, const Refinement<State>& r) override {
    if (r.tag < 0 || static_cast<std::size_t>(r.tag) >= done.size()) return false;
    if (static_cast<std::size_t>(r.tag) >= first_of_this_solve_) return true;  // refined in this world
    std::string why;
    const bool ok = e_.still_valid(from, done[static_cast<std::size_t>(r.tag)], why);
    e_.trace("root plan: %s from an earlier solve %s%s", a.text().c_str(), ok ? "reused" : "not reused: ", why.c_str());
    reused_from_earlier += ok ? 1 : 0;
    return ok;
  }

  bool reached(const State& s) override { return unmet(e_.goal_, e_.sc_.scene, check_state(s)).empty(); }

  // Admissible: every step's own bound, and the drives between them: each
  // leg at least the gap between the areas the robot stands in, as boxes in
  // the plane.
  double bound(const State& s, const std::vector<TreeAction>& rest) override {
    auto gap = [](const StandArea& a, const StandArea& b) {
      const Eigen::Vector2d d = (b.lo - a.hi).cwiseMax(a.lo - b.hi).cwiseMax(0.0);
      return std::max(0.0, d.norm() - a.slack - b.slack);
    };
    double b = 0.0;
    StandArea at{s.q.head<2>(), s.q.head<2>(), 0.0};
    for (const TreeAction& a : rest) {
      const StepBound sb = e_.skills_.find(a.name)->bound(e_, s, a, &a == &rest.front());
      b += sb.effort;
      if (!sb.stand) continue;
      b += e_.drive_bound(gap(at, *sb.stand));
      at = *sb.stand;
    }
    return b;
  }

  std::vector<Refinement<State>> refine(const State& s, const TreeAction& a, double budget, std::string& why,
                                        FailureReason& reason) override {
    // SolverOptions::max_attempts is per root-plan action: a drive continued
    // after a move aside spends what its start left.
    // A step an earlier solve left half done starts afresh.
    const bool going_on = s.step >= 0 && static_cast<std::size_t>(s.step) >= first_step_;
    const int step = going_on ? s.step : static_cast<int>(step_queries_.size());
    if (!going_on) step_queries_.push_back(0);
    e_.queries_ = step_queries_[static_cast<std::size_t>(step)];
    e_.protect_placed(s);
    e_.context_node = s.export_node;
    e_.root_relocations = s.relocations;
    SkillResult r = e_.skills_.find(a.name)->refine(e_, s, a, budget);
    step_queries_[static_cast<std::size_t>(step)] = e_.queries_;
    e_.trace("root plan: %s %s", a.text().c_str(), r.outcomes.empty() ? "not refined" : "refined");
    if (r.outcomes.empty()) {
      why = "no refinement of " + a.text() + (r.why.empty() ? "" : ": " + r.why);
      std::string budget_why;
      reason = e_.out_of_budget(budget_why) ? FailureReason::kBudget : r.reason;
      return {};
    }
    // All of them: Traverse keeps the root_alternatives best by cost plus the
    // bound of what follows, and every one that replans (a move aside).
    std::vector<Refinement<State>> out;
    for (SkillOutcome& o : r.outcomes) {
      const int node = o.ktree_node >= 0 ? o.ktree_node : e_.add_node(a.text(), o.effort, e_.context_node, a.name);
      State end(std::move(o.end), node);
      end.relocations = o.replan ? s.relocations + 1 : 0;
      end.step = o.replan ? step : -1;
      Refinement<State> ref{end, state_key(end), o.effort, o.replan, static_cast<int>(done.size())};
      done.push_back({o.effort, std::move(o.actions), std::move(end), std::move(o.moved), node});
      out.push_back(std::move(ref));
    }
    return out;
  }

 private:
  Engine& e_;
  std::size_t first_of_this_solve_;  // done[i] for i below it were refined by earlier solves
  std::vector<int>& step_queries_;   // State::step -> the motion queries its refinements made
  std::size_t first_step_;           // the steps below it are earlier solves'
};

void Engine::record_failures(const KTree<State>& tree, int first_edge) {
  for (int e = first_edge; e < tree.num_edges(); ++e) {
    const auto& edge = tree.edge(e);
    if (edge.status == EdgeStatus::kRefined) continue;
    const char* kind = edge.status == EdgeStatus::kPruned          ? "pruned"
                       : edge.reason == FailureReason::kProven   ? "proven"
                       : edge.reason == FailureReason::kSampling ? "sampling"
                                                                 : "budget";
    sol_.failures.push_back({edge.action.text(), edge.why, kind});
  }
}

bool Engine::still_valid(const State& from, const Branch& b, std::string& why) const {
  const std::unique_ptr<motion::RobotMotion> rm = motion_for(from);
  PlanCheck check;
  check.end = b.actions.size();
  why = plan_conflict(sc_, *rm, from.held, from.q, b.actions, check);
  return why.empty();
}

Solution Engine::run_plan(const State& start, Clock::time_point t0) {
  Memory own;
  Memory& mem = memory_ ? *memory_ : own;
  KTree<State>& tree = mem.tree;
  // The nodes exported by earlier solves stay (the tree's states point at
  // them); which of them the plan passes is this solve's to say.
  sol_.ktree = std::move(mem.exported);
  for (KTreeNode& n : sol_.ktree) n.on_solution = false;
  State s0 = start;
  const int known = tree.find(state_key(s0));
  s0.export_node = known >= 0 ? tree.node(known).state.export_node
                              : add_node(tree.num_nodes() == 0 ? "start" : "observed", 0.0, -1, "");
  const int root = tree.add_root(s0, state_key(s0));
  RootRefiner refiner(*this, mem);
  TraverseOptions to;
  to.max_attempts = opt_.max_refinements;
  to.max_children = opt_.root_alternatives;
  to.stop = deadline_;
  const int first_edge = tree.num_edges();  // the edges of earlier solves were reported by them
  const TraverseResult r = traverse(tree, root, refiner, to, root_incumbent_);
  sol_.stats.reused_edges = refiner.reused_from_earlier;
  sol_.stats.refinements += r.attempts;
  record_failures(tree, first_edge);
  mem.exported = sol_.ktree;
  if (!r.solved) {
    std::string why;
    const bool budget = r.reason == FailureReason::kBudget || out_of_budget(why);
    std::string msg = r.why;
    if (msg.find("no plan from the start") != std::string::npos) {
      const bool limited = task_limited_;
      msg = (limited ? "the task planner found no plan within its budget for the goal " : "the task planner found no plan for the goal ") +
            sc_.scene.task.goal;
      return finish(limited || budget ? Status::kLimitReached : Status::kUnsolvable, msg + (why.empty() ? "" : ": " + why), t0);
    }
    // Unsolvable only with a proof: a sampling failure may have missed a way.
    const bool proven = !budget && r.reason == FailureReason::kProven;
    if (!proven && why.empty() && !budget) why = "sampling found no refinement; not a proof that none exists";
    return finish(proven ? Status::kUnsolvable : Status::kLimitReached, msg + (why.empty() ? "" : " (" + why + ")"), t0);
  }
  for (int e : r.edges) {
    const Branch& b = refiner.done[static_cast<std::size_t>(tree.edge(e).tag)];
    for (const auto& a : b.actions) sol_.actions.push_back(a);  // copied: a later solve may reuse the edge
    add_moved(sol_.moved_objects, b.moved);
    // The exported nodes of this branch: back from where it ended to where it began.
    const int began = tree.node(tree.edge(e).from).state.export_node;
    for (int n = b.node; n >= 0 && n != began;) {
      sol_.ktree[n].on_solution = true;
      n = sol_.ktree[n].parents.empty() ? -1 : sol_.ktree[n].parents.front();
    }
  }
  sol_.ktree[s0.export_node].on_solution = true;
  double swept_change = 0.0;
  if (std::string why = sweep_plan(start, sol_.actions, swept_change); !why.empty()) {
    return finish(Status::kLimitReached, "the plan found cannot be kept: " + why, t0);
  }
  const State& end = tree.node(r.goal_node).state;
  sol_.final_state = final_state_of(end);
  const auto missed = unmet(goal_, sc_.scene, check_state(end));
  if (!missed.empty()) {
    // An alternative moved an object off its goal, or a place landed off its surface.
    std::string m;
    for (const auto& x : missed) m += (m.empty() ? "" : "; ") + x;
    return finish(Status::kUnsolvable, "the refined plan misses the goal: " + m, t0);
  }
  sol_.total_effort = r.cost + swept_change;
  return finish(Status::kSolved, r.edges.empty() ? "the goal holds at the start" : "", t0);
}

}  // namespace ctamp::tamp::detail
