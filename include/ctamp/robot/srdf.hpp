#pragma once
/// MoveIt's Semantic Robot Description Format (SRDF): the robot's planning
/// groups, end effectors, link pairs that need no collision check, and named
/// group states (poses). Read with TinyXML, as urdfdom reads the URDF; no
/// TinyXML type appears here. Only what ctamp uses is kept: virtual joints,
/// passive joints and sphere approximations are read past.
///
/// Units: group state values are radians or metres, as the URDF's joints.

#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace ctamp::robot {

class RobotModel;

/// Thrown for an SRDF that cannot be read: "file:line:col: what is wrong".
class SrdfError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A planning group: any mix of chains (base link to tip link), joints, links
/// and other groups, as the SRDF lists them.
struct SrdfGroup {
  std::string name;
  std::vector<std::pair<std::string, std::string>> chains;  ///< (base_link, tip_link)
  std::vector<std::string> joints, links, subgroups;
  int line = 0;  ///< where the group is written, for messages
};

/// An end effector: the group of the hand (`group`), the link of the arm it
/// hangs on (`parent_link`) and, when given, the arm's group (`parent_group`).
struct SrdfEndEffector {
  std::string name, group, parent_link, parent_group;
  int line = 0;
};

/// A named joint configuration of a group (`<group_state>`).
struct SrdfGroupState {
  std::string name, group;
  std::map<std::string, double> values;  ///< joint name -> value (rad or m)
  int line = 0;
};

/// Two links never checked against each other, with the SRDF's reason
/// (Adjacent, Never, Default, ...).
struct SrdfDisabledPair {
  std::string link1, link2, reason;
  int line = 0;  ///< where the pair is written, for messages
};

/// What an SRDF file says about a robot.
struct Srdf {
  std::string file;        ///< path it was read from, for messages
  std::string robot_name;  ///< `<robot name=...>`
  std::vector<SrdfGroup> groups;
  std::vector<SrdfEndEffector> end_effectors;
  std::vector<SrdfGroupState> group_states;
  std::vector<SrdfDisabledPair> disabled_pairs;

  const SrdfGroup* group(const std::string& name) const;
  const SrdfGroupState* group_state(const std::string& name) const;
};

/// Reads an SRDF file. Throws SrdfError naming the file, line and column, and
/// the element or attribute that is missing or wrong.
Srdf read_srdf(const std::string& path);
/// Reads SRDF text; `source_name` names it in messages.
Srdf read_srdf_string(const std::string& xml, const std::string& source_name = "<string>");

/// What the planner takes from an SRDF for one arm: the arm's root and tip
/// links, the gripper's active joints and the tool link (the end effector's
/// parent link).
struct SrdfArm {
  std::string arm_root, tool;
  std::vector<std::string> gripper_joints;
};

/// The arm of `srdf` for `model`: the end effector's parent group (or, with
/// one end effector and no parent group, the group whose chain ends at its
/// parent link) must be a single chain; the gripper joints are the end
/// effector group's active, non-mimic 1-dof joints (listed, or of its links).
/// Throws SrdfError saying which element is missing or ambiguous.
SrdfArm srdf_arm(const Srdf& srdf, const RobotModel& model);

/// Checks every link and joint name of `srdf` against `model` (SrdfError with
/// the line of the first unknown name) and that group state values are
/// within the joints' limits.
void check_srdf(const Srdf& srdf, const RobotModel& model);

}  // namespace ctamp::robot
