// ctamp.task: the FF-style PDDL task planner on domain and problem files.
#include "bindings.hpp"

#include "ctamp/pddl/parser.hpp"
#include "ctamp/pddl/validator.hpp"
#include "ctamp/task/search.hpp"

namespace ctamp::python {

namespace {
struct LoadedTask {
  pddl::Domain domain;
  pddl::Problem problem;
};
LoadedTask load_task(const std::string& domain_file, const std::string& problem_file) {
  pddl::Domain domain = pddl::parse_domain_file(domain_file);
  pddl::Problem problem = pddl::parse_problem_file(domain, problem_file);
  return {std::move(domain), std::move(problem)};
}
}  // namespace

void bind_task(py::module_& m) {
  py::module_ t = m.def_submodule("task", "The FF-style PDDL task planner");
  t.def(
      "plan",
      [](const std::string& domain_file, const std::string& problem_file, const std::string& search, double time_limit) {
        const LoadedTask t = load_task(domain_file, problem_file);
        const pddl::Domain& domain = t.domain;
        const pddl::Problem& problem = t.problem;
        task::SearchOptions so;
        if (search == "astar") {
          so.algorithm = task::SearchAlgorithm::kAStar;
          so.heuristic = task::HeuristicKind::kLmCut;
        } else if (search != "ff") {
          throw py::value_error("search must be 'ff' or 'astar', got '" + search + "'");
        }
        so.termination.set_time_limit(time_limit);
        struct Outcome {
          std::string status, plan;
          double cost = 0.0;
          std::uint64_t expansions = 0;
        };
        const Outcome o = run_interruptibly<Outcome>(
            [&]() {
              const auto gt = task::GroundTask::ground(domain, problem);
              const task::SearchResult r = task::search(*gt, so);
              Outcome out;
              out.status = r.status == task::SearchStatus::kSolved         ? "solved"
                           : r.status == task::SearchStatus::kLimitReached ? "limit reached"
                                                                           : "unsolvable";
              if (r.status == task::SearchStatus::kSolved) out.plan = task::format_plan(*gt, r.plan);
              out.cost = r.cost;
              out.expansions = r.stats.expansions;
              return out;
            },
            so.termination);
        py::dict d;
        d["status"] = o.status;
        d["plan"] = o.plan;
        d["cost"] = o.cost;
        d["expansions"] = o.expansions;
        return d;
      },
      py::arg("domain_file"), py::arg("problem_file"), py::arg("search") = "ff", py::arg("time_limit") = 60.0,
      "Plans a PDDL problem: a dict with status, plan (IPC text), cost, expansions.");
  t.def(
      "validate",
      [](const std::string& domain_file, const std::string& problem_file, const std::string& plan) {
        const LoadedTask t = load_task(domain_file, problem_file);
        const pddl::Domain& domain = t.domain;
        const pddl::Problem& problem = t.problem;
        // A plan given as text (what task.plan returns) or as the path of a plan file.
        const bool text = plan.find('(') != std::string::npos;
        const pddl::Plan steps = text ? pddl::read_plan_string(plan, "plan") : pddl::read_plan_file(plan);
        const pddl::ValidationResult r = pddl::validate_plan(domain, problem, steps);
        py::dict d;
        d["valid"] = r.valid;
        d["failed_step"] = r.failed_step;
        d["reason"] = r.reason;
        d["cost"] = r.cost;
        return d;
      },
      py::arg("domain_file"), py::arg("problem_file"), py::arg("plan"),
      "Checks a plan (IPC text, or a plan file's path) on the lifted semantics: a dict with valid, failed_step "
      "(0-based; the plan's length when the goal does not hold; -1 when valid), reason, cost.");
}


}  // namespace ctamp::python
