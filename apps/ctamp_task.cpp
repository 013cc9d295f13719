// ctamp-task: the embedded FF-style task planner on a PDDL domain and problem.
// Exit codes: 0 plan found, 10 proven unsolvable, 12 limit reached, 2 bad input.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "ctamp/pddl/parser.hpp"
#include "ctamp/pddl/validator.hpp"
#include "ctamp/task/search.hpp"

#include "stop_on_signal.hpp"

namespace {

std::string fmt_number(double v) {
  char buf[64];
  if (std::floor(v) == v && std::fabs(v) < 1e15) {
    std::snprintf(buf, sizeof buf, "%.0f", v);
  } else {
    std::snprintf(buf, sizeof buf, "%.6g", v);
  }
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace ctamp;
  CLI::App app{"ctamp-task: FF-style task planner (EHC + helpful actions, GBFS, weighted A*, anytime, A*)"};
  std::string domain_path, problem_path, plan_file, search_name = "ff", heuristic_name, cost_mode_name = "auto";
  double weight = 5.0, time_limit = 0.0;
  std::uint64_t max_expansions = 0;
  double max_memory_mb = 4096;
  bool validate = false, quiet = false, no_landmarks = false, no_goal_agenda = false, ehc_generation_order = false;
  app.add_option("DOMAIN", domain_path, "PDDL domain file")->required();
  app.add_option("PROBLEM", problem_path, "PDDL problem file")->required();
  app.add_option("--search", search_name, "ff | gbfs | wastar | anytime | astar")->capture_default_str();
  app.add_option("--heuristic", heuristic_name, "ff | add | max | lmcut | blind (default: ff; lmcut for astar)");
  app.add_option("--weight", weight, "heuristic weight for wastar and the FF fallback")->capture_default_str();
  app.add_option("--time-limit", time_limit, "wall-clock limit in seconds (0 = none)")->capture_default_str();
  app.add_option("--max-expansions", max_expansions, "expansion limit (0 = none)");
  app.add_option("--max-memory-mb", max_memory_mb, "search memory limit in MiB")->capture_default_str();
  app.add_option("--plan-file", plan_file, "also write the plan to this file");
  app.add_flag("--validate", validate, "check the plan with the lifted validator before printing it");
  app.add_flag("--quiet", quiet, "print only the plan and the cost");
  app.add_flag("--no-landmarks", no_landmarks, "greedy best-first search without the landmark-count queues");
  app.add_flag("--no-goal-agenda", no_goal_agenda, "enforced hill-climbing on the whole goal at once (no FF goal agenda)");
  app.add_flag("--ehc-generation-order", ehc_generation_order,
               "enforced hill-climbing expands each depth in generation order, as FF (default: lowest h first)");
  app.add_option("--costs", cost_mode_name,
                 "auto | unit | costs: guide and count by action costs or by plan length (auto: costs for "
                 "wastar, anytime and astar on tasks with costs)")
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }

  task::SearchOptions opt;
  try {
    opt.algorithm = task::parse_search_algorithm(search_name);
    if (heuristic_name.empty()) heuristic_name = opt.algorithm == task::SearchAlgorithm::kAStar ? "lmcut" : "ff";
    opt.heuristic = task::parse_heuristic(heuristic_name);
  } catch (const std::invalid_argument& e) {
    std::cerr << "ctamp-task: " << e.what() << "\n";
    return 2;
  }
  if (!(weight >= 1.0) || !(time_limit >= 0.0) || !(max_memory_mb > 0)) {
    std::cerr << "ctamp-task: --weight must be >= 1, --time-limit >= 0 and --max-memory-mb > 0\n";
    return 2;
  }
  opt.weight = weight;
  opt.landmarks = !no_landmarks;
  opt.goal_agenda = !no_goal_agenda;
  opt.ehc_layer_order = !ehc_generation_order;
  if (cost_mode_name == "unit") {
    opt.cost_mode = task::SearchOptions::CostMode::kUnit;
  } else if (cost_mode_name == "costs") {
    opt.cost_mode = task::SearchOptions::CostMode::kCosts;
  } else if (cost_mode_name != "auto") {
    std::cerr << "ctamp-task: unknown --costs '" << cost_mode_name << "' (expected auto, unit or costs)\n";
    return 2;
  }
  opt.termination.set_time_limit(time_limit);
  opt.termination.set_max_expansions(max_expansions);
  opt.max_memory_bytes = static_cast<std::size_t>(max_memory_mb * 1024 * 1024);
  const ctamp::apps::StopOnSignal stop_on_signal(opt.termination);

