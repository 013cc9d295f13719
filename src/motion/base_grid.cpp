#include "ctamp/motion/base_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <list>
#include <mutex>
#include <queue>
#include <stdexcept>

namespace ctamp::motion {

namespace {

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

}  // namespace

std::vector<Eigen::Vector2d> convex_hull(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  std::vector<Eigen::Vector2d> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

double distance_to_polygon(const std::vector<Eigen::Vector2d>& hull, const Eigen::Vector2d& p) {
  if (hull.empty()) return std::numeric_limits<double>::infinity();
  if (hull.size() == 1) return (p - hull[0]).norm();
  bool inside = hull.size() >= 3;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d& a = hull[i];
    const Eigen::Vector2d& b = hull[(i + 1) % hull.size()];
    if (hull.size() >= 3 && cross(a, b, p) < 0) inside = false;
    const Eigen::Vector2d ab = b - a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (p - (a + t * ab)).norm());
  }
  return inside ? 0.0 : best;
}

double signed_distance_to_polygon(const std::vector<Eigen::Vector2d>& hull, const Eigen::Vector2d& p) {
  const double outside = distance_to_polygon(hull, p);
  if (outside > 0.0 || hull.size() < 3) return outside;
  double inside = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d& a = hull[i];
    const Eigen::Vector2d ab = hull[(i + 1) % hull.size()] - a;
    const double len = ab.norm();
    if (len > 0) inside = std::min(inside, cross(a, hull[(i + 1) % hull.size()], p) / len);
  }
  return -inside;
}

std::vector<std::pair<int, double>> cells_near(const std::vector<Eigen::Vector2d>& hull, double radius,
                                               const GridFrame& g) {
  std::vector<std::pair<int, double>> out;
  if (hull.empty()) return out;
  double bx0 = hull[0].x(), bx1 = bx0, by0 = hull[0].y(), by1 = by0;
  for (const auto& v : hull) {
    bx0 = std::min(bx0, v.x());
    bx1 = std::max(bx1, v.x());
    by0 = std::min(by0, v.y());
    by1 = std::max(by1, v.y());
  }
  // Clamped as doubles first: an object far outside must not overflow the casts.
  auto cell = [](double v, int n) { return static_cast<int>(std::clamp(std::floor(v), -1.0, static_cast<double>(n))); };
  const int i0 = std::max(0, cell((bx0 - radius - g.x0) / g.res, g.nx));
  const int i1 = std::min(g.nx - 1, cell((bx1 + radius - g.x0) / g.res, g.nx));
  const int j0 = std::max(0, cell((by0 - radius - g.y0) / g.res, g.ny));
  const int j1 = std::min(g.ny - 1, cell((by1 + radius - g.y0) / g.res, g.ny));
  for (int j = j0; j <= j1; ++j) {
    for (int i = i0; i <= i1; ++i) {
      const Eigen::Vector2d c(g.x0 + (i + 0.5) * g.res, g.y0 + (j + 0.5) * g.res);
      const double d = signed_distance_to_polygon(hull, c);
      if (d <= radius) out.emplace_back(j * g.nx + i, d);
    }
  }
  return out;
}

Footprint footprint_of(const geometry::Shape& shape, const geometry::Isometry& pose) {
  std::vector<Eigen::Vector3d> local;
  using T = geometry::Shape::Type;
  constexpr int kSides = 24;
  switch (shape.type) {
    case T::kBox: {
      const Eigen::Vector3d h = 0.5 * shape.box_size;
      for (int i = 0; i < 8; ++i) local.emplace_back(i & 1 ? h.x() : -h.x(), i & 2 ? h.y() : -h.y(), i & 4 ? h.z() : -h.z());
      break;
    }
    case T::kCylinder:
      for (int i = 0; i < kSides; ++i) {
        const double a = 2.0 * M_PI * i / kSides;
        for (double z : {-0.5 * shape.length, 0.5 * shape.length}) {
          local.emplace_back(shape.radius * std::cos(a), shape.radius * std::sin(a), z);
        }
      }
      break;
    case T::kSphere: {
      // The equator gives the footprint; the poles the height range.
      for (int i = 0; i < kSides; ++i) {
        const double a = 2.0 * M_PI * i / kSides;
        local.emplace_back(shape.radius * std::cos(a), shape.radius * std::sin(a), 0.0);
      }
      Footprint f;
      std::vector<Eigen::Vector2d> pts;
      for (const auto& v : local) pts.push_back((pose * v).head<2>());
      f.hull = convex_hull(pts);
      f.z_min = pose.translation().z() - shape.radius;
      f.z_max = pose.translation().z() + shape.radius;
      return f;
    }
    case T::kMesh:
      if (shape.mesh) local = shape.mesh->vertices;
      break;
  }
  Footprint f;
  f.z_min = std::numeric_limits<double>::infinity();
  f.z_max = -std::numeric_limits<double>::infinity();
  std::vector<Eigen::Vector2d> pts;
  pts.reserve(local.size());
  for (const auto& v : local) {
    const Eigen::Vector3d w = pose * v;
    pts.push_back(w.head<2>());
    f.z_min = std::min(f.z_min, w.z());
    f.z_max = std::max(f.z_max, w.z());
  }
  f.hull = convex_hull(std::move(pts));
  return f;
}

