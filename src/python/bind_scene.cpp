// ctamp.Scene: loaded from a file or YAML text, edited in code (objects
// added and removed, locations, the goal), solved with ctamp.solve.
#include "bindings.hpp"

#include <algorithm>
#include <cctype>

#include "ctamp/io/world_builder.hpp"
#include "ctamp/tamp/solver.hpp"

namespace ctamp::python {

namespace {

using Shared = std::shared_ptr<io::LoadedScene>;

// The scene rebuilt after an edit: every check of build_scene again (a robot
// now in collision, an object overlapping another is a SceneError).
void rebuild(io::LoadedScene& s, io::Scene edited) { s = io::build_scene(edited); }

bool plain_name(const std::string& n) {
  if (n.empty() || !std::isalpha(static_cast<unsigned char>(n[0]))) return false;
  return std::all_of(n.begin(), n.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-'; });
}

geometry::Shape shape_of(const std::string& type, const std::vector<double>& size, double radius, double length) {
  if (type == "box") {
    if (size.size() != 3) throw py::value_error("a box needs size=[x, y, z] (m)");
    return geometry::Shape::box(size[0], size[1], size[2]);
  }
  if (type == "cylinder") return geometry::Shape::cylinder(radius, length);
  if (type == "sphere") return geometry::Shape::sphere(radius);
  throw py::value_error("shape must be 'box', 'cylinder' or 'sphere', got '" + type + "'");
}

void add_object(io::LoadedScene& s, const std::string& name, const std::string& type, const std::vector<double>& size,
                double radius, double length, const std::vector<double>& pose, bool movable, double mass, double friction) {
  if (!plain_name(name)) throw py::value_error("invalid name '" + name + "': a letter followed by letters, digits, '_' or '-'");
  if (s.scene.find_object(name)) throw py::value_error("the scene already has an object '" + name + "'");
  if (pose.size() != 4) throw py::value_error("pose must be [x, y, z, yaw] (m, rad)");
  io::SceneObject o;
  o.name = name;
  try {
    o.shape = shape_of(type, size, radius, length);
  } catch (const geometry::GeometryError& e) {
    throw py::value_error(name + ": " + e.what());
  }
  o.pose = Eigen::Translation3d(pose[0], pose[1], pose[2]) * Eigen::AngleAxisd(pose[3], Eigen::Vector3d::UnitZ());
  o.movable = movable;
  o.graspable = o.pushable = o.pullable = movable;  // as `movable: true` in a file: what its size allows
  o.mass = mass;
  o.friction = friction;
  io::Scene edited = s.scene;
  edited.objects.push_back(o);
  rebuild(s, edited);
}

void remove_object(io::LoadedScene& s, const std::string& name) {
  if (!s.scene.find_object(name)) throw py::value_error("no object '" + name + "' in the scene");
  for (const auto& surface : s.scene.surfaces) {
    if (surface.object == name) throw py::value_error("'" + name + "' carries the surface '" + surface.name + "'");
  }
  io::Scene edited = s.scene;
  edited.objects.erase(std::remove_if(edited.objects.begin(), edited.objects.end(),
                                      [&](const io::SceneObject& o) { return o.name == name; }),
                       edited.objects.end());
  rebuild(s, edited);
}

void add_location(io::LoadedScene& s, const std::string& name, const std::vector<double>& base) {
  if (!plain_name(name)) throw py::value_error("invalid name '" + name + "'");
  for (const auto& l : s.scene.locations)
    if (l.name == name) throw py::value_error("the scene already has a location '" + name + "'");
  if (base.size() != 3) throw py::value_error("base must be [x, y, yaw] (m, rad)");
  io::Scene edited = s.scene;
  io::Location l;
  l.name = name;
  l.base = io::BasePose{base[0], base[1], std::remainder(base[2], 2.0 * M_PI)};
  edited.locations.push_back(l);
  rebuild(s, edited);
}

}  // namespace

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
      .def("add_object", &add_object, py::arg("name"), py::arg("shape") = "box", py::arg("size") = std::vector<double>{},
           py::arg("radius") = 0.0, py::arg("length") = 0.0, py::arg("pose") = std::vector<double>{0, 0, 0, 0},
           py::arg("movable") = false, py::arg("mass") = 0.0, py::arg("friction") = 0.5,
           "Adds a box (size=[x, y, z]), cylinder (radius, length) or sphere (radius) at pose [x, y, z, yaw] "
           "(m, rad; z of its centre); movable objects are grasped, pushed or pulled as their size allows. "
           "The scene is checked again (SceneError).")
      .def("remove_object", &remove_object, py::arg("name"), "Removes an object (not one that carries a surface).")
      .def("add_location", &add_location, py::arg("name"), py::arg("base"), "Adds a location: a base pose [x, y, yaw].")
      .def("__repr__", [](const io::LoadedScene& s) { return "Scene(" + s.scene.file + ", goal " + s.scene.task.goal + ")"; });
  m.def(
      "load_scene", [](const std::string& path) { return std::make_shared<io::LoadedScene>(io::build_scene(io::load_scene(path))); },
      py::arg("path"), "Reads a scene file and builds its robot and world (raises SceneError).");
  m.def(
      "scene_from_yaml",
      [](const std::string& text, const std::string& base_dir, const std::string& name) {
        return std::make_shared<io::LoadedScene>(io::build_scene(io::load_scene_string(text, base_dir, name)));
      },
      py::arg("text"), py::arg("base_dir") = ".", py::arg("name") = "<string>",
      "A scene from YAML text (the scene format); relative paths resolve against base_dir.");
  m.def(
      "solve",
      [](const io::LoadedScene& scene, const std::string& mode, std::uint64_t seed, double time_limit,
         const std::string& effort, int max_attempts, bool baseline_first,
         const std::function<void(const std::string&)>& progress) {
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
        LineQueue lines;
        if (progress) o.trace = [&lines](const std::string& line) { lines.push(line); };
        return run_interruptibly<tamp::Solution>([&]() { return tamp::solve(scene, o); }, o.stop, &lines, progress);
      },
      py::arg("scene"), py::arg("mode") = "effort", py::arg("seed") = 1, py::arg("time_limit") = 60.0,
      py::arg("effort") = "time", py::arg("max_attempts") = 200, py::arg("baseline_first") = true,
      py::arg("progress") = nullptr,
      "Plans the scene's goal (Ctrl-C stops it and raises KeyboardInterrupt). progress(line), when given, "
      "receives the engine's decisions (the lines of ctamp-plan --trace) while it plans.");
  m.def("unmet_goal", [](const io::LoadedScene& s, const tamp::Solution& sol) { return tamp::unmet_goal(s, sol); },
        "The goal atoms the solution's final state misses, each with the reason.");
}


}  // namespace ctamp::python
