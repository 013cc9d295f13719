#pragma once
// ctamp-plan's solution.json (its layout: docs/solution-format.md).
#include <nlohmann/json.hpp>
#include <string>

#include "ctamp/io/world_builder.hpp"
#include "ctamp/tamp/solver.hpp"

namespace ctamp::apps {

/// The names of the robot's configuration entries in order: a joint's name,
/// or NAME/x, NAME/y, NAME/theta for a planar joint (MoveIt's convention;
/// floating joints NAME/x ... NAME/yaw).
std::vector<std::string> joint_names(const robot::RobotModel& model);

/// The solution as solution.json holds it; `mode` and `effort` as the run was asked.
nlohmann::json solution_json(const io::LoadedScene& scene, const tamp::Solution& sol, const std::string& mode,
                             const std::string& effort);

}  // namespace ctamp::apps
