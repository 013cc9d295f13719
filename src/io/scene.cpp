#include "ctamp/io/scene.hpp"
#include "ctamp/io/events.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <tuple>
#include <utility>

#include "ctamp/geometry/collision_world.hpp"
#include "scene_sections.hpp"

/// The schema implemented here is documented in docs/scene-format.md; keep the
/// two in step. Every check reports the node it rejects, so a person editing a
/// scene by hand is sent to the exact line and column.

namespace ctamp::io {

namespace fs = std::filesystem;
using namespace yaml;

namespace {

// ---- sections ----

void read_workspace(const Reader& r, const YAML::Node& node, Scene& scene) {
  const MapView m(r, node, "workspace", {"x", "y"});
  std::tie(scene.x_min, scene.x_max) = r.interval(m.need("x"), m.at("x"));
  std::tie(scene.y_min, scene.y_max) = r.interval(m.need("y"), m.at("y"));
}


const std::vector<std::string> kShapeKeys = {"size", "radius", "length", "file", "scale"};

geometry::Shape read_shape(const Reader& r, const MapView& m, SceneObject& object) {
  const YAML::Node type_node = m.need("shape");
  const std::string type = r.string(type_node, m.at("shape"));
  std::vector<std::string> wanted;
  if (type == "box") wanted = {"size"};
  else if (type == "cylinder") wanted = {"radius", "length"};
  else if (type == "sphere") wanted = {"radius"};
  else if (type == "mesh") wanted = {"file", "scale"};
  else r.fail(type_node, m.at("shape"), "unknown shape '" + type + "' (allowed: box, cylinder, sphere, mesh)");

  // A key of another shape (radius on a box) is almost surely a mistake in the
  // shape, so it is rejected rather than ignored.
  for (const auto& key : kShapeKeys) {
    if (std::find(wanted.begin(), wanted.end(), key) != wanted.end()) continue;
    for (const auto& e : m.entries())
      if (e.key == key)
        r.fail(e.key_node, m.at(key), "key '" + key + "' does not apply to shape " + type + " (it takes " +
                                         join(wanted) + ")");
  }

  try {
    if (type == "box") {
      const YAML::Node size = m.need("size");
      r.numbers(size, m.at("size"), 3, "[x, y, z]");  // shape and types first, then signs
      double s[3];
      for (std::size_t i = 0; i < 3; ++i) s[i] = r.positive(size[i], index_path(m.at("size"), i));
      return geometry::Shape::box(s[0], s[1], s[2]);
    }
    if (type == "cylinder")
      return geometry::Shape::cylinder(r.positive(m.need("radius"), m.at("radius")),
                                       r.positive(m.need("length"), m.at("length")));
    if (type == "sphere") return geometry::Shape::sphere(r.positive(m.need("radius"), m.at("radius")));
  } catch (const geometry::GeometryError& e) {
    // Should not happen after the checks above; keep the place if geometry is stricter.
    r.fail(m.node(), m.path(), e.what());
  }

  // mesh
  const YAML::Node file = m.need("file");
  object.mesh_file = r.existing_file(file, m.at("file"));
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  if (auto s = m.get("scale")) {
    if (s->IsSequence()) {
      r.numbers(*s, m.at("scale"), 3, "[x, y, z]");
      for (std::size_t i = 0; i < 3; ++i) scale[static_cast<int>(i)] = r.positive((*s)[i], index_path(m.at("scale"), i));
    } else {
      scale = Eigen::Vector3d::Constant(r.positive(*s, m.at("scale")));
    }
  }
  try {
    return geometry::Shape::from_mesh(geometry::load_mesh(object.mesh_file, scale));
  } catch (const geometry::GeometryError& e) {
    r.fail(file, m.at("file"), e.what());
  }
}

// `movable: [grasp, push, pull]`: exactly the ways listed, at least one.
void read_ways(const Reader& r, const YAML::Node& n, const std::string& path, SceneObject& object) {
  const std::vector<std::string> ways = r.strings(n, path);
  if (ways.empty()) r.fail(n, path, "list at least one of grasp, push, pull (or write movable: false)");
  object.movable = object.ways_given = true;
  for (std::size_t i = 0; i < ways.size(); ++i) {
    bool* flag = ways[i] == "grasp" ? &object.graspable : ways[i] == "push" ? &object.pushable
               : ways[i] == "pull"  ? &object.pullable : nullptr;
    if (!flag) r.fail(n[i], index_path(path, i), "unknown way to move an object '" + ways[i] + "' (known: grasp, push, pull)");
    *flag = true;
  }
}

// One object map. `need_pose`: objects of a scene stand somewhere; an object
// that may be in the hand has no pose of its own. `default_movable`: objects
// of events (in the hand, occluders) are movable unless they say otherwise.
SceneObject read_object(const Reader& r, const YAML::Node& node, const std::string& path, bool need_pose,
                        bool default_movable) {
  const MapView m(r, node, path,
                  {"name", "shape", "size", "radius", "length", "file", "scale", "pose", "movable", "graspable",
                   "mass", "friction"});
  SceneObject object;
  object.name = r.name(m.need("name"), m.at("name"));
  object.shape = read_shape(r, m, object);
  if (need_pose || m.has("pose")) object.pose = read_pose(r, m.need("pose"), m.at("pose"));
  object.movable = default_movable;
  if (auto n = m.get("movable")) {
    if (n->IsSequence()) {
      read_ways(r, *n, m.at("movable"), object);
    } else {
      object.movable = r.boolean(*n, m.at("movable"));
    }
  }
  if (!object.ways_given) object.graspable = object.pushable = object.pullable = object.movable;
  if (auto n = m.get("graspable")) {
    if (object.ways_given) r.fail(*n, m.at("graspable"), "give 'grasp' in the list of 'movable' instead");
    object.graspable = r.boolean(*n, m.at("graspable"));
    // Grasping means carrying the object away: a fixed object cannot be.
    if (object.graspable && !object.movable) r.fail(*n, m.at("graspable"), "a graspable object must be movable");
  }
  if (auto n = m.get("mass")) object.mass = r.non_negative(*n, m.at("mass"));
  if (auto n = m.get("friction")) object.friction = r.non_negative(*n, m.at("friction"));
  return object;
}

void read_objects(const Reader& r, const YAML::Node& node, Scene& scene) {
  r.expect_list(node, "objects", "a list of objects");
  std::map<std::string, int> first_line;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string path = index_path("objects", i);
    const YAML::Node name = node[i].IsMap() ? node[i]["name"] : YAML::Node();
    SceneObject object = read_object(r, node[i], path, true, false);
    if (auto it = first_line.find(object.name); it != first_line.end())
      r.fail(name, child_path(path, "name"),
             "duplicate object name '" + object.name + "' (first defined at line " + std::to_string(it->second) + ")");
    first_line[object.name] = name.Mark().line + 1;
    scene.objects.push_back(std::move(object));
  }
}

// The world-frame axis-aligned box of an object: exact for meshes (from the
// vertices) and for unrotated primitives; for rotated primitives the box of
// the rotated half-extent box, which is conservative.
void world_aabb(const SceneObject& o, Eigen::Vector3d& lo, Eigen::Vector3d& hi) {
  if (o.shape.type == geometry::Shape::Type::kMesh && o.shape.mesh && !o.shape.mesh->vertices.empty()) {
    lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    hi = -lo;
    for (const auto& v : o.shape.mesh->vertices) {
      const Eigen::Vector3d w = o.pose * v;
      lo = lo.cwiseMin(w);
      hi = hi.cwiseMax(w);
    }
    return;
  }
  const Eigen::Vector3d h = o.pose.linear().cwiseAbs() * o.shape.half_extents();
  lo = o.pose.translation() - h;
  hi = o.pose.translation() + h;
}

void read_surfaces(const Reader& r, const YAML::Node& node, Scene& scene) {
  r.expect_list(node, "surfaces", "a list of surfaces");
  std::set<std::string> names;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string path = index_path("surfaces", i);
    const MapView m(r, node[i], path, {"name", "object", "region"});
    Surface s;
    const YAML::Node name = m.need("name");
    s.name = r.name(name, m.at("name"));
    if (!names.insert(s.name).second) r.fail(name, m.at("name"), "duplicate surface name '" + s.name + "'");
    if (m.has("object") == m.has("region"))
      r.fail(m.node(), path, "give exactly one of 'object' (its top face) or 'region'");
    if (auto n = m.get("object")) {
      s.object = r.string(*n, m.at("object"));
      const SceneObject* o = scene.find_object(s.object);
      if (!o) {
        std::vector<std::string> known;
        for (const auto& obj : scene.objects) known.push_back(obj.name);
        r.fail(*n, m.at("object"),
               "unknown object '" + s.object + "' (objects: " + (known.empty() ? "none" : join(known)) + ")");
      }
      Eigen::Vector3d lo, hi;
      world_aabb(*o, lo, hi);
      s.x_min = lo.x(), s.x_max = hi.x(), s.y_min = lo.y(), s.y_max = hi.y(), s.z = hi.z();
    } else {
      const MapView reg(r, *m.get("region"), m.at("region"), {"x", "y", "z"});
      std::tie(s.x_min, s.x_max) = r.interval(reg.need("x"), reg.at("x"));
      std::tie(s.y_min, s.y_max) = r.interval(reg.need("y"), reg.at("y"));
      s.z = r.number(reg.need("z"), reg.at("z"));
    }
    scene.surfaces.push_back(std::move(s));
  }
}

