// The factor by which tests stretch their wall-clock budgets in slow builds.
#pragma once

#include <cstdlib>

namespace ctamp::test_support {

/// Factor (>= 1) from CTAMP_TEST_TIME_SCALE. The planners are bounded by wall
/// clock, and under AddressSanitizer they run several times slower: the same
/// budgets would then end searches and queries that an optimised build
/// completes, and the test would see another outcome. scripts/test.sh sets it
/// for the sanitizer runs.
inline double time_scale() {
  const char* v = std::getenv("CTAMP_TEST_TIME_SCALE");
  if (!v || !*v) return 1.0;
  char* end = nullptr;
  const double s = std::strtod(v, &end);
  return end && *end == '\0' && s >= 1.0 && s <= 100.0 ? s : 1.0;
}

}  // namespace ctamp::test_support
