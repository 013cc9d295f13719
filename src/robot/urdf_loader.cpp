// URDF loading with urdfdom. The parse happens in this file only, so no urdfdom,
// tinyxml or console_bridge type reaches a public header (Pinocchio's pattern).
//
// tinyxml (already a dependency of urdfdom) is used for a pre-pass: it reports
// malformed XML with a line number, names unsupported joint types before urdfdom
// gives up on them, and gives the document order of the joints, which urdfdom
// loses (it keeps joints in a name-sorted map). Configuration entries follow
// document order, so q reads like the URDF.

#include <console_bridge/console.h>
#include <tinyxml.h>

#include "xml_depth.hpp"

#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <sstream>
#include <unordered_map>

#include "ctamp/robot/robot_model.hpp"

namespace ctamp::robot {

namespace fs = std::filesystem;
using detail::kMaxXmlDepth;
using detail::line_too_deep;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();

// console_bridge is global state: the capture handler and the log level are
// swapped in and out under one mutex, so concurrent loads do not interleave.
std::mutex& parse_mutex() {
  static std::mutex m;
  return m;
}

// Keeps urdfdom's error messages so the exception can say why a parse failed
// instead of printing them to the console.
class CaptureHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char* /*filename*/,
           int /*line*/) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
      if (!errors.empty()) errors += "; ";
      errors += text;
    }
  }
  std::string errors;
};

urdf::ModelInterfaceSharedPtr parse_with_capture(const std::string& xml, std::string& errors) {
  std::lock_guard<std::mutex> lock(parse_mutex());
  CaptureHandler handler;
  const console_bridge::LogLevel old_level = console_bridge::getLogLevel();
  console_bridge::useOutputHandler(&handler);
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_ERROR);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    // urdfdom throws ParseError from a few helpers (bad numbers) instead of returning null.
    handler.log(e.what(), console_bridge::CONSOLE_BRIDGE_LOG_ERROR, "", 0);
    model.reset();
  }
  console_bridge::restorePreviousOutputHandler();
  // The rest of the process stays silent: urdfdom is chatty at INFO and DEBUG.
  console_bridge::setLogLevel(old_level < console_bridge::CONSOLE_BRIDGE_LOG_NONE
                                  ? console_bridge::CONSOLE_BRIDGE_LOG_NONE
                                  : old_level);
  errors = handler.errors;
  return model;
}

Isometry to_isometry(const urdf::Pose& p) {
  Isometry t = Isometry::Identity();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  // urdf::Rotation is (x, y, z, w); Eigen's constructor takes (w, x, y, z).
  Eigen::Quaterniond q(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
  if (q.norm() < 1e-12) q = Eigen::Quaterniond::Identity();
  t.linear() = q.normalized().toRotationMatrix();
  return t;
}

std::string join(const std::vector<std::string>& items, const char* sep) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i) out += sep;
    out += items[i];
  }
  return out;
}

bool regular_file_exists(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

}  // namespace

/// Builds a RobotModel from urdfdom's model. Friend of RobotModel.
class UrdfLoader {
 public:
  UrdfLoader(std::string source, std::string base_dir, const UrdfOptions& options)
      : source_(std::move(source)), base_dir_(std::move(base_dir)), options_(options) {}

