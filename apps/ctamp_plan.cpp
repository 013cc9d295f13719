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

// The command line.
struct Args {
  std::string scene_path, mode = "effort", effort = "time", out_dir, ktree_path, faults_path, tree_path;
  std::uint64_t seed = 1;
  double time_limit = 60, sensor_range = 0.0;
  int max_attempts = 200, other_routes = 0, max_replans = 5;
  bool crossing_routes = true, execute = false, trace = false;
};

// -1 when the arguments are good, else the exit code (0 for --help, 2 for bad input).
int parse_args(int argc, char** argv, Args& a) {
  CLI::App app{"ctamp-plan: effort-based conditional task and motion planning on a scene"};
  app.add_option("SCENE", a.scene_path, "scene file (YAML)")->required();
  app.add_option("--mode", a.mode, "effort | blocked-only")->capture_default_str();
  app.add_option("--seed", a.seed, "seed of every random choice")->capture_default_str();
  app.add_option("--time-limit", a.time_limit, "wall-clock budget (s)")->capture_default_str();
  app.add_option("--max-attempts", a.max_attempts, "motion queries allowed")->capture_default_str();
  app.add_option("--other-routes", a.other_routes,
                 "routes a drive tries past other movables where moving what is in its way does not pay")
      ->capture_default_str();
  app.add_flag("!--no-crossing-routes", a.crossing_routes,
               "drives try no cheapest route through the movables besides the lazy query's");
  app.add_option("--effort", a.effort, "time | energy")->capture_default_str();
  app.add_option("--out", a.out_dir, "write solution.json, plan.svg and plan.html (the 3-D viewer) here");
  app.add_option("--ktree", a.ktree_path, "write the KTree as Graphviz DOT here");
  app.add_flag("--execute", a.execute, "plan, then execute in the simulated world with monitoring and replanning");
  app.add_flag("--trace", a.trace, "print the engine's decisions (queries, branches, prunes) on stderr");
  app.add_option("--faults", a.faults_path, "faults file (YAML) injected by the simulated world (with --execute)");
  app.add_option("--sensor-range", a.sensor_range, "sensor range (m) of the simulated robot; 0: unlimited")
      ->capture_default_str();
  app.add_option("--max-replans", a.max_replans, "replans allowed during execution")->capture_default_str();
  app.add_option("--tree", a.tree_path, "write the conditional plan (decision tree) as Graphviz DOT here");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if ((a.mode != "effort" && a.mode != "blocked-only") || (a.effort != "time" && a.effort != "energy") ||
      a.time_limit <= 0 || a.max_attempts <= 0 || a.other_routes < 0 || a.sensor_range < 0 || a.max_replans < 0 ||
      (!a.faults_path.empty() && !a.execute)) {
    std::cerr << "ctamp-plan: --mode must be effort or blocked-only, --effort time or energy, limits positive;"
                 " --faults needs --execute\n";
    return 2;
  }
  return -1;
}

ctamp::tamp::SolverOptions solver_options(const Args& a, const ctamp::io::LoadedScene& ls) {
  using namespace ctamp;
  tamp::SolverOptions opt;
  opt.mode = a.mode == "effort" ? tamp::Mode::kEffort : tamp::Mode::kBlockedOnly;
  opt.effort = a.effort;
  opt.seed = a.seed;
  if (a.trace) {
    opt.trace = [](const std::string& line) { std::fprintf(stderr, "trace: %s\n", line.c_str()); };
    const robot::SelfCollisionProof p = ls.model->self_collision_proof();
    std::fprintf(stderr, "trace: robot %s: %zu link pairs never collide, %s in %.2f s%s%s\n", ls.model->name().c_str(),
                 p.pairs, p.from_cache ? "read from the cache" : "proven", p.seconds,
                 p.cache_file.empty() ? " (no cache folder)" : " (", p.cache_file.empty() ? "" : (p.cache_file + ")").c_str());
  }
  opt.time_limit = a.time_limit;
  opt.max_attempts = a.max_attempts;
  opt.other_routes = a.other_routes;
  opt.crossing_routes = a.crossing_routes;
  return opt;
}

// What a run produced: the plan, the conditional plan it belongs to, and
// after --execute the report and the simulated world.
struct Outcome {
  ctamp::tamp::Solution sol;
  ctamp::execution::ConditionalPlan conditional;
  ctamp::execution::ExecutionReport report;
  std::unique_ptr<ctamp::execution::SimulatedWorld> sim;
};