void read_locations(const Reader& r, const YAML::Node& node, Scene& scene) {
  r.expect_list(node, "locations", "a list of locations");
  std::set<std::string> names;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string path = index_path("locations", i);
    const MapView m(r, node[i], path, {"name", "base", "region"});
    Location l;
    const YAML::Node name = m.need("name");
    l.name = r.name(name, m.at("name"));
    if (!names.insert(l.name).second) r.fail(name, m.at("name"), "duplicate location name '" + l.name + "'");
    if (m.has("base") == m.has("region"))
      r.fail(m.node(), path, "give exactly one of 'base' [x, y, yaw] or 'region' {x, y}");
    if (auto n = m.get("base")) {
      l.base = r.base_pose(*n, m.at("base"));
    } else {
      const MapView reg(r, *m.get("region"), m.at("region"), {"x", "y"});
      std::tie(l.x_min, l.x_max) = r.interval(reg.need("x"), reg.at("x"));
      std::tie(l.y_min, l.y_max) = r.interval(reg.need("y"), reg.at("y"));
    }
    scene.locations.push_back(std::move(l));
  }
}

TaskSpec read_task(const Reader& r, const YAML::Node& node) {
  const MapView m(r, node, "task", {"domain", "goal"});
  TaskSpec task;
  task.domain = r.existing_file(m.need("domain"), m.at("domain"));
  const YAML::Node goal = m.need("goal");
  task.goal = r.string(goal, m.at("goal"));
  // Plain and quoted scalars: the goal's text starts one column later when quoted.
  task.goal_line = goal.Mark().line + 1;
  task.goal_column = goal.Mark().column + 1;
  return task;
}

