// fuzz_pddl_domain: the PDDL domain parser; a domain that parses is also
// grounded against an empty problem with tight limits (pddl_paths.hpp).
#include <stdexcept>

#include "fuzz_common.hpp"
#include "pddl_paths.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ctamp;
  try {
    fuzz::run_domain(fuzz::as_string(data, size));
  } catch (const pddl::ParseError& e) {
    fuzz::note(e);
  } catch (const task::GroundingError& e) {
    fuzz::note(e);
  } catch (const std::invalid_argument& e) {
    fuzz::note(e);
  }
  return 0;
}
