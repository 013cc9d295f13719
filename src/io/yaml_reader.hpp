#pragma once
// Internal to src/io: typed reading of YAML nodes with errors at the node
// (file:line:col: key.path: message). Shared by the scene's sections, each in
// its own file.

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "ctamp/geometry/shapes.hpp"
#include "ctamp/io/scene.hpp"

namespace ctamp::io::yaml {

namespace fs = std::filesystem;

// "file:line:col: key.path: message", dropping the parts that are unknown so
// that a file-level error (line 0) does not print a meaningless "0:0".
inline std::string format_what(const std::string& file, int line, int column, const std::string& key_path,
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

inline std::string fmt(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

inline std::string join(const std::vector<std::string>& items) {
  std::string s;
  for (const auto& item : items) s += (s.empty() ? "" : ", ") + item;
  return s;
}

inline std::string child_path(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

inline std::string index_path(const std::string& parent, std::size_t i) {
  return parent + "[" + std::to_string(i) + "]";
}

// A quoted scalar is a string in YAML even when it looks like a number; yaml-cpp
// would convert "0.4" silently, which hides mistakes such as size: ["0.4", ...].
inline bool is_quoted(const YAML::Node& n) { return n.Tag() == "!"; }

// How a node that has the wrong type is shown in a message.
inline std::string describe(const YAML::Node& n) {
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

// Fixed-axis roll, pitch, yaw as in URDF: R = Rz(yaw) * Ry(pitch) * Rx(roll).
inline geometry::Isometry make_pose(double x, double y, double z, double roll, double pitch, double yaw) {
  geometry::Isometry t = geometry::Isometry::Identity();
  t.translation() = Eigen::Vector3d(x, y, z);
  t.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return t;
}

inline geometry::Isometry read_pose(const Reader& r, const YAML::Node& n, const std::string& path) {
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

}  // namespace ctamp::io::yaml
