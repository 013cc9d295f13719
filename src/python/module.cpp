// The Python module `ctamp` (pybind11): scenes, solve, the solution, the
// task planner as ctamp.task, execution in the simulated world, the viewer.
// One file per part (bind_*.cpp); bindings.hpp holds what they share.
#include "bindings.hpp"

PYBIND11_MODULE(ctamp, m) {
  using namespace ctamp::python;
  m.doc() = "ctamp: conditional task and motion planning with the least effort";
  bind_errors(m);
  bind_solution(m);
  bind_scene(m);
  bind_task(m);
  bind_execution(m);
}