namespace {

// Calls f(shape, pose) on every object a grid of `mode` counts: the movable
// ones only in full mode, and never what the robot carries.
template <class F>
void for_each_floor_object(const geometry::CollisionWorld& world, geometry::CheckMode mode, F&& f) {
  const std::vector<std::string> attached = world.attached();
  for (const auto& name : world.object_names()) {
    if (mode == geometry::CheckMode::kStaticOnly && world.is_movable(name)) continue;
    if (std::find(attached.begin(), attached.end(), name) != attached.end()) continue;
    f(world.shape(name), world.pose(name));
  }
}

// What a grid depends on, compared exactly: a hit is the same grid.
struct GridKey {
  std::vector<double> numbers;  // rectangle, options, then per object its shape and pose
  std::vector<std::shared_ptr<const geometry::Mesh>> meshes;  // held: their addresses cannot be reused
  bool operator==(const GridKey& o) const { return numbers == o.numbers && meshes == o.meshes; }
};

GridKey grid_key(const geometry::CollisionWorld& world, geometry::CheckMode mode, double x_min, double x_max,
                 double y_min, double y_max, const BaseGrid::Options& o) {
  GridKey k;
  k.numbers = {x_min, x_max, y_min, y_max, o.resolution, o.radius, o.z_min, o.z_max,
               o.upright_primitives_only ? 1.0 : 0.0};
  for_each_floor_object(world, mode, [&](const geometry::Shape& shape, const geometry::Isometry& pose) {
    k.numbers.push_back(static_cast<double>(shape.type));
    k.numbers.insert(k.numbers.end(), {shape.box_size.x(), shape.box_size.y(), shape.box_size.z(), shape.radius,
                                       shape.length});
    k.numbers.insert(k.numbers.end(), pose.matrix().data(), pose.matrix().data() + 16);
    if (shape.mesh) k.meshes.push_back(shape.mesh);
  });
  return k;
}

}  // namespace

std::shared_ptr<const BaseGrid> BaseGrid::shared(const geometry::CollisionWorld& world, geometry::CheckMode mode,
                                                 double x_min, double x_max, double y_min, double y_max,
                                                 const Options& options) {
  static std::mutex mutex;
  static std::list<std::pair<GridKey, std::shared_ptr<const BaseGrid>>> cache;  // most recent first
  constexpr std::size_t kKept = 32;
  GridKey key = grid_key(world, mode, x_min, x_max, y_min, y_max, options);
  {
    std::lock_guard<std::mutex> lock(mutex);
    for (auto it = cache.begin(); it != cache.end(); ++it) {
      if (it->first == key) {
        cache.splice(cache.begin(), cache, it);
        return cache.front().second;
      }
    }
  }
  // Built outside the lock: another thread may build the same one meanwhile (harmless).
  auto grid = std::make_shared<const BaseGrid>(world, mode, x_min, x_max, y_min, y_max, options);
  std::lock_guard<std::mutex> lock(mutex);
  for (const auto& entry : cache) {
    if (entry.first == key) return entry.second;  // built by another thread meanwhile
  }
  cache.emplace_front(std::move(key), grid);
  if (cache.size() > kKept) cache.pop_back();
  return grid;
}

