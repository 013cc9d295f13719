// Wall-clock budgets of the planning tests, scaled for slow builds.
#pragma once

#include <string>

#include "ctamp/tamp/solver.hpp"
#include "time_factor.hpp"

namespace ctamp::test_support {

/// The solver options with every wall-clock budget multiplied by time_scale().
inline tamp::SolverOptions scaled(tamp::SolverOptions opt) {
  const double s = time_scale();
  opt.time_limit *= s;
  opt.query_time *= s;
  return opt;
}

}  // namespace ctamp::test_support
