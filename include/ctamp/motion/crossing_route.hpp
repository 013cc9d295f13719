#pragma once
/// Routes through movable objects, for navigation among movable obstacles:
/// the floor grid of the fixed objects, on which the footprint of a movable
/// one may be crossed at a price, a lower bound on the effort of moving it out
/// of the way. The cheapest route names the movable objects it crosses, in
/// path order: which objects a drive could move to pass. The lazy query's path
/// (every movable ignored) names only those on its one line, which may be many,
/// or dear to move, where a slightly longer way crosses one light box.
///
/// The price of an object grows with how deep the route runs into its
/// footprint: to open a way through a point `depth` metres inside the footprint
/// grown by the robot's radius, the object must move at least `depth` (a
/// translation moves the boundary of a convex footprint no farther than
/// itself). A skill that picks the object up pays a grasp and a release
/// whatever the depth; a slide pays the time of sliding that far.

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "ctamp/geometry/collision_world.hpp"
#include "ctamp/motion/base_grid.hpp"

namespace ctamp::motion {

/// What crossing the movable `object` costs where the robot's centre is `depth`
/// metres inside its footprint grown by the robot's radius: a lower bound on the
/// effort of moving it that far. Non-decreasing in depth; +inf makes the object
/// a wall (no skill moves it).
using CrossingCost = std::function<double(const std::string& object, double depth)>;

/// A crossing route query on the floor.
struct CrossingQuery {
  Eigen::Vector2d from = Eigen::Vector2d::Zero(), to = Eigen::Vector2d::Zero();  ///< base centre (m)
  GridFrame grid;                    ///< the floor covered and its cell side
  double radius = 0.3;               ///< every footprint grown by this (m)
  double z_min = 0.0, z_max = 2.0;   ///< only objects meeting this height band count (m)
  double per_metre = 2.0;            ///< effort of a metre of travel, a lower bound
};

/// The cheapest route of a CrossingQuery.
struct CrossingRoute {
  /// Travel plus the crossings' prices (effort); +inf: no route, even moving
  /// every movable object that some skill can move.
  double cost = std::numeric_limits<double>::infinity();
  double length = 0.0;               ///< on the grid (m)
  std::vector<std::string> objects;  ///< the movable objects crossed, in the order met
  bool found() const { return cost < std::numeric_limits<double>::infinity(); }
};

/// The cheapest 8-connected route from `q.from` to `q.to` over the grid: the
/// fixed objects of `world` are walls, its movable ones (not those attached to
/// the robot) priced by `cost`. Entering a cell pays its travel (at cos(pi/8)
/// of `per_metre`: a grid path is up to 1 / cos(pi/8) as long as the line
/// between its ends) and, for each
/// object covering it, how much dearer it is there than in the cell before
/// (the price of the deepest point reached, for a route that goes in and out
/// once: a straight line through a convex footprint does).
CrossingRoute cheapest_crossing(const geometry::CollisionWorld& world, const CrossingQuery& q, const CrossingCost& cost);

/// A route known from elsewhere (`points`, the base centre's positions, m,
/// straight between them) priced as cheapest_crossing prices its own: its
/// length at `q.per_metre`, and each movable object it runs into at its price
/// for the deepest point reached (`q.from`, `q.to` and `q.grid` unused but for
/// the sampling step, half a cell). The fixed objects are not looked at (the
/// route is known to pass them); +inf where it runs into an object priced +inf.
CrossingRoute price_route(const geometry::CollisionWorld& world, const CrossingQuery& q,
                          const std::vector<Eigen::Vector2d>& points, const CrossingCost& cost);

}  // namespace ctamp::motion
