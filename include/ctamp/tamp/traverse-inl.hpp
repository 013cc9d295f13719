#pragma once
// The body of Traverse (traverse.hpp). Included by the library's own
// instantiation (src/tamp/traverse.cpp) and by a user who runs Traverse over
// a state type of their own.

#include <algorithm>
#include <tuple>
#include <utility>
#include <unordered_map>

#include "ctamp/tamp/traverse.hpp"

namespace ctamp::tamp {

namespace traverse_detail {

template <class State>
class Search {
 public:
  Search(KTree<State>& tree, Refiner<State>& refiner, const TraverseOptions& options, int start, double incumbent)
      : tree_(tree), refiner_(refiner), opt_(options) {
    result_.cost = incumbent;
    g_[start] = 0.0;
    tree_.set_best(start, -1, 0.0);
  }

  // Depth first from node v with `plan` still to do; g_[v] is its cost in
  // this search. The state is copied: the tree grows (its storage moves) below.
  void visit(int v, const std::vector<TreeAction>& plan) {
    const double g = g_.at(v);
    if (plan.empty()) {
      if (!refiner_.reached(tree_.node(v).state)) {
        return fail(v, {"(goal)", {}}, 0.0, "the plan ends at " + tree_.node(v).key + ", which misses the goal",
                    FailureReason::kProven);
      }
      if (g < result_.cost) result_.cost = g, result_.goal_node = v, result_.solved = true;
      return;
    }
    if (result_.attempts >= opt_.max_attempts || opt_.stop.should_stop()) {
      result_.exhausted = true;
      return;
    }
    const State s = tree_.node(v).state;
    const TreeAction a = plan.front();
    const std::vector<TreeAction> rest(plan.begin() + 1, plan.end());
    const double b = refiner_.bound(s, plan);
    if (g + b >= result_.cost) return prune(v, a, b);
    std::vector<Outcome> outs = reused(v, a);
    if (outs.empty()) {
      std::string why;
      FailureReason reason = FailureReason::kSampling;
      ++result_.attempts;
      for (auto& r : refiner_.refine(s, a, result_.cost - g, why, reason)) outs.push_back({std::move(r), -1});
      if (outs.empty()) return fail(v, a, b, why.empty() ? "no refinement of " + a.text() : why, reason);
    }
    std::vector<Next> next;
    for (std::size_t i = 0; i < outs.size(); ++i) {
      const Refinement<State>& o = outs[i].refinement;
      std::optional<std::vector<TreeAction>> p = o.replan ? refiner_.plan(o.state) : rest;
      if (!p) {
        fail(v, a, b, "no plan on from " + o.key + " after " + a.text(), FailureReason::kProven);
        continue;
      }
      next.push_back({i, std::move(*p), o.cost + refiner_.bound(o.state, *p)});
    }
    keep_cheapest(outs, next);
    for (Next& n : next) {
      Outcome& o = outs[n.index];
      if (g + n.estimate >= result_.cost) {
        prune(v, a, b);
        continue;
      }
      int edge = o.edge, child = edge >= 0 ? tree_.edge(edge).to : -1;
      if (edge < 0) std::tie(edge, child) = tree_.add_child(v, o.refinement.state, o.refinement.key, a, b, o.refinement.cost,
                                                    o.refinement.tag, o.refinement.replan);
      const double gc = g + o.refinement.cost;
      if (child == v) {
        // Done without changing the state: on with the rest from here when it
        // cost nothing; else a loop, recorded as such.
        if (o.refinement.cost <= 0.0 && !o.refinement.replan) {
          visit(v, n.plan);
        } else {
          fail(v, a, b, a.text() + " leads back to the state it starts from", FailureReason::kProven);
        }
        continue;
      }
      const auto known = g_.find(child);
      if (known != g_.end() && known->second <= gc) continue;  // reached as cheaply in this search: explored
      g_[child] = gc;
      tree_.set_best(child, edge, gc);
      visit(child, n.plan);
    }
  }

