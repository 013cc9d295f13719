// fuzz_plan: the plan reader and the lifted plan validator on a fixed
// gripper-like task with conditional effects and action costs (pddl_paths.hpp).
#include <stdexcept>

#include "fuzz_common.hpp"
#include "pddl_paths.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ctamp;
  try {
    fuzz::run_plan(fuzz::as_string(data, size));
  } catch (const pddl::ParseError& e) {
    fuzz::note(e);
  } catch (const std::invalid_argument& e) {
    fuzz::note(e);
  }
  return 0;
}
