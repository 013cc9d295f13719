// ctamp.execute: the plan executed in the simulated world (faults from a
// script, a limited-range sensor), replanning from what is observed; the
// report with its events. ctamp.write_plan_html: the 3-D viewer of a plan.
#include "bindings.hpp"

#include <fstream>
#include <limits>

#include "ctamp/execution/executor.hpp"
#include "ctamp/execution/simulated_world.hpp"
#include "ctamp/io/events.hpp"
#include "ctamp/viewer/plan_html.hpp"

namespace ctamp::python {

namespace {

execution::ExecutionReport run(const io::LoadedScene& scene, const std::string& faults, const std::string& faults_yaml,
                               double sensor_range, int max_replans, std::uint64_t seed, double time_limit,
                               const std::string& mode) {
  if (!faults.empty() && !faults_yaml.empty()) throw py::value_error("give faults (a file) or faults_yaml (text), not both");
  if (mode != "effort" && mode != "blocked-only") throw py::value_error("mode must be 'effort' or 'blocked-only'");
  const io::FaultScript script = !faults.empty()        ? io::load_faults(faults)
                                 : !faults_yaml.empty() ? io::load_faults_string(faults_yaml, "faults_yaml")
                                                        : io::FaultScript{};
  execution::SimulationOptions so;
  so.sensor_range = sensor_range;
  so.seed = seed;
  execution::ExecutionOptions eo;
  eo.max_attempts = max_replans;
  eo.solver.seed = seed;
  eo.solver.time_limit = time_limit;
  eo.solver.mode = mode == "effort" ? tamp::Mode::kEffort : tamp::Mode::kBlockedOnly;
  return run_interruptibly<execution::ExecutionReport>(
      [&]() {
        execution::SimulatedWorld world(scene, script.faults, so);
        return execution::execute(scene, world, eo);
      },
      eo.solver.stop);
}

}  // namespace

void bind_execution(py::module_& m) {
  using execution::ExecutedAction;
  using execution::ExecutionEvent;
  using execution::ExecutionReport;
  py::class_<ExecutionEvent>(m, "Event")
      .def_readonly("time", &ExecutionEvent::time, "s of execution")
      .def_readonly("action", &ExecutionEvent::action, "index of the action in the plan being run")
      .def_readonly("kind", &ExecutionEvent::kind, "contemplated, unexpected, branch, replan or seen")
      .def_readonly("what", &ExecutionEvent::what)
      .def_property_readonly("where", [](const ExecutionEvent& e) { return std::vector<double>{e.x, e.y}; }, "base x, y (m)")
      .def("__repr__", [](const ExecutionEvent& e) { return "Event(" + std::to_string(e.time) + " s, " + e.kind + ": " + e.what + ")"; });
  py::class_<ExecutedAction>(m, "ExecutedAction")
      .def_readonly("name", &ExecutedAction::name)
      .def_readonly("args", &ExecutedAction::args)
      .def_readonly("start", &ExecutedAction::start, "s")
      .def_readonly("duration", &ExecutedAction::duration, "s")
      .def_readonly("effort", &ExecutedAction::effort)
      .def_readonly("completed", &ExecutedAction::completed)
      .def("__repr__", [](const ExecutedAction& a) { return "ExecutedAction(" + a.name + (a.completed ? "" : ", cut") + ")"; });
  py::class_<ExecutionReport>(m, "ExecutionReport")
      .def_readonly("succeeded", &ExecutionReport::succeeded)
      .def_readonly("message", &ExecutionReport::message)
      .def_readonly("replans", &ExecutionReport::replans)
      .def_readonly("events", &ExecutionReport::events)
      .def_readonly("executed", &ExecutionReport::executed)
      .def_readonly("branches_taken", &ExecutionReport::branches_taken)
      .def_readonly("executed_effort", &ExecutionReport::executed_effort)
      .def_readonly("executed_time", &ExecutionReport::executed_time, "s")
      .def_readonly("planned_effort", &ExecutionReport::planned_effort, "of the first nominal plan")
      .def("__repr__", [](const ExecutionReport& r) {
        return std::string("ExecutionReport(") + (r.succeeded ? "succeeded" : "failed") + ", " + std::to_string(r.replans) +
               " replans, " + std::to_string(r.events.size()) + " events)";
      });
  m.def("execute", &run, py::arg("scene"), py::arg("faults") = "", py::arg("faults_yaml") = "",
        py::arg("sensor_range") = std::numeric_limits<double>::infinity(), py::arg("max_replans") = 5,
        py::arg("seed") = 1, py::arg("time_limit") = 60.0, py::arg("mode") = "effort",
        "Plans and executes the scene in the simulated world: faults from a fault script file (or its YAML text), "
        "a sensor that sees objects within sensor_range (m) of the base, up to max_replans replans. "
        "Ctrl-C stops it and raises KeyboardInterrupt.");
  m.def(
      "write_plan_html",
      [](const io::LoadedScene& scene, const tamp::Solution& solution, const std::string& path) {
        const std::string page = viewer::plan_html(scene, solution);
        std::ofstream out(path, std::ios::binary);
        if (!out || !(out << page)) throw std::runtime_error(path + ": cannot be written");
      },
      py::arg("scene"), py::arg("solution"), py::arg("path"),
      "Writes the plan viewer (one self-contained HTML page, three.js from libjs-three) to path.");
}

}  // namespace ctamp::python
