// The Python module `ctamp` (pybind11): load a scene, solve it, read the
// solution; the task planner as ctamp.task. A solve runs with the GIL
// released in a worker thread while the calling thread watches for signals:
// Ctrl-C (KeyboardInterrupt) sets the engine's stop flag, the solve ends at
// its next check, and the interrupt is raised. Errors keep their place:
// ctamp.SceneError has file, line, column and key; ctamp.ParseError file,
// line and column.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cmath>
#include <future>
#include <thread>

#include "ctamp/io/world_builder.hpp"
#include "ctamp/pddl/parser.hpp"
#include "ctamp/task/search.hpp"
#include "ctamp/tamp/solver.hpp"

namespace py = pybind11;
using namespace ctamp;

namespace {

// Runs `work` off the GIL; polls for signals every `poll` so that Ctrl-C
// stops it through `stop` (then the interrupt propagates).
template <typename Result>
Result run_interruptibly(const std::function<Result()>& work, const Termination& stop) {
  std::future<Result> done;
  {
    py::gil_scoped_release release;
    done = std::async(std::launch::async, work);
  }
  constexpr auto kPoll = std::chrono::milliseconds(50);
  for (;;) {
    {
      py::gil_scoped_release release;
      if (done.wait_for(kPoll) == std::future_status::ready) break;
    }
    if (PyErr_CheckSignals() != 0) {
      stop.request_stop();
      {
        py::gil_scoped_release release;
        done.wait();
      }
      throw py::error_already_set();
    }
  }
  return done.get();
}

py::array_t<double> rows(const std::vector<Eigen::VectorXd>& v) {
  const py::ssize_t n = static_cast<py::ssize_t>(v.size()), m = v.empty() ? 0 : static_cast<py::ssize_t>(v[0].size());
  py::array_t<double> a({n, m});
  auto r = a.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i) {
    for (py::ssize_t j = 0; j < m; ++j) r(i, j) = v[static_cast<std::size_t>(i)][j];
  }
  return a;
}

std::vector<double> pose4(const geometry::Isometry& p) {
  const Eigen::Vector3d t = p.translation();
  return {t.x(), t.y(), t.z(), std::atan2(p.linear()(1, 0), p.linear()(0, 0))};
}

void bind_errors(py::module_& m) {
  static py::exception<std::runtime_error> error(m, "Error");
  static py::exception<io::SceneError> scene_error(m, "SceneError", error.ptr());
  static py::exception<pddl::ParseError> parse_error(m, "ParseError", error.ptr());
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const io::SceneError& e) {
      py::object x = py::reinterpret_borrow<py::object>(scene_error.ptr())(e.what());
      x.attr("file") = e.file();
      x.attr("line") = e.line();
      x.attr("column") = e.column();
      x.attr("key") = e.key_path();
      PyErr_SetObject(scene_error.ptr(), x.ptr());
    } catch (const pddl::ParseError& e) {
      py::object x = py::reinterpret_borrow<py::object>(parse_error.ptr())(e.what());
      x.attr("file") = e.location().file;
      x.attr("line") = e.location().line;
      x.attr("column") = e.location().column;
      PyErr_SetObject(parse_error.ptr(), x.ptr());
    }
  });
}

