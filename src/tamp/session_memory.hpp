#pragma once
// What a Session (tamp/session.hpp) keeps of its solves for the next one: the
// root search's KTree with the branches on its edges, and the answers to the
// motion queries asked.
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "ctamp/motion/robot_motion.hpp"
#include "ctamp/tamp/ktree.hpp"
#include "ctamp/task/task.hpp"
#include "state.hpp"

namespace ctamp::tamp::detail {

// The motion queries a session has answered, by a fingerprint of the query
// and of the motion layer's world: the effort search after the baseline asks
// most of the baseline's queries again (all 79 on the cluttered table), and a
// replan those of the plan it replaces that its event did not change.
// Also the task planner's groundings (Engine::task_view), by domain, object
// set and static facts: a replan's symbolic problems are those of the solve
// before.
struct QueryCache {
  std::unordered_map<std::uint64_t, motion::RobotMotionResult> results;
  // The answers again (their keys in `results`), by the query and motion
  // layer without the world's objects, with those objects (sorted prints): a
  // world that only has more objects (a new obstacle seen, a contingency's
  // object) takes an answer whose path they leave clear, and every proof
  // that no path exists.
  struct Kept {
    std::vector<std::uint64_t> objects;
    std::uint64_t key;
  };
  std::unordered_map<std::uint64_t, std::vector<Kept>> by_layer;
  std::map<std::string, std::shared_ptr<const task::GroundTask>> groundings;
  // Motions the swept check found clear, by their path and world: the effort
  // search's plan shares most of its motions with the baseline's.
  std::unordered_set<std::uint64_t> swept_clear;
  // The clear paths that replaced grazing ones, by the same key: a motion
  // met again (the effort search answers from the baseline's queries) takes
  // the same mended path instead of a new random one.
  std::unordered_map<std::uint64_t, motion::RobotMotionResult> reswept;
};

// The root search's KTree, the branch refined on each of its edges (by
// Refinement::tag) and the KTree nodes exported so far (Solution::ktree,
// which State::export_node indexes).
struct Memory {
  KTree<State> tree;
  std::vector<Branch> done;
  std::vector<KTreeNode> exported;
  // The motion queries of each root-plan step left half done (State::step).
  std::vector<int> step_queries;
};

}  // namespace ctamp::tamp::detail
