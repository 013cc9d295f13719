#pragma once
// Internal to src/task: the landmark-count heuristic's landmarks, used by the
// greedy searches' landmark queues (search.cpp).
#include <algorithm>
#include <cstdint>
#include <vector>

#include "ctamp/task/heuristics.hpp"
#include "relaxed.hpp"

namespace ctamp::task::detail {

// Fact landmarks by backchaining from the goal (Zhu & Givan; the fact part of
// Richter, Helmert & Westphal's method): a fact that is a precondition of every
// possible first achiever of a landmark is a landmark ordered greedy-necessarily
// before it. The first achievers are those reachable in the delete relaxation
// without the landmark. The count heuristic (LAMA's h_LM with unit costs) is
// path dependent: each node keeps the set of landmarks reached on its path.
class Landmarks {
 public:
  Landmarks(const GroundTask& t, const std::uint64_t* init, const Goal& goal) : rt_(t, {}) {
    const int nf = rt_.num_facts;
    lm_of_.assign(static_cast<std::size_t>(nf), -1);
    for (FactId f : goal.pos) add(f, true);
    Backchaining b;
    b.reach.resize(static_cast<std::size_t>(nf));
    b.unsat.resize(rt_.ops.size());
    b.count.assign(static_cast<std::size_t>(nf), 0);
    // Bounds the preprocessing on large tasks: each backchaining step is one relaxed exploration.
    const double work = static_cast<double>(rt_.ops.size() + rt_.pre.size() + static_cast<std::size_t>(nf)) + 1.0;
    const std::size_t max_steps = static_cast<std::size_t>(std::clamp(4e7 / work, 1.0, 4000.0));
    for (std::size_t next = 0; next < fact_.size() && next < max_steps; ++next) {
      const int L = fact_[next];
      if (test(init, L)) continue;
      reach_without_achievers_of(L, init, b);
      order_shared_preconditions(L, b);
    }
    words_ = std::max(1, (static_cast<int>(fact_.size()) + 63) / 64);
    compute_costs(t);
  }

  int size() const { return static_cast<int>(fact_.size()); }
  int words() const { return words_; }

  // The landmarks true in the initial state are reached.
  void initial(const std::uint64_t* s, std::uint64_t* out) const {
    std::fill(out, out + words_, 0);
    for (int i = 0; i < size(); ++i) {
      if (test(s, fact_[i])) set(out, i);
    }
  }
  // A landmark becomes reached when it holds and all its predecessors were reached before.
  void progress(const std::uint64_t* parent, const std::uint64_t* s, std::uint64_t* out) const {
    std::copy(parent, parent + words_, out);
    for (int i = 0; i < size(); ++i) {
      if (get(parent, i) || !test(s, fact_[i])) continue;
      bool ok = true;
      for (int p : pred_[i]) ok = ok && get(parent, p);
      if (ok) set(out, i);
    }
  }
  // Landmarks not yet reached, plus reached ones needed again: false goals and
  // false predecessors of landmarks not yet reached. Each counts 1, or with
  // `costs` its cheapest achiever's cost + 1 (LAMA's landmark-sum with cost + 1).
  double value(const std::uint64_t* s, const std::uint64_t* reached, bool costs = false) const {
    double h = 0;
    for (int i = 0; i < size(); ++i) {
      bool count = false;
      if (!get(reached, i)) {
        count = true;
      } else if (!test(s, fact_[i])) {
        count = goal_[i];
        for (int j : succ_[i]) count = count || !get(reached, j);
      }
      if (count) h += costs ? cost_[static_cast<std::size_t>(i)] : 1.0;
    }
    return h;
  }

 private:
  // The backchaining's scratch space, kept across its steps.
  struct Backchaining {
    std::vector<char> reach;  // per fact: reached in the relaxation without the landmark's achievers
    std::vector<int> unsat, stack, count, touched;
  };

  // The landmark of fact f, made one if it is not yet.
  int add(int f, bool is_goal) {
    if (lm_of_[f] < 0) {
      lm_of_[f] = static_cast<int>(fact_.size());
      fact_.push_back(f);
      goal_.push_back(0);
      pred_.emplace_back();
      succ_.emplace_back();
    }
    if (is_goal) goal_[lm_of_[f]] = 1;
    return lm_of_[f];
  }