  TraverseResult result() && { return std::move(result_); }

 private:
  struct Outcome {
    Refinement<State> refinement;
    int edge;  // the tree's edge when reused, else -1
  };
  struct Next {
    std::size_t index;
    std::vector<TreeAction> plan;
    double estimate;  // the refinement's cost plus the bound of what follows it
  };

  // The max_children cheapest refinements that do the action, and every one
  // that replans: each of those opens a branch of its own (Algorithm 2's
  // effect states), in order of estimate; those that end the plan first, since
  // their cost is exact and lowers c* before any other branch is refined.
  void keep_cheapest(const std::vector<Outcome>& outs, std::vector<Next>& next) const {
    std::stable_sort(next.begin(), next.end(), [](const Next& x, const Next& y) {
      return std::make_pair(!x.plan.empty(), x.estimate) < std::make_pair(!y.plan.empty(), y.estimate);
    });
    const std::size_t keep = static_cast<std::size_t>(std::max(1, opt_.max_children));
    std::vector<Next> kept;
    std::size_t doing = 0;
    for (Next& n : next) {
      const bool replans = outs[n.index].refinement.replan;
      if (replans || doing++ < keep) kept.push_back(std::move(n));
    }
    next = std::move(kept);
  }
  void prune(int v, const TreeAction& a, double b) {
    tree_.add_dead_edge(v, a, b, EdgeStatus::kPruned, "cost so far plus bound reaches c*");
    ++result_.pruned;
  }
  void fail(int v, const TreeAction& a, double b, const std::string& why, FailureReason reason) {
    tree_.add_dead_edge(v, a, b, EdgeStatus::kFailed, why, reason);
    result_.why = why;
    // The search's failure is a proof only if every failure met is one.
    if (reason == FailureReason::kBudget || (reason == FailureReason::kSampling && result_.reason == FailureReason::kProven)) {
      result_.reason = reason;
    }
    if (std::find(result_.failures.begin(), result_.failures.end(), why) == result_.failures.end()) {
      result_.failures.push_back(why);
    }
  }
  // The refinements of `a` out of v that the tree holds already (a replan
  // meeting an explored state) and the refiner still accepts: no new work.
  std::vector<Outcome> reused(int v, const TreeAction& a) {
    std::vector<Outcome> out;
    for (int e : tree_.node(v).out_edges) {
      const auto& edge = tree_.edge(e);
      if (edge.status != EdgeStatus::kRefined || edge.action.text() != a.text()) continue;
      const auto& child = tree_.node(edge.to);
      Refinement<State> done{child.state, child.key, edge.cost, edge.replan, edge.tag};
      if (!refiner_.reusable(tree_.node(v).state, a, done)) continue;
      out.push_back({std::move(done), e});
    }
    result_.reused += static_cast<int>(out.size());
    return out;
  }

  KTree<State>& tree_;
  Refiner<State>& refiner_;
  const TraverseOptions& opt_;
  std::unordered_map<int, double> g_;
  TraverseResult result_;
};

}  // namespace traverse_detail

template <class State>
TraverseResult traverse(KTree<State>& tree, int start, Refiner<State>& refiner, const TraverseOptions& options,
                        double incumbent) {
  const std::optional<std::vector<TreeAction>> plan = refiner.plan(tree.node(start).state);
  if (!plan) {
    TraverseResult r;
    r.why = "the task planner finds no plan from the start";
    r.failures.push_back(r.why);
    return r;
  }
  traverse_detail::Search<State> search(tree, refiner, options, start, incumbent);
  search.visit(start, *plan);
  TraverseResult r = std::move(search).result();
  if (r.solved) {
    r.edges = tree.path_to(r.goal_node);
  } else if (r.exhausted) {
    r.reason = FailureReason::kBudget;
    r.why = "the work budget ran out (" + std::to_string(r.attempts) + " refinements)" +
            (r.why.empty() ? "" : "; last failure: " + r.why);
  }
  return r;
}

}  // namespace ctamp::tamp
