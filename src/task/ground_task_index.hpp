#pragma once
// The fact index GroundTask shares between the grounder that fills it and the
// views that read it.
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "ctamp/task/task.hpp"

namespace ctamp::task {

struct VecHash {
  std::size_t operator()(const std::vector<int>& v) const noexcept {
    std::size_t h = 0x9e3779b97f4a7c15ull ^ v.size();
    for (int x : v) h = (h ^ static_cast<std::size_t>(x)) * 0x100000001b3ull + (h >> 29);
    return h;
  }
};

struct GroundTask::Index {
  std::unordered_map<std::vector<int>, FactId, VecHash> fact_ids;  // [pred, args...]
  std::unordered_set<std::vector<int>, VecHash> statics;           // [pred, args...]
};

}  // namespace ctamp::task
