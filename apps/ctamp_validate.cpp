// ctamp-validate DOMAIN PROBLEM PLAN: checks a sequential plan against a PDDL task.
// Exit status: 0 valid, 1 invalid plan, 2 unreadable or malformed input / usage.
#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>

#include "ctamp/pddl/parser.hpp"
#include "ctamp/pddl/validator.hpp"

namespace {

constexpr int kValid = 0;
constexpr int kInvalid = 1;
constexpr int kBadInput = 2;

void print_usage(std::ostream& out) {
  out << "usage: ctamp-validate DOMAIN PROBLEM PLAN\n"
         "  Executes PLAN (IPC format, one \"(action arg ...)\" per line) on the PDDL task\n"
         "  and checks its preconditions and goal.\n"
         "  exit status: 0 valid, 1 invalid plan, 2 unreadable or malformed input\n";
}

// Integer costs print as "12", not "12.000000"; others keep enough digits to
// compare with other validators' output.
std::string format_cost(double c) {
  char buf[64];
  if (std::isfinite(c) && std::fabs(c) < 1e15 && c == std::floor(c)) {
    std::snprintf(buf, sizeof buf, "%.0f", c);
  } else {
    std::snprintf(buf, sizeof buf, "%.15g", c);
  }
  return buf;
}

int run(int argc, char** argv) {
  using namespace ctamp::pddl;
  if (argc == 2 && (std::string(argv[1]) == "-h" || std::string(argv[1]) == "--help")) {
    print_usage(std::cout);
    return kValid;
  }
  if (argc != 4) {
    print_usage(std::cerr);
    return kBadInput;
  }
  Domain domain;
  Problem problem;
  Plan plan;
  try {
    domain = parse_domain_file(argv[1]);
    problem = parse_problem_file(domain, argv[2]);
    plan = read_plan_file(argv[3]);
  } catch (const ParseError& e) {
    std::cerr << e.what() << "\n";
    return kBadInput;
  }
  const ValidationResult r = validate_plan(domain, problem, plan);
  if (r.valid) {
    std::cout << "valid plan, cost = " << format_cost(r.cost) << "\n";
    return kValid;
  }
  std::cout << "invalid plan: " << r.reason << "\n";
  if (r.failed_step >= 0 && static_cast<std::size_t>(r.failed_step) < plan.size()) {
    // The location lets an editor jump to the offending line.
    std::cout << "  at " << plan[static_cast<std::size_t>(r.failed_step)].loc.str() << "\n";
  }
  return kInvalid;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "ctamp-validate: error: " << e.what() << "\n";
    return kBadInput;
  }
}