ActionDurations read_durations(const Reader& r, const YAML::Node& node) {
  const MapView m(r, node, "durations", {"grasp", "release"});
  ActionDurations d;
  if (auto n = m.get("grasp")) d.grasp = r.non_negative(*n, m.at("grasp"));
  if (auto n = m.get("release")) d.release = r.non_negative(*n, m.at("release"));
  return d;
}

double fraction(const Reader& r, const YAML::Node& n, const std::string& path, const char* what) {
  const double p = r.number(n, path);
  if (p < 0.0 || p > 1.0) r.fail(n, path, std::string(what) + " must be in [0, 1], got " + fmt(p));
  return p;
}

void read_contingencies(const Reader& r, const YAML::Node& node, Scene& scene) {
  r.expect_list(node, "contingencies", "a list of contingencies");
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string path = index_path("contingencies", i);
    const MapView m(r, node[i], path, {"event", "probability", "object", "target"});
    Contingency c;
    const YAML::Node ev = m.need("event");
    const std::string e = r.string(ev, m.at("event"));
    if (e == "gripper_not_empty") c.type = Contingency::Type::kGripperNotEmpty;
    else if (e == "occluded") c.type = Contingency::Type::kOccluded;
    else r.fail(ev, m.at("event"), "unknown event '" + e + "' (known: gripper_not_empty, occluded)");
    if (auto n = m.get("probability")) c.probability = fraction(r, *n, m.at("probability"), "a probability");
    const YAML::Node obj = m.need("object");
    c.object = read_object(r, obj, m.at("object"), c.type == Contingency::Type::kOccluded, true);
    if (scene.find_object(c.object.name))
      r.fail(obj, child_path(m.at("object"), "name"),
             "'" + c.object.name + "' is already an object of the scene: a contingency brings an object the plan does not know");
    if (!c.object.graspable) r.fail(obj, m.at("object"), "the object of a contingency must be graspable (the plan handles it)");
    if (c.type == Contingency::Type::kOccluded) {
      const YAML::Node t = m.need("target");
      c.target = r.name(t, m.at("target"));
      if (!scene.find_object(c.target)) r.fail(t, m.at("target"), "unknown object '" + c.target + "'");
    } else if (auto t = m.get("target")) {
      r.fail(*t, m.at("target"), "only an 'occluded' contingency has a target");
    }
    scene.contingencies.push_back(std::move(c));
  }
}

