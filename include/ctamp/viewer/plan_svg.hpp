#pragma once
/// Top-down pictures of a plan and of an execution, as SVG text: a title line
/// (scene, status, effort), a legend, a scale bar in metres, the objects
/// (cylinders as circles, surfaces apart from walls, moved objects where they
/// were and where they end), the goal's targets ringed, the robot's footprint
/// at the start, at every stance where it picks, places or pushes, and at the
/// end, and labels placed so that none overlaps another. At least 800 px wide.

#include <string>

#include "ctamp/execution/executor.hpp"
#include "ctamp/io/world_builder.hpp"
#include "ctamp/tamp/solver.hpp"

namespace ctamp::viewer {

/// plan.svg: `title` heads the picture (e.g. the scene's name and the mode).
std::string plan_svg(const io::LoadedScene& scene, const tamp::Solution& solution, const std::string& title);

/// execution.svg: the true objects at the end (those the model lacked
/// outlined), the base trace of every executed action (dashed when cut
/// short), and a numbered marker at each event.
std::string execution_svg(const io::LoadedScene& scene, const execution::ExecutionReport& report,
                          const execution::WorldState& truth, const std::string& title);

}  // namespace ctamp::viewer
