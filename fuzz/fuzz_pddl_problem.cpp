// fuzz_pddl_problem: the PDDL problem parser against a fixed ADL domain, then
// grounding with tight limits (pddl_paths.hpp).
#include <stdexcept>

#include "fuzz_common.hpp"
#include "pddl_paths.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ctamp;
  try {
    fuzz::run_problem(fuzz::as_string(data, size));
  } catch (const pddl::ParseError& e) {
    fuzz::note(e);
  } catch (const task::GroundingError& e) {
    fuzz::note(e);
  } catch (const std::invalid_argument& e) {
    fuzz::note(e);
  }
  return 0;
}
