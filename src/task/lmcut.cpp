// LM-cut (Helmert & Domshlak 2009): repeatedly compute h_max, cut the
// justification graph between the state and the goal zone, and charge the
// cheapest operator of the cut. Admissible; exact on many small tasks.
#include <algorithm>
#include <queue>

#include "ctamp/task/heuristics.hpp"
#include "relaxed.hpp"

namespace ctamp::task {

namespace {

using detail::RelaxedOp;
using detail::RelaxedTask;

class LmCutHeuristic final : public Heuristic {
  static detail::RelaxationOptions options(bool use_costs) {
    detail::RelaxationOptions o;
    o.use_costs = use_costs;
    o.merge_conditional = true;
    return o;
  }

 public:
  LmCutHeuristic(const GroundTask& t, bool use_costs) : rt_(t, options(use_costs)) {
    const int nf = rt_.num_facts;
    hmax_.resize(static_cast<std::size_t>(nf));
    cost_.resize(rt_.ops.size());
    unsat_.resize(rt_.ops.size());
    pcf_.resize(rt_.ops.size());
    opval_.resize(rt_.ops.size());
    zone_.resize(static_cast<std::size_t>(nf));
    reached_.resize(static_cast<std::size_t>(nf));
    is_goal_.assign(static_cast<std::size_t>(nf), 0);
  }
  bool admissible() const override { return true; }

  double evaluate(const State& s, const Goal& g) override {
    if (g.impossible) return kInfinity;
    if (g.pos.empty()) return 0.0;
    for (std::size_t r = 0; r < rt_.ops.size(); ++r) cost_[r] = rt_.ops[r].cost;
    for (FactId f : g.pos) is_goal_[f] = 1;
    double h = 0.0;
    for (int round = 0;; ++round) {
      const double goal_h = compute_hmax(s, g);
      if (goal_h == kInfinity) {
        h = kInfinity;
        break;
      }
      if (goal_h <= 1e-9) break;
      mark_goal_zone(g, goal_h);
      find_cut(s);
      double m = kInfinity;
      for (int r : cut_) m = std::min(m, cost_[r]);
      if (cut_.empty() || m == kInfinity || m <= 0) break;  // cannot happen with h_max > 0; guards a loop
      for (int r : cut_) cost_[r] -= m;
      h += m;
    }
    for (FactId f : g.pos) is_goal_[f] = 0;
    return h;
  }

 private:
  // Goal zone: facts from which a goal is reached through zero-cost
  // justification edges (pcf -> effect).
  void mark_goal_zone(const Goal& g, double goal_h) {
    std::fill(zone_.begin(), zone_.end(), 0);
    stack_.clear();
    for (FactId f : g.pos) {
      // Only the goal fact with maximal h_max justifies the artificial goal.
      if (hmax_[f] == goal_h && !zone_[f]) {
        zone_[f] = 1;
        stack_.push_back(f);
        break;
      }
    }
    while (!stack_.empty()) {
      const int f = stack_.back();
      stack_.pop_back();
      for (int i = rt_.ach_begin[f]; i < rt_.ach_begin[f + 1]; ++i) {
        const int r = rt_.ach[i];
        if (cost_[r] > 1e-12 || pcf_[r] == -2) continue;
        const int p = pcf_[r];
        if (p >= 0 && !zone_[p]) {
          zone_[p] = 1;
          stack_.push_back(p);
        }
      }
    }
  }

