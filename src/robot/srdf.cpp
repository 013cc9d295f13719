// SRDF reading (MoveIt's format, https://wiki.ros.org/srdf) with TinyXML,
// which urdfdom already brings. Every message names the file, line and column.
#include "ctamp/robot/srdf.hpp"

#include <tinyxml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include "ctamp/robot/robot_model.hpp"
#include "xml_depth.hpp"

namespace ctamp::robot {

namespace {

class SrdfReader {
 public:
  explicit SrdfReader(std::string source) : source_(std::move(source)) {}

  Srdf read(const std::string& xml) {
    if (const int deep = detail::line_too_deep(xml, detail::kMaxXmlDepth)) {
      fail(deep, 0, "XML elements nested deeper than " + std::to_string(detail::kMaxXmlDepth) + " levels");
    }
    TiXmlDocument doc;
    doc.Parse(xml.c_str());
    if (doc.Error()) fail(doc.ErrorRow(), doc.ErrorCol(), std::string("malformed XML: ") + doc.ErrorDesc());
    const TiXmlElement* robot = doc.FirstChildElement("robot");
    if (!robot) fail(1, 0, "no <robot> element: not an SRDF");
    Srdf out;
    out.file = source_;
    out.robot_name = optional(robot, "name");
    for (const TiXmlElement* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
      const std::string tag = e->Value();
      if (tag == "group") out.groups.push_back(group(e));
      else if (tag == "end_effector") out.end_effectors.push_back(end_effector(e));
      else if (tag == "group_state") out.group_states.push_back(group_state(e));
      else if (tag == "disable_collisions") out.disabled_pairs.push_back(disabled(e));
    }
    return out;
  }

 private:
  [[noreturn]] void fail(int line, int column, const std::string& what) const {
    std::string s = source_;
    if (line > 0) s += ":" + std::to_string(line) + (column > 0 ? ":" + std::to_string(column) : "");
    throw SrdfError(s + ": " + what);
  }
  [[noreturn]] void fail(const TiXmlElement* e, const std::string& what) const { fail(e->Row(), e->Column(), what); }

  std::string need(const TiXmlElement* e, const char* attribute) const {
    const char* v = e->Attribute(attribute);
    if (!v || !*v) fail(e, std::string("<") + e->Value() + "> needs the attribute '" + attribute + "'");
    return v;
  }
  static std::string optional(const TiXmlElement* e, const char* attribute) {
    const char* v = e->Attribute(attribute);
    return v ? v : "";
  }

  SrdfGroup group(const TiXmlElement* e) const {
    SrdfGroup g;
    g.name = need(e, "name");
    g.line = e->Row();
    for (const TiXmlElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
      const std::string tag = c->Value();
      if (tag == "chain") g.chains.emplace_back(need(c, "base_link"), need(c, "tip_link"));
      else if (tag == "joint") g.joints.push_back(need(c, "name"));
      else if (tag == "link") g.links.push_back(need(c, "name"));
      else if (tag == "group") g.subgroups.push_back(need(c, "name"));
      else fail(c, "unknown element <" + tag + "> in group '" + g.name + "' (allowed: chain, joint, link, group)");
    }
    return g;
  }

  SrdfEndEffector end_effector(const TiXmlElement* e) const {
    SrdfEndEffector ee;
    ee.name = need(e, "name");
    ee.group = need(e, "group");
    ee.parent_link = need(e, "parent_link");
    ee.parent_group = optional(e, "parent_group");
    ee.line = e->Row();
    return ee;
  }

  SrdfGroupState group_state(const TiXmlElement* e) const {
    SrdfGroupState s;
    s.name = need(e, "name");
    s.group = need(e, "group");
    s.line = e->Row();
    for (const TiXmlElement* j = e->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
      const std::string name = need(j, "name");
      const std::string text = need(j, "value");
      // A multi-dof joint's value is a list; ctamp's poses name 1-dof joints only.
      char* end = nullptr;
      const double v = std::strtod(text.c_str(), &end);
      if (end == text.c_str() || *end != '\0' || !std::isfinite(v)) {
        fail(j, "group state '" + s.name + "': joint '" + name + "' has value '" + text +
                    "', not one finite number (only 1-dof joints can be named)");
      }
      if (!s.values.emplace(name, v).second) fail(j, "group state '" + s.name + "' names joint '" + name + "' twice");
    }
    return s;
  }

  SrdfDisabledPair disabled(const TiXmlElement* e) const {
    return {need(e, "link1"), need(e, "link2"), optional(e, "reason"), e->Row()};
  }

