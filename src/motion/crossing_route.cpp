#include "ctamp/motion/crossing_route.hpp"

#include <algorithm>
#include <cmath>
#include <queue>

namespace ctamp::motion {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// An 8-connected path is up to 1 / cos(pi/8) as long as the straight line
// between its ends: its travel is priced that much less, so that the route's
// cost stays a lower bound.
const double kOctileToLine = std::cos(M_PI / 8.0);

// The floor as the search sees it: walls, and per cell the movable objects
// covering it with their price there (compressed rows: cell k's entries are
// covers[first[k]] .. covers[first[k + 1] - 1]).
struct Floor {
  GridFrame g;
  std::vector<std::uint8_t> wall;
  std::vector<std::size_t> first;
  std::vector<std::pair<int, double>> covers;  // object, price
  std::vector<std::string> names;

  std::size_t cells() const { return wall.size(); }
  // The price of `object` in cell k (0 where it does not cover k).
  double price(int k, int object) const {
    for (std::size_t e = first[static_cast<std::size_t>(k)]; e < first[static_cast<std::size_t>(k) + 1]; ++e) {
      if (covers[e].first == object) return covers[e].second;
    }
    return 0.0;
  }
  // What entering cell m from cell k costs beyond the travel.
  double crossing(int k, int m) const {
    double extra = 0.0;
    for (std::size_t e = first[static_cast<std::size_t>(m)]; e < first[static_cast<std::size_t>(m) + 1]; ++e) {
      extra += std::max(0.0, covers[e].second - price(k, covers[e].first));
    }
    return extra;
  }
};

Floor build_floor(const geometry::CollisionWorld& world, const CrossingQuery& q, const CrossingCost& cost) {
  Floor f;
  f.g = q.grid;
  const std::size_t n = static_cast<std::size_t>(f.g.nx) * static_cast<std::size_t>(f.g.ny);
  f.wall.assign(n, 0);
  std::vector<std::pair<int, std::pair<int, double>>> entries;  // cell, (object, price)
  const std::vector<std::string> attached = world.attached();
  for (const auto& name : world.object_names()) {
    if (std::find(attached.begin(), attached.end(), name) != attached.end()) continue;
    const Footprint fp = footprint_of(world.shape(name), world.pose(name));
    if (fp.hull.empty() || fp.z_max < q.z_min || fp.z_min > q.z_max) continue;
    const bool movable = world.is_movable(name);
    const int object = static_cast<int>(f.names.size());
    if (movable) f.names.push_back(name);
    for (const auto& [k, d] : cells_near(fp.hull, q.radius, f.g)) {
      const double price = movable ? cost(name, q.radius - d) : kInf;
      if (price == kInf) {
        f.wall[static_cast<std::size_t>(k)] = 1;
      } else {
        entries.push_back({k, {object, price}});
      }
    }
  }
  std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  f.first.assign(n + 1, 0);
  for (const auto& e : entries) ++f.first[static_cast<std::size_t>(e.first) + 1];
  for (std::size_t k = 0; k < n; ++k) f.first[k + 1] += f.first[k];
  f.covers.reserve(entries.size());
  for (const auto& e : entries) f.covers.push_back(e.second);
  return f;
}

// The objects met along the route ending in `goal`, in order, and its length.
void read_route(const Floor& f, const std::vector<int>& parent, int start, int goal, CrossingRoute& r) {
  std::vector<int> cells;
  for (int k = goal; k != start; k = parent[static_cast<std::size_t>(k)]) cells.push_back(k);
  cells.push_back(start);
  std::reverse(cells.begin(), cells.end());
  std::vector<bool> met(f.names.size(), false);
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const auto k = static_cast<std::size_t>(cells[i]);
    for (std::size_t e = f.first[k]; e < f.first[k + 1]; ++e) {
      const auto o = static_cast<std::size_t>(f.covers[e].first);
      if (!met[o]) r.objects.push_back(f.names[o]);
      met[o] = true;
    }
    if (i == 0) continue;
    const int a = cells[i - 1], b = cells[i];
    r.length += f.g.res * ((a % f.g.nx != b % f.g.nx && a / f.g.nx != b / f.g.nx) ? std::sqrt(2.0) : 1.0);
  }
}

}  // namespace