  std::shared_ptr<const RobotModel> load(const std::string& xml) {
    prepass(xml);
    std::string errors;
    urdf::ModelInterfaceSharedPtr urdf_model = parse_with_capture(xml, errors);
    if (!urdf_model) {
      fail(std::string("not a valid URDF (urdfdom could not parse it)") + (errors.empty() ? "" : ": " + errors));
    }
    if (!urdf_model->getRoot()) fail("not a valid URDF (urdfdom found no root link)");

    std::shared_ptr<RobotModel> model(new RobotModel());
    model_ = model.get();
    model_->name_ = urdf_model->getName();

    // Links in depth-first order from the root, children in document order of
    // their joints: parents are always posed before children.
    add_link_tree(urdf_model->getRoot());
    resolve_mimics();
    if (options_.add_virtual_base) add_virtual_base();
    finish();
    return model;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const { throw RobotModelError(source_ + ": " + what); }

  // ---- tinyxml pre-pass ----
  void prepass(const std::string& xml) {
    if (const int deep = line_too_deep(xml, kMaxXmlDepth)) {
      fail("not a valid URDF: XML elements nested deeper than " + std::to_string(kMaxXmlDepth) +
           " levels (line " + std::to_string(deep) + ")");
    }
    TiXmlDocument doc;
    doc.Parse(xml.c_str());
    if (doc.Error()) {
      std::ostringstream os;
      os << "not a valid URDF (urdfdom could not parse it): malformed XML at line " << doc.ErrorRow() << ": "
         << doc.ErrorDesc();
      fail(os.str());
    }
    const TiXmlElement* robot = doc.FirstChildElement("robot");
    if (!robot) fail("not a valid URDF (urdfdom could not parse it): no <robot> element");
    int order = 0;
    std::unordered_map<std::string, std::pair<std::string, std::string>> parent_of;  // child -> parent, joint
    for (const TiXmlElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
      const char* name = j->Attribute("name");
      const char* type = j->Attribute("type");
      const std::string jname = name ? name : "";
      if (type) {
        const std::string t = type;
        if (t != "fixed" && t != "revolute" && t != "continuous" && t != "prismatic" && t != "planar" &&
            t != "floating") {
          std::ostringstream os;
          os << "joint '" << jname << "' (line " << j->Row() << ") has unsupported type '" << t
             << "' (supported: fixed, revolute, continuous, prismatic, planar, floating)";
          fail(os.str());
        }
        // urdfdom refuses these too, but its message names neither file nor line.
        if ((t == "revolute" || t == "prismatic") && !j->FirstChildElement("limit")) {
          std::ostringstream os;
          os << "joint '" << jname << "' (line " << j->Row() << ") is " << t << " but has no <limit>";
          fail(os.str());
        }
      }
      if (!jname.empty()) {
        doc_order_.emplace(jname, order++);
        line_.emplace(jname, j->Row());
      }
      const TiXmlElement* pe = j->FirstChildElement("parent");
      const TiXmlElement* ce = j->FirstChildElement("child");
      const char* parent = pe ? pe->Attribute("link") : nullptr;
      const char* child = ce ? ce->Attribute("link") : nullptr;
      if (!parent || !child) continue;  // urdfdom names the joint
      std::ostringstream os;
      os << "joint '" << jname << "' (line " << j->Row() << ")";
      const std::string where = os.str();
      if (std::string(parent) == child) fail(where + " has link '" + child + "' as both parent and child");
      const auto [it, fresh] = parent_of.emplace(child, std::make_pair(std::string(parent), where));
      if (!fresh) fail("link '" + std::string(child) + "' is the child of two joints: " + it->second.second + " and " + where);
    }
    // urdfdom builds a cycle of shared pointers that it never frees and leaves
    // the links on it out of the tree: refuse a cycle here.
    for (const auto& [start, up] : parent_of) {
      std::string link = up.first;
      for (std::size_t steps = 0; steps <= parent_of.size(); ++steps) {
        if (link == start) fail("the joints form a cycle through link '" + start + "' (" + up.second + "): a URDF must be a tree");
        const auto next = parent_of.find(link);
        if (next == parent_of.end()) break;
        link = next->second.first;
      }
    }
  }

  std::string joint_ref(const std::string& name) const {
    auto it = line_.find(name);
    std::string s = "joint '" + name + "'";
    if (it != line_.end()) s += " (line " + std::to_string(it->second) + ")";
    return s;
  }

  // ---- links and joints ----
  void add_link_tree(const urdf::LinkConstSharedPtr& root) {
    // Iterative DFS: URDF trees can be deep enough (snakes, ropes) to worry a recursion.
    struct Item {
      urdf::LinkConstSharedPtr link;
      urdf::JointConstSharedPtr joint;  // the joint above it, null for the root
    };
    std::vector<Item> stack{{root, nullptr}};
    std::unordered_map<const urdf::Link*, int> link_of;
    while (!stack.empty()) {
      Item item = stack.back();
      stack.pop_back();
      const int li = add_link(*item.link);
      link_of[item.link.get()] = li;
      if (item.joint) {
        const int parent = link_of.at(item.link->getParent().get());
        const int ji = add_joint(*item.joint, parent, li);
        model_->links_[li].parent_joint = ji;
      }
      // Push children in reverse document order so they pop in document order.
      std::vector<Item> kids;
      for (std::size_t i = 0; i < item.link->child_links.size(); ++i) {
        const urdf::LinkConstSharedPtr child = item.link->child_links[i];
        kids.push_back({child, child->parent_joint});
      }
      std::sort(kids.begin(), kids.end(), [this](const Item& a, const Item& b) {
        return order_of(a.joint->name) < order_of(b.joint->name);
      });
      for (auto it = kids.rbegin(); it != kids.rend(); ++it) stack.push_back(*it);
    }
  }

  int order_of(const std::string& joint_name) const {
    auto it = doc_order_.find(joint_name);
    return it == doc_order_.end() ? std::numeric_limits<int>::max() : it->second;
  }

  int add_link(const urdf::Link& ul) {
    Link link;
    link.name = ul.name;
    if (ul.inertial) link.mass = ul.inertial->mass;
    std::vector<urdf::CollisionSharedPtr> collisions = ul.collision_array;
    if (collisions.empty() && ul.collision) collisions.push_back(ul.collision);
    for (std::size_t i = 0; i < collisions.size(); ++i) {
      const urdf::Collision& c = *collisions[i];
      const std::string where = "link '" + ul.name + "' collision[" + std::to_string(i) + "]";
      if (!c.geometry) fail(where + " has no geometry");
      link.collisions.emplace_back(make_shape(*c.geometry, ul.name, where), to_isometry(c.origin));
    }
    model_->links_.push_back(std::move(link));
    return static_cast<int>(model_->links_.size()) - 1;
  }

  geometry::Shape make_shape(const urdf::Geometry& g, const std::string& link_name, const std::string& where) {
    try {
      switch (g.type) {
        case urdf::Geometry::BOX: {
          const auto& b = static_cast<const urdf::Box&>(g);
          return geometry::Shape::box(b.dim.x, b.dim.y, b.dim.z);
        }
        case urdf::Geometry::CYLINDER: {
          const auto& c = static_cast<const urdf::Cylinder&>(g);
          return geometry::Shape::cylinder(c.radius, c.length);
        }
        case urdf::Geometry::SPHERE: {
          const auto& s = static_cast<const urdf::Sphere&>(g);
          return geometry::Shape::sphere(s.radius);
        }
        case urdf::Geometry::MESH: {
          const auto& m = static_cast<const urdf::Mesh&>(g);
          const std::string path = resolve_mesh(m.filename, link_name);
          const Eigen::Vector3d scale(m.scale.x, m.scale.y, m.scale.z);
          try {
            return geometry::Shape::from_mesh(geometry::load_mesh(path, scale));
          } catch (const geometry::GeometryError& e) {
            fail("link '" + link_name + "' collision mesh '" + m.filename + "' (" + path +
                 ") could not be loaded: " + e.what());
          }
        }
      }
    } catch (const geometry::GeometryError& e) {
      fail(where + ": " + e.what());
    }
    fail(where + " has an unknown geometry type");
  }

  /// package://NAME/rest: SEARCH/NAME/rest for each search path, then any folder
  /// named NAME above the URDF, then the URDF folder itself (a URDF at the package
  /// root). file:// and absolute paths are used as they are; relative paths are
  /// relative to the URDF folder.
  std::string resolve_mesh(const std::string& uri, const std::string& link_name) const {
    std::vector<fs::path> candidates;
    const fs::path base = base_dir_.empty() ? fs::path(".") : fs::path(base_dir_);
    const std::string pkg_prefix = "package://";
    const std::string file_prefix = "file://";
    if (uri.compare(0, pkg_prefix.size(), pkg_prefix) == 0) {
      const std::string rest_all = uri.substr(pkg_prefix.size());
      const std::size_t slash = rest_all.find('/');
      if (slash == std::string::npos || slash == 0 || slash + 1 >= rest_all.size()) {
        fail("link '" + link_name + "' collision mesh '" + uri + "' is not of the form package://NAME/PATH");
      }
      const std::string pkg = rest_all.substr(0, slash);
      const std::string rest = rest_all.substr(slash + 1);
      for (const std::string& search : options_.package_paths) candidates.push_back(fs::path(search) / pkg / rest);
      std::error_code ec;
      fs::path dir = fs::absolute(base, ec);
      for (fs::path d = dir; !d.empty(); d = d.parent_path()) {
        if (d.filename() == pkg) candidates.push_back(d / rest);
        if (d == d.parent_path()) break;
      }
      candidates.push_back(base / rest);
    } else if (uri.compare(0, file_prefix.size(), file_prefix) == 0) {
      candidates.emplace_back(uri.substr(file_prefix.size()));
    } else {
      const fs::path p(uri);
      candidates.push_back(p.is_absolute() ? p : base / p);
    }
    std::vector<std::string> searched;
    for (const fs::path& c : candidates) {
      if (regular_file_exists(c)) return c.lexically_normal().string();
      searched.push_back(c.lexically_normal().string());
    }
    fail("link '" + link_name + "' collision mesh '" + uri + "' not found (searched: " + join(searched, ", ") + ")");
  }

  int add_joint(const urdf::Joint& uj, int parent, int child) {
    Joint j;
    j.name = uj.name;
    j.parent_link = parent;
    j.child_link = child;
    j.origin = to_isometry(uj.parent_to_joint_origin_transform);
    j.axis = Eigen::Vector3d(uj.axis.x, uj.axis.y, uj.axis.z);
    const std::string ref = joint_ref(uj.name);
    const bool needs_axis = uj.type == urdf::Joint::REVOLUTE || uj.type == urdf::Joint::CONTINUOUS ||
                            uj.type == urdf::Joint::PRISMATIC || uj.type == urdf::Joint::PLANAR;
    if (needs_axis) {
      if (!(j.axis.norm() > 1e-9) || !j.axis.allFinite()) fail(ref + " has a zero axis");
      j.axis.normalize();
    }
    const double vel = uj.limits && uj.limits->velocity > 0 ? uj.limits->velocity : kInf;
    const double eff = uj.limits && uj.limits->effort > 0 ? uj.limits->effort : kInf;
    auto one = [&](double lo, double hi) {
      j.nq = 1;
      j.lower = {lo};
      j.upper = {hi};
      j.max_velocity = {vel};
      j.max_effort = {eff};
    };
    switch (uj.type) {
      case urdf::Joint::FIXED:
        j.type = Joint::Type::kFixed;
        break;
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::PRISMATIC: {
        j.type = uj.type == urdf::Joint::REVOLUTE ? Joint::Type::kRevolute : Joint::Type::kPrismatic;
        const char* kind = uj.type == urdf::Joint::REVOLUTE ? "revolute" : "prismatic";
        if (!uj.limits) fail(ref + " is " + kind + " but has no <limit>");
        if (!(uj.limits->lower <= uj.limits->upper)) {
          std::ostringstream os;
          os << ref << " has lower limit " << uj.limits->lower << " above upper limit " << uj.limits->upper;
          fail(os.str());
        }
        one(uj.limits->lower, uj.limits->upper);
        break;
      }
      case urdf::Joint::CONTINUOUS:
        j.type = Joint::Type::kContinuous;
        one(-kPi, kPi);
        break;
      case urdf::Joint::PLANAR: {
        j.type = Joint::Type::kPlanar;
        // Our planar joint moves in the joint frame's xy plane; a tilted plane would
        // silently mean something else, so it is refused.
        if (std::abs(std::abs(j.axis.z()) - 1.0) > 1e-9) {
          fail(ref + " is planar with axis other than 0 0 1 (only motion in the joint frame's xy plane is supported)");
        }
        j.axis = Eigen::Vector3d::UnitZ();
        j.nq = 3;
        j.lower = {-kInf, -kInf, -kPi};
        j.upper = {kInf, kInf, kPi};
        j.max_velocity = {vel, vel, vel};
        j.max_effort = {eff, eff, eff};
        break;
      }
      case urdf::Joint::FLOATING:
        j.type = Joint::Type::kFloating;
        j.nq = 6;
        // roll, pitch, yaw: pitch within +-pi/2 keeps the angles unique.
        j.lower = {-kInf, -kInf, -kInf, -kPi, -kPi / 2, -kPi};
        j.upper = {kInf, kInf, kInf, kPi, kPi / 2, kPi};
        j.max_velocity.assign(6, vel);
        j.max_effort.assign(6, eff);
        break;
      default:
        fail(ref + " has an unsupported joint type");
    }
    if (uj.mimic) {
      if (j.nq != 1) fail(ref + " mimics '" + uj.mimic->joint_name + "' but only 1-dof joints can mimic");
      mimic_names_.emplace_back(static_cast<int>(model_->joints_.size()), uj.mimic->joint_name);
      j.mimic_multiplier = uj.mimic->multiplier;
      j.mimic_offset = uj.mimic->offset;
    }
    model_->joints_.push_back(std::move(j));
    return static_cast<int>(model_->joints_.size()) - 1;
  }

  /// Mimic sources by index; chains (a mimics b mimics c) are folded so that
  /// mimic_of always names an active joint and FK needs no ordering among mimics.
  void resolve_mimics() {
    auto& joints = model_->joints_;
    std::vector<int> source(joints.size(), -1);
    for (const auto& [ji, name] : mimic_names_) {
      int si = -1;
      for (std::size_t k = 0; k < joints.size(); ++k) {
        if (joints[k].name == name) si = static_cast<int>(k);
      }
      if (si < 0) fail(joint_ref(joints[ji].name) + " mimics unknown joint '" + name + "'");
      if (si == ji) fail(joint_ref(joints[ji].name) + " mimics itself");
      // Mimic joints still have nq == 1 here (it drops to 0 below).
      if (joints[si].nq != 1) fail(joint_ref(joints[ji].name) + " mimics '" + name + "', which is not a 1-dof joint");
      source[ji] = si;
    }
    for (std::size_t ji = 0; ji < joints.size(); ++ji) {
      if (source[ji] < 0) continue;
      double mult = joints[ji].mimic_multiplier, off = joints[ji].mimic_offset;
      int s = source[ji];
      std::size_t steps = 0;
      while (source[s] >= 0) {
        // value_ji = mult * value_s + off, value_s = m_s * value_t + o_s
        off = mult * joints[s].mimic_offset + off;
        mult = mult * joints[s].mimic_multiplier;
        s = source[s];
        if (++steps > joints.size()) fail(joint_ref(joints[ji].name) + " is part of a mimic cycle");
      }
      joints[ji].mimic_of = s;
      joints[ji].mimic_multiplier = mult;
      joints[ji].mimic_offset = off;
    }
    // Mimics own no configuration entries; their URDF limits stay for reference.
    for (std::size_t ji = 0; ji < joints.size(); ++ji) {
      if (joints[ji].mimic_of >= 0) joints[ji].nq = 0;
    }
  }

  void add_virtual_base() {
    for (const Joint& j : model_->joints_) {
      if (j.type == Joint::Type::kPlanar || j.type == Joint::Type::kFloating) return;
    }
    std::string world = "world";
    while (link_named(world)) world = "virtual_" + world;
    std::string jname = "virtual_base";
    while (joint_named(jname)) jname = "virtual_" + jname;
    // The new root goes first so that its joint (and the base's q entries) come first.
    for (Joint& j : model_->joints_) {
      ++j.parent_link;
      ++j.child_link;
    }
    Link w;
    w.name = world;
    model_->links_.insert(model_->links_.begin(), std::move(w));
    for (Link& l : model_->links_) {
      if (l.parent_joint >= 0) ++l.parent_joint;
    }
    for (Joint& j : model_->joints_) {
      if (j.mimic_of >= 0) ++j.mimic_of;
    }
    Joint base;
    base.name = jname;
    base.type = Joint::Type::kPlanar;
    base.parent_link = 0;
    base.child_link = 1;
    base.nq = 3;
    base.lower = {-kInf, -kInf, -kPi};
    base.upper = {kInf, kInf, kPi};
    base.max_velocity = {kInf, kInf, kInf};
    base.max_effort = {kInf, kInf, kInf};
    model_->joints_.insert(model_->joints_.begin(), std::move(base));
    model_->links_[1].parent_joint = 0;
  }

  bool link_named(const std::string& n) const {
    for (const Link& l : model_->links_) {
      if (l.name == n) return true;
    }
    return false;
  }
  bool joint_named(const std::string& n) const {
    for (const Joint& j : model_->joints_) {
      if (j.name == n) return true;
    }
    return false;
  }

  void finish() {
    RobotModel& m = *model_;
    m.root_link_ = 0;
    // Joints were created depth-first (and the virtual base, if any, put first), so
    // index order already poses every parent link first; checked here because FK
    // relies on it.
    m.joint_order_.resize(m.joints_.size());
    for (std::size_t ji = 0; ji < m.joints_.size(); ++ji) {
      m.joint_order_[ji] = static_cast<int>(ji);
      const int above = m.links_[m.joints_[ji].parent_link].parent_joint;
      if (above >= static_cast<int>(ji)) fail("internal error: joint order is not parents-first");
    }
    int q = 0;
    for (int ji : m.joint_order_) {
      Joint& j = m.joints_[ji];
      if (j.nq > 0) {
        j.q_index = q;
        q += j.nq;
      } else {
        j.q_index = -1;
      }
    }
    m.nq_ = q;
  }

  std::string source_;
  std::string base_dir_;
  const UrdfOptions& options_;
  RobotModel* model_ = nullptr;
  std::unordered_map<std::string, int> doc_order_;
  std::unordered_map<std::string, int> line_;
  std::vector<std::pair<int, std::string>> mimic_names_;
};

std::shared_ptr<const RobotModel> RobotModel::load_urdf(const std::string& path, const UrdfOptions& options) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw RobotModelError(path + ": file not found");
  if (fs::is_directory(path, ec)) throw RobotModelError(path + ": is a directory, not a URDF file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw RobotModelError(path + ": cannot be opened for reading");
  std::ostringstream text;
  text << in.rdbuf();
  const std::string base_dir = fs::path(path).parent_path().string();
  return load_urdf_string(text.str(), base_dir.empty() ? "." : base_dir, options, path);
}

std::shared_ptr<const RobotModel> RobotModel::load_urdf_string(const std::string& xml, const std::string& base_dir,
                                                               const UrdfOptions& options,
                                                               const std::string& source_name) {
  UrdfLoader loader(source_name, base_dir, options);
  return loader.load(xml);
}

}  // namespace ctamp::robot
