#include "ctamp/task/heuristics.hpp"

#include <algorithm>
#include <queue>

#include "relaxed.hpp"

namespace ctamp::task {
namespace detail {

RelaxedTask::RelaxedTask(const GroundTask& t, bool use_costs, bool merge_conditional, double cost_offset)
    : num_facts(t.num_facts()) {
  auto add_op = [&](OpId o, const std::vector<FactId>& p1, const std::vector<FactId>* p2, const std::vector<FactId>& e,
                    double cost) {
    if (e.empty()) return;
    RelaxedOp r;
    r.op = o;
    r.cost = cost;
    r.pre_begin = static_cast<int>(pre.size());
    pre.insert(pre.end(), p1.begin(), p1.end());
    if (p2) pre.insert(pre.end(), p2->begin(), p2->end());
    std::sort(pre.begin() + r.pre_begin, pre.end());
    pre.erase(std::unique(pre.begin() + r.pre_begin, pre.end()), pre.end());
    r.pre_end = static_cast<int>(pre.size());
    r.eff_begin = static_cast<int>(eff.size());
    eff.insert(eff.end(), e.begin(), e.end());
    r.eff_end = static_cast<int>(eff.size());
    ops.push_back(r);
  };
  for (OpId o = 0; o < t.num_operators(); ++o) {
    const Operator& op = t.op(o);
    const double c = use_costs ? op.cost + (op.artificial ? 0.0 : cost_offset) : (op.artificial ? 0.0 : 1.0);
    if (merge_conditional && !op.cond.empty()) {
      std::vector<FactId> all = op.add;
      for (const ConditionalEffect& ce : op.cond) all.insert(all.end(), ce.add.begin(), ce.add.end());
      std::sort(all.begin(), all.end());
      all.erase(std::unique(all.begin(), all.end()), all.end());
      add_op(o, op.pre_pos, nullptr, all, c);
      continue;
    }
    add_op(o, op.pre_pos, nullptr, op.add, c);
    for (const ConditionalEffect& ce : op.cond) add_op(o, op.pre_pos, &ce.pre_pos, ce.add, c);
  }
  auto build_csr = [&](std::vector<int>& begin, std::vector<int>& list, bool use_pre) {
    begin.assign(static_cast<std::size_t>(num_facts) + 1, 0);
    for (const RelaxedOp& r : ops) {
      const int b = use_pre ? r.pre_begin : r.eff_begin, e = use_pre ? r.pre_end : r.eff_end;
      for (int i = b; i < e; ++i) ++begin[(use_pre ? pre : eff)[i] + 1];
    }
    for (int f = 0; f < num_facts; ++f) begin[f + 1] += begin[f];
    list.assign(static_cast<std::size_t>(begin[num_facts]), 0);
    std::vector<int> fill(begin.begin(), begin.end() - 1);
    for (int ri = 0; ri < static_cast<int>(ops.size()); ++ri) {
      const RelaxedOp& r = ops[ri];
      const int b = use_pre ? r.pre_begin : r.eff_begin, e = use_pre ? r.pre_end : r.eff_end;
      for (int i = b; i < e; ++i) list[fill[(use_pre ? pre : eff)[i]]++] = ri;
    }
  };
  build_csr(pre_of_begin, pre_of, true);
  build_csr(ach_begin, ach, false);
  for (int ri = 0; ri < static_cast<int>(ops.size()); ++ri) {
    if (ops[ri].pre_begin == ops[ri].pre_end) no_pre.push_back(ri);
    const double c = ops[ri].cost;
    integral_costs = integral_costs && c >= 0 && c < 1e6 && std::floor(c) == c;
  }
}

}  // namespace detail

std::unique_ptr<Heuristic> make_lmcut(const GroundTask& task, bool use_costs);

namespace {

using detail::RelaxedOp;
using detail::RelaxedTask;

// h_max, h_add and h_FF share one Dijkstra-style exploration.
class RelaxationHeuristic final : public Heuristic {
 public:
  RelaxationHeuristic(const GroundTask& t, HeuristicKind kind, bool use_costs, bool want_helpful,
                      double cost_offset = 0.0)
      : task_(t), rt_(t, use_costs, false, cost_offset), kind_(kind), want_helpful_(want_helpful && kind == HeuristicKind::kFF) {
    cost_.resize(static_cast<std::size_t>(rt_.num_facts));
    supporter_.resize(static_cast<std::size_t>(rt_.num_facts));
    unsat_.resize(rt_.ops.size());
    val_.resize(rt_.ops.size());
    fact_mark_.assign(static_cast<std::size_t>(rt_.num_facts), 0);
    op_mark_.assign(static_cast<std::size_t>(t.num_operators()), 0);
    is_goal_.assign(static_cast<std::size_t>(rt_.num_facts), 0);
    queue_.set_integral(rt_.integral_costs);
  }

  bool admissible() const override { return kind_ == HeuristicKind::kMax; }
  const std::vector<OpId>& helpful() const override { return helpful_; }

  double evaluate(const State& s, const Goal& g) override {
    helpful_.clear();
    if (g.impossible) return kInfinity;
    if (g.pos.empty()) return 0.0;
    explore(s, g);
    double h = 0.0;
    for (FactId f : g.pos) {
      if (cost_[f] == kInfinity) return kInfinity;
      h = kind_ == HeuristicKind::kMax ? std::max(h, cost_[f]) : h + cost_[f];
    }
    if (kind_ == HeuristicKind::kFF) h = relaxed_plan(s, g);
    return h;
  }