FaultScript read_faults(const Reader& r, const YAML::Node& root, const std::string& source_name) {
  if (root.IsNull() || !root.IsDefined()) r.fail(root, "", "the faults file is empty: expected a map with 'faults'");
  const MapView top(r, root, "", {"sensor_range", "faults"});
  FaultScript script;
  if (auto n = top.get("sensor_range")) script.sensor_range = r.positive(*n, top.at("sensor_range"));
  const YAML::Node list = top.need("faults");
  r.expect_list(list, "faults", "a list of faults");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string path = index_path("faults", i);
    const MapView m(r, list[i], path,
                    {"type", "at", "object", "count", "offset", "name", "shape", "size", "radius", "length", "pose",
                     "mass", "ahead"});
    FaultSpec f;
    f.file = source_name;
    f.line = list[i].Mark().line + 1;
    const YAML::Node tn = m.need("type");
    const std::string t = r.string(tn, m.at("type"));
    using T = FaultSpec::Type;
    if (t == "drop") f.type = T::kDrop;
    else if (t == "new_static") f.type = T::kNewStatic;
    else if (t == "new_movable") f.type = T::kNewMovable;
    else if (t == "grasp_fail") f.type = T::kGraspFail;
    else if (t == "pose_noise") f.type = T::kPoseNoise;
    else if (t == "gripper_not_empty") f.type = T::kGripperNotEmpty;
    else
      r.fail(tn, m.at("type"),
             "unknown fault '" + t + "' (known: drop, new_static, new_movable, grasp_fail, pose_noise, gripper_not_empty)");
    if (auto n = m.get("at")) f.at = fraction(r, *n, m.at("at"), "'at' (a fraction of the plan's duration)");
    auto refuse = [&](const char* key, const std::string& why) {
      if (auto n = m.get(key)) r.fail(*n, m.at(key), why);
    };
    const bool obstacle = f.type == T::kNewStatic || f.type == T::kNewMovable;
    if (!obstacle) {
      for (const char* k : {"name", "shape", "size", "radius", "length", "pose", "mass", "ahead"})
        refuse(k, std::string("only new_static and new_movable faults have '") + k + "'");
    }
    if (f.type != T::kGraspFail) refuse("count", "only a grasp_fail fault has 'count'");
    if (f.type != T::kPoseNoise) refuse("offset", "only a pose_noise fault has 'offset'");
    switch (f.type) {
      case T::kDrop:
        refuse("object", "a drop fault drops what the robot holds: it names no object");
        break;
      case T::kGraspFail:
        if (auto n = m.get("object")) f.target = r.name(*n, m.at("object"));
        if (auto n = m.get("count")) {
          const double c = r.positive(*n, m.at("count"));
          if (c != std::floor(c) || c > 100) r.fail(*n, m.at("count"), "expected a whole number from 1 to 100, got " + fmt(c));
          f.count = static_cast<int>(c);
        }
        break;
      case T::kPoseNoise: {
        f.target = r.name(m.need("object"), m.at("object"));
        const auto v = r.numbers(m.need("offset"), m.at("offset"), 3, "[dx, dy, dyaw]");
        f.dx = v[0], f.dy = v[1], f.dyaw = v[2];
        break;
      }
      case T::kGripperNotEmpty:
        f.object = read_object(r, m.need("object"), m.at("object"), false, true);
        if (!f.object->graspable)
          r.fail(m.need("object"), m.at("object"), "an object put in the hand must be graspable (and movable)");
        break;
      case T::kNewStatic:
      case T::kNewMovable: {
        refuse("object", "a new obstacle is described by name, shape and size, not 'object'");
        // The obstacle's own keys, read like a scene object (the pose is [x, y, yaw] on the floor).
        SceneObject o;
        o.name = m.has("name") ? r.name(m.need("name"), m.at("name"))
                               : std::string(f.type == T::kNewStatic ? "new_static_" : "new_movable_") + std::to_string(i);
        if (m.has("shape")) {
          o.shape = read_shape(r, m, o);
        } else {
          refuse("radius", "'radius' needs 'shape: cylinder'");
          refuse("length", "'length' needs 'shape: cylinder'");
          Eigen::Vector3d size(0.3, 0.3, 0.5);
          if (auto n = m.get("size")) {
            const auto v = r.numbers(*n, m.at("size"), 3, "[x, y, z]");
            for (int k = 0; k < 3; ++k) {
              if (!(v[static_cast<std::size_t>(k)] > 0)) r.fail(*n, m.at("size"), "sizes must be > 0");
              size[k] = v[static_cast<std::size_t>(k)];
            }
          }
          o.shape = geometry::Shape::box(size.x(), size.y(), size.z());
        }
        o.movable = f.type == T::kNewMovable;
        o.graspable = o.pushable = o.pullable = o.movable;
        if (auto n = m.get("mass")) o.mass = r.non_negative(*n, m.at("mass"));
        if (auto n = m.get("pose")) {
          // [x, y, yaw] stands it on the floor; [x, y, z, yaw] puts its centre at z (on a table).
          if (n->IsSequence() && n->size() == 4) {
            const auto v = r.numbers(*n, m.at("pose"), 4, "[x, y, z, yaw]");
            o.pose = make_pose(v[0], v[1], v[2], 0, 0, v[3]);
          } else {
            const auto v = r.numbers(*n, m.at("pose"), 3, "[x, y, yaw] or [x, y, z, yaw]");
            o.pose = make_pose(v[0], v[1], o.shape.half_extents().z(), 0, 0, v[2]);
          }
          f.has_pose = true;
        }
        if (auto n = m.get("ahead")) f.ahead = r.positive(*n, m.at("ahead"));
        f.object = o;
        break;
      }
    }
    script.faults.push_back(std::move(f));
  }
  return script;
}