  const auto t0 = std::chrono::steady_clock::now();
  pddl::Domain domain;
  pddl::Problem problem;
  std::shared_ptr<const task::GroundTask> task;
  try {
    domain = pddl::parse_domain_file(domain_path);
    problem = pddl::parse_problem_file(domain, problem_path);
    task::GroundingOptions gopt;
    gopt.termination = opt.termination;  // --time-limit and SIGINT bound the grounding too
    task = task::GroundTask::ground(domain, problem, gopt);
  } catch (const pddl::ParseError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const task::GroundingStopped& e) {
    std::printf("; status = %s: %s\n", task::to_string(task::SearchStatus::kLimitReached).c_str(), e.what());
    return 12;
  } catch (const task::GroundingError& e) {
    std::cerr << "ctamp-task: grounding failed: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "ctamp-task: " << e.what() << "\n";
    return 2;
  }
  const double prep = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const task::SearchResult r = task::search(*task, opt);
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  if (r.status == task::SearchStatus::kSolved) {
    const std::string plan = task::format_plan(*task, r.plan);
    if (validate) {
      const auto v = pddl::validate_plan(domain, problem, pddl::read_plan_string(plan, "<plan>"));
      if (!v.valid) {
        std::cerr << "ctamp-task: internal error: the plan found does not validate: " << v.reason << "\n";
        return 3;
      }
    }
    std::cout << plan;
    std::cout << "; cost = " << fmt_number(r.cost) << " (" << (task->uses_action_costs() ? "total-cost" : "unit cost")
              << ")\n";
    if (!plan_file.empty()) {
      std::ofstream out(plan_file);
      out << plan << "; cost = " << fmt_number(r.cost) << "\n";
      if (!out) {
        std::cerr << "ctamp-task: cannot write " << plan_file << "\n";
        return 2;
      }
    }
  }
  if (!quiet || r.status != task::SearchStatus::kSolved) {
    std::printf("; status = %s%s%s\n", task::to_string(r.status).c_str(), r.message.empty() ? "" : ": ",
                r.message.c_str());
    std::printf("; length = %zu\n", r.plan.size());
    std::printf("; facts = %d, operators = %d, grounding+parsing = %.3f s\n", task->num_facts(),
                task->num_operators(), prep);
    std::printf("; expansions = %llu, evaluations = %llu, generated = %llu%s\n",
                static_cast<unsigned long long>(r.stats.expansions),
                static_cast<unsigned long long>(r.stats.evaluations),
                static_cast<unsigned long long>(r.stats.generated), r.stats.ehc_failed ? " (EHC failed)" : "");
    std::printf("; search time = %.3f s, total time = %.3f s\n", r.stats.seconds, total);
    for (const task::PlanImprovement& p : r.stats.improvements) {
      std::printf("; anytime: cost %s at %.3f s\n", fmt_number(p.cost).c_str(), p.seconds);
    }
    std::printf("; search memory = %.1f MiB, peak RSS = %.1f MiB\n", r.stats.search_memory_bytes / 1048576.0,
                r.stats.peak_rss_bytes / 1048576.0);
  }
  switch (r.status) {
    case task::SearchStatus::kSolved: return 0;
    case task::SearchStatus::kUnsolvable: return 10;
    case task::SearchStatus::kLimitReached: return 12;
  }
  return 12;
}
