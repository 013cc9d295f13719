#include "proof_cache.hpp"

#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "ctamp/geometry/fingerprint.hpp"
#include "ctamp/robot/robot_model.hpp"

namespace ctamp::robot::detail {

namespace {

constexpr const char* kHeader = "ctamp never-colliding link pairs v1";

using geometry::Fingerprint;

}  // namespace

std::string model_fingerprint(const RobotModel& m, const std::string& parameters) {
  Fingerprint h;
  h.text(kHeader);
  h.text(parameters);
  for (const Link& l : m.links()) {
    h.text(l.name);
    h.number(l.parent_joint);
    for (const auto& [s, at] : l.collisions) h.shape(s), h.pose(at);
  }
  for (const Joint& j : m.joints()) {
    h.text(j.name);
    h.number(static_cast<int>(j.type)), h.number(j.parent_link), h.number(j.child_link);
    h.pose(j.origin);
    for (int i = 0; i < 3; ++i) h.number(j.axis[i]);
    for (double v : j.lower) h.number(v);
    for (double v : j.upper) h.number(v);
    h.number(j.mimic_of), h.number(j.mimic_multiplier), h.number(j.mimic_offset);
  }
  return h.hex();
}

std::string cache_dir() {
  if (const char* d = std::getenv("CTAMP_CACHE_DIR")) return d;
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return std::string(x) + "/ctamp";
  if (const char* home = std::getenv("HOME"); home && *home) return std::string(home) + "/.cache/ctamp";
  return "";
}

std::optional<std::vector<std::pair<int, int>>> load_pairs(const std::string& file, const std::string& fingerprint,
                                                           const RobotModel& m) {
  std::ifstream in(file);
  if (!in) return std::nullopt;
  std::string header, key;
  if (!std::getline(in, header) || header != kHeader || !std::getline(in, key) || key != fingerprint) return std::nullopt;
  std::vector<std::pair<int, int>> pairs;
  std::string line;
  while (std::getline(in, line)) {
    if (line == "end") return pairs;
    std::istringstream ls(line);
    std::string a, b, rest;
    if (!(ls >> a >> b) || (ls >> rest)) return std::nullopt;
    const int ia = m.link_index(a), ib = m.link_index(b);
    if (ia < 0 || ib < 0) return std::nullopt;
    pairs.emplace_back(ia, ib);
  }
  return std::nullopt;  // no "end": cut short
}

bool store_pairs(const std::string& file, const std::string& fingerprint, const RobotModel& m,
                 const std::vector<std::pair<int, int>>& pairs) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(fs::path(file).parent_path(), ec);
  const std::string tmp = file + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(tmp);
    if (!out) return false;
    out << kHeader << '\n' << fingerprint << '\n';
    for (const auto& [a, b] : pairs) out << m.links()[a].name << ' ' << m.links()[b].name << '\n';
    out << "end\n";
    if (!out.flush()) return false;
  }
  fs::rename(tmp, file, ec);
  if (ec) fs::remove(tmp, ec);
  return !ec;
}

}  // namespace ctamp::robot::detail