Scene read_scene(const Reader& r, const YAML::Node& root, const std::string& source_name) {
  if (root.IsNull() || !root.IsDefined())
    r.fail(root, "", "the scene is empty: expected a map with at least 'robot' and 'task'");
  const MapView top(r, root, "",
                    {"robot", "workspace", "objects", "surfaces", "locations", "task", "durations", "contingencies"});
  Scene scene;
  scene.file = source_name;
  // Fixed order rather than file order: surfaces refer to objects.
  scene.robot = read_robot(r, top.need("robot"));
  if (auto n = top.get("workspace")) read_workspace(r, *n, scene);
  if (auto n = top.get("objects")) read_objects(r, *n, scene);
  if (auto n = top.get("surfaces")) read_surfaces(r, *n, scene);
  if (auto n = top.get("locations")) read_locations(r, *n, scene);
  scene.task = read_task(r, top.need("task"));
  if (auto n = top.get("durations")) scene.durations = read_durations(r, *n);
  if (auto n = top.get("contingencies")) read_contingencies(r, *n, scene);
  return scene;
}

// Counts the documents of a YAML text, event by event, without building nodes.
// yaml-cpp 0.7 loops for ever in LoadAll on text left after a top-level flow
// collection ("[1], 2"): its parser reports empty documents that all start at
// the same place. A document that starts where the previous one did is refused
// here, so LoadAll only ever sees text on which it makes progress.
class DocumentCounter : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark& mark) override {
    if (count_ > 0 && mark.pos == last_.pos) stuck_ = true;
    last_ = mark;
    ++count_;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
  bool stuck() const { return stuck_; }
  const YAML::Mark& last() const { return last_; }

 private:
  int count_ = 0;
  bool stuck_ = false;
  YAML::Mark last_ = YAML::Mark::null_mark();
};

// Throws SceneError where yaml-cpp would stop making progress (see DocumentCounter).
void check_yaml_progress(const std::string& yaml, const std::string& source_name) {
  std::istringstream in(yaml);
  YAML::Parser parser(in);
  DocumentCounter counter;
  while (parser.HandleNextDocument(counter)) {
    if (!counter.stuck()) continue;
    const YAML::Mark& m = counter.last();
    std::string what = "unexpected text after the end of the document";
    if (m.pos >= 0 && static_cast<std::size_t>(m.pos) < yaml.size()) {
      const unsigned char c = static_cast<unsigned char>(yaml[static_cast<std::size_t>(m.pos)]);
      if (c >= 0x21 && c < 0x7f) what = std::string("unexpected '") + static_cast<char>(c) + "' after the end of the document";
    }
    throw SceneError(source_name, m.line + 1, m.column + 1, "", "YAML syntax error: " + what);
  }
}

}  // namespace

