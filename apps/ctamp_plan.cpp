// ctamp-plan: effort-based task and motion planning on a scene file.
// Exit codes as ctamp-task's: 0 solved, 10 unsolvable, 12 limit reached, 2 bad input.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "ctamp/execution/executor.hpp"
#include "ctamp/execution/simulated_world.hpp"
#include "ctamp/io/events.hpp"
#include "ctamp/io/scene.hpp"
#include "ctamp/io/world_builder.hpp"
#include "ctamp/tamp/solver.hpp"
#include "ctamp/viewer/plan_html.hpp"
#include "ctamp/viewer/plan_svg.hpp"

#include "solution_json.hpp"
#include "stop_on_signal.hpp"

namespace {

nlohmann::json execution_json(const ctamp::execution::ExecutionReport& rep, const ctamp::execution::Accounting& acc,
                              const ctamp::execution::SimulatedWorld& sim) {
  using nlohmann::json;
  auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  json j;
  j["outcome"] = rep.succeeded ? "succeeded" : "failed";
  j["message"] = rep.message;
  j["replans"] = rep.replans;
  j["executed_effort"] = rep.executed_effort;
  j["executed_time"] = rep.executed_time;
  j["planned_effort"] = rep.planned_effort;
  j["expected_effort"] = num(rep.expected_effort);
  j["worst_effort"] = num(rep.worst_effort);
  j["branches_taken"] = rep.branches_taken;
  j["events"] = json::array();
  for (const auto& e : rep.events)
    j["events"].push_back({{"time", e.time}, {"action", e.action}, {"kind", e.kind}, {"what", e.what}, {"x", e.x}, {"y", e.y}});
  j["replan_log"] = json::array();
  for (const auto& r : rep.replan_log)
    j["replan_log"].push_back({{"time", r.time}, {"reason", r.reason}, {"seconds", r.seconds}, {"status", r.status},
                               {"planned_effort", r.planned_effort}, {"reused_edges", r.reused_edges}});
  j["executed"] = json::array();
  for (const auto& a : rep.executed)
    j["executed"].push_back({{"name", a.name}, {"args", a.args}, {"start", a.start}, {"duration", a.duration},
                             {"effort", a.effort}, {"completed", a.completed}});
  j["faults"] = json::array();
  for (const auto& f : sim.log())
    j["faults"].push_back({{"type", ctamp::io::to_string(f.type)}, {"time", f.time}, {"what", f.what}, {"injected", f.injected}});
  for (const auto& f : sim.pending())
    j["faults"].push_back({{"type", ctamp::io::to_string(f.type)}, {"time", nullptr}, {"what", f.what}, {"injected", false}});
  j["objects_accounted_for"] = acc.ok;
  j["accounting_problems"] = acc.problems;
  return j;
}

// --out DIR: solution.json, plan.svg, plan.html, and after --execute
// execution.json, execution.svg and execution.html. A page without three.js
// is a warning: the rest is written.
void write_out_dir(const std::string& dir, const std::string& scene_path, const ctamp::io::LoadedScene& ls,
                   const ctamp::tamp::Solution& sol, const std::string& mode, const std::string& effort,
                   const ctamp::execution::ExecutionReport* report, const ctamp::execution::SimulatedWorld* sim,
                   const ctamp::execution::Accounting& accounting) {
  using namespace ctamp;
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/solution.json") << apps::solution_json(ls, sol, mode, effort).dump(2) << "\n";
  const std::string title = std::filesystem::path(scene_path).stem().string() + " (" + mode + " mode)";
  std::ofstream(dir + "/plan.svg") << viewer::plan_svg(ls, sol, title);
  viewer::PlanHtmlOptions vo;
  vo.mode = mode, vo.effort_model = effort;
  try {
    std::ofstream(dir + "/plan.html") << viewer::plan_html(ls, sol, vo);
    if (report && sim) std::ofstream(dir + "/execution.html") << viewer::execution_html(ls, *report, *sim, vo);
  } catch (const viewer::ViewerError& e) {
    std::cerr << "warning: " << e.what() << "\n";
  }
  if (report && sim) {
    std::ofstream(dir + "/execution.json") << execution_json(*report, accounting, *sim).dump(2) << "\n";
    std::ofstream(dir + "/execution.svg") << viewer::execution_svg(ls, *report, sim->truth(), title);
  }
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
  int other_routes = 0;
  app.add_option("--other-routes", other_routes,
                 "routes a drive tries past other movables where moving what is in its way does not pay")
      ->capture_default_str();
  app.add_option("--effort", effort, "time | energy")->capture_default_str();
  app.add_option("--out", out_dir, "write solution.json, plan.svg and plan.html (the 3-D viewer) here");
  app.add_option("--ktree", ktree_path, "write the KTree as Graphviz DOT here");
  bool execute = false;
  std::string faults_path, tree_path;
  double sensor_range = 0.0;
  int max_replans = 5;
  app.add_flag("--execute", execute, "plan, then execute in the simulated world with monitoring and replanning");
  bool trace = false;
  app.add_flag("--trace", trace, "print the engine's decisions (queries, branches, prunes) on stderr");
  app.add_option("--faults", faults_path, "faults file (YAML) injected by the simulated world (with --execute)");
  app.add_option("--sensor-range", sensor_range, "sensor range (m) of the simulated robot; 0: unlimited")->capture_default_str();
  app.add_option("--max-replans", max_replans, "replans allowed during execution")->capture_default_str();
  app.add_option("--tree", tree_path, "write the conditional plan (decision tree) as Graphviz DOT here");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if ((mode != "effort" && mode != "blocked-only") || (effort != "time" && effort != "energy") || time_limit <= 0 ||
      max_attempts <= 0 || other_routes < 0 || sensor_range < 0 || max_replans < 0 || (!faults_path.empty() && !execute)) {
    std::cerr << "ctamp-plan: --mode must be effort or blocked-only, --effort time or energy, limits positive;"
                 " --faults needs --execute\n";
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
  io::FaultScript script;
  if (!faults_path.empty()) {
    try {
      script = io::load_faults(faults_path);
    } catch (const std::exception& e) {
      std::cerr << e.what() << "\n";
      return 2;
    }
  }
  tamp::SolverOptions opt;
  opt.mode = mode == "effort" ? tamp::Mode::kEffort : tamp::Mode::kBlockedOnly;
  opt.effort = effort;
  opt.seed = seed;
  if (trace) {
    opt.trace = [](const std::string& line) { std::fprintf(stderr, "trace: %s\n", line.c_str()); };
    const robot::SelfCollisionProof p = ls.model->self_collision_proof();
    std::fprintf(stderr, "trace: robot %s: %zu link pairs never collide, %s in %.2f s%s%s\n", ls.model->name().c_str(),
                 p.pairs, p.from_cache ? "read from the cache" : "proven", p.seconds,
                 p.cache_file.empty() ? " (no cache folder)" : " (", p.cache_file.empty() ? "" : (p.cache_file + ")").c_str());
  }
  opt.time_limit = time_limit;
  opt.max_attempts = max_attempts;
  opt.other_routes = other_routes;
  const ctamp::apps::StopOnSignal stop_on_signal(opt.stop);
  tamp::Solution sol;
  execution::ConditionalPlan conditional;
  execution::ExecutionReport report;
  std::unique_ptr<execution::SimulatedWorld> sim;
  try {
    if (execute) {
      execution::SimulationOptions so;
      so.seed = seed;
      if (!out_dir.empty()) so.record_period = 0.1;  // for execution.html
      if (sensor_range > 0) so.sensor_range = sensor_range;
      else if (script.sensor_range) so.sensor_range = *script.sensor_range;
      sim = std::make_unique<execution::SimulatedWorld>(ls, script.faults, so);
      execution::ExecutionOptions eo;
      eo.solver = opt;
      eo.max_attempts = max_replans;
      report = execution::execute(ls, *sim, eo);
      conditional = report.first_plan;
      sol = conditional.branches.empty() ? tamp::Solution{} : conditional.branches[0].plan;
    } else if (!ls.scene.contingencies.empty() || !tree_path.empty()) {
      conditional = execution::plan_conditional(ls, execution::initial_state(ls), opt);
      sol = conditional.branches[0].plan;
    } else {
      sol = tamp::solve(ls, opt);
    }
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
  if (conditional.branches.size() > 1 || !ls.scene.contingencies.empty()) {
    std::printf("conditional plan: %zu branches, expected effort %.2f, worst %.2f, %d contingencies uncovered\n",
                conditional.branches.size(), conditional.expected_effort(), conditional.worst_effort(),
                conditional.uncovered());
    for (const auto& b : conditional.branches) {
      if (b.parent < 0) continue;
      std::printf("  branch %d (from %d): if %s: %zu actions, %s, effort %.2f%s%s\n", b.id, b.parent, b.condition.c_str(),
                  b.plan.actions.size(), tamp::to_string(b.plan.status).c_str(), b.plan.total_effort,
                  b.plan.message.empty() ? "" : ": ", b.plan.message.c_str());
    }
  }
  if (!tree_path.empty()) std::ofstream(tree_path) << conditional.to_dot();
  execution::Accounting accounting;
  if (execute) {
    accounting = execution::account(report.belief, sim->truth(), report.ever_seen);
    std::printf("\nexecution:\n%-8s %-6s %-13s %s\n", "time_s", "action", "kind", "event");
    for (const auto& e : report.events) std::printf("%-8.2f %-6zu %-13s %s\n", e.time, e.action, e.kind.c_str(), e.what.c_str());
    std::printf("%s: %s; executed effort %.2f (first plan %.2f), %d replans, %zu branches taken, objects accounted for: %s\n",
                report.succeeded ? "succeeded" : "failed", report.message.c_str(), report.executed_effort,
                report.planned_effort, report.replans, report.branches_taken.size(), accounting.ok ? "yes" : "NO");
    for (const auto& p : accounting.problems) std::printf("  %s\n", p.c_str());
  }
  if (!out_dir.empty()) {
    write_out_dir(out_dir, scene_path, ls, sol, mode, effort, execute ? &report : nullptr, sim.get(), accounting);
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
  if (execute && sol.status == tamp::Status::kSolved) {
    if (report.succeeded) return 0;
    // A replan that proved the task unsolvable, or attempts and time exhausted.
    return report.message.find("unsolvable") != std::string::npos ? 10 : 12;
  }
  switch (sol.status) {
    case tamp::Status::kSolved: return 0;
    case tamp::Status::kUnsolvable: return 10;
    case tamp::Status::kLimitReached: return 12;
  }
  return 12;
}
