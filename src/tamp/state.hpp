#pragma once
// The state a branch of the KTree reaches and the branch itself: what the
// engine's refinements (src/tamp/) hand each other and the root search keeps.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "ctamp/tamp/goal.hpp"
#include "ctamp/tamp/ktree.hpp"
#include "ctamp/tamp/skill.hpp"
#include "ctamp/tamp/solver.hpp"

namespace ctamp::tamp::detail {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

// Adds the objects of `more` not yet in `moved`, in order: an object slid
// twice, or moved on two branches of the plan, is one moved object.
inline void add_moved(std::vector<std::string>& moved, const std::vector<std::string>& more) {
  for (const auto& o : more)
    if (std::find(moved.begin(), moved.end(), o) == moved.end()) moved.push_back(o);
}

struct State : WorldState {
  State() = default;
  State(WorldState w, int node) : WorldState(std::move(w)), export_node(node) {}
  int export_node = -1;  // the exported KTree node (Solution::ktree) that reached it
  // A root-plan step left half done (a drive whose way a move aside was
  // cleared in, each move a KTree edge): the objects moved so far on the
  // branch, and which step it is (the root search's count of its motion
  // queries). Not part of the key: equal states are one node however reached.
  int relocations = 0;
  int step = -1;  // -1: none in progress
};

// The goal's view of a state.
inline GoalCheckState check_state(const WorldState& s) { return {s.q[0], s.q[1], s.poses, s.held, s.facts}; }

// What identifies a state as a KTree node: base pose, arm, object poses and
// the held object, to a tenth of a millimetre / milliradian.
std::string state_key(const State& s);

struct Branch {
  double cost = kInf;
  std::vector<SolvedAction> actions;
  State end;
  std::vector<std::string> moved;
  int node = -1;
  // With cost inf: of what kind the failure is (kProven: no refinement
  // exists, e.g. the floor grid proves no way among the fixed objects).
  FailureReason failure = FailureReason::kSampling;
};

// The state's geometric facts as the solution reports them.
inline FinalState final_state_of(const State& s) {
  FinalState f;
  f.x = s.q[0], f.y = s.q[1], f.yaw = s.q[2];
  f.q = s.q;
  f.held = s.held;
  f.facts.assign(s.facts.begin(), s.facts.end());
  for (const auto& [name, pose] : s.poses) {
    const Eigen::Vector3d p = pose.translation();
    f.objects[name] = {p.x(), p.y(), p.z(), std::atan2(pose.linear()(1, 0), pose.linear()(0, 0))};
  }
  return f;
}

}  // namespace ctamp::tamp::detail
