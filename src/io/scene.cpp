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

/// The schema implemented here is documented in docs/scene-format.md; keep the
/// two in step. Every check reports the node it rejects, so a person editing a
/// scene by hand is sent to the exact line and column.

namespace ctamp::io {

namespace fs = std::filesystem;

namespace {

// "file:line:col: key.path: message", dropping the parts that are unknown so
// that a file-level error (line 0) does not print a meaningless "0:0".
std::string format_what(const std::string& file, int line, int column, const std::string& key_path,
                        const std::string& message) {
  std::string s = file.empty() ? std::string("<string>") : file;
  if (line > 0) {
    s += ":" + std::to_string(line);
    if (column > 0) s += ":" + std::to_string(column);
  }
  s += ": ";
  if (!key_path.empty()) s += key_path + ": ";
  return s + message;
}

std::string fmt(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

std::string join(const std::vector<std::string>& items) {
  std::string s;
  for (const auto& item : items) s += (s.empty() ? "" : ", ") + item;
  return s;
}

std::string child_path(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

std::string index_path(const std::string& parent, std::size_t i) {
  return parent + "[" + std::to_string(i) + "]";
}

// A quoted scalar is a string in YAML even when it looks like a number; yaml-cpp
// would convert "0.4" silently, which hides mistakes such as size: ["0.4", ...].
bool is_quoted(const YAML::Node& n) { return n.Tag() == "!"; }

// How a node that has the wrong type is shown in a message.
std::string describe(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null:
      return "nothing (null)";
    case YAML::NodeType::Scalar:
      return (is_quoted(n) ? "the string \"" : "'") + n.Scalar() + (is_quoted(n) ? "\"" : "'");
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a map";
    default:
      return "an undefined node";
  }
}

/// Reads typed values out of YAML nodes and throws SceneError at the offending
/// node. Holds what every check needs: the file name and the directory that
/// relative paths resolve against.
class Reader {
 public:
  Reader(std::string file, fs::path base_dir) : file_(std::move(file)), base_dir_(std::move(base_dir)) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& path, const std::string& message) const {
    int line = 0, column = 0;
    if (at.IsDefined()) {
      YAML::Mark m = at.Mark();
      // An empty value ("name:" and nothing) is marked where the next token
      // starts, often the next line; its key is where the reader should look.
      if (at.IsNull())
        for (const auto& [value, key_mark] : null_values_)
          if (value.is(at)) m = key_mark;
      if (!m.is_null()) {
        line = m.line + 1;
        column = m.column + 1;
      }
    }
    throw SceneError(file_, line, column, path, message);
  }

  double number(const YAML::Node& n, const std::string& path) const {
    double v = 0;
    if (!n.IsScalar() || is_quoted(n) || !YAML::convert<double>::decode(n, v))
      fail(n, path, "expected a number, got " + describe(n));
    // yaml-cpp accepts .nan and .inf; no length, angle or time in a scene may be either.
    if (!std::isfinite(v)) fail(n, path, "expected a finite number, got " + describe(n));
    return v;
  }

  double positive(const YAML::Node& n, const std::string& path) const {
    const double v = number(n, path);
    if (!(v > 0)) fail(n, path, "must be > 0, got " + fmt(v));
    return v;
  }

  double non_negative(const YAML::Node& n, const std::string& path) const {
    const double v = number(n, path);
    if (v < 0) fail(n, path, "must be >= 0, got " + fmt(v));
    return v;
  }

  bool boolean(const YAML::Node& n, const std::string& path) const {
    bool v = false;
    if (!n.IsScalar() || is_quoted(n) || !YAML::convert<bool>::decode(n, v))
      fail(n, path, "expected true or false, got " + describe(n));
    return v;
  }

  std::string string(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar()) fail(n, path, "expected a string, got " + describe(n));
    if (n.Scalar().empty()) fail(n, path, "must not be empty");
    return n.Scalar();
  }

  // Names end up as PDDL object names and in messages, so they are held to PDDL's
  // identifier syntax here rather than failing later in the planner.
  std::string name(const YAML::Node& n, const std::string& path) const {
    const std::string s = string(n, path);
    const bool ok = std::isalpha(static_cast<unsigned char>(s[0])) &&
                    std::all_of(s.begin(), s.end(), [](char c) {
                      return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
                    });
    if (!ok)
      fail(n, path, "invalid name '" + s + "': use a letter followed by letters, digits, '_' or '-'");
    return s;
  }

  void expect_list(const YAML::Node& n, const std::string& path, const std::string& what) const {
    if (!n.IsSequence()) fail(n, path, "expected " + what + ", got " + describe(n));
  }

  /// Exactly `count` numbers; `what` describes the expected list, e.g. "[x, y, yaw]".
  std::vector<double> numbers(const YAML::Node& n, const std::string& path, std::size_t count,
                              const std::string& what) const {
    expect_list(n, path, "a list " + what);
    if (n.size() != count)
      fail(n, path, "expected " + std::to_string(count) + " numbers " + what + ", got " + std::to_string(n.size()));
    std::vector<double> v;
    for (std::size_t i = 0; i < count; ++i) v.push_back(number(n[i], index_path(path, i)));
    return v;
  }

