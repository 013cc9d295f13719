#pragma once
// Internal to src/robot: helpers shared by IK (kinematics.cpp) and base-pose
// sampling (base_poses.cpp).

#include <cmath>
#include <stdexcept>
#include <string>

#include "ctamp/robot/robot_model.hpp"

namespace ctamp::robot::detail {

constexpr double kPi = 3.14159265358979323846;

inline double wrap_angle(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a < 0) a += 2.0 * kPi;
  return a - kPi;
}

inline void check_groups(const RobotModel& model, const PlanningGroups& groups, const char* where) {
  if (groups.tool_link < 0 || groups.tool_link >= model.num_links() || groups.arm_joints.empty()) {
    throw std::invalid_argument(std::string(where) + ": groups have no arm (use make_groups)");
  }
}

}  // namespace ctamp::robot::detail
