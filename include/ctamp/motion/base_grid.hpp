#pragma once
/// A floor grid for the mobile base: the footprints of the objects whose height
/// range meets a band of the robot, grown by a radius, rasterized on a regular
/// grid, with 8-connected shortest paths on it.
///
/// Two uses in the motion layer (RobotMotion::plan, base queries):
///  - a guide: with a radius near the robot's circumscribed one, the shortest
///    grid path, pulled taut, is a near-shortest base path that the exact
///    collision checker then validates (KPIECE's first path can take any way
///    round, which makes its effort useless as a bound and its detours long);
///  - a proof: with a radius no larger than the base's inscribed one (less the
///    cell's half diagonal), every cell a free base centre can occupy is free, so
///    start and goal in different components means that no collision-free base
///    path exists, which a sampling planner can never show.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "ctamp/geometry/collision_world.hpp"

namespace ctamp::motion {

/// A convex footprint on the floor (x, y in m, counter-clockwise) with the height
/// range of the body it comes from (m).
struct Footprint {
  std::vector<Eigen::Vector2d> hull;
  double z_min = 0.0, z_max = 0.0;
};

/// The footprint of a shape at a pose: the convex hull of its vertices projected
/// on the floor (cylinders and spheres as inscribed 24-gons).
Footprint footprint_of(const geometry::Shape& shape, const geometry::Isometry& pose);

/// The convex hull of points (Andrew's monotone chain), counter-clockwise.
std::vector<Eigen::Vector2d> convex_hull(std::vector<Eigen::Vector2d> points);

/// Distance (m) from p to a convex polygon; 0 inside.
double distance_to_polygon(const std::vector<Eigen::Vector2d>& hull, const Eigen::Vector2d& p);
/// Signed distance (m) from p to a convex polygon's boundary: negative inside.
double signed_distance_to_polygon(const std::vector<Eigen::Vector2d>& hull, const Eigen::Vector2d& p);

/// A regular floor grid's geometry: the lower corner (m), the cell side (m)
/// and the cells along x and y. Cell k is column k % nx, row k / nx.
struct GridFrame {
  double x0 = 0.0, y0 = 0.0, res = 0.05;
  int nx = 0, ny = 0;
  /// The cell holding p, or -1 outside the grid.
  int index(const Eigen::Vector2d& p) const;
};
/// The cells whose centres lie within `radius` (m) of the convex `hull`, each
/// with its centre's signed distance to the hull (m, negative inside).
std::vector<std::pair<int, double>> cells_near(const std::vector<Eigen::Vector2d>& hull, double radius,
                                               const GridFrame& grid);

class BaseGrid {
 public:
  struct Options {
    double resolution = 0.05;          ///< cell side (m)
    double radius = 0.3;               ///< footprints are grown by this (m)
    double z_min = 0.0, z_max = 2.0;   ///< only objects meeting this height band count (m)
    /// Only objects whose footprint is the same at every height (upright boxes and
    /// cylinders): the footprint of any other shape over-approximates its slice
    /// in the band, which a proof of disconnection must not do.
    bool upright_primitives_only = false;
  };
  /// The objects of `mode` in `world` (attached objects excluded) over the
  /// rectangle [x_min, x_max] x [y_min, y_max].
  BaseGrid(const geometry::CollisionWorld& world, geometry::CheckMode mode, double x_min, double x_max, double y_min,
           double y_max, const Options& options);

  /// The grid the constructor would build, shared with an earlier call whose
  /// objects (shapes and poses, of `mode`, attached ones excluded), rectangle
  /// and options were the same: the engine asks for the same static-only grids
  /// at every lazy base query. A few dozen grids are kept, the oldest dropped.
  static std::shared_ptr<const BaseGrid> shared(const geometry::CollisionWorld& world, geometry::CheckMode mode,
                                                double x_min, double x_max, double y_min, double y_max,
                                                const Options& options);

  int width() const { return nx_; }
  int height() const { return ny_; }
  double resolution() const { return res_; }
  /// True if the point is inside the grid and its cell is free.
  bool free(const Eigen::Vector2d& p) const;
  /// True if the cells of the segment a-b are all free (sampled at half a cell).
  bool line_free(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;
  /// True if `to` is reachable from `from` by 8-connected moves over free cells
  /// (diagonal moves between two blocked cells allowed: the optimistic reading).
  bool connected(const Eigen::Vector2d& from, const Eigen::Vector2d& to) const;
  /// A lower bound on path length, for pruning: the least number of
  /// 8-connected moves over free cells (diagonal ones between two blocked
  /// cells allowed, as in connected()) from the cell of `from` to that of
  /// `to`, times the resolution (m). Any path whose points all lie in free
  /// cells is at least this long less one resolution (sampled every
  /// resolution, its cells are neighbours). The search stops past
  /// `max_length` (m) and then returns +infinity; -1 when they are not
  /// connected or an end is outside or blocked.
  double step_distance(const Eigen::Vector2d& from, const Eigen::Vector2d& to, double max_length) const;
  /// The shortest 8-connected grid path from `from` to `to` (A*), pulled taut by
  /// line of sight on the grid: a few corner points, `from` first and `to` last.
  /// Cells closer than `escape` (m) to either end count as free: a robot that
  /// stands close to an obstacle can still leave (the exact check decides).
  /// Empty when they are not connected.
  std::vector<Eigen::Vector2d> shortest_path(const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                                             double escape = 0.0) const;

 private:
  bool blocked(int k, const Eigen::Vector2d& from, const Eigen::Vector2d& to, double escape) const;
  int index(const Eigen::Vector2d& p) const;  // -1 outside
  Eigen::Vector2d centre(int i) const;
  double x0_, y0_, res_;
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint8_t> blocked_;
  // 8-connected components of the free cells, labelled on the first
  // connected() call (a shared grid answers many): -1 for blocked cells.
  mutable std::once_flag labelled_;
  mutable std::vector<int> component_;
};

}  // namespace ctamp::motion