BaseGrid::BaseGrid(const geometry::CollisionWorld& world, geometry::CheckMode mode, double x_min, double x_max,
                   double y_min, double y_max, const Options& o)
    : x0_(x_min), y0_(y_min), res_(o.resolution) {
  if (!(o.resolution > 0) || !(x_max > x_min) || !(y_max > y_min)) {
    throw std::invalid_argument("BaseGrid: need a positive resolution and a non-empty rectangle");
  }
  nx_ = std::max(1, static_cast<int>(std::ceil((x_max - x_min) / res_)));
  ny_ = std::max(1, static_cast<int>(std::ceil((y_max - y_min) / res_)));
  // A guard on memory: 10 million cells (a 158 m square at 5 cm).
  if (static_cast<double>(nx_) * ny_ > 1e7) throw std::invalid_argument("BaseGrid: too many cells for the workspace");
  blocked_.assign(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_), 0);
  for_each_floor_object(world, mode, [&](const geometry::Shape& shape, const geometry::Isometry& pose) {
    if (o.upright_primitives_only) {
      const bool prism = shape.type == geometry::Shape::Type::kBox || shape.type == geometry::Shape::Type::kCylinder;
      if (!prism || std::abs(pose.linear()(2, 2)) < 1.0 - 1e-9) return;
    }
    const Footprint f = footprint_of(shape, pose);
    if (f.hull.empty() || f.z_max < o.z_min || f.z_min > o.z_max) return;
    for (const auto& cell : cells_near(f.hull, o.radius, {x0_, y0_, res_, nx_, ny_})) {
      blocked_[static_cast<std::size_t>(cell.first)] = 1;
    }
  });
}

int GridFrame::index(const Eigen::Vector2d& p) const {
  const double fi = std::floor((p.x() - x0) / res), fj = std::floor((p.y() - y0) / res);
  if (!(fi >= 0 && fj >= 0 && fi < nx && fj < ny)) return -1;  // also NaN
  return static_cast<int>(fj) * nx + static_cast<int>(fi);
}

int BaseGrid::index(const Eigen::Vector2d& p) const { return GridFrame{x0_, y0_, res_, nx_, ny_}.index(p); }

Eigen::Vector2d BaseGrid::centre(int k) const {
  return {x0_ + (k % nx_ + 0.5) * res_, y0_ + (k / nx_ + 0.5) * res_};
}

bool BaseGrid::free(const Eigen::Vector2d& p) const {
  const int k = index(p);
  return k >= 0 && !blocked_[static_cast<std::size_t>(k)];
}

bool BaseGrid::line_free(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / (0.5 * res_))));
  for (int s = 0; s <= n; ++s) {
    if (!free(a + (b - a) * (static_cast<double>(s) / n))) return false;
  }
  return true;
}

bool BaseGrid::connected(const Eigen::Vector2d& from, const Eigen::Vector2d& to) const {
  const int s = index(from), g = index(to);
  if (s < 0 || g < 0 || blocked_[static_cast<std::size_t>(s)] || blocked_[static_cast<std::size_t>(g)]) return false;
  std::call_once(labelled_, [this]() {
    component_.assign(blocked_.size(), -1);
    std::vector<int> stack;
    int label = 0;
    for (std::size_t start = 0; start < blocked_.size(); ++start) {
      if (blocked_[start] || component_[start] >= 0) continue;
      component_[start] = label;
      stack.assign(1, static_cast<int>(start));
      while (!stack.empty()) {
        const int k = stack.back();
        stack.pop_back();
        const int i = k % nx_, j = k / nx_;
        for (int dj = -1; dj <= 1; ++dj) {
          for (int di = -1; di <= 1; ++di) {
            const int ii = i + di, jj = j + dj;
            if ((di == 0 && dj == 0) || ii < 0 || jj < 0 || ii >= nx_ || jj >= ny_) continue;
            const std::size_t n = static_cast<std::size_t>(jj) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(ii);
            if (blocked_[n] || component_[n] >= 0) continue;
            component_[n] = label;
            stack.push_back(static_cast<int>(n));
          }
        }
      }
      ++label;
    }
  });
  return component_[static_cast<std::size_t>(s)] == component_[static_cast<std::size_t>(g)];
}

