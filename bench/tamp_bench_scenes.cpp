// The generators of tamp_bench's scene families (tamp_bench_scenes.hpp).
#include "tamp_bench_scenes.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

namespace ctamp::bench {

namespace {

// A wall segment across the room at x, from y0 to y1 (static).
Box wall_y(const std::string& name, double x, double y0, double y1, double t = 0.2) {
  return Box{name, t, y1 - y0, 1.0, x, 0.5 * (y0 + y1), 0.5, 0.0, false, 0.0};
}

// Corridor: gates at x_i; the opening |y| < 0.6 of every gate holds a board

// Oriented rectangles overlap (separating axes), each inflated by `margin`.
bool rects_overlap(const Box& a, const Box& b, double margin) {
  auto axes = [](const Box& r) {
    return std::vector<Eigen::Vector2d>{{std::cos(r.yaw), std::sin(r.yaw)}, {-std::sin(r.yaw), std::cos(r.yaw)}};
  };
  std::vector<Eigen::Vector2d> all = axes(a);
  for (const auto& v : axes(b)) all.push_back(v);
  const Eigen::Vector2d d(b.x - a.x, b.y - a.y);
  auto radius = [&](const Box& r, const Eigen::Vector2d& n) {
    const auto ax = axes(r);
    return (0.5 * r.sx + margin) * std::abs(ax[0].dot(n)) + (0.5 * r.sy + margin) * std::abs(ax[1].dot(n));
  };
  for (const auto& n : all) {
    if (std::abs(d.dot(n)) > radius(a, n) + radius(b, n)) return false;
  }
  return true;
}

// A room from x = -5 to 5 crossed from (-4, 0) to (4, 0), `half_height` to each side.
Instance crossed_room(const std::string& family, int n, std::uint64_t seed, double half_height) {
  Instance in;
  in.family = family;
  in.size = n;
  in.seed = seed;
  in.sx = -4;
  in.gx = 4;
  in.x_min = -5;
  in.x_max = 5;
  in.y_min = -half_height;
  in.y_max = half_height;
  return in;
}

// True if the box keeps `keep` (m) clear of the start and the goal.
bool far_from_ends(const Instance& in, const Box& b, double keep) {
  const double r = 0.5 * std::hypot(b.sx, b.sy);
  return std::hypot(b.x - in.sx, b.y - in.sy) - r > keep && std::hypot(b.x - in.gx, b.y - in.gy) - r > keep;
}

}  // namespace

std::string to_yaml(const Instance& in, const std::vector<Box>& boxes) {
  std::ostringstream y;
  y.precision(4);
  y << std::fixed;
  y << "# tamp_bench " << in.key() << " seed " << in.seed << "\n"
    << "robot:\n"
    << "  urdf: robots/mobile_manipulator/mobile_manipulator.urdf\n"
    << "  base: [" << in.sx << ", " << in.sy << ", 0]\n"
    << "  arm_root: arm_base_link\n  tool: tool_link\n  gripper: [left_finger_joint]\n"
    << "  base_velocity: {linear: 0.5, angular: 1.0}\n  base_acceleration: {linear: 0.5, angular: 1.0}\n"
    << "workspace: {x: [" << in.x_min - kBodyMargin << ", " << in.x_max + kBodyMargin << "], y: [" << in.y_min - kBodyMargin
    << ", " << in.y_max + kBodyMargin << "]}\n"
    << "objects:\n";
  for (const auto& b : boxes) {
    y << "  - {name: " << b.name;
    if (b.cylinder) {
      y << ", shape: cylinder, radius: " << b.sx << ", length: " << b.sz;
    } else {
      y << ", shape: box, size: [" << b.sx << ", " << b.sy << ", " << b.sz << "]";
    }
    y << ", pose: [" << b.x << ", " << b.y << ", " << b.z << ", " << b.yaw << "], movable: " << (b.movable ? "true" : "false");
    if (b.movable && b.friction >= 0) {
      y << ", mass: " << b.mass << ", friction: " << b.friction;
    } else if (b.movable) {
      y << ", graspable: true, mass: " << b.mass;
    }
    y << "}\n";
  }
  if (!in.goal.empty()) {
    y << "surfaces:\n";
    for (const auto& [name, object] : in.surfaces) y << "  - {name: " << name << ", object: " << object << "}\n";
    y << "locations:\n  - {name: start, base: [" << in.sx << ", " << in.sy << ", 0]}\n"
      << "task: {domain: ../pddl/mobile_manipulator/domain.pddl, goal: \"" << in.goal << "\"}\n";
  } else if (in.family == "table") {
    y << "surfaces:\n  - {name: table_top, object: table}\n"
      << "locations:\n  - {name: start, base: [" << in.sx << ", " << in.sy << ", 0]}\n"
      << "task: {domain: ../pddl/mobile_manipulator/domain.pddl, goal: \"(holding " << in.target << ")\"}\n";
  } else {
    y << "locations:\n  - {name: start, base: [" << in.sx << ", " << in.sy << ", 0]}\n  - {name: goal, base: [" << in.gx
      << ", " << in.gy << ", 0]}\n"
      << "task: {domain: ../pddl/mobile_manipulator/domain.pddl, goal: \"(robot-at goal)\"}\n";
  }
  y << "durations: {grasp: 2.0, release: 1.5}\n";
  return y.str();
}


// 0.08 x 1.1 m; the detour opening (1.3 m wide) is centred at y = yd.
Instance make_corridor(int k, double ratio, std::uint64_t seed) {
  Instance in;
  in.family = "corridor";
  in.size = k;
  in.ratio_target = ratio;
  in.seed = seed;
  in.detour_exists = true;
  std::mt19937_64 rng(seed * 7919 + static_cast<std::uint64_t>(k) * 131 + static_cast<std::uint64_t>(ratio * 10));
  std::uniform_real_distribution<double> jit(-1.0, 1.0);
  in.sx = -3.5;
  in.gx = 3.5;
  in.x_min = -5;
  in.x_max = 5;
  std::vector<double> xs;
  // Gates 2 m apart, centred: k = 1 at 0, k = 2 at -1, 1, k = 3 at -2, 0, 2 (each +- 0.15).
  for (int i = 0; i < k; ++i) xs.push_back(-(k - 1) + 2.0 * i + 0.15 * jit(rng));
  const double half_open = 0.6, detour_half = 0.65, clearance = 0.4;  // robot half width ~0.35
  // Detour polyline (robot centre crossing the gates at y_eff = yd - half + clearance).
  const double direct = in.gx - in.sx;
  auto detour_len = [&](double y_eff) {
    return std::hypot(xs.front() - in.sx, y_eff) + (xs.back() - xs.front()) + std::hypot(in.gx - xs.back(), y_eff);
  };
  const double yd_min = half_open + 0.3 + detour_half;  // a 0.3 m post between the openings
  double lo = yd_min - detour_half + clearance, hi = 40.0;
  if (detour_len(lo) / direct < ratio) {
    for (int it = 0; it < 80; ++it) {
      const double mid = 0.5 * (lo + hi);
      (detour_len(mid) / direct < ratio ? lo : hi) = mid;
    }
  }
  const double yd = lo + detour_half - clearance;
  in.ratio_geom = detour_len(lo) / direct;
  in.y_min = -3.0;
  in.y_max = std::max(3.0, yd + detour_half + 1.5);
  const double w0 = in.y_min - 0.3 - kBodyMargin, w1 = in.y_max + 0.3 + kBodyMargin;  // walls reach past the workspace
  std::uniform_real_distribution<double> umass(1.0, 2.5);
  for (int i = 0; i < k; ++i) {
    const std::string g = "gate" + std::to_string(i);
    in.boxes.push_back(wall_y(g + "_south", xs[i], w0, -half_open));
    in.boxes.push_back(wall_y(g + "_mid", xs[i], half_open, yd - detour_half));
    in.boxes.push_back(wall_y(g + "_north", xs[i], yd + detour_half, w1));
    in.closed_boxes.push_back(wall_y(g + "_south", xs[i], w0, -half_open));
    in.closed_boxes.push_back(wall_y(g + "_north", xs[i], half_open, w1));
  }
  for (int i = 0; i < k; ++i) {
    Box b{"board" + std::to_string(i), 0.08, 1.1, 0.5, xs[i] + 0.02 * jit(rng), 0.02 * jit(rng), 0.251, 0.015 * jit(rng),
          true, umass(rng)};
    in.boxes.push_back(b);
    in.closed_boxes.push_back(b);
  }
  return in;
}



Instance make_room(int n, std::uint64_t seed) {
  Instance in = crossed_room("rooms", n, seed, 3.5);
  std::mt19937_64 rng(seed * 104729 + static_cast<std::uint64_t>(n));
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  // Three short static walls, axis aligned.
  for (int w = 0, tries = 0; w < 3 && tries < 1000; ++tries) {
    const double len = 1.0 + 1.5 * u01(rng);
    const bool vertical = u01(rng) < 0.5;
    Box b{"wall" + std::to_string(w), vertical ? 0.2 : len, vertical ? len : 0.2, 1.0, -2.8 + 5.6 * u01(rng),
          -2.6 + 5.2 * u01(rng), 0.5, 0.0, false, 0.0};
    if (!far_from_ends(in, b, 1.0)) continue;
    bool clash = false;
    for (const auto& o : in.boxes) clash = clash || rects_overlap(o, b, 0.5);
    if (clash) continue;
    in.boxes.push_back(b);
    ++w;
  }
  for (int i = 0, tries = 0; i < n && tries < 20000; ++tries) {
    Box b{"board" + std::to_string(i), 0.08, 0.6 + 0.6 * u01(rng), 0.5, -3.3 + 6.6 * u01(rng), -2.6 + 5.2 * u01(rng),
          0.251, -M_PI + 2 * M_PI * u01(rng), true, 1.0 + 1.5 * u01(rng)};
    if (!far_from_ends(in, b, 0.8)) continue;
    bool clash = false;
    for (const auto& o : in.boxes) clash = clash || rects_overlap(o, b, 0.05);
    if (clash) continue;
    in.boxes.push_back(b);
    ++i;
  }
  return in;
}

Instance make_furniture(int n, std::uint64_t seed) {
  Instance in = crossed_room("furniture", n, seed, 6.0);
  std::mt19937_64 rng(seed * 7919 + static_cast<std::uint64_t>(n) * 31);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  // The dividing wall: a doorway |y| < 0.75 on the direct line, a far opening
  // 5 < y < 6 (driving round is about twice the direct way).
  const double door = 0.75;
  in.boxes.push_back(wall_y("wall_south", 0.0, in.y_min - kBodyMargin, -door));
  in.boxes.push_back(wall_y("wall_mid", 0.0, door, 5.0));
  // One piece of furniture i: a quarter thin boards (grasped), the rest
  // 0.3-1.5 m wide, 5-65 kg (at friction 0.3-0.6, the heaviest beyond the
  // robot's 200 N), pushed or pulled as the engine finds best.
  auto piece = [&](int i) {
    Box b;
    b.name = "piece" + std::to_string(i);
    b.movable = true;
    if (u01(rng) < 0.25) {
      b.sx = 0.08, b.sy = 0.6 + 0.6 * u01(rng), b.sz = 0.5, b.mass = 1.0 + 1.5 * u01(rng);
    } else {
      b.sx = 0.3 + 1.2 * u01(rng), b.sy = 0.3 + (std::min(1.5, 2.0 * b.sx) - 0.3) * u01(rng), b.sz = 0.4 + 0.6 * u01(rng);
      b.mass = 5 + 60 * u01(rng) * u01(rng);
      b.friction = 0.3 + 0.3 * u01(rng);
    }
    b.z = 0.5 * b.sz + 0.001;
    return b;
  };
  // The first piece stands in the doorway, turned to fit it.
  for (int i = 0, tries = 0; i < n && tries < 20000; ++tries) {
    Box b = piece(i);
    if (i == 0) {
      b.yaw = b.sx > b.sy ? 0.5 * M_PI : 0.0;
      if (std::min(b.sx, b.sy) > 1.4) continue;
      b.x = (0.5 * std::min(b.sx, b.sy) + 0.15) * (u01(rng) < 0.5 ? -1 : 1), b.y = 0.2 * (u01(rng) - 0.5);
    } else {
      b.x = -4.3 + 8.6 * u01(rng), b.y = -5.3 + 10.6 * u01(rng), b.yaw = -M_PI + 2 * M_PI * u01(rng);
      if (!far_from_ends(in, b, 0.9)) continue;
    }
    bool clash = false;
    for (const auto& o : in.boxes) clash = clash || rects_overlap(o, b, i == 0 ? 0.0 : 0.05);
    if (clash) continue;
    in.boxes.push_back(b);
    ++i;
  }
  return in;
}

// A table (0.8 x 1.2 m, 0.7 m high) with a can and n cups around it, nearest
// first; cans and cups are grasped from the side only, so the cups between the
// robot and the can must go first. The robot starts 2.5 m from the table.
Instance make_table(int n, std::uint64_t seed) {
  Instance in;
  in.family = "table";
  in.size = n;
  in.seed = seed;
  in.target = "can";
  in.sx = -1.2;
  in.sy = 0.0;
  in.x_min = -2.5;
  in.x_max = 3.0;
  in.y_min = -2.0;
  in.y_max = 2.0;
  std::mt19937_64 rng(seed * 15485863 + static_cast<std::uint64_t>(n) * 17);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double tx0 = 1.1, tx1 = 1.9, ty0 = -0.6, ty1 = 0.6, top = 0.7;
  in.boxes.push_back({"table", tx1 - tx0, ty1 - ty0, top, 0.5 * (tx0 + tx1), 0.0, 0.5 * top, 0.0, false, 0.0});
  std::vector<Box> round;
  Box can{"can", 0.033, 0.0, 0.12, tx0 + 0.2 + 0.25 * u01(rng), -0.3 + 0.6 * u01(rng), top + 0.061, 0.0, true, 0.35, true};
  round.push_back(can);
  for (int i = 0, tries = 0; i < n && tries < 20000; ++tries) {
    // Around the can, spreading out as the count grows.
    const double spread = 0.12 + 0.05 * std::sqrt(static_cast<double>(n));
    const double r = 0.09 + spread * std::sqrt(u01(rng)), a = 2 * M_PI * u01(rng);
    Box c{"cup" + std::to_string(i), 0.035 + 0.01 * u01(rng), 0.0, 0.1, can.x + r * std::cos(a), can.y + r * std::sin(a),
          top + 0.051, 0.0, true, 0.2, true};
    if (c.x - c.sx < tx0 + 0.03 || c.x + c.sx > tx1 - 0.03 || c.y - c.sx < ty0 + 0.03 || c.y + c.sx > ty1 - 0.03) continue;
    bool clash = false;
    for (const auto& o : round) clash = clash || std::hypot(o.x - c.x, o.y - c.y) < o.sx + c.sx + 0.015;
    if (clash) continue;
    round.push_back(c);
    ++i;
  }
  for (const auto& c : round) in.boxes.push_back(c);
  return in;
}


namespace {

// Up to n cups (radius 3.5-4.5 cm) scattered on a table top, 3 cm inside its
// edges and 2 cm apart from every cylinder already there; returns how many fit.
int scatter_cups(Instance& in, const Box& table, int n, const std::string& prefix, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double top = table.sz;
  int placed = 0;
  for (int tries = 0; placed < n && tries < 400 * (n + 1); ++tries) {
    const double r = 0.035 + 0.01 * u01(rng);
    Box c{prefix + std::to_string(placed), r, 0.0, 0.1, table.x - 0.5 * table.sx + r + 0.03 + (table.sx - 2 * r - 0.06) * u01(rng),
          table.y - 0.5 * table.sy + r + 0.03 + (table.sy - 2 * r - 0.06) * u01(rng), top + 0.051, 0.0, true, 0.2, true};
    bool clash = false;
    for (const auto& o : in.boxes) {
      if (o.cylinder) clash = clash || std::hypot(o.x - c.x, o.y - c.y) < o.sx + c.sx + 0.02;
    }
    if (clash) continue;
    in.boxes.push_back(c);
    ++placed;
  }
  return placed;
}

Box table_box(const std::string& name, double x, double y, double sx, double sy) {
  return Box{name, sx, sy, 0.7, x, y, 0.35, 0.0, false, 0.0};
}

}  // namespace

Instance make_transport(int distractors, std::uint64_t seed) {
  Instance in;
  in.family = "transport";
  in.size = distractors;
  in.seed = seed;
  in.x_min = -3.5, in.x_max = 3.5, in.y_min = -3.0, in.y_max = 3.5;
  std::mt19937_64 rng(seed * 2654435761u + static_cast<std::uint64_t>(distractors) * 31);
  std::uniform_real_distribution<double> jit(-1.0, 1.0);
  const Box t1 = table_box("table1", 1.7, 0.0, 0.5, 1.2), t2 = table_box("table2", 0.0, 2.4, 1.6, 0.6),
            t3 = table_box("table3", -2.4, -1.2, 0.6, 1.6);
  in.boxes = {t1, t2, t3};
  in.surfaces = {{"table1_top", "table1"}, {"table2_top", "table2"}, {"table3_top", "table3"}};
  // The can near the robot's edge of table1, its ring of four cups 10-12 cm round it.
  const double cx = t1.x - 0.05 + 0.04 * jit(rng), cy = 0.3 * jit(rng), top = t1.sz;
  in.boxes.push_back({"can", 0.033, 0.0, 0.12, cx, cy, top + 0.061, 0.0, true, 0.35, true});
  const char* ring[] = {"cup_front", "cup_left", "cup_back", "cup_right"};
  for (int i = 0; i < 4; ++i) {
    const double a = M_PI + i * M_PI / 2 + 0.15 * jit(rng), r = 0.105 + 0.01 * jit(rng);
    in.boxes.push_back({ring[i], 0.035, 0.0, 0.1, cx + r * std::cos(a), cy + r * std::sin(a), top + 0.051, 0.0, true, 0.2, true});
  }
  // Distractors: two thirds on table3, the rest on table2 where the can goes.
  const int on3 = (2 * distractors + 2) / 3;
  scatter_cups(in, t3, on3, "mug", rng);
  scatter_cups(in, t2, distractors - on3, "jar", rng);
  in.goal = "(and (on can table2_top) (robot-at start))";
  return in;
}

Instance make_rearrange(int n, std::uint64_t seed) {
  Instance in;
  in.family = "rearrange";
  in.size = n;
  in.seed = seed;
  in.sx = 0.0, in.sy = -1.5;
  in.x_min = -3.5, in.x_max = 3.5, in.y_min = -3.0, in.y_max = 3.0;
  std::mt19937_64 rng(seed * 40503u + static_cast<std::uint64_t>(n) * 7);
  const Box left = table_box("left_table", -1.9, 0.5, 0.6, 1.4), right = table_box("right_table", 1.9, 0.5, 0.6, 1.4);
  in.boxes = {left, right};
  in.surfaces = {{"left_top", "left_table"}, {"right_top", "right_table"}};
  const int placed = scatter_cups(in, left, n, "obj", rng);
  std::ostringstream g;
  g << "(and";
  for (int i = 0; i < placed; ++i) g << " (on obj" << i << " right_top)";
  g << " (robot-at start))";
  in.goal = g.str();
  return in;
}

}  // namespace ctamp::bench
