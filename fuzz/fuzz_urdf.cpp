// fuzz_urdf: the URDF loader (TinyXML pre-pass, urdfdom, our model builder)
// and forward kinematics on what it loads (robot_paths.hpp).
#include <stdexcept>

#include "ctamp/geometry/shapes.hpp"
#include "fuzz_common.hpp"
#include "robot_paths.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ctamp;
  try {
    fuzz::run_urdf(fuzz::as_string(data, size));
  } catch (const robot::RobotModelError& e) {
    fuzz::note(e);
  } catch (const geometry::GeometryError& e) {
    fuzz::note(e);
  } catch (const std::invalid_argument& e) {
    fuzz::note(e);
  }
  return 0;
}