  // Relaxed reachability from the initial state without the achievers of L (into b.reach).
  void reach_without_achievers_of(int L, const std::uint64_t* init, Backchaining& b) const {
    const int nf = rt_.num_facts;
    std::fill(b.reach.begin(), b.reach.end(), 0);
    b.stack.clear();
    for (int f = 0; f < nf; ++f) {
      if (test(init, f)) b.reach[f] = 1, b.stack.push_back(f);
    }
    auto fire = [&](int r) {
      const detail::RelaxedOp& op = rt_.ops[static_cast<std::size_t>(r)];
      for (int i = op.eff_begin; i < op.eff_end; ++i) {
        if (rt_.eff[i] == L) return;
      }
      for (int i = op.eff_begin; i < op.eff_end; ++i) {
        const int e = rt_.eff[i];
        if (!b.reach[e]) b.reach[e] = 1, b.stack.push_back(e);
      }
    };
    for (std::size_t r = 0; r < rt_.ops.size(); ++r) b.unsat[r] = rt_.ops[r].pre_end - rt_.ops[r].pre_begin;
    for (int r : rt_.no_pre) fire(r);
    while (!b.stack.empty()) {
      const int f = b.stack.back();
      b.stack.pop_back();
      for (int i = rt_.pre_of_begin[f]; i < rt_.pre_of_begin[f + 1]; ++i) {
        const int r = rt_.pre_of[i];
        if (--b.unsat[static_cast<std::size_t>(r)] == 0) fire(r);
      }
    }
  }

  // Preconditions shared by all first achievers of L (those b.reach allows)
  // become landmarks ordered before it.
  void order_shared_preconditions(int L, Backchaining& b) {
    int achievers = 0;
    b.touched.clear();
    for (int i = rt_.ach_begin[L]; i < rt_.ach_begin[L + 1]; ++i) {
      const detail::RelaxedOp& op = rt_.ops[static_cast<std::size_t>(rt_.ach[i])];
      bool ok = true;
      for (int k = op.pre_begin; k < op.pre_end && ok; ++k) ok = b.reach[rt_.pre[k]];
      if (!ok) continue;
      ++achievers;
      for (int k = op.pre_begin; k < op.pre_end; ++k) {
        if (b.count[rt_.pre[k]]++ == 0) b.touched.push_back(rt_.pre[k]);
      }
    }
    const int to = lm_of_[L];
    for (int f : b.touched) {
      if (b.count[f] == achievers && f != L) {
        const int from = add(f, false);
        if (std::find(pred_[to].begin(), pred_[to].end(), from) == pred_[to].end()) {
          pred_[to].push_back(from);
          succ_[from].push_back(to);
        }
      }
      b.count[f] = 0;
    }
  }

  // LAMA's landmark cost with "cost + 1": the cheapest achiever's cost plus one.
  void compute_costs(const GroundTask& t) {
    cost_.assign(fact_.size(), kInfinity);
    for (std::size_t i = 0; i < fact_.size(); ++i) {
      const int L = fact_[i];
      for (int k = rt_.ach_begin[L]; k < rt_.ach_begin[L + 1]; ++k) {
        const Operator& op = t.op(rt_.ops[static_cast<std::size_t>(rt_.ach[k])].op);
        cost_[i] = std::min(cost_[i], op.artificial ? 0.0 : op.cost + 1.0);
      }
      if (cost_[i] == kInfinity) cost_[i] = 1.0;  // true initially, nothing adds it again
    }
  }

  static bool test(const std::uint64_t* s, int f) { return (s[f >> 6] >> (f & 63)) & 1u; }
  static bool get(const std::uint64_t* b, int i) { return (b[i >> 6] >> (i & 63)) & 1u; }
  static void set(std::uint64_t* b, int i) { b[i >> 6] |= std::uint64_t{1} << (i & 63); }

  detail::RelaxedTask rt_;
  std::vector<int> lm_of_, fact_;
  std::vector<char> goal_;
  std::vector<double> cost_;
  std::vector<std::vector<int>> pred_, succ_;
  int words_ = 1;
};

}  // namespace ctamp::task::detail
