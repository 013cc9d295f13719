#pragma once
/// The plan viewer: one self-contained HTML file (no server, no network)
/// that shows the scene in 3-D with three.js and plays the plan: the robot's
/// links along every trajectory, a carried object with the hand, a pushed one
/// with the base, placed objects where they land; the action list with
/// durations and cumulative effort, the KTree and the failures beside it.
/// three.js is read from Debian's libjs-three (or a folder with
/// three.min.js and OrbitControls.js) when the file is written and inlined.
///
/// Units: metres, radians, seconds.

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include "ctamp/execution/executor.hpp"
#include "ctamp/execution/simulated_world.hpp"
#include "ctamp/io/world_builder.hpp"
#include "ctamp/tamp/solver.hpp"

namespace ctamp::viewer {

/// Thrown when the page cannot be written: three.js not found (naming the
/// folders searched and the package to install).
class ViewerError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct PlanHtmlOptions {
  /// Folder with three.min.js (and examples/js/controls/OrbitControls.js, or
  /// OrbitControls.js beside it); empty: $CTAMP_THREE_DIR, else Debian's
  /// /usr/share/javascript/three.
  std::string three_dir;
  double sample_period = 0.1;  ///< s between samples of a motion (the page interpolates between them)
  std::string title;           ///< page title; empty: the scene file's name
  std::string mode = "effort";       ///< shown in the summary
  std::string effort_model = "time";  ///< "time" (s) or "energy" (J)
};

/// A pose as PlanFrames holds it: [x, y, z, qx, qy, qz, qw] (m, unit quaternion).
std::array<double, 7> pose7(const geometry::Isometry& pose);

/// The robot's link poses and the moved objects' poses along a plan.
struct PlanFrames {
  std::vector<double> times;  ///< s from the plan's start, rising
  std::vector<int> links;     ///< the links with collision bodies, in model order
  /// Per time: per entry of `links`, [x, y, z, qx, qy, qz, qw].
  std::vector<std::vector<std::array<double, 7>>> link_poses;
  /// The movable objects whose pose changes, and per time their pose.
  std::vector<std::string> objects;
  std::vector<std::vector<std::array<double, 7>>> object_poses;
  /// Start time of each action of the plan (s).
  std::vector<double> action_starts;
};

/// Samples `solution`'s actions from the scene's start: every motion each
/// `sample_period` and at its waypoints, other actions at their start and end.
/// A picked object follows the tool, a slid one the base, a placed one is
/// where the place put it.
PlanFrames sample_plan(const io::LoadedScene& scene, const tamp::Solution& solution, double sample_period = 0.1);

/// The whole page. Throws ViewerError when three.js is not found.
std::string plan_html(const io::LoadedScene& scene, const tamp::Solution& solution, const PlanHtmlOptions& options = {});

/// The viewer playing an execution in a simulated world: the true states it
/// recorded (SimulationOptions::record_period > 0; objects that appear are
/// shown from then on), the executed actions (those cut short marked), the
/// events on the time line. Throws ViewerError without three.js or without a
/// recording.
std::string execution_html(const io::LoadedScene& scene, const execution::ExecutionReport& report,
                           const execution::SimulatedWorld& world, const PlanHtmlOptions& options = {});

}  // namespace ctamp::viewer
