#pragma once
// Internal: the delete relaxation of a GroundTask in flat arrays, shared by the
// relaxation heuristics and LM-cut. One relaxed operator per operator (its
// unconditional adds) and one per conditional effect (condition folded into
// the precondition).
#include <vector>

#include "ctamp/task/task.hpp"

namespace ctamp::task::detail {

struct RelaxedOp {
  int pre_begin = 0, pre_end = 0;
  int eff_begin = 0, eff_end = 0;
  double cost = 1.0;
  OpId op = -1;
};

struct RelaxedTask {
  explicit RelaxedTask(const GroundTask& t, bool use_costs);
  int num_facts = 0;
  std::vector<RelaxedOp> ops;
  std::vector<int> pre;   // fact ids, sliced by RelaxedOp::pre_*
  std::vector<int> eff;   // fact ids, sliced by RelaxedOp::eff_*
  std::vector<int> pre_of_begin, pre_of;  // fact -> relaxed ops with it as a precondition (CSR)
  std::vector<int> ach_begin, ach;        // fact -> relaxed ops adding it (CSR)
  std::vector<int> no_pre;                // relaxed ops without preconditions
};

}  // namespace ctamp::task::detail