 private:
  void explore(const State& s, const Goal& g) {
    std::fill(cost_.begin(), cost_.end(), kInfinity);
    queue_.clear();
    int goals_left = 0;
    for (FactId f : g.pos) {
      if (!is_goal_[f]) is_goal_[f] = 1, ++goals_left;
    }
    const auto& words = s.words();
    for (std::size_t w = 0; w < words.size(); ++w) {
      for (std::uint64_t bits = words[w]; bits; bits &= bits - 1) {
        const int f = static_cast<int>(w * 64 + static_cast<std::size_t>(__builtin_ctzll(bits)));
        cost_[f] = 0.0;
        queue_.push(0.0, f);
      }
    }
    for (std::size_t r = 0; r < rt_.ops.size(); ++r) {
      unsat_[r] = rt_.ops[r].pre_end - rt_.ops[r].pre_begin;
      val_[r] = 0.0;
    }
    auto fire = [&](int r) {
      const RelaxedOp& op = rt_.ops[r];
      const double c = val_[r] + op.cost;
      for (int i = op.eff_begin; i < op.eff_end; ++i) {
        const int e = rt_.eff[i];
        if (c < cost_[e]) {
          cost_[e] = c;
          supporter_[e] = r;
          queue_.push(c, e);
        }
      }
    };
    for (int r : rt_.no_pre) fire(r);
    const bool is_max = kind_ == HeuristicKind::kMax;
    while (!queue_.empty() && goals_left > 0) {
      const auto [c, f] = queue_.pop();
      if (c > cost_[f]) continue;
      if (is_goal_[f]) {
        is_goal_[f] = 0;
        --goals_left;
      }
      for (int i = rt_.pre_of_begin[f]; i < rt_.pre_of_begin[f + 1]; ++i) {
        const int r = rt_.pre_of[i];
        val_[r] = is_max ? std::max(val_[r], c) : val_[r] + c;
        if (--unsat_[r] == 0) fire(r);
      }
    }
    for (FactId f : g.pos) is_goal_[f] = 0;
  }

  double relaxed_plan(const State& s, const Goal& g) {
    double h = 0.0;
    stack_.assign(g.pos.begin(), g.pos.end());
    marked_facts_.clear();
    marked_ops_.clear();
    while (!stack_.empty()) {
      const int f = stack_.back();
      stack_.pop_back();
      if (fact_mark_[f] || cost_[f] == 0.0) continue;
      fact_mark_[f] = 1;
      marked_facts_.push_back(f);
      const int r = supporter_[f];
      const RelaxedOp& op = rt_.ops[r];
      if (!op_mark_[op.op]) {
        op_mark_[op.op] = 1;
        marked_ops_.push_back(op.op);
        h += op.cost;
      }
      for (int i = op.pre_begin; i < op.pre_end; ++i) stack_.push_back(rt_.pre[i]);
    }
    if (want_helpful_) {
      // FF's helpful actions: applicable operators adding a relaxed-plan subgoal
      // whose supporter is applicable now (the first layer of the relaxed plan).
      for (int f : marked_facts_) {
        if (val_[supporter_[f]] != 0.0) continue;
        for (int i = rt_.ach_begin[f]; i < rt_.ach_begin[f + 1]; ++i) {
          const RelaxedOp& op = rt_.ops[rt_.ach[i]];
          if (op_mark_[op.op] == 2) continue;
          bool ok = true;
          for (int k = op.pre_begin; k < op.pre_end && ok; ++k) ok = s.test(rt_.pre[k]);
          if (ok && task_.applicable(s, op.op)) {
            if (op_mark_[op.op] == 0) marked_ops_.push_back(op.op);
            op_mark_[op.op] = 2;
            helpful_.push_back(op.op);
          }
        }
      }
    }
    for (int f : marked_facts_) fact_mark_[f] = 0;
    for (int o : marked_ops_) op_mark_[o] = 0;
    return h;
  }

  const GroundTask& task_;
  RelaxedTask rt_;
  HeuristicKind kind_;
  bool want_helpful_;
  std::vector<double> cost_, val_;
  std::vector<int> supporter_, unsat_, stack_, marked_facts_, marked_ops_;
  std::vector<char> fact_mark_, op_mark_, is_goal_;
  detail::CostQueue queue_;
  std::vector<OpId> helpful_;
};

class BlindHeuristic final : public Heuristic {
 public:
  // Outside the goal at least one more action is needed: the cheapest cost is a bound.
  BlindHeuristic(const GroundTask& t, bool use_costs) : task_(t) {
    for (const Operator& op : t.operators()) min_cost_ = std::min(min_cost_, use_costs ? op.cost : 1.0);
    if (min_cost_ == kInfinity) min_cost_ = 0.0;
  }
  double evaluate(const State& s, const Goal& g) override {
    if (g.impossible) return kInfinity;
    return task_.satisfies(s, g) ? 0.0 : min_cost_;
  }
  bool admissible() const override { return true; }

 private:
  const GroundTask& task_;
  double min_cost_ = kInfinity;
};

}  // namespace

std::unique_ptr<Heuristic> make_heuristic(const GroundTask& task, HeuristicKind kind, bool use_costs,
                                          bool want_helpful) {
  switch (kind) {
    case HeuristicKind::kLmCut: return make_lmcut(task, use_costs);
    case HeuristicKind::kBlind: return std::make_unique<BlindHeuristic>(task, use_costs);
    default: return std::make_unique<RelaxationHeuristic>(task, kind, use_costs, want_helpful);
  }
}

std::unique_ptr<Heuristic> make_heuristic_cost_offset(const GroundTask& task, HeuristicKind kind, double cost_offset,
                                                      bool want_helpful) {
  switch (kind) {
    case HeuristicKind::kFF:
    case HeuristicKind::kAdd:
    case HeuristicKind::kMax: return std::make_unique<RelaxationHeuristic>(task, kind, true, want_helpful, cost_offset);
    default: return make_heuristic(task, kind, true, want_helpful);
  }
}

}  // namespace ctamp::task
