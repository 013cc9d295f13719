#pragma once
/// A planning session over one task: the KTree of every solve it ran, with
/// the refinement on each edge. A solve after the first, from a state
/// observed after an unexpected event (the scene rebased on what is now
/// seen: an object dropped, a new obstacle), adds that state to the tree and
/// runs Traverse from it; where the search meets a state explored before,
/// an edge refined there is taken as it is once its motions are checked
/// against the world as now seen (tamp::plan_conflict), instead of being
/// planned anew (Castaman et al., Fig. 2). tamp::solve is one solve of a
/// fresh session.
///
/// The solves of a session should share the options that shape refinements
/// (mode, effort, slides, skills): a tree is kept per mode and effort.

#include <memory>

#include "ctamp/tamp/solver.hpp"

namespace ctamp::tamp {

class Session {
 public:
  Session();
  ~Session();
  Session(Session&&) noexcept;
  Session& operator=(Session&&) noexcept;

  /// Solves `scene`'s task from its start (q_start, the objects' poses,
  /// options.held_object) over the tree of the solves before, as tamp::solve
  /// does. Solution::stats.reused_edges counts the edges taken from earlier
  /// solves; Solution::ktree holds every solve's nodes.
  Solution solve(const io::LoadedScene& scene, const SolverOptions& options);

  /// States the session's trees hold, over every mode.
  int nodes() const;

 private:
  struct Trees;
  std::unique_ptr<Trees> trees_;
};

}  // namespace ctamp::tamp
