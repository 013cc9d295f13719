#pragma once
// Small pieces the engine's files share: its constants of reach and query
// share, a re-entrancy guard, a refinement's early stop, and geometry and
// formatting helpers.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "ctamp/geometry/shapes.hpp"
#include "state.hpp"

namespace ctamp::tamp::detail {

// The farthest a base pose stands from an object it picks or places (m).
inline constexpr double kPickRadius = 1.1;
// Exploratory queries (choosing a pick base, trying an approach, the way on
// from a placement) get this fraction of SolverOptions::query_time: enough for
// the grid or a clear approach, and a candidate that needs more is not worth
// the whole budget. A fraction, so that a caller scaling query_time (a slow
// machine, a sanitizer build) scales them too.
inline constexpr double kShortLook = 0.2;

// True while in scope: a re-entrancy guard that holds when an exception leaves.
struct ScopedFlag {
  explicit ScopedFlag(bool& f) : flag(f) { flag = true; }
  ~ScopedFlag() { flag = false; }
  ScopedFlag(const ScopedFlag&) = delete;
  ScopedFlag& operator=(const ScopedFlag&) = delete;
  bool& flag;
};

// Where a refinement stops early: once its cost so far plus `tail` (what
// is still to come after a drive with the arm tucked, before the place)
// reaches `cap`; arm motions planned for at most `arm_seconds` (s; <= 0:
// the query time).
struct RefineLimits {
  double cap = kInf;
  double tail = 0.0;
  double arm_seconds = -1.0;
};

// The turn about the vertical (rad) that maps an upright shape onto itself; 0
// for any turn (a cylinder), 2 pi for none known (a mesh).
inline double symmetry_period(const geometry::Shape& shape) {
  switch (shape.type) {
    case geometry::Shape::Type::kBox:
      return std::abs(shape.box_size.x() - shape.box_size.y()) < 1e-9 ? M_PI / 2 : M_PI;
    case geometry::Shape::Type::kCylinder:
    case geometry::Shape::Type::kSphere:
      return 0.0;
    default:
      return 2.0 * M_PI;
  }
}

// Distance (m) in the plane from p to the polyline of the base path's (x, y).
inline double distance_to_path(const std::vector<Eigen::VectorXd>& path, const Eigen::Vector2d& p) {
  double best = kInf;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const Eigen::Vector2d a = path[i].head<2>();
    if (i + 1 == path.size()) {
      best = std::min(best, (p - a).norm());
      break;
    }
    const Eigen::Vector2d b = path[i + 1].head<2>(), ab = b - a;
    const double t = ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
    best = std::min(best, (p - (a + t * ab)).norm());
  }
  return best;
}

// "(x, y)" of a configuration or base pose, for traces (m).
inline std::string xy(const Eigen::VectorXd& q) {
  char b[64];
  std::snprintf(b, sizeof b, "(%.2f, %.2f)", q[0], q[1]);
  return b;
}

// A cost for the task planner, to a millionth (of a second): which of two
// symbolic plans is cheaper does not hinge on floating-point noise.
inline double to_micro(double v) { return std::round(v * 1e6) / 1e6; }

}  // namespace ctamp::tamp::detail
