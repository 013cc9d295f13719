// ctamp-plan: effort-based task and motion planning on a scene file.
// Exit codes as ctamp-task's: 0 solved, 10 unsolvable, 12 limit reached, 2 bad input.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "ctamp/io/scene.hpp"
#include "ctamp/io/world_builder.hpp"
#include "ctamp/tamp/solver.hpp"

namespace {
ctamp::Termination* g_stop = nullptr;
extern "C" void on_signal(int) {
  if (g_stop) g_stop->request_stop();
}

// A top-down picture: static objects grey, movable ones orange (dashed where
// they started when moved), the base path of each action in its own colour.
void write_svg(const std::string& path, const ctamp::io::LoadedScene& ls, const ctamp::tamp::Solution& sol) {
  const auto& sc = ls.scene;
  const double scale = 60.0, w = (sc.x_max - sc.x_min) * scale, h = (sc.y_max - sc.y_min) * scale;
  auto X = [&](double x) { return (x - sc.x_min) * scale; };
  auto Y = [&](double y) { return (sc.y_max - y) * scale; };
  std::ofstream out(path);
  out << "<svg xmlns='http://www.w3.org/2000/svg' width='" << w << "' height='" << h << "' viewBox='0 0 " << w << " " << h
      << "'>\n<rect width='100%' height='100%' fill='white' stroke='black'/>\n";
  auto draw = [&](const ctamp::io::SceneObject& o, const ctamp::geometry::Isometry& pose, const char* fill,
                  const char* extra) {
    const Eigen::Vector3d he = o.shape.half_extents();
    const double yaw = std::atan2(pose.linear()(1, 0), pose.linear()(0, 0)) * 180.0 / M_PI;
    out << "<rect x='" << -he.x() * scale << "' y='" << -he.y() * scale << "' width='" << 2 * he.x() * scale
        << "' height='" << 2 * he.y() * scale << "' fill='" << fill << "' " << extra << " transform='translate("
        << X(pose.translation().x()) << "," << Y(pose.translation().y()) << ") rotate(" << -yaw << ")'/>\n";
  };
  for (const auto& o : sc.objects) draw(o, o.pose, o.movable ? "#f5a623" : "#888888", o.movable && std::count(sol.moved_objects.begin(), sol.moved_objects.end(), o.name) ? "fill-opacity='0.3' stroke='#f5a623' stroke-dasharray='4'" : "");
  for (const auto& a : sol.actions) {
    if (a.name == "place") {
      if (const auto* o = sc.find_object(a.object)) draw(*o, a.object_pose, "#f5a623", "stroke='black'");
    }
  }
  const char* colours[] = {"#1f77b4", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#17becf"};
  int k = 0;
  for (const auto& a : sol.actions) {
    if (a.name != "move-base" || a.path.empty()) continue;
    out << "<polyline fill='none' stroke-width='3' stroke='" << colours[k++ % 7] << "' points='";
    for (const auto& q : a.path) out << X(q[0]) << "," << Y(q[1]) << " ";
    out << "'/>\n";
  }
  for (const auto& l : sc.locations) {
    if (l.base) {
      out << "<circle cx='" << X(l.base->x) << "' cy='" << Y(l.base->y) << "' r='6' fill='black'/><text x='"
          << X(l.base->x) + 8 << "' y='" << Y(l.base->y) - 8 << "' font-size='14'>" << l.name << "</text>\n";
    }
  }
  out << "</svg>\n";
}

}  // namespace

int main(int argc, char** argv) {
  using namespace ctamp;
  CLI::App app{"ctamp-plan: effort-based conditional task and motion planning on a scene"};
  std::string scene_path, mode = "effort", effort = "time", out_dir, ktree_path;
  std::uint64_t seed = 1;
  double time_limit = 60;
  int max_attempts = 200;
  app.add_option("SCENE", scene_path, "scene file (YAML)")->required();
  app.add_option("--mode", mode, "effort | blocked-only")->capture_default_str();
  app.add_option("--seed", seed, "seed of every random choice")->capture_default_str();
  app.add_option("--time-limit", time_limit, "wall-clock budget (s)")->capture_default_str();
  app.add_option("--max-attempts", max_attempts, "motion queries allowed")->capture_default_str();
  app.add_option("--effort", effort, "time | energy")->capture_default_str();
  app.add_option("--out", out_dir, "write solution.json and plan.svg here");
  app.add_option("--ktree", ktree_path, "write the KTree as Graphviz DOT here");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if ((mode != "effort" && mode != "blocked-only") || (effort != "time" && effort != "energy") || time_limit <= 0 ||
      max_attempts <= 0) {
    std::cerr << "ctamp-plan: --mode must be effort or blocked-only, --effort time or energy, limits positive\n";
    return 2;
  }
  io::LoadedScene ls;
  try {
    ls = io::build_scene(io::load_scene(scene_path));
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
  for (const auto& w : ls.warnings) std::cerr << "warning: " << w << "\n";
  tamp::SolverOptions opt;
  opt.mode = mode == "effort" ? tamp::Mode::kEffort : tamp::Mode::kBlockedOnly;
  opt.effort = effort;
  opt.seed = seed;
  opt.time_limit = time_limit;
  opt.max_attempts = max_attempts;
  g_stop = &opt.stop;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  tamp::Solution sol;
  try {
    sol = tamp::solve(ls, opt);
  } catch (const std::exception& e) {
    std::cerr << "ctamp-plan: " << e.what() << "\n";
    return 2;
  }
  if (sol.status == tamp::Status::kSolved) {
    std::printf("%-4s %-10s %-40s %10s %12s\n", "#", "action", "arguments", "duration_s", "cumulative");
    double cum = 0;
    int i = 0;
    for (const auto& a : sol.actions) {
      cum += a.effort;
      std::string args;
      for (const auto& s : a.args) args += (args.empty() ? "" : " ") + s;
      std::printf("%-4d %-10s %-40s %10.2f %12.2f\n", ++i, a.name.c_str(), args.c_str(), a.duration, cum);
    }
  }
  std::string moved;
  for (const auto& m : sol.moved_objects) moved += (moved.empty() ? "" : ",") + m;
  std::printf("%s: total effort %.2f (%s), %zu actions, moved [%s], %d task / %d motion queries, %d KTree nodes, %.2f s\n",
              tamp::to_string(sol.status).c_str(), sol.total_effort, effort.c_str(), sol.actions.size(), moved.c_str(),
              sol.stats.task_planner_calls, sol.stats.motion_queries, sol.stats.ktree_nodes, sol.stats.total_seconds);
  if (!sol.message.empty()) std::printf("%s\n", sol.message.c_str());
  if (!out_dir.empty()) {
    std::filesystem::create_directories(out_dir);
    nlohmann::json j;
    j["status"] = tamp::to_string(sol.status);
    j["total_effort"] = sol.status == tamp::Status::kSolved ? nlohmann::json(sol.total_effort) : nlohmann::json(nullptr);
    j["effort_model"] = effort;
    j["mode"] = mode;
    j["message"] = sol.message;
    j["moved_objects"] = sol.moved_objects;
    j["actions"] = nlohmann::json::array();
    for (const auto& a : sol.actions) {
      nlohmann::json ja{{"name", a.name}, {"args", a.args}, {"duration", a.duration}, {"effort", a.effort}};
      if (!a.object.empty()) ja["object"] = a.object;
      nlohmann::json path = nlohmann::json::array();
      for (const auto& q : a.path) path.push_back(std::vector<double>(q.data(), q.data() + q.size()));
      ja["path"] = path;
      j["actions"].push_back(ja);
    }
    j["stats"] = {{"task_planner_calls", sol.stats.task_planner_calls}, {"motion_queries", sol.stats.motion_queries},
                  {"lazy_queries", sol.stats.lazy_queries}, {"collision_checks", sol.stats.collision_checks},
                  {"ktree_nodes", sol.stats.ktree_nodes}, {"branches_pruned", sol.stats.branches_pruned},
                  {"task_seconds", sol.stats.task_seconds}, {"motion_seconds", sol.stats.motion_seconds},
                  {"total_seconds", sol.stats.total_seconds}};
    std::ofstream(out_dir + "/solution.json") << j.dump(2) << "\n";
    write_svg(out_dir + "/plan.svg", ls, sol);
  }
  if (!ktree_path.empty()) {
    std::ofstream dot(ktree_path);
    dot << "digraph ktree {\n  node [shape=box];\n";
    for (const auto& n : sol.ktree) {
      dot << "  n" << n.id << " [label=\"" << n.label << "\\ncost " << n.cost << "\"" << (n.on_solution ? " color=red" : "") << "];\n";
      for (int p : n.parents) dot << "  n" << p << " -> n" << n.id << " [label=\"" << n.edge << "\"];\n";
    }
    dot << "}\n";
  }
  switch (sol.status) {
    case tamp::Status::kSolved: return 0;
    case tamp::Status::kUnsolvable: return 10;
    case tamp::Status::kLimitReached: return 12;
  }
  return 12;
}