  // Forward from the state without entering the goal zone; operators
  // whose precondition choice is reached and that add a zone fact form the cut.
  void find_cut(const State& s) {
    std::fill(reached_.begin(), reached_.end(), 0);
    cut_.clear();
    stack_.clear();
    const auto& words = s.words();
    for (std::size_t w = 0; w < words.size(); ++w) {
      for (std::uint64_t bits = words[w]; bits; bits &= bits - 1) {
        const int f = static_cast<int>(w * 64 + static_cast<std::size_t>(__builtin_ctzll(bits)));
        if (!reached_[f] && !zone_[f]) {
          reached_[f] = 1;
          stack_.push_back(f);
        }
      }
    }
    for (int r : rt_.no_pre) {
      if (pcf_[r] == -1) visit_cut_op(r);
    }
    while (!stack_.empty()) {
      const int f = stack_.back();
      stack_.pop_back();
      for (int i = rt_.pre_of_begin[f]; i < rt_.pre_of_begin[f + 1]; ++i) {
        const int r = rt_.pre_of[i];
        if (pcf_[r] == f) visit_cut_op(r);
      }
    }
  }
  // An operator reached by find_cut: into the cut if it adds a zone fact, else its effects are reached.
  void visit_cut_op(int r) {
    const RelaxedOp& op = rt_.ops[r];
    bool into_zone = false;
    for (int i = op.eff_begin; i < op.eff_end; ++i) into_zone = into_zone || zone_[rt_.eff[i]];
    if (into_zone) {
      cut_.push_back(r);
      return;
    }
    for (int i = op.eff_begin; i < op.eff_end; ++i) {
      const int e = rt_.eff[i];
      if (!reached_[e]) {
        reached_[e] = 1;
        stack_.push_back(e);
      }
    }
  }

  // h_max under cost_, recording each operator's precondition choice function
  // (pcf = its precondition with the largest h_max; -1 = no precondition,
  // -2 = never reached).
  double compute_hmax(const State& s, const Goal& g) {
    using Entry = std::pair<double, int>;
    auto cmp = [](const Entry& a, const Entry& b) { return a.first > b.first; };
    std::fill(hmax_.begin(), hmax_.end(), kInfinity);
    heap_.clear();
    const auto& words = s.words();
    for (std::size_t w = 0; w < words.size(); ++w) {
      for (std::uint64_t bits = words[w]; bits; bits &= bits - 1) {
        const int f = static_cast<int>(w * 64 + static_cast<std::size_t>(__builtin_ctzll(bits)));
        hmax_[f] = 0.0;
        heap_.push_back({0.0, f});
      }
    }
    for (std::size_t r = 0; r < rt_.ops.size(); ++r) {
      unsat_[r] = rt_.ops[r].pre_end - rt_.ops[r].pre_begin;
      pcf_[r] = unsat_[r] == 0 ? -1 : -2;
      opval_[r] = 0.0;
    }
    std::make_heap(heap_.begin(), heap_.end(), cmp);
    auto fire = [&](int r) {
      const RelaxedOp& op = rt_.ops[r];
      const double c = opval_[r] + cost_[r];
      for (int i = op.eff_begin; i < op.eff_end; ++i) {
        const int e = rt_.eff[i];
        if (c < hmax_[e]) {
          hmax_[e] = c;
          heap_.push_back({c, e});
          std::push_heap(heap_.begin(), heap_.end(), cmp);
        }
      }
    };
    for (int r : rt_.no_pre) fire(r);
    while (!heap_.empty()) {
      std::pop_heap(heap_.begin(), heap_.end(), cmp);
      const auto [c, f] = heap_.back();
      heap_.pop_back();
      if (c > hmax_[f]) continue;
      for (int i = rt_.pre_of_begin[f]; i < rt_.pre_of_begin[f + 1]; ++i) {
        const int r = rt_.pre_of[i];
        // The last precondition to be popped has the largest h_max: it is the pcf.
        if (--unsat_[r] == 0) {
          pcf_[r] = f;
          opval_[r] = c;
          fire(r);
        }
      }
    }
    double goal_h = 0.0;
    for (FactId f : g.pos) goal_h = std::max(goal_h, hmax_[f]);
    return goal_h;
  }

  RelaxedTask rt_;
  std::vector<double> hmax_, cost_, opval_;
  std::vector<int> unsat_, pcf_, stack_, cut_;
  std::vector<char> zone_, reached_, is_goal_;
  std::vector<std::pair<double, int>> heap_;
};

}  // namespace

std::unique_ptr<Heuristic> make_lmcut(const GroundTask& task, bool use_costs) {
  return std::make_unique<LmCutHeuristic>(task, use_costs);
}

}  // namespace ctamp::task
