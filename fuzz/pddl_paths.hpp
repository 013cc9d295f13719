#pragma once
// The PDDL input paths of the fuzz targets (fuzz/, issue 8), shared with the
// regression tests (tests/pddl/test_fuzz_regressions.cpp) so that both run
// exactly the same code. Each function lets the expected errors escape:
// ParseError, GroundingError, std::invalid_argument.
#include <cstddef>
#include <string>

#include "ctamp/pddl/parser.hpp"
#include "ctamp/pddl/validator.hpp"
#include "ctamp/task/task.hpp"

namespace ctamp::fuzz {

/// Tight grounding limits: a fuzz input must stay fast.
inline task::GroundingOptions tight_grounding() {
  task::GroundingOptions options;
  options.limits.max_operators = 20000;
  options.limits.max_facts = 20000;
  options.limits.max_enumerations = 100000;
  return options;
}

/// fuzz_pddl_domain: parse a domain, then ground it against an empty problem
/// (the domain's constants are the only objects).
inline void run_domain(const std::string& text) {
  const pddl::Domain domain = pddl::parse_domain_string(text, "fuzz-domain.pddl");
  const pddl::Problem problem = pddl::parse_problem_string(
      domain, "(define (problem empty) (:domain " + domain.name + ") (:init) (:goal (and)))", "empty.pddl");
  task::GroundTask::ground(domain, problem, tight_grounding());
}

/// The fixed ADL domain of fuzz_pddl_problem: types, constants, quantifiers,
/// conditional effects, costs.
inline const char* const kFuzzworldDomain = R"((define (domain fuzzworld)
  (:requirements :adl :action-costs)
  (:types place thing - object robot - thing box - thing)
  (:constants home - place)
  (:predicates (at ?t - thing ?p - place) (holding ?r - robot ?b - box) (free ?r - robot)
               (connected ?a ?b - place) (heavy ?b - box) (done))
  (:functions (total-cost) - number (distance ?a ?b - place) - number)
  (:action move :parameters (?r - robot ?from ?to - place)
    :precondition (and (at ?r ?from) (or (connected ?from ?to) (connected ?to ?from)))
    :effect (and (not (at ?r ?from)) (at ?r ?to)
                 (forall (?b - box) (when (holding ?r ?b) (and (not (at ?b ?from)) (at ?b ?to))))
                 (increase (total-cost) (distance ?from ?to))))
  (:action pick :parameters (?r - robot ?b - box ?p - place)
    :precondition (and (at ?r ?p) (at ?b ?p) (free ?r) (not (heavy ?b)))
    :effect (and (holding ?r ?b) (not (free ?r)) (increase (total-cost) 1)))
  (:action drop :parameters (?r - robot ?b - box)
    :precondition (holding ?r ?b)
    :effect (and (not (holding ?r ?b)) (free ?r) (increase (total-cost) 1)))
  (:action finish :parameters ()
    :precondition (forall (?b - box) (imply (not (heavy ?b)) (at ?b home)))
    :effect (done)))
)";

/// fuzz_pddl_problem: parse a problem of kFuzzworldDomain and ground it.
inline void run_problem(const std::string& text) {
  static const pddl::Domain domain = pddl::parse_domain_string(kFuzzworldDomain, "fuzzworld.pddl");
  const pddl::Problem problem = pddl::parse_problem_string(domain, text, "fuzz-problem.pddl");
  task::GroundTask::ground(domain, problem, tight_grounding());
}

/// The fixed gripper-like task of fuzz_plan (conditional effects, action costs).
inline const char* const kGripperDomain = R"((define (domain gripper-costs)
  (:requirements :typing :conditional-effects :negative-preconditions :action-costs :equality)
  (:types room ball gripper)
  (:constants left right - gripper)
  (:predicates (at-robby ?r - room) (at ?b - ball ?r - room) (free ?g - gripper) (carry ?b - ball ?g - gripper)
               (lit ?r - room))
  (:functions (total-cost) - number (move-cost ?a ?b - room) - number)
  (:action move :parameters (?from ?to - room)
    :precondition (and (at-robby ?from) (not (= ?from ?to)))
    :effect (and (at-robby ?to) (not (at-robby ?from)) (when (not (lit ?to)) (lit ?to))
                 (increase (total-cost) (move-cost ?from ?to))))
  (:action pick :parameters (?b - ball ?r - room ?g - gripper)
    :precondition (and (at ?b ?r) (at-robby ?r) (free ?g))
    :effect (and (carry ?b ?g) (not (at ?b ?r)) (not (free ?g)) (increase (total-cost) 1)))
  (:action drop :parameters (?b - ball ?r - room ?g - gripper)
    :precondition (and (carry ?b ?g) (at-robby ?r))
    :effect (and (at ?b ?r) (free ?g) (not (carry ?b ?g)) (increase (total-cost) 1))))
)";
inline const char* const kGripperProblem = R"((define (problem gripper-2) (:domain gripper-costs)
  (:objects rooma roomb - room ball1 ball2 - ball)
  (:init (at-robby rooma) (free left) (free right) (at ball1 rooma) (at ball2 rooma)
         (= (total-cost) 0) (= (move-cost rooma roomb) 3) (= (move-cost roomb rooma) 2)
         (= (move-cost rooma rooma) 0) (= (move-cost roomb roomb) 0))
  (:goal (and (at ball1 roomb) (at ball2 roomb)))
  (:metric minimize (total-cost)))
)";

/// fuzz_plan: read a plan and validate it on the gripper task. Returns the result.
inline pddl::ValidationResult run_plan(const std::string& text) {
  static const pddl::Domain domain = pddl::parse_domain_string(kGripperDomain, "gripper.pddl");
  static const pddl::Problem problem = pddl::parse_problem_string(domain, kGripperProblem, "gripper-2.pddl");
  const pddl::Plan plan = pddl::read_plan_string(text, "fuzz.plan");
  pddl::ValidationResult r = pddl::validate_plan(domain, problem, plan);
  // The documented contract of ValidationResult::failed_step.
  if (r.valid ? r.failed_step != -1 : (r.failed_step < 0 || r.failed_step > static_cast<int>(plan.size())))
    __builtin_trap();
  return r;
}

}  // namespace ctamp::fuzz
