#pragma once
// Internal to src/python: what the binding files share. A solve runs with the
// GIL released in a worker thread while the calling thread watches for
// signals: Ctrl-C (KeyboardInterrupt) sets the engine's stop flag, the solve
// ends at its next check, and the interrupt is raised.
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cmath>
#include <deque>
#include <functional>
#include <future>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "ctamp/core/termination.hpp"
#include "ctamp/geometry/shapes.hpp"

namespace ctamp::python {

namespace py = pybind11;

/// Lines a worker thread writes (the engine's trace) and the Python thread
/// hands to a callback while it waits, with the GIL held.
class LineQueue {
 public:
  void push(const std::string& line) {
    std::lock_guard<std::mutex> lock(m_);
    lines_.push_back(line);
  }
  std::deque<std::string> take() {
    std::lock_guard<std::mutex> lock(m_);
    std::deque<std::string> out;
    out.swap(lines_);
    return out;
  }

 private:
  std::mutex m_;
  std::deque<std::string> lines_;
};

// Runs `work` off the GIL; polls for signals every `poll` so that Ctrl-C
// stops it through `stop` (then the interrupt propagates).
/// Runs `work` off the GIL; every `poll` delivers `queue`'s lines to
/// `progress` (when both are given) and checks for signals.
template <typename Result>
Result run_interruptibly(const std::function<Result()>& work, const Termination& stop, LineQueue* queue = nullptr,
                         const std::function<void(const std::string&)>& progress = {}) {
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
    if (queue && progress)
      for (const auto& line : queue->take()) progress(line);
    if (PyErr_CheckSignals() != 0) {
      stop.request_stop();
      {
        py::gil_scoped_release release;
        done.wait();
      }
      throw py::error_already_set();
    }
  }
  if (queue && progress)
    for (const auto& line : queue->take()) progress(line);
  return done.get();
}

inline py::array_t<double> rows(const std::vector<Eigen::VectorXd>& v) {
  const py::ssize_t n = static_cast<py::ssize_t>(v.size()), m = v.empty() ? 0 : static_cast<py::ssize_t>(v[0].size());
  py::array_t<double> a({n, m});
  auto r = a.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i) {
    for (py::ssize_t j = 0; j < m; ++j) r(i, j) = v[static_cast<std::size_t>(i)][j];
  }
  return a;
}

inline std::vector<double> pose4(const geometry::Isometry& p) {
  const Eigen::Vector3d t = p.translation();
  return {t.x(), t.y(), t.z(), std::atan2(p.linear()(1, 0), p.linear()(0, 0))};
}

void bind_errors(py::module_& m);
void bind_solution(py::module_& m);
void bind_scene(py::module_& m);
void bind_task(py::module_& m);
void bind_execution(py::module_& m);

}  // namespace ctamp::python
