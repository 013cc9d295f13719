// ctamp.SceneError (file, line, column, key) and ctamp.ParseError (file, line,
// column), both ctamp.Error: a message keeps its place, never a crash.
#include "bindings.hpp"

#include "ctamp/io/scene.hpp"
#include "ctamp/pddl/error.hpp"

namespace ctamp::python {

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


}  // namespace ctamp::python