SceneError::SceneError(std::string file, int line, int column, std::string key_path, std::string message)
    : std::runtime_error(format_what(file, line, column, key_path, message)),
      file_(std::move(file)),
      key_path_(std::move(key_path)),
      message_(std::move(message)),
      line_(line),
      column_(column) {}

const SceneObject* Scene::find_object(const std::string& name) const {
  for (const auto& o : objects)
    if (o.name == name) return &o;
  return nullptr;
}

Scene load_scene(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneError(path, 0, 0, "", "cannot open scene file");
  std::ostringstream text;
  text << in.rdbuf();
  fs::path dir = fs::path(path).parent_path();
  if (dir.empty()) dir = ".";
  return load_scene_string(text.str(), dir.string(), path);
}

Scene load_scene_string(const std::string& yaml, const std::string& base_dir, const std::string& source_name) {
  const Reader r(source_name, base_dir.empty() ? fs::path(".") : fs::path(base_dir));
  std::vector<YAML::Node> docs;
  try {
    check_yaml_progress(yaml, source_name);
    docs = YAML::LoadAll(yaml);
  } catch (const YAML::Exception& e) {
    const int line = e.mark.is_null() ? 0 : e.mark.line + 1;
    const int column = e.mark.is_null() ? 0 : e.mark.column + 1;
    throw SceneError(source_name, line, column, "", "YAML syntax error: " + e.msg);
  }
  if (docs.size() > 1) r.fail(docs[1], "", "a scene file holds one YAML document, found " + std::to_string(docs.size()));
  try {
    return read_scene(r, docs.empty() ? YAML::Node() : docs[0], source_name);
  } catch (const YAML::Exception& e) {
    // yaml-cpp should not throw once the text is parsed; if it does, keep its place.
    throw SceneError(source_name, e.mark.is_null() ? 0 : e.mark.line + 1, e.mark.is_null() ? 0 : e.mark.column + 1,
                     "", e.msg);
  }
}

std::vector<std::pair<std::string, std::string>> overlapping_objects(const Scene& scene) {
  geometry::CollisionWorld world;
  for (const auto& o : scene.objects) world.add_object(o.name, o.shape, o.pose, o.movable);
  // Pairs in scene order (earlier object first), each once.
  std::map<std::string, std::size_t> order;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) order[scene.objects[i].name] = i;
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    for (const auto& other : world.objects_touching(scene.objects[i].name)) {
      const auto it = order.find(other);
      if (it == order.end() || it->second <= i) continue;
      pairs.emplace_back(i, it->second);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& [a, b] : pairs) out.emplace_back(scene.objects[a].name, scene.objects[b].name);
  return out;
}


FaultScript load_faults(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneError(path, 0, 0, "", "cannot open faults file");
  std::ostringstream text;
  text << in.rdbuf();
  return load_faults_string(text.str(), path);
}

FaultScript load_faults_string(const std::string& yaml, const std::string& source_name) {
  const Reader r(source_name, fs::path("."));
  std::vector<YAML::Node> docs;
  try {
    check_yaml_progress(yaml, source_name);
    docs = YAML::LoadAll(yaml);
  } catch (const YAML::Exception& e) {
    throw SceneError(source_name, e.mark.is_null() ? 0 : e.mark.line + 1, e.mark.is_null() ? 0 : e.mark.column + 1, "",
                     "YAML syntax error: " + e.msg);
  }
  if (docs.size() > 1) r.fail(docs[1], "", "a faults file holds one YAML document, found " + std::to_string(docs.size()));
  try {
    return read_faults(r, docs.empty() ? YAML::Node() : docs[0], source_name);
  } catch (const YAML::Exception& e) {
    throw SceneError(source_name, e.mark.is_null() ? 0 : e.mark.line + 1, e.mark.is_null() ? 0 : e.mark.column + 1,
                     "", e.msg);
  }
}

std::string to_string(FaultSpec::Type t) {
  switch (t) {
    case FaultSpec::Type::kDrop: return "drop";
    case FaultSpec::Type::kNewStatic: return "new_static";
    case FaultSpec::Type::kNewMovable: return "new_movable";
    case FaultSpec::Type::kGraspFail: return "grasp_fail";
    case FaultSpec::Type::kPoseNoise: return "pose_noise";
    case FaultSpec::Type::kGripperNotEmpty: return "gripper_not_empty";
  }
  return "?";
}

std::string to_string(Contingency::Type t) {
  return t == Contingency::Type::kGripperNotEmpty ? "gripper_not_empty" : "occluded";
}

}  // namespace ctamp::io
