#pragma once
/// The swept check of a path: every point between its waypoints, not only the
/// samples the planner checked (every MotionQuery::resolution), is kept clear
/// of the world. Conservative advancement: at a configuration whose clearance
/// is d, no point of the robot can reach an obstacle before it has moved d,
/// and an upper bound of how far any point moves along the rest of a segment
/// comes from the robot's levers (how far a point moves per unit of each
/// coordinate, whatever the others are); where the bound is below d, the rest
/// of the segment is clear, else the check steps on by what d allows. A path
/// grazes an obstacle where a configuration the check steps to collides.
///
/// Units: metres and radians; levers in m per m or m per rad.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "ctamp/robot/robot_model.hpp"

namespace ctamp::motion {

/// Per link, per configuration coordinate: an upper bound of how far any
/// point of the link's collision bodies, and of what it carries (`carried`:
/// per link, the largest distance from its frame of what it carries, m),
/// moves when that coordinate changes by one unit, whatever the others are.
/// A planar joint's x and y share one lever (the translation is taken as a
/// whole, see swept_bound); a mimic joint's add to its source's.
using Levers = std::vector<std::vector<double>>;
Levers motion_levers(const robot::RobotModel& model, const std::vector<double>& carried = {});

/// How far any point of a link moves at most on the straight segment from
/// `a` to `b` (full configurations; the planar base's yaw the short way
/// round), given the link's row of the levers.
double swept_bound(const robot::RobotModel& model, const std::vector<double>& link_levers, const Eigen::VectorXd& a,
                   const Eigen::VectorXd& b);

/// What the swept check found.
struct SweptCheck {
  bool clear = true;
  int segment = -1;            ///< where it grazes (waypoints segment, segment + 1); -1: nowhere
  double at = 0.0;             ///< the fraction of that segment where it does
  Eigen::VectorXd where;       ///< the configuration there
  std::uint64_t distances = 0; ///< clearance queries made
  bool gave_up = false;        ///< the query budget ran out before the path was covered (clear is false)
};

/// The parts of the robot at a full configuration: each part's link and its
/// smallest distance to the obstacles that count (m; 0 touching), into
/// `parts`; false where the configuration is not valid (it collides).
using ClearanceFn = std::function<bool(const Eigen::VectorXd&, std::vector<std::pair<int, double>>& parts)>;

/// Conservative advancement along every segment of `path` (its waypoints
/// valid): samples placed so that between two no point of a part moves
/// farther than that part's clearance at the first, or than `contact` (m)
/// where that is smaller (a start resting on a table); clear when none is
/// invalid. A part that the segment does not move (the base in an arm
/// motion) does not slow it down, however close it stands to something. So nothing between
/// the waypoints is missed but a penetration shallower than `contact`. At most
/// `max_distances` clearance queries (the work budget; 0: no limit); a part
/// with no bound on its motion (a planar or floating joint mid-chain) gives
/// up too. Throws std::invalid_argument for a `contact` that is not positive.
SweptCheck swept_check(const robot::RobotModel& model, const Levers& levers,
                       const std::vector<Eigen::VectorXd>& path, const ClearanceFn& clearance, double contact,
                       std::uint64_t max_distances);

}  // namespace ctamp::motion