double BaseGrid::step_distance(const Eigen::Vector2d& from, const Eigen::Vector2d& to, double max_length) const {
  const int s = index(from), g = index(to);
  if (s < 0 || g < 0 || blocked_[static_cast<std::size_t>(s)] || blocked_[static_cast<std::size_t>(g)]) return -1.0;
  // Unit moves, so Chebyshev cells to the goal is the consistent heuristic.
  const int gi = g % nx_, gj = g / nx_;
  const double cap = max_length / res_;
  const int max_steps = cap >= static_cast<double>(std::numeric_limits<int>::max() / 2)
                            ? std::numeric_limits<int>::max() / 2
                            : static_cast<int>(std::floor(cap + 1e-9));  // a goal exactly at the cap counts
  std::vector<int> dist(blocked_.size(), std::numeric_limits<int>::max());
  using Entry = std::pair<int, int>;  // f, cell
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  auto h = [&](int i, int j) { return std::max(std::abs(i - gi), std::abs(j - gj)); };
  dist[static_cast<std::size_t>(s)] = 0;
  open.emplace(h(s % nx_, s / nx_), s);
  bool cut = false;
  while (!open.empty()) {
    const auto [f, k] = open.top();
    open.pop();
    const int i = k % nx_, j = k / nx_;
    const int dk = dist[static_cast<std::size_t>(k)];
    if (f > dk + h(i, j)) continue;  // stale
    if (k == g) return dk * res_;
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        const int ii = i + di, jj = j + dj;
        if ((di == 0 && dj == 0) || ii < 0 || jj < 0 || ii >= nx_ || jj >= ny_) continue;
        const std::size_t m = static_cast<std::size_t>(jj) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(ii);
        if (blocked_[m] || dk + 1 >= dist[m]) continue;
        if (dk + 1 + h(ii, jj) > max_steps) {
          cut = true;
          continue;
        }
        dist[m] = dk + 1;
        open.emplace(dk + 1 + h(ii, jj), static_cast<int>(m));
      }
    }
  }
  return cut ? std::numeric_limits<double>::infinity() : -1.0;
}

bool BaseGrid::blocked(int k, const Eigen::Vector2d& from, const Eigen::Vector2d& to, double escape) const {
  if (!blocked_[static_cast<std::size_t>(k)]) return false;
  if (escape <= 0.0) return true;
  const Eigen::Vector2d c = centre(k);
  return (c - from).norm() >= escape && (c - to).norm() >= escape;
}

std::vector<Eigen::Vector2d> BaseGrid::shortest_path(const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                                                     double escape) const {
  const int s = index(from), g = index(to);
  if (s < 0 || g < 0 || blocked(s, from, to, escape) || blocked(g, from, to, escape)) return {};
  const std::size_t n = blocked_.size();
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  std::vector<int> parent(n, -1);
  const int gi = g % nx_, gj = g / nx_;
  auto h = [&](int k) {  // octile distance: admissible on the 8-connected grid
    const double dx = std::abs(k % nx_ - gi), dy = std::abs(k / nx_ - gj);
    return res_ * (std::max(dx, dy) + (std::sqrt(2.0) - 1.0) * std::min(dx, dy));
  };
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  dist[static_cast<std::size_t>(s)] = 0.0;
  open.emplace(h(s), s);
  bool found = false;
  while (!open.empty()) {
    const auto [f, k] = open.top();
    open.pop();
    if (k == g) {
      found = true;
      break;
    }
    const double dk = dist[static_cast<std::size_t>(k)];
    if (f > dk + h(k) + 1e-12) continue;  // stale entry
    const int i = k % nx_, j = k / nx_;
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        const int ii = i + di, jj = j + dj;
        if ((di == 0 && dj == 0) || ii < 0 || jj < 0 || ii >= nx_ || jj >= ny_) continue;
        const int m = jj * nx_ + ii;
        if (blocked(m, from, to, escape)) continue;
        // No corner cutting: a diagonal step needs both side cells free.
        if (di != 0 && dj != 0 && (blocked(j * nx_ + ii, from, to, escape) || blocked(jj * nx_ + i, from, to, escape))) {
          continue;
        }
        const double nd = dk + res_ * (di != 0 && dj != 0 ? std::sqrt(2.0) : 1.0);
        if (nd < dist[static_cast<std::size_t>(m)]) {
          dist[static_cast<std::size_t>(m)] = nd;
          parent[static_cast<std::size_t>(m)] = k;
          open.emplace(nd + h(m), m);
        }
      }
    }
  }
  if (!found) return {};
  std::vector<Eigen::Vector2d> cells;
  for (int k = g; k != s; k = parent[static_cast<std::size_t>(k)]) cells.push_back(centre(k));
  cells.push_back(from);
  std::reverse(cells.begin(), cells.end());
  cells.back() = to;
  // Pull taut: from each corner, the farthest cell still in line of sight.
  auto sight = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / (0.5 * res_))));
    for (int i = 0; i <= n; ++i) {
      const int k = index(a + (b - a) * (static_cast<double>(i) / n));
      if (k < 0 || blocked(k, from, to, escape)) return false;
    }
    return true;
  };
  std::vector<Eigen::Vector2d> out{from};
  std::size_t a = 0;
  while (a + 1 < cells.size()) {
    std::size_t b = a + 1;
    while (b + 1 < cells.size() && sight(cells[a], cells[b + 1])) ++b;
    out.push_back(cells[b]);
    a = b;
  }
  return out;
}

}  // namespace ctamp::motion
