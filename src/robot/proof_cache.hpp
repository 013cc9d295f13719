#pragma once
// Internal to src/robot: the never-colliding link pairs of a model kept on
// disk between runs, keyed by a fingerprint of everything the proof reads
// (links, collision bodies, joints, limits) and of the proof's parameters.

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace ctamp::robot {

class RobotModel;

namespace detail {

/// 64-bit FNV-1a of the model's kinematics and collision geometry and of
/// `parameters` (the proof's constants), as 16 hex digits.
std::string model_fingerprint(const RobotModel& m, const std::string& parameters);

/// The cache folder: $CTAMP_CACHE_DIR, else $XDG_CACHE_HOME/ctamp, else
/// $HOME/.cache/ctamp; empty (no cache) when CTAMP_CACHE_DIR is set empty or
/// none of them is known.
std::string cache_dir();

/// The pairs stored for `fingerprint`, as link indices of `m`, or nothing when
/// there is no such file or it is not exactly what store_pairs writes for
/// this model (a stale or damaged file is recomputed, never trusted).
std::optional<std::vector<std::pair<int, int>>> load_pairs(const std::string& file, const std::string& fingerprint,
                                                           const RobotModel& m);

/// Writes the pairs by link name (to a temporary file, then renamed, so that
/// two processes never see half a file). Returns false when it cannot.
bool store_pairs(const std::string& file, const std::string& fingerprint, const RobotModel& m,
                 const std::vector<std::pair<int, int>>& pairs);

}  // namespace detail
}  // namespace ctamp::robot