void run(const Args& a, const ctamp::io::LoadedScene& ls, const ctamp::io::FaultScript& script,
         const ctamp::tamp::SolverOptions& opt, Outcome& o) {
  using namespace ctamp;
  if (a.execute) {
    execution::SimulationOptions so;
    so.seed = a.seed;
    if (!a.out_dir.empty()) so.record_period = 0.1;  // for execution.html
    if (a.sensor_range > 0) so.sensor_range = a.sensor_range;
    else if (script.sensor_range) so.sensor_range = *script.sensor_range;
    o.sim = std::make_unique<execution::SimulatedWorld>(ls, script.faults, so);
    execution::ExecutionOptions eo;
    eo.solver = opt;
    eo.max_attempts = a.max_replans;
    o.report = execution::execute(ls, *o.sim, eo);
    o.conditional = o.report.first_plan;
    o.sol = o.conditional.branches.empty() ? tamp::Solution{} : o.conditional.branches[0].plan;
  } else if (!ls.scene.contingencies.empty() || !a.tree_path.empty()) {
    o.conditional = execution::plan_conditional(ls, execution::initial_state(ls), opt);
    o.sol = o.conditional.branches[0].plan;
  } else {
    o.sol = tamp::solve(ls, opt);
  }
}

void print_plan(const ctamp::tamp::Solution& sol, const std::string& effort) {
  using namespace ctamp;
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
}

void print_conditional(const ctamp::execution::ConditionalPlan& conditional) {
  std::printf("conditional plan: %zu branches, expected effort %.2f, worst %.2f, %d contingencies uncovered\n",
              conditional.branches.size(), conditional.expected_effort(), conditional.worst_effort(),
              conditional.uncovered());
  for (const auto& b : conditional.branches) {
    if (b.parent < 0) continue;
    std::printf("  branch %d (from %d): if %s: %zu actions, %s, effort %.2f%s%s\n", b.id, b.parent, b.condition.c_str(),
                b.plan.actions.size(), ctamp::tamp::to_string(b.plan.status).c_str(), b.plan.total_effort,
                b.plan.message.empty() ? "" : ": ", b.plan.message.c_str());
  }
}

void print_execution(const ctamp::execution::ExecutionReport& report, const ctamp::execution::Accounting& accounting) {
  std::printf("\nexecution:\n%-8s %-6s %-13s %s\n", "time_s", "action", "kind", "event");
  for (const auto& e : report.events) std::printf("%-8.2f %-6zu %-13s %s\n", e.time, e.action, e.kind.c_str(), e.what.c_str());
  std::printf("%s: %s; executed effort %.2f (first plan %.2f), %d replans, %zu branches taken, objects accounted for: %s\n",
              report.succeeded ? "succeeded" : "failed", report.message.c_str(), report.executed_effort,
              report.planned_effort, report.replans, report.branches_taken.size(), accounting.ok ? "yes" : "NO");
  for (const auto& p : accounting.problems) std::printf("  %s\n", p.c_str());
}

void write_ktree_dot(const std::string& path, const ctamp::tamp::Solution& sol) {
  std::ofstream dot(path);
  dot << "digraph ktree {\n  node [shape=box];\n";
  for (const auto& n : sol.ktree) {
    dot << "  n" << n.id << " [label=\"" << n.label << "\\ncost " << n.cost << "\"" << (n.on_solution ? " color=red" : "") << "];\n";
    for (int p : n.parents) dot << "  n" << p << " -> n" << n.id << " [label=\"" << n.edge << "\"];\n";
  }
  dot << "}\n";
}

int exit_code(const Args& a, const Outcome& o) {
  using ctamp::tamp::Status;
  if (a.execute && o.sol.status == Status::kSolved) {
    if (o.report.succeeded) return 0;
    // A replan that proved the task unsolvable, or attempts and time exhausted.
    return o.report.message.find("unsolvable") != std::string::npos ? 10 : 12;
  }
  switch (o.sol.status) {
    case Status::kSolved: return 0;
    case Status::kUnsolvable: return 10;
    case Status::kLimitReached: return 12;
  }
  return 12;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace ctamp;
  Args a;
  if (const int code = parse_args(argc, argv, a); code >= 0) return code;
  io::LoadedScene ls;
  io::FaultScript script;
  try {
    ls = io::build_scene(io::load_scene(a.scene_path));
    for (const auto& w : ls.warnings) std::cerr << "warning: " << w << "\n";
    if (!a.faults_path.empty()) script = io::load_faults(a.faults_path);
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
  tamp::SolverOptions opt = solver_options(a, ls);
  const ctamp::apps::StopOnSignal stop_on_signal(opt.stop);
  Outcome o;
  try {
    run(a, ls, script, opt, o);
  } catch (const std::exception& e) {
    std::cerr << "ctamp-plan: " << e.what() << "\n";
    return 2;
  }
  print_plan(o.sol, a.effort);
  if (o.conditional.branches.size() > 1 || !ls.scene.contingencies.empty()) print_conditional(o.conditional);
  if (!a.tree_path.empty()) std::ofstream(a.tree_path) << o.conditional.to_dot();
  execution::Accounting accounting;
  if (a.execute) {
    accounting = execution::account(o.report.belief, o.sim->truth(), o.report.ever_seen);
    print_execution(o.report, accounting);
  }
  if (!a.out_dir.empty()) {
    write_out_dir(a.out_dir, a.scene_path, ls, o.sol, a.mode, a.effort, a.execute ? &o.report : nullptr, o.sim.get(),
                  accounting);
  }
  if (!a.ktree_path.empty()) write_ktree_dot(a.ktree_path, o.sol);
  return exit_code(a, o);
}