void bind_solution(py::module_& m) {
  py::class_<tamp::SolvedAction>(m, "Action")
      .def_readonly("name", &tamp::SolvedAction::name)
      .def_readonly("args", &tamp::SolvedAction::args)
      .def_readonly("duration", &tamp::SolvedAction::duration, "s")
      .def_readonly("effort", &tamp::SolvedAction::effort)
      .def_readonly("object", &tamp::SolvedAction::object)
      .def_readonly("slide", &tamp::SolvedAction::slide)
      .def_property_readonly("path", [](const tamp::SolvedAction& a) { return rows(a.path); },
                             "full configurations, one row each (joint_names)")
      .def_property_readonly("times", [](const tamp::SolvedAction& a) { return a.trajectory.times(); },
                             "s from the action's start, one per row of path (empty when untimed)")
      .def_property_readonly("object_pose", [](const tamp::SolvedAction& a) { return pose4(a.object_pose); },
                             "place: x, y, z (m), yaw (rad)")
      .def("__repr__", [](const tamp::SolvedAction& a) {
        std::string s = "Action(" + a.name;
        for (const auto& x : a.args) s += " " + x;
        return s + ", " + std::to_string(a.duration) + " s)";
      });
  py::class_<tamp::FinalState>(m, "FinalState")
      .def_property_readonly("base", [](const tamp::FinalState& f) { return std::vector<double>{f.x, f.y, f.yaw}; })
      .def_readonly("objects", &tamp::FinalState::objects, "name -> [x, y, z, yaw]")
      .def_readonly("held", &tamp::FinalState::held)
      .def_readonly("q", &tamp::FinalState::q)
      .def_readonly("facts", &tamp::FinalState::facts);
  py::class_<tamp::StepFailure>(m, "StepFailure")
      .def_readonly("step", &tamp::StepFailure::step)
      .def_readonly("why", &tamp::StepFailure::why)
      .def_readonly("kind", &tamp::StepFailure::kind)
      .def("__repr__", [](const tamp::StepFailure& f) { return "StepFailure(" + f.step + ", " + f.kind + ": " + f.why + ")"; });
  py::class_<tamp::Solution>(m, "Solution")
      .def_property_readonly("status", [](const tamp::Solution& s) { return tamp::to_string(s.status); })
      .def_property_readonly("solved", [](const tamp::Solution& s) { return s.status == tamp::Status::kSolved; })
      .def_property_readonly("total_effort", [](const tamp::Solution& s) -> py::object {
        return s.status == tamp::Status::kSolved ? py::cast(s.total_effort) : py::none();
      })
      .def_readonly("actions", &tamp::Solution::actions)
      .def_readonly("moved_objects", &tamp::Solution::moved_objects)
      .def_readonly("message", &tamp::Solution::message)
      .def_readonly("final_state", &tamp::Solution::final_state)
      .def_readonly("failures", &tamp::Solution::failures)
      .def_property_readonly("stats", [](const tamp::Solution& s) {
        py::dict d;
        d["task_planner_calls"] = s.stats.task_planner_calls;
        d["motion_queries"] = s.stats.motion_queries;
        d["collision_checks"] = s.stats.collision_checks;
        d["ktree_nodes"] = s.stats.ktree_nodes;
        d["branches_pruned"] = s.stats.branches_pruned;
        d["total_seconds"] = s.stats.total_seconds;
        return d;
      })
      .def("__repr__", [](const tamp::Solution& s) {
        return "Solution(" + tamp::to_string(s.status) + ", effort " +
               (s.status == tamp::Status::kSolved ? std::to_string(s.total_effort) : std::string("-")) + ", " +
               std::to_string(s.actions.size()) + " actions)";
      });
}