  std::vector<std::string> strings(const YAML::Node& n, const std::string& path) const {
    expect_list(n, path, "a list of names");
    std::vector<std::string> v;
    for (std::size_t i = 0; i < n.size(); ++i) v.push_back(string(n[i], index_path(path, i)));
    return v;
  }

  /// [min, max] with min < max.
  std::pair<double, double> interval(const YAML::Node& n, const std::string& path) const {
    const auto v = numbers(n, path, 2, "[min, max]");
    if (!(v[0] < v[1])) fail(n, path, "min (" + fmt(v[0]) + ") must be less than max (" + fmt(v[1]) + ")");
    return {v[0], v[1]};
  }

  BasePose base_pose(const YAML::Node& n, const std::string& path) const {
    const auto v = numbers(n, path, 3, "[x, y, yaw]");
    // Normalised to [-pi, pi]: a yaw written as 3.141593 is just past the
    // planners' bounds, and OMPL refuses a goal there.
    return BasePose{v[0], v[1], std::remainder(v[2], 2.0 * M_PI)};
  }

  fs::path resolve(const std::string& p) const {
    const fs::path path(p);
    return (path.is_absolute() ? path : base_dir_ / path).lexically_normal();
  }

  /// A path relative to the scene that must name an existing regular file.
  std::string existing_file(const YAML::Node& n, const std::string& path) const {
    const fs::path p = resolve(string(n, path));
    std::error_code ec;
    if (!fs::exists(p, ec)) fail(n, path, "file not found: " + p.string());
    if (!fs::is_regular_file(p, ec)) fail(n, path, "not a regular file: " + p.string());
    return p.string();
  }

  void note_null_value(const YAML::Node& value, const YAML::Mark& key_mark) const {
    null_values_.emplace_back(value, key_mark);
  }

  std::string existing_directory(const YAML::Node& n, const std::string& path) const {
    const fs::path p = resolve(string(n, path));
    std::error_code ec;
    if (!fs::is_directory(p, ec)) fail(n, path, "directory not found: " + p.string());
    return p.string();
  }

 private:
  std::string file_;
  fs::path base_dir_;
  mutable std::vector<std::pair<YAML::Node, YAML::Mark>> null_values_;
};

/// A YAML map checked against a fixed set of keys (or any keys, for maps keyed by
/// joint names). Built once per map so that unknown and duplicate keys are
/// reported before any value is read.
class MapView {
 public:
  struct Entry {
    std::string key;
    YAML::Node key_node, value;
  };

  /// `allowed` empty means any key is accepted.
  MapView(const Reader& r, const YAML::Node& node, std::string path, std::vector<std::string> allowed)
      : r_(r), node_(node), path_(std::move(path)) {
    if (!node.IsMap()) r.fail(node, path_, "expected a map, got " + describe(node));
    for (auto it = node.begin(); it != node.end(); ++it) {
      const YAML::Node key = it->first;
      if (!key.IsScalar()) r.fail(key, path_, "keys must be plain names, got " + describe(key));
      const std::string k = key.Scalar();
      if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), k) == allowed.end())
        r.fail(key, child_path(path_, k), "unknown key '" + k + "' (allowed: " + join(allowed) + ")");
      // yaml-cpp keeps both values of a repeated key; which one wins would be an accident.
      for (const auto& e : entries_)
        if (e.key == k)
          r.fail(key, child_path(path_, k),
                 "duplicate key '" + k + "' (first at line " + std::to_string(e.key_node.Mark().line + 1) + ")");
      if (it->second.IsNull()) r.note_null_value(it->second, key.Mark());
      entries_.push_back({k, key, it->second});
    }
  }

  const std::vector<Entry>& entries() const { return entries_; }
  const std::string& path() const { return path_; }
  const YAML::Node& node() const { return node_; }
  std::string at(const std::string& key) const { return child_path(path_, key); }

  std::optional<YAML::Node> get(const std::string& key) const {
    for (const auto& e : entries_)
      if (e.key == key) return e.value;
    return std::nullopt;
  }
  bool has(const std::string& key) const { return get(key).has_value(); }

  /// A missing key is reported at the map that lacks it.
  YAML::Node need(const std::string& key) const {
    auto v = get(key);
    if (!v) r_.fail(node_, at(key), "missing required key '" + key + "'");
    return *v;
  }

 private:
  const Reader& r_;
  YAML::Node node_;
  std::string path_;
  std::vector<Entry> entries_;
};

// ---- sections ----

