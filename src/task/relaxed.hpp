#pragma once
// Internal: the delete relaxation of a GroundTask in flat arrays, shared by the
// relaxation heuristics and LM-cut. One relaxed operator per operator (its
// unconditional adds) and one per conditional effect (condition folded into
// the precondition).
#include <algorithm>
#include <cmath>
#include <vector>

#include "ctamp/task/task.hpp"

namespace ctamp::task::detail {

struct RelaxedOp {
  int pre_begin = 0, pre_end = 0;
  int eff_begin = 0, eff_end = 0;
  double cost = 1.0;
  OpId op = -1;
  int cond = -1;  // index of the operator's conditional effect, -1 for its unconditional effect
};

// A monotone priority queue for Dijkstra-style relaxed explorations: Dial's
// buckets when every cost is a small integer (unit-cost and most IPC cost
// domains), a binary heap otherwise.
class CostQueue {
 public:
  void set_integral(bool integral) { integral_ = integral; }
  void clear() {
    if (integral_) {
      for (std::size_t b = cur_; b < buckets_.size() && size_ > 0; ++b) {
        size_ -= buckets_[b].size();
        buckets_[b].clear();
      }
      for (auto& b : buckets_) b.clear();
      cur_ = 0;
      size_ = 0;
    } else {
      heap_.clear();
    }
  }
  bool empty() const { return integral_ ? size_ == 0 : heap_.empty(); }
  void push(double c, int f) {
    if (integral_) {
      const std::size_t b = static_cast<std::size_t>(c);
      if (b >= buckets_.size()) buckets_.resize(std::max(b + 1, buckets_.size() * 2));
      buckets_[b].push_back(f);
      ++size_;
      if (b < cur_) cur_ = b;
    } else {
      heap_.push_back({c, f});
      std::push_heap(heap_.begin(), heap_.end(), cmp);
    }
  }
  std::pair<double, int> pop() {
    if (integral_) {
      while (buckets_[cur_].empty()) ++cur_;
      const int f = buckets_[cur_].back();
      buckets_[cur_].pop_back();
      --size_;
      return {static_cast<double>(cur_), f};
    }
    std::pop_heap(heap_.begin(), heap_.end(), cmp);
    const auto e = heap_.back();
    heap_.pop_back();
    return e;
  }

 private:
  static bool cmp(const std::pair<double, int>& a, const std::pair<double, int>& b) { return a.first > b.first; }
  bool integral_ = false;
  std::vector<std::vector<int>> buckets_;
  std::size_t cur_ = 0, size_ = 0;
  std::vector<std::pair<double, int>> heap_;
};

// How a RelaxedTask is built.
struct RelaxationOptions {
  bool use_costs = false;
  // One relaxed operator per operator whose effects are all its adds,
  // conditions dropped. LM-cut needs this: charging one operator per
  // conditional effect would count its cost twice and overestimate.
  bool merge_conditional = false;
  // With use_costs: added to every non-artificial operator's cost.
  double cost_offset = 0.0;
  // A fact "f is false" for each fact that the task's goal, a precondition
  // or an effect condition negates, added by every operator or conditional
  // effect deleting f and true where f is false (FF's compilation of negative
  // conditions). Without it a goal such as (not (carried p)) counts nothing
  // (h = 0 outside the goal) and a relaxed plan loads a package already in
  // another truck. Not with merge_conditional.
  bool negations = false;
};

struct RelaxedTask {
  RelaxedTask(const GroundTask& t, const RelaxationOptions& options);
  int num_facts = 0;       // task facts, then the negation facts
  int num_task_facts = 0;
  std::vector<FactId> negated;     // negation fact num_task_facts + i stands for "negated[i] is false"
  std::vector<int> negation_of;    // task fact -> its negation fact, or -1
  std::vector<RelaxedOp> ops;
  std::vector<int> pre;   // fact ids, sliced by RelaxedOp::pre_*
  std::vector<int> eff;   // fact ids, sliced by RelaxedOp::eff_*
  std::vector<int> pre_of_begin, pre_of;  // fact -> relaxed ops with it as a precondition (CSR)
  std::vector<int> ach_begin, ach;        // fact -> relaxed ops adding it (CSR)
  std::vector<int> no_pre;                // relaxed ops without preconditions
  // True if relaxed fact f holds in the packed state (negation facts: their fact is false).
  bool holds(const State& s, int f) const {
    return f < num_task_facts ? s.test(f) : !s.test(negated[static_cast<std::size_t>(f - num_task_facts)]);
  }
  bool integral_costs = true;             // every cost is a non-negative integer below 1e6
 private:
  // The relaxed operator of `o`'s unconditional effect (cond < 0) or of its
  // conditional effect `cond`, adding `add` (and negation facts of its deletes).
  void add_op(const Operator& op, OpId o, int cond, const std::vector<FactId>& add, double cost);
  void add_negation(FactId f);
  void build_csr(std::vector<int>& begin, std::vector<int>& list, bool use_pre);
};

}  // namespace ctamp::task::detail