CrossingRoute cheapest_crossing(const geometry::CollisionWorld& world, const CrossingQuery& q, const CrossingCost& cost) {
  CrossingRoute r;
  if (q.grid.nx <= 0 || q.grid.ny <= 0 || !(q.grid.res > 0)) return r;
  const Floor f = build_floor(world, q, cost);
  const int s = f.g.index(q.from), g = f.g.index(q.to);
  if (s < 0 || g < 0 || f.wall[static_cast<std::size_t>(s)] || f.wall[static_cast<std::size_t>(g)]) return r;
  const int nx = f.g.nx, ny = f.g.ny, gi = g % nx, gj = g / nx;
  auto h = [&](int k) {  // octile cells to the goal at the travel's price: admissible
    const double dx = std::abs(k % nx - gi), dy = std::abs(k / nx - gj);
    return kOctileToLine * q.per_metre * f.g.res * (std::max(dx, dy) + (std::sqrt(2.0) - 1.0) * std::min(dx, dy));
  };
  std::vector<double> dist(f.cells(), kInf);
  std::vector<int> parent(f.cells(), -1);
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  dist[static_cast<std::size_t>(s)] = 0.0;
  open.emplace(h(s), s);
  while (!open.empty()) {
    const auto [fk, k] = open.top();
    open.pop();
    const double dk = dist[static_cast<std::size_t>(k)];
    if (fk > dk + h(k) + 1e-12) continue;  // stale
    if (k == g) {
      r.cost = dk;
      read_route(f, parent, s, g, r);
      return r;
    }
    const int i = k % nx, j = k / nx;
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        const int ii = i + di, jj = j + dj;
        if ((di == 0 && dj == 0) || ii < 0 || jj < 0 || ii >= nx || jj >= ny) continue;
        const int m = jj * nx + ii;
        if (f.wall[static_cast<std::size_t>(m)]) continue;
        // No corner cutting past a wall.
        if (di != 0 && dj != 0 && (f.wall[static_cast<std::size_t>(j * nx + ii)] || f.wall[static_cast<std::size_t>(jj * nx + i)])) {
          continue;
        }
        const double step = f.g.res * (di != 0 && dj != 0 ? std::sqrt(2.0) : 1.0);
        const double nd = dk + kOctileToLine * q.per_metre * step + f.crossing(k, m);
        if (nd < dist[static_cast<std::size_t>(m)]) {
          dist[static_cast<std::size_t>(m)] = nd;
          parent[static_cast<std::size_t>(m)] = k;
          open.emplace(nd + h(m), m);
        }
      }
    }
  }
  return r;
}

CrossingRoute price_route(const geometry::CollisionWorld& world, const CrossingQuery& q,
                          const std::vector<Eigen::Vector2d>& points, const CrossingCost& cost) {
  CrossingRoute r;
  std::vector<Eigen::Vector2d> samples;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const double len = (points[i + 1] - points[i]).norm();
    r.length += len;
    const int n = std::max(1, static_cast<int>(std::ceil(len / (0.5 * q.grid.res))));
    for (int k = 0; k < n; ++k) samples.push_back(points[i] + (points[i + 1] - points[i]) * (static_cast<double>(k) / n));
  }
  if (!points.empty()) samples.push_back(points.back());
  r.cost = q.per_metre * r.length;
  std::vector<std::pair<std::size_t, std::string>> met;  // first sample inside, object
  const std::vector<std::string> attached = world.attached();
  for (const auto& name : world.object_names()) {
    if (!world.is_movable(name) || std::find(attached.begin(), attached.end(), name) != attached.end()) continue;
    const Footprint fp = footprint_of(world.shape(name), world.pose(name));
    if (fp.hull.empty() || fp.z_max < q.z_min || fp.z_min > q.z_max) continue;
    double deepest = -kInf;
    std::size_t first = samples.size();
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const double depth = q.radius - signed_distance_to_polygon(fp.hull, samples[i]);
      if (depth >= 0.0) first = std::min(first, i);
      deepest = std::max(deepest, depth);
    }
    if (deepest < 0.0) continue;
    r.cost += cost(name, deepest);
    met.emplace_back(first, name);
  }
  if (!(r.cost < kInf)) return CrossingRoute{};
  std::stable_sort(met.begin(), met.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (auto& m : met) r.objects.push_back(std::move(m.second));
  return r;
}

}  // namespace ctamp::motion
