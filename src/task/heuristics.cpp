#include "ctamp/task/heuristics.hpp"

#include <algorithm>
#include <queue>

#include "relaxed.hpp"

namespace ctamp::task {
namespace detail {

void RelaxedTask::add_op(const Operator& op, OpId o, int cond, const std::vector<FactId>& add, double cost) {
  const ConditionalEffect* ce = cond >= 0 ? &op.cond[static_cast<std::size_t>(cond)] : nullptr;
  const int eff_begin = static_cast<int>(eff.size());
  eff.insert(eff.end(), add.begin(), add.end());
  for (FactId d : ce ? ce->del : op.del) {
    if (negation_of[d] >= 0) eff.push_back(negation_of[d]);
  }
  if (static_cast<int>(eff.size()) == eff_begin) return;
  RelaxedOp r;
  r.op = o;
  r.cond = cond;
  r.cost = cost;
  r.eff_begin = eff_begin;
  r.eff_end = static_cast<int>(eff.size());
  r.pre_begin = static_cast<int>(pre.size());
  pre.insert(pre.end(), op.pre_pos.begin(), op.pre_pos.end());
  if (ce) pre.insert(pre.end(), ce->pre_pos.begin(), ce->pre_pos.end());
  for (FactId f : op.pre_neg) {
    if (negation_of[f] >= 0) pre.push_back(negation_of[f]);
  }
  for (FactId f : ce ? ce->pre_neg : std::vector<FactId>{}) {
    if (negation_of[f] >= 0) pre.push_back(negation_of[f]);
  }
  std::sort(pre.begin() + r.pre_begin, pre.end());
  pre.erase(std::unique(pre.begin() + r.pre_begin, pre.end()), pre.end());
  r.pre_end = static_cast<int>(pre.size());
  ops.push_back(r);
}

void RelaxedTask::add_negation(FactId f) {
  if (negation_of[f] >= 0) return;
  negation_of[f] = num_facts++;
  negated.push_back(f);
}

void RelaxedTask::build_csr(std::vector<int>& begin, std::vector<int>& list, bool use_pre) {
  begin.assign(static_cast<std::size_t>(num_facts) + 1, 0);
  const std::vector<int>& facts = use_pre ? pre : eff;
  for (const RelaxedOp& r : ops) {
    const int b = use_pre ? r.pre_begin : r.eff_begin, e = use_pre ? r.pre_end : r.eff_end;
    for (int i = b; i < e; ++i) ++begin[facts[i] + 1];
  }
  for (int f = 0; f < num_facts; ++f) begin[f + 1] += begin[f];
  list.assign(static_cast<std::size_t>(begin[num_facts]), 0);
  std::vector<int> fill(begin.begin(), begin.end() - 1);
  for (int ri = 0; ri < static_cast<int>(ops.size()); ++ri) {
    const RelaxedOp& r = ops[ri];
    const int b = use_pre ? r.pre_begin : r.eff_begin, e = use_pre ? r.pre_end : r.eff_end;
    for (int i = b; i < e; ++i) list[fill[facts[i]]++] = ri;
  }
}

RelaxedTask::RelaxedTask(const GroundTask& t, const RelaxationOptions& options)
    : num_facts(t.num_facts()), num_task_facts(t.num_facts()) {
  negation_of.assign(static_cast<std::size_t>(num_task_facts), -1);
  if (options.negations && !options.merge_conditional) {
    for (FactId f : t.goal().neg) add_negation(f);
    for (const Operator& op : t.operators()) {
      for (FactId f : op.pre_neg) add_negation(f);
      for (const ConditionalEffect& ce : op.cond) {
        for (FactId f : ce.pre_neg) add_negation(f);
      }
    }
  }
  for (OpId o = 0; o < t.num_operators(); ++o) {
    const Operator& op = t.op(o);
    const double c = options.use_costs ? op.cost + (op.artificial ? 0.0 : options.cost_offset)
                                       : (op.artificial ? 0.0 : 1.0);
    if (options.merge_conditional && !op.cond.empty()) {
      std::vector<FactId> all = op.add;
      for (const ConditionalEffect& ce : op.cond) all.insert(all.end(), ce.add.begin(), ce.add.end());
      std::sort(all.begin(), all.end());
      all.erase(std::unique(all.begin(), all.end()), all.end());
      add_op(op, o, -1, all, c);
      continue;
    }
    add_op(op, o, -1, op.add, c);
    for (std::size_t k = 0; k < op.cond.size(); ++k) add_op(op, o, static_cast<int>(k), op.cond[k].add, c);
  }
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
      : task_(t), rt_(t, options(use_costs, cost_offset)), kind_(kind),
        want_helpful_(want_helpful && kind == HeuristicKind::kFF) {
    cost_.resize(static_cast<std::size_t>(rt_.num_facts));
    supporter_.resize(static_cast<std::size_t>(rt_.num_facts));
    unsat_.resize(rt_.ops.size());
    for (const RelaxedOp& r : rt_.ops) num_pre_.push_back(r.pre_end - r.pre_begin);
    val_.resize(rt_.ops.size());
    fact_mark_.assign(static_cast<std::size_t>(rt_.num_facts), 0);
    op_mark_.assign(static_cast<std::size_t>(t.num_operators()), 0);
    is_goal_.assign(static_cast<std::size_t>(rt_.num_facts), 0);
    queue_.set_integral(rt_.integral_costs);
    if (kind == HeuristicKind::kFF && t.has_conditional_effects()) index_falsifiers(use_costs, cost_offset);
  }

  bool admissible() const override { return kind_ == HeuristicKind::kMax; }
  const std::vector<OpId>& helpful() const override { return helpful_; }

  double evaluate(const State& s, const Goal& g) override {
    helpful_.clear();
    if (g.impossible) return kInfinity;
    collect_goals(g);
    if (goals_.empty()) return 0.0;
    explore(s);
    double h = 0.0;
    for (int f : goals_) {
      if (cost_[f] == kInfinity) return kInfinity;
      h = kind_ == HeuristicKind::kMax ? std::max(h, cost_[f]) : h + cost_[f];
    }
    if (kind_ == HeuristicKind::kFF) h = relaxed_plan(s);
    return h;
  }

 private:
  static detail::RelaxationOptions options(bool use_costs, double cost_offset) {
    detail::RelaxationOptions o;
    o.use_costs = use_costs;
    o.cost_offset = cost_offset;
    o.negations = true;
    return o;
  }

  // The relaxed goal: the positive facts, and the negation facts of the
  // negative ones the relaxation knows (those of the task's own goal).
  void collect_goals(const Goal& g) {
    goals_.assign(g.pos.begin(), g.pos.end());
    for (FactId f : g.neg) {
      if (rt_.negation_of[f] >= 0) goals_.push_back(rt_.negation_of[f]);
    }
  }

  void explore(const State& s) {
    std::fill(cost_.begin(), cost_.end(), kInfinity);
    queue_.clear();
    int goals_left = 0;
    for (int f : goals_) {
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
    for (std::size_t i = 0; i < rt_.negated.size(); ++i) {
      if (s.test(rt_.negated[i])) continue;
      cost_[rt_.num_task_facts + static_cast<int>(i)] = 0.0;
      queue_.push(0.0, rt_.num_task_facts + static_cast<int>(i));
    }
    // Contiguous copies, not a pass over the operator records: on tasks with
    // many conditional effects (a relaxed operator each) this reset is a
    // third of an evaluation.
    std::copy(num_pre_.begin(), num_pre_.end(), unsat_.begin());
    std::fill(val_.begin(), val_.end(), 0.0);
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
    for (int f : goals_) is_goal_[f] = 0;
  }

  void fire(int r) {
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
  }

  double relaxed_plan(const State& s) {
    double h = 0.0;
    stack_.assign(goals_.begin(), goals_.end());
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
    if (!falsifier_begin_.empty()) h += goal_deletion_penalty(s);
    if (want_helpful_) {
      add_helpful(s);
      add_falsifiers(s);
    }
    for (int f : marked_facts_) fact_mark_[f] = 0;
    for (int o : marked_ops_) op_mark_[o] = 0;
    return h;
  }

  // FF's helpful actions: applicable operators adding a relaxed-plan subgoal
  // whose supporter is applicable now (the first layer of the relaxed plan).
  void add_helpful(const State& s) {
    for (int f : marked_facts_) {
      if (val_[supporter_[f]] != 0.0) continue;
      for (int i = rt_.ach_begin[f]; i < rt_.ach_begin[f + 1]; ++i) {
        const RelaxedOp& op = rt_.ops[rt_.ach[i]];
        bool ok = true;
        for (int k = op.pre_begin; k < op.pre_end && ok; ++k) ok = rt_.holds(s, rt_.pre[k]);
        if (ok) mark_helpful(s, op.op);
      }
    }
  }

  void mark_helpful(const State& s, OpId o) {
    if (op_mark_[o] == 2 || !task_.applicable(s, o)) return;
    if (op_mark_[o] == 0) marked_ops_.push_back(o);
    op_mark_[o] = 2;
    helpful_.push_back(o);
  }

  // Goal deletion by conditional effects. The relaxation ignores that an
  // operator of the relaxed plan whose conditional effect holds now deletes a
  // goal that holds now (a truck driven off with a package already at its
  // destination, through forall/when). The real plan must first falsify the
  // effect's condition (unload the package) or achieve the goal again; h_FF
  // alone sees neither, and a search on such a task meets long plateaus where
  // the step that keeps the goal (the unload) is never helpful. Each such goal
  // adds the cost of the cheapest operator deleting a fact of the condition,
  // and the applicable ones become helpful. Goals no operator protects this
  // way are left as FF leaves them.
  double goal_deletion_penalty(const State& s) {
    double extra = 0.0;
    threatened_.clear();
    for (int f : goals_) {
      if (f < rt_.num_task_facts && s.test(f)) is_goal_[f] = 1;
    }
    for (OpId o : marked_ops_) {
      const Operator& op = task_.op(o);
      for (const ConditionalEffect& ce : op.cond) {
        if (ce.del.empty() || !fires(s, ce)) continue;
        const double protect = cheapest_falsifier(ce);
        if (protect == kInfinity) continue;
        for (FactId d : ce.del) {
          if (is_goal_[d] != 1 || adds(op, ce, d)) continue;
          is_goal_[d] = 2;  // one penalty per goal, whichever operators threaten it
          extra += protect;
          threatened_.push_back(&ce);
        }
      }
    }
    // A goal the relaxed plan reaches through a conditional effect is in the
    // same place once reached (the truck must move on): the falsifier is paid
    // now, so that reaching the goal does not raise h by it.
    for (int f : goals_) {
      if (f >= rt_.num_task_facts || is_goal_[f] == 2 || cost_[f] == 0.0) continue;
      const RelaxedOp& r = rt_.ops[supporter_[f]];
      if (r.cond < 0) continue;
      const double protect = cheapest_falsifier(task_.op(r.op).cond[static_cast<std::size_t>(r.cond)]);
      if (protect != kInfinity) extra += protect;
    }
    for (int f : goals_) is_goal_[f] = 0;
    return extra;
  }

  static bool fires(const State& s, const ConditionalEffect& ce) {
    for (FactId f : ce.pre_pos) {
      if (!s.test(f)) return false;
    }
    for (FactId f : ce.pre_neg) {
      if (s.test(f)) return false;
    }
    return true;
  }
  static bool adds(const Operator& op, const ConditionalEffect& ce, FactId f) {
    return std::find(ce.add.begin(), ce.add.end(), f) != ce.add.end() ||
           std::binary_search(op.add.begin(), op.add.end(), f);
  }
  double cheapest_falsifier(const ConditionalEffect& ce) const {
    double c = kInfinity;
    for (FactId f : ce.pre_pos) c = std::min(c, falsifier_cost_[f]);
    return c;
  }

  // The applicable operators deleting a fact of a threatening effect's condition.
  void add_falsifiers(const State& s) {
    for (const ConditionalEffect* ce : threatened_) {
      for (FactId f : ce->pre_pos) {
        for (int i = falsifier_begin_[f]; i < falsifier_begin_[f + 1]; ++i) mark_helpful(s, falsifier_[i]);
      }
    }
  }

  // fact -> operators deleting it unconditionally (CSR), and the cheapest one's cost.
  void index_falsifiers(bool use_costs, double cost_offset) {
    const int nf = task_.num_facts();
    falsifier_begin_.assign(static_cast<std::size_t>(nf) + 1, 0);
    falsifier_cost_.assign(static_cast<std::size_t>(nf), kInfinity);
    for (const Operator& op : task_.operators()) {
      const double c = use_costs ? op.cost + (op.artificial ? 0.0 : cost_offset) : (op.artificial ? 0.0 : 1.0);
      for (FactId d : op.del) {
        ++falsifier_begin_[d + 1];
        falsifier_cost_[d] = std::min(falsifier_cost_[d], c);
      }
    }
    for (int f = 0; f < nf; ++f) falsifier_begin_[f + 1] += falsifier_begin_[f];
    falsifier_.resize(static_cast<std::size_t>(falsifier_begin_[nf]));
    std::vector<int> fill(falsifier_begin_.begin(), falsifier_begin_.end() - 1);
    for (OpId o = 0; o < task_.num_operators(); ++o) {
      for (FactId d : task_.op(o).del) falsifier_[fill[d]++] = o;
    }
  }

  const GroundTask& task_;
  RelaxedTask rt_;
  HeuristicKind kind_;
  bool want_helpful_;
  std::vector<double> cost_, val_;
  std::vector<int> goals_, supporter_, num_pre_, unsat_, stack_, marked_facts_, marked_ops_;
  std::vector<char> fact_mark_, op_mark_, is_goal_;
  detail::CostQueue queue_;
  std::vector<OpId> helpful_;
  std::vector<int> falsifier_begin_, falsifier_;  // empty: no goal deletion penalty
  std::vector<double> falsifier_cost_;
  std::vector<const ConditionalEffect*> threatened_;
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
