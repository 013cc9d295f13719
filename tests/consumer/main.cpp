// Solves the installed mobile-manipulator domain's demo problem through the
// installed package: proves headers, libraries and ctamp_PDDL_DIR all work.
#include <iostream>

#include "ctamp/pddl/parser.hpp"
#include "ctamp/pddl/validator.hpp"
#include "ctamp/task/search.hpp"

int main() {
  using namespace ctamp;
  const std::string dir = CTAMP_PDDL_DIR;
  const auto d = pddl::parse_domain_file(dir + "/mobile_manipulator/domain.pddl");
  const auto p = pddl::parse_problem_file(d, dir + "/mobile_manipulator/fetch_can.pddl");
  const auto t = task::GroundTask::ground(d, p);
  const auto r = task::search(*t, task::SearchOptions{});
  if (r.status != task::SearchStatus::kSolved) {
    std::cerr << "not solved: " << r.message << "\n";
    return 1;
  }
  const auto v = pddl::validate_plan(d, p, pddl::read_plan_string(task::format_plan(*t, r.plan)));
  std::cout << task::format_plan(*t, r.plan) << "cost " << r.cost << (v.valid ? " valid" : " INVALID") << "\n";
  return v.valid ? 0 : 1;
}
