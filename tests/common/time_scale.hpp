// Wall-clock budgets of the planning tests, scaled for slow builds.
#pragma once

#include <cstdlib>
#include <string>

#include "ctamp/tamp/solver.hpp"

namespace ctamp::test_support {

/// Factor (>= 1) from CTAMP_TEST_TIME_SCALE. The planners are bounded by wall
/// clock, and under AddressSanitizer they run several times slower: the same
/// budgets would then end queries that an optimised build completes, and the
/// test would see another plan. scripts/test.sh sets it for the sanitizer run.
inline double time_scale() {
  const char* v = std::getenv("CTAMP_TEST_TIME_SCALE");
  if (!v || !*v) return 1.0;
  char* end = nullptr;
  const double s = std::strtod(v, &end);
  return end && *end == '\0' && s >= 1.0 && s <= 100.0 ? s : 1.0;
}

/// The solver options with every wall-clock budget multiplied by time_scale().
inline tamp::SolverOptions scaled(tamp::SolverOptions opt) {
  const double s = time_scale();
  opt.time_limit *= s;
  opt.query_time *= s;
  return opt;
}

}  // namespace ctamp::test_support