void bind_scene(py::module_& m) {
  py::class_<io::LoadedScene, std::shared_ptr<io::LoadedScene>>(m, "Scene")
      .def_property_readonly("file", [](const io::LoadedScene& s) { return s.scene.file; })
      .def_property_readonly("objects", [](const io::LoadedScene& s) {
        std::vector<std::string> out;
        for (const auto& o : s.scene.objects) out.push_back(o.name);
        return out;
      })
      .def_property_readonly("locations", [](const io::LoadedScene& s) {
        std::vector<std::string> out;
        for (const auto& l : s.scene.locations) out.push_back(l.name);
        return out;
      })
      .def_property(
          "goal", [](const io::LoadedScene& s) { return s.scene.task.goal; },
          [](io::LoadedScene& s, const std::string& g) { s.scene.task.goal = g; }, "the task's goal (PDDL text)")
      .def_property_readonly("q_start", [](const io::LoadedScene& s) { return s.q_start; })
      .def("__repr__", [](const io::LoadedScene& s) { return "Scene(" + s.scene.file + ", goal " + s.scene.task.goal + ")"; });
  m.def(
      "load_scene", [](const std::string& path) { return std::make_shared<io::LoadedScene>(io::build_scene(io::load_scene(path))); },
      py::arg("path"), "Reads a scene file and builds its robot and world (raises SceneError).");
  m.def(
      "solve",
      [](const io::LoadedScene& scene, const std::string& mode, std::uint64_t seed, double time_limit,
         const std::string& effort, int max_attempts, bool baseline_first) {
        if (mode != "effort" && mode != "blocked-only") {
          throw py::value_error("mode must be 'effort' or 'blocked-only', got '" + mode + "'");
        }
        tamp::SolverOptions o;
        o.mode = mode == "effort" ? tamp::Mode::kEffort : tamp::Mode::kBlockedOnly;
        o.seed = seed;
        o.time_limit = time_limit;
        o.effort = effort;
        o.max_attempts = max_attempts;
        o.baseline_first = baseline_first;
        return run_interruptibly<tamp::Solution>([&]() { return tamp::solve(scene, o); }, o.stop);
      },
      py::arg("scene"), py::arg("mode") = "effort", py::arg("seed") = 1, py::arg("time_limit") = 60.0,
      py::arg("effort") = "time", py::arg("max_attempts") = 200, py::arg("baseline_first") = true,
      "Plans the scene's goal (Ctrl-C stops it and raises KeyboardInterrupt).");
  m.def("unmet_goal", [](const io::LoadedScene& s, const tamp::Solution& sol) { return tamp::unmet_goal(s, sol); },
        "The goal atoms the solution's final state misses, each with the reason.");
}

void bind_task(py::module_& m) {
  py::module_ t = m.def_submodule("task", "The FF-style PDDL task planner");
  t.def(
      "plan",
      [](const std::string& domain_file, const std::string& problem_file, const std::string& search, double time_limit) {
        const pddl::Domain domain = pddl::parse_domain_file(domain_file);
        const pddl::Problem problem = pddl::parse_problem_file(domain, problem_file);
        task::SearchOptions so;
        if (search == "astar") {
          so.algorithm = task::SearchAlgorithm::kAStar;
          so.heuristic = task::HeuristicKind::kLmCut;
        } else if (search != "ff") {
          throw py::value_error("search must be 'ff' or 'astar', got '" + search + "'");
        }
        so.termination.set_time_limit(time_limit);
        struct Outcome {
          std::string status, plan;
          double cost = 0.0;
          std::uint64_t expansions = 0;
        };
        const Outcome o = run_interruptibly<Outcome>(
            [&]() {
              const auto gt = task::GroundTask::ground(domain, problem);
              const task::SearchResult r = task::search(*gt, so);
              Outcome out;
              out.status = r.status == task::SearchStatus::kSolved         ? "solved"
                           : r.status == task::SearchStatus::kLimitReached ? "limit reached"
                                                                           : "unsolvable";
              if (r.status == task::SearchStatus::kSolved) out.plan = task::format_plan(*gt, r.plan);
              out.cost = r.cost;
              out.expansions = r.stats.expansions;
              return out;
            },
            so.termination);
        py::dict d;
        d["status"] = o.status;
        d["plan"] = o.plan;
        d["cost"] = o.cost;
        d["expansions"] = o.expansions;
        return d;
      },
      py::arg("domain_file"), py::arg("problem_file"), py::arg("search") = "ff", py::arg("time_limit") = 60.0,
      "Plans a PDDL problem: a dict with status, plan (IPC text), cost, expansions.");
}

}  // namespace

PYBIND11_MODULE(ctamp, m) {
  m.doc() = "ctamp: conditional task and motion planning with the least effort";
  bind_errors(m);
  bind_solution(m);
  bind_scene(m);
  bind_task(m);
}
