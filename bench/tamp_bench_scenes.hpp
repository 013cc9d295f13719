#pragma once
// tamp_bench's scene families, generated per seed as scene YAML text:
//   corridor:  k gates whose direct openings are blocked by boards, a detour about
//              1, 1.5, 2 or 3 times the direct route;
//   rooms:     a room with three short walls and n boards at random poses;
//   table:     a can on a table among n cups, goal (holding can);
//   transport: a can in a ring of four cups on one table, to be put on a second
//              table, then back to the start; n distractors on the other tables;
//   rearrange: n objects on the left table, goal: all of them on the right one,
//              then back to the start;
//   furniture: a room split by a wall with a doorway on the direct line and a
//              far opening (about twice the direct way); n pieces 0.3-1.5 m wide (boxes, tables, sofas,
//              crates: pushed or pulled, the heaviest not at all) and thin
//              boards (grasped), one of them in the doorway.
#include <cstdint>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace ctamp::bench {

/// The families were laid out when the workspace bounded only the robot's
/// base centre; the workspace edges are now walls (io::workspace_edges), so a
/// scene file's workspace is the layout's rectangle grown by this (m, about
/// the robot's half width): the same room for the robot as before.
constexpr double kBodyMargin = 0.5;

struct Box {
  std::string name;
  double sx, sy, sz, x, y, z, yaw;
  bool movable;
  double mass;
  bool cylinder = false;  // then sx is the radius and sz the length
  double friction = -1;   // >= 0: furniture (`movable: true` with its friction: the engine picks the way)
};

struct Instance {
  std::string family;  // "corridor", "rooms" or "table"
  std::string target;  // table: the object to fetch
  int size = 0;        // k boards in the corridor / n boards in the room
  double ratio_target = 0, ratio_geom = 0;  // corridor only
  std::uint64_t seed = 0;
  double sx = 0, sy = 0, gx = 0, gy = 0;
  double x_min = -5, x_max = 5, y_min = -5, y_max = 5;
  std::vector<Box> boxes;
  std::vector<Box> closed_boxes;  // corridor: the same scene with the detour opening closed
  bool detour_exists = false;     // known by construction
  // transport, rearrange: the goal and the surfaces (name, object) it names.
  std::string goal;
  std::vector<std::pair<std::string, std::string>> surfaces;
  std::string key() const {
    std::ostringstream s;
    if (family == "corridor") {
      s << "corridor k=" << size << " r=" << ratio_target;
    } else if (family == "rooms") {
      s << "rooms n=" << size;
    } else {
      s << family << " n=" << size;
    }
    return s.str();
  }
};

/// The scene file of `in` with `boxes` as its objects (paths relative to examples/).
std::string to_yaml(const Instance& in, const std::vector<Box>& boxes);
Instance make_corridor(int k, double ratio, std::uint64_t seed);
Instance make_room(int n, std::uint64_t seed);
Instance make_table(int n, std::uint64_t seed);
Instance make_transport(int distractors, std::uint64_t seed);
Instance make_rearrange(int n, std::uint64_t seed);
Instance make_furniture(int n, std::uint64_t seed);

}  // namespace ctamp::bench