RobotSpec read_robot(const Reader& r, const YAML::Node& node) {
  const MapView m(r, node, "robot",
                  {"urdf", "package_paths", "base", "arm", "poses", "arm_root", "tool", "gripper", "disabled_collisions",
                   "velocity_limits", "base_velocity", "base_acceleration", "push_speed", "push_force"});
  RobotSpec robot;
  robot.urdf = r.existing_file(m.need("urdf"), m.at("urdf"));
  if (auto n = m.get("package_paths")) {
    r.expect_list(*n, m.at("package_paths"), "a list of directories");
    for (std::size_t i = 0; i < n->size(); ++i)
      robot.package_paths.push_back(r.existing_directory((*n)[i], index_path(m.at("package_paths"), i)));
  }
  if (auto n = m.get("base")) robot.base = r.base_pose(*n, m.at("base"));
  if (auto n = m.get("arm")) {
    const MapView arm(r, *n, m.at("arm"), {});
    for (const auto& e : arm.entries()) robot.arm[e.key] = r.number(e.value, arm.at(e.key));
  }
  if (auto n = m.get("poses")) {
    const MapView poses(r, *n, m.at("poses"), {});
    for (const auto& p : poses.entries()) {
      const MapView joints(r, p.value, poses.at(p.key), {});
      auto& pose = robot.poses[p.key];
      for (const auto& e : joints.entries()) pose[e.key] = r.number(e.value, joints.at(e.key));
    }
  }
  if (auto n = m.get("arm_root")) robot.arm_root = r.string(*n, m.at("arm_root"));
  if (auto n = m.get("tool")) robot.tool = r.string(*n, m.at("tool"));
  if (auto n = m.get("gripper")) robot.gripper = r.strings(*n, m.at("gripper"));
  if (auto n = m.get("disabled_collisions")) {
    const std::string path = m.at("disabled_collisions");
    r.expect_list(*n, path, "a list of [link, link] pairs");
    for (std::size_t i = 0; i < n->size(); ++i) {
      const YAML::Node pair = (*n)[i];
      const std::string p = index_path(path, i);
      r.expect_list(pair, p, "a pair [link, link]");
      if (pair.size() != 2) r.fail(pair, p, "expected 2 link names, got " + std::to_string(pair.size()));
      robot.disabled_collisions.emplace_back(r.string(pair[0], index_path(p, 0)), r.string(pair[1], index_path(p, 1)));
    }
  }
  if (auto n = m.get("velocity_limits")) {
    const MapView limits(r, *n, m.at("velocity_limits"), {});
    for (const auto& e : limits.entries()) robot.velocity_limits[e.key] = r.positive(e.value, limits.at(e.key));
  }
  if (auto n = m.get("base_velocity")) {
    const MapView v(r, *n, m.at("base_velocity"), {"linear", "angular"});
    if (auto x = v.get("linear")) robot.base_linear_velocity = r.positive(*x, v.at("linear"));
    if (auto x = v.get("angular")) robot.base_angular_velocity = r.positive(*x, v.at("angular"));
  }
  if (auto n = m.get("base_acceleration")) {
    const MapView v(r, *n, m.at("base_acceleration"), {"linear", "angular"});
    if (auto x = v.get("linear")) robot.base_linear_acceleration = r.positive(*x, v.at("linear"));
    if (auto x = v.get("angular")) robot.base_angular_acceleration = r.positive(*x, v.at("angular"));
  }
  if (auto n = m.get("push_speed")) robot.push_speed = r.positive(*n, m.at("push_speed"));
  if (auto n = m.get("push_force")) robot.push_force = r.positive(*n, m.at("push_force"));
  return robot;
}

void read_workspace(const Reader& r, const YAML::Node& node, Scene& scene) {
  const MapView m(r, node, "workspace", {"x", "y"});
  std::tie(scene.x_min, scene.x_max) = r.interval(m.need("x"), m.at("x"));
  std::tie(scene.y_min, scene.y_max) = r.interval(m.need("y"), m.at("y"));
}

// Fixed-axis roll, pitch, yaw as in URDF: R = Rz(yaw) * Ry(pitch) * Rx(roll).
geometry::Isometry make_pose(double x, double y, double z, double roll, double pitch, double yaw) {
  geometry::Isometry t = geometry::Isometry::Identity();
  t.translation() = Eigen::Vector3d(x, y, z);
  t.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return t;
}

geometry::Isometry read_pose(const Reader& r, const YAML::Node& n, const std::string& path) {
  if (n.IsSequence()) {
    const auto v = r.numbers(n, path, 4, "[x, y, z, yaw]");
    return make_pose(v[0], v[1], v[2], 0, 0, v[3]);
  }
  if (n.IsMap()) {
    const MapView m(r, n, path, {"xyz", "rpy"});
    const auto xyz = r.numbers(m.need("xyz"), m.at("xyz"), 3, "[x, y, z]");
    std::vector<double> rpy{0, 0, 0};
    if (auto a = m.get("rpy")) rpy = r.numbers(*a, m.at("rpy"), 3, "[roll, pitch, yaw]");
    return make_pose(xyz[0], xyz[1], xyz[2], rpy[0], rpy[1], rpy[2]);
  }
  r.fail(n, path, "expected a list [x, y, z, yaw] or a map {xyz: [x, y, z], rpy: [roll, pitch, yaw]}, got " +
                      describe(n));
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