  std::string source_;
};

std::string at_line(const Srdf& s, int line) { return s.file + (line > 0 ? ":" + std::to_string(line) : ""); }

}  // namespace

const SrdfGroup* Srdf::group(const std::string& name) const {
  for (const auto& g : groups)
    if (g.name == name) return &g;
  return nullptr;
}

const SrdfGroupState* Srdf::group_state(const std::string& name) const {
  for (const auto& s : group_states)
    if (s.name == name) return &s;
  return nullptr;
}

Srdf read_srdf_string(const std::string& xml, const std::string& source_name) {
  return SrdfReader(source_name).read(xml);
}

Srdf read_srdf(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SrdfError(path + ": cannot be opened for reading");
  std::ostringstream text;
  text << in.rdbuf();
  return read_srdf_string(text.str(), path);
}

void check_srdf(const Srdf& srdf, const RobotModel& model) {
  auto link = [&](const std::string& name, int line, const std::string& where) {
    if (model.link_index(name) < 0)
      throw SrdfError(at_line(srdf, line) + ": " + where + " names link '" + name + "', not a link of the URDF");
  };
  auto joint = [&](const std::string& name, int line, const std::string& where) {
    const int j = model.joint_index(name);
    if (j < 0) throw SrdfError(at_line(srdf, line) + ": " + where + " names joint '" + name + "', not a joint of the URDF");
    return j;
  };
  for (const auto& g : srdf.groups) {
    const std::string where = "group '" + g.name + "'";
    for (const auto& [base, tip] : g.chains) link(base, g.line, where), link(tip, g.line, where);
    for (const auto& l : g.links) link(l, g.line, where);
    for (const auto& j : g.joints) joint(j, g.line, where);
    for (const auto& sub : g.subgroups)
      if (!srdf.group(sub)) throw SrdfError(at_line(srdf, g.line) + ": " + where + " includes unknown group '" + sub + "'");
  }
  for (const auto& ee : srdf.end_effectors) {
    const std::string where = "end effector '" + ee.name + "'";
    link(ee.parent_link, ee.line, where);
    if (!srdf.group(ee.group)) throw SrdfError(at_line(srdf, ee.line) + ": " + where + " names unknown group '" + ee.group + "'");
    if (!ee.parent_group.empty() && !srdf.group(ee.parent_group))
      throw SrdfError(at_line(srdf, ee.line) + ": " + where + " names unknown parent group '" + ee.parent_group + "'");
  }
  for (const auto& p : srdf.disabled_pairs) {
    link(p.link1, p.line, "disable_collisions"), link(p.link2, p.line, "disable_collisions");
  }
  for (const auto& s : srdf.group_states) {
    const std::string where = "group state '" + s.name + "'";
    if (!srdf.group(s.group)) throw SrdfError(at_line(srdf, s.line) + ": " + where + " names unknown group '" + s.group + "'");
    for (const auto& [name, value] : s.values) {
      const Joint& jt = model.joints()[static_cast<std::size_t>(joint(name, s.line, where))];
      if (jt.nq != 1) throw SrdfError(at_line(srdf, s.line) + ": " + where + ": joint '" + name + "' is not a 1-dof joint");
      if (value < jt.lower[0] || value > jt.upper[0]) {
        std::ostringstream os;
        os << at_line(srdf, s.line) << ": " << where << ": joint '" << name << "' = " << value
           << " is outside its limits [" << jt.lower[0] << ", " << jt.upper[0] << "]";
        throw SrdfError(os.str());
      }
    }
  }
}

SrdfArm srdf_arm(const Srdf& srdf, const RobotModel& model) {
  if (srdf.end_effectors.empty()) throw SrdfError(srdf.file + ": no <end_effector>: the arm and gripper cannot be told");
  if (srdf.end_effectors.size() > 1) {
    std::string names;
    for (const auto& ee : srdf.end_effectors) names += (names.empty() ? "" : ", ") + ee.name;
    throw SrdfError(srdf.file + ": " + std::to_string(srdf.end_effectors.size()) + " end effectors (" + names +
                    "); name the arm in the scene (robot.arm_root, robot.tool, robot.gripper)");
  }
  const SrdfEndEffector& ee = srdf.end_effectors.front();
  const SrdfGroup* arm = ee.parent_group.empty() ? nullptr : srdf.group(ee.parent_group);
  if (!arm) {
    for (const auto& g : srdf.groups)
      for (const auto& chain : g.chains)
        if (chain.second == ee.parent_link) arm = &g;
  }
  if (!arm) {
    throw SrdfError(at_line(srdf, ee.line) + ": end effector '" + ee.name +
                    "' has no parent_group and no group's chain ends at its parent link '" + ee.parent_link + "'");
  }
  if (arm->chains.size() != 1 || !arm->joints.empty() || !arm->links.empty() || !arm->subgroups.empty()) {
    throw SrdfError(at_line(srdf, arm->line) + ": the arm group '" + arm->name +
                    "' must be one <chain> for ctamp (set robot.arm_root in the scene instead)");
  }
  SrdfArm out;
  out.arm_root = arm->chains.front().first;
  out.tool = ee.parent_link;
  const SrdfGroup* hand = srdf.group(ee.group);
  std::set<std::string> links(hand->links.begin(), hand->links.end());
  for (int j = 0; j < model.num_joints(); ++j) {
    const Joint& jt = model.joints()[static_cast<std::size_t>(j)];
    const bool listed = std::find(hand->joints.begin(), hand->joints.end(), jt.name) != hand->joints.end();
    const bool of_link = links.count(model.links()[static_cast<std::size_t>(jt.child_link)].name) > 0;
    if ((listed || of_link) && jt.nq == 1 && jt.mimic_of < 0) out.gripper_joints.push_back(jt.name);
  }
  if (out.gripper_joints.empty()) {
    throw SrdfError(at_line(srdf, hand->line) + ": the end effector group '" + hand->name +
                    "' has no active 1-dof joint for the fingers");
  }
  return out;
}

}  // namespace ctamp::robot
