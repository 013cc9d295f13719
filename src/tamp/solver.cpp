// Traverse on a KTree (Castaman et al., Alg. 1-3), for navigation among movable
// objects: each move-base edge is refined by a lazy query (its effort is the
// admissible bound, its contacts the candidate obstacles) and a full query
// (the detour); each blocking object spawns relocation branches whose symbolic
// part comes from the task planner (TP(v, s): pick it, carry it, place it) and
// whose remainder is Traverse again from the new state (TP(s, child)).
// The lazy bound prunes; the incumbent c* is the best complete plan found.
#include "ctamp/tamp/solver.hpp"

#include "engine.hpp"

namespace ctamp::tamp {

std::string to_string(Status s) {
  switch (s) {
    case Status::kSolved: return "solved";
    case Status::kUnsolvable: return "unsolvable";
    case Status::kLimitReached: return "limit reached";
  }
  return "?";
}

Solution solve(const io::LoadedScene& scene, const SolverOptions& options) {
  motion::seed_motion_planning(options.seed);
  detail::Engine e(scene, options);
  return e.run();
}

}  // namespace ctamp::tamp
