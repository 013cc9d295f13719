#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "ctamp/pddl/parser.hpp"
#include "ctamp/pddl/validator.hpp"
#include "../common/sample_pddl.hpp"

using namespace ctamp::pddl;

namespace {
using ctamp::test::kBlocks;
using ctamp::test::kSussman;

// Parses domain, problem and plan text and validates in one go.
struct Task {
  Domain domain;
  Problem problem;
  Task(const char* dom, const std::string& prob)
      : domain(parse_domain_string(dom, "domain.pddl")),
        problem(parse_problem_string(domain, prob, "problem.pddl")) {}
  ValidationResult check(const std::string& plan_text) const {
    return validate_plan(domain, problem, read_plan_string(plan_text, "plan.txt"));
  }
};

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

// ---------------------------------------------------------------- STRIPS


const char* kSussmanPlan =
    "(unstack c a)\n(put-down c)\n(pick-up b)\n(stack b c)\n(pick-up a)\n(stack a b)\n";

TEST(PddlValidator, AcceptsAValidStripsPlanAndCountsSteps) {
  Task t(kBlocks, kSussman);
  const ValidationResult r = t.check(kSussmanPlan);
  EXPECT_TRUE(r.valid) << r.reason;
  EXPECT_EQ(r.failed_step, -1);
  EXPECT_EQ(r.cost, 6.0);
  EXPECT_TRUE(r.reason.empty());
}

TEST(PddlValidator, ReportsAFalsePreconditionAtTheFirstStep) {
  Task t(kBlocks, kSussman);
  const ValidationResult r = t.check("(pick-up a)\n");
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.failed_step, 0);
  EXPECT_EQ(r.reason, "step 1 (pick-up a): precondition (clear a) is false");
}

TEST(PddlValidator, ReportsAFalsePreconditionAfterEarlierStepsChangedTheState) {
  Task t(kBlocks, kSussman);
  // After (stack a b), b is no longer clear.
  const ValidationResult r = t.check("(unstack c a)\n(put-down c)\n(pick-up a)\n(stack a b)\n(pick-up b)\n");
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.failed_step, 4);
  EXPECT_EQ(r.reason, "step 5 (pick-up b): precondition (clear b) is false");
}

TEST(PddlValidator, GoalNotReachedFailsAfterTheLastStep) {
  Task t(kBlocks, kSussman);
  const ValidationResult r = t.check("(unstack c a)\n(put-down c)\n(pick-up b)\n(stack b c)\n");
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.failed_step, 4);  // == plan.size()
  EXPECT_EQ(r.reason, "goal not satisfied: (on a b) is false");
}

TEST(PddlValidator, EmptyPlanChecksTheGoalInTheInitialState) {
  Task t(kBlocks, kSussman);
  const ValidationResult r = t.check("");
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.failed_step, 0);
  EXPECT_EQ(r.reason, "goal not satisfied: (on a b) is false");

  Task solved(kBlocks, R"((define (problem done) (:domain blocks) (:objects a)
    (:init (ontable a) (clear a) (handempty)) (:goal (clear a))))");
  const ValidationResult ok = solved.check("; nothing to do\n");
  EXPECT_TRUE(ok.valid) << ok.reason;
  EXPECT_EQ(ok.cost, 0.0);
}

TEST(PddlValidator, UnknownActionFailsAtItsStep) {
  Task t(kBlocks, kSussman);
  const ValidationResult r = t.check("(unstack c a)\n(fly c)\n");
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.failed_step, 1);
  EXPECT_EQ(r.reason, "step 2 (fly c): unknown action 'fly'");
}

TEST(PddlValidator, UnknownObjectFailsAtItsStep) {
  Task t(kBlocks, kSussman);
  const ValidationResult r = t.check("(unstack c a)\n(stack c d)\n");
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.failed_step, 1);
  EXPECT_EQ(r.reason, "step 2 (stack c d): unknown object 'd'");
}

TEST(PddlValidator, WrongArityFailsAtItsStep) {
  Task t(kBlocks, kSussman);
  ValidationResult r = t.check("(unstack c)\n");
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.failed_step, 0);
  EXPECT_EQ(r.reason, "step 1 (unstack c): action 'unstack' takes 2 arguments, 1 given");

  r = t.check("(unstack c a)\n(put-down c a)\n");
  EXPECT_EQ(r.failed_step, 1);
  EXPECT_EQ(r.reason, "step 2 (put-down c a): action 'put-down' takes 1 argument, 2 given");
}

TEST(PddlValidator, PlanNamesAreCaseInsensitive) {
  Task t(kBlocks, kSussman);
  const ValidationResult r =
      t.check("(UNSTACK C A)\n(Put-Down c)\n(pick-up B)\n(stack b c)\n(pick-up a)\n(Stack A B)\n");
  EXPECT_TRUE(r.valid) << r.reason;
}

// ---------------------------------------------------------------- typing

const char* kLogistics = R"((define (domain mini-logistics)
  (:requirements :strips :typing)
  (:types locatable location - object truck package - locatable)
  (:predicates (at ?x - locatable ?l - location) (in ?p - package ?t - truck))
  (:action drive :parameters (?t - truck ?from ?to - location)
    :precondition (at ?t ?from)
    :effect (and (not (at ?t ?from)) (at ?t ?to)))
  (:action load :parameters (?p - package ?t - truck ?l - location)
    :precondition (and (at ?p ?l) (at ?t ?l))
    :effect (and (not (at ?p ?l)) (in ?p ?t)))
  (:action unload :parameters (?p - package ?t - truck ?l - location)
    :precondition (and (in ?p ?t) (at ?t ?l))
    :effect (and (not (in ?p ?t)) (at ?p ?l)))))";

const char* kLogisticsProblem = R"((define (problem deliver) (:domain mini-logistics)
  (:objects t1 - truck p1 - package l1 l2 - location)
  (:init (at t1 l1) (at p1 l1))
  (:goal (at p1 l2))))";

TEST(PddlValidator, TypedPlanIsValid) {
  Task t(kLogistics, kLogisticsProblem);
  const ValidationResult r = t.check("(load p1 t1 l1)\n(drive t1 l1 l2)\n(unload p1 t1 l2)\n");
  EXPECT_TRUE(r.valid) << r.reason;
  EXPECT_EQ(r.cost, 3.0);
}

TEST(PddlValidator, TypeMismatchFailsAtItsStep) {
  Task t(kLogistics, kLogisticsProblem);
  ValidationResult r = t.check("(drive p1 l1 l2)\n");
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.failed_step, 0);
  EXPECT_EQ(r.reason, "step 1 (drive p1 l1 l2): argument 1 'p1' is not of type truck (parameter ?t)");

  // Without the type check this step would apply: (at t1 l1) holds.
  r = t.check("(load p1 t1 l1)\n(drive t1 l1 t1)\n");
  EXPECT_EQ(r.failed_step, 1);
  EXPECT_TRUE(contains(r.reason, "argument 3 't1' is not of type location")) << r.reason;
}

// ---------------------------------------------------------------- conditional and forall effects

// Miconic (simple ADL): stopping boards everyone waiting and serves everyone
// who arrived, through quantified conditional effects.
const char* kLift = R"((define (domain lift)
  (:requirements :typing :adl)
  (:types passenger floor)
  (:predicates (origin ?p - passenger ?f - floor) (destin ?p - passenger ?f - floor)
               (above ?f1 - floor ?f2 - floor) (boarded ?p - passenger) (served ?p - passenger)
               (lift-at ?f - floor))
  (:action stop :parameters (?f - floor)
    :precondition (lift-at ?f)
    :effect (and (forall (?p - passenger)
                   (when (and (boarded ?p) (destin ?p ?f)) (and (not (boarded ?p)) (served ?p))))
                 (forall (?p - passenger)
                   (when (and (origin ?p ?f) (not (served ?p))) (boarded ?p)))))
  (:action up :parameters (?f1 ?f2 - floor)
    :precondition (and (lift-at ?f1) (above ?f1 ?f2))
    :effect (and (lift-at ?f2) (not (lift-at ?f1))))
  (:action down :parameters (?f1 ?f2 - floor)
    :precondition (and (lift-at ?f1) (above ?f2 ?f1))
    :effect (and (lift-at ?f2) (not (lift-at ?f1))))))";

const char* kLiftProblem = R"((define (problem three) (:domain lift)
  (:objects p1 p2 p3 - passenger f0 f1 f2 - floor)
  (:init (above f0 f1) (above f0 f2) (above f1 f2) (lift-at f0)
         (origin p1 f0) (destin p1 f2) (origin p2 f1) (destin p2 f0) (origin p3 f0) (destin p3 f2))
  (:goal (and (served p1) (served p2) (served p3)))))";

TEST(PddlValidator, ForallConditionalEffectsServePassengers) {
  Task t(kLift, kLiftProblem);
  // One stop at f0 boards p1 and p3 together; one at f2 serves both.
  const ValidationResult r =
      t.check("(stop f0)\n(up f0 f1)\n(stop f1)\n(up f1 f2)\n(stop f2)\n(down f2 f0)\n(stop f0)\n");
  EXPECT_TRUE(r.valid) << r.reason;
  EXPECT_EQ(r.cost, 7.0);
}

TEST(PddlValidator, ConditionalEffectsDoNotFireWhenTheirConditionIsFalse) {
  Task t(kLift, kLiftProblem);
  // p2 is never picked up, so stopping at its destination does not serve it.
  const ValidationResult r = t.check("(stop f0)\n(up f0 f2)\n(stop f2)\n(down f2 f0)\n(stop f0)\n");
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.failed_step, 5);
  EXPECT_EQ(r.reason, "goal not satisfied: (served p2) is false");
}

TEST(PddlValidator, DirectionPreconditionUsesTheRightArgumentOrder) {
  Task t(kLift, kLiftProblem);
  const ValidationResult r = t.check("(down f0 f1)\n");
  EXPECT_EQ(r.failed_step, 0);
  EXPECT_EQ(r.reason, "step 1 (down f0 f1): precondition (above f1 f0) is false");
}

const char* kFlip = R"((define (domain flip)
  (:requirements :adl)
  (:predicates (a) (b) (flag ?x))
  (:action swap :parameters ()
    :effect (and (when (a) (and (not (a)) (b))) (when (b) (and (not (b)) (a)))))
  (:action touch :parameters (?x)
    :precondition (flag ?x)
    :effect (and (not (flag ?x)) (flag ?x)))))";

const char* kFlipProblem = R"((define (problem f) (:domain flip)
  (:objects o1)
  (:init (a) (flag o1))
  (:goal (and (b) (not (a)) (flag o1)))))";

TEST(PddlValidator, EffectConditionsAreEvaluatedInTheStateBeforeTheStep) {
  Task t(kFlip, kFlipProblem);
  // Evaluated one after another, the second `when` would see (b) and swap back.
  ValidationResult r = t.check("(swap)\n");
  EXPECT_TRUE(r.valid) << r.reason;

  r = t.check("(swap)\n(swap)\n");
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.failed_step, 2);
  EXPECT_EQ(r.reason, "goal not satisfied: (b) is false");
}

TEST(PddlValidator, AddWinsOverDeleteOfTheSameAtom) {
  Task t(kFlip, kFlipProblem);
  const ValidationResult r = t.check("(swap)\n(touch o1)\n(touch o1)\n");
  EXPECT_TRUE(r.valid) << r.reason;
  EXPECT_EQ(r.cost, 3.0);
}

// ---------------------------------------------------------------- action costs

const char* kRoads = R"((define (domain roads)
  (:requirements :typing :action-costs)
  (:types city)
  (:predicates (at ?c - city) (road ?a ?b - city) (visited ?c - city))
  (:functions (total-cost) - number (road-length ?a ?b - city) - number)
  (:action drive :parameters (?a ?b - city)
    :precondition (and (at ?a) (road ?a ?b))
    :effect (and (not (at ?a)) (at ?b) (visited ?b) (increase (total-cost) (road-length ?a ?b))))
  (:action rest :parameters (?c - city)
    :precondition (at ?c)
    :effect (increase (total-cost) 2.5))))";

std::string roads_problem(bool metric) {
  return std::string(R"((define (problem trip) (:domain roads)
    (:objects x y z - city)
    (:init (at x) (road x y) (road y z) (road x z)
           (= (road-length x y) 7) (= (road-length y z) 3) (= (total-cost) 0))
    (:goal (and (at z) (visited y))))") +
         (metric ? "(:metric minimize (total-cost)))" : ")");
}

TEST(PddlValidator, SumsConstantAndStaticFunctionCosts) {
  Task t(kRoads, roads_problem(true));
  const ValidationResult r = t.check("(drive x y)\n(rest y)\n(drive y z)\n");
  EXPECT_TRUE(r.valid) << r.reason;
  EXPECT_DOUBLE_EQ(r.cost, 12.5);  // 7 + 2.5 + 3
}

TEST(PddlValidator, WithoutAMetricTheCostIsThePlanLength) {
  Task t(kRoads, roads_problem(false));
  const ValidationResult r = t.check("(drive x y)\n(rest y)\n(drive y z)\n");
  EXPECT_TRUE(r.valid) << r.reason;
  EXPECT_EQ(r.cost, 3.0);
}

TEST(PddlValidator, MissingCostFunctionValueIsAFailure) {
  Task t(kRoads, roads_problem(true));
  const ValidationResult r = t.check("(drive x z)\n");
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.failed_step, 0);
  EXPECT_TRUE(contains(r.reason, "step 1 (drive x z): ")) << r.reason;
  EXPECT_TRUE(contains(r.reason, "(road-length x z)")) << r.reason;
}

// ---------------------------------------------------------------- preconditions

const char* kFeatures = R"((define (domain features)
  (:requirements :adl)
  (:types item)
  (:predicates (broken ?x - item) (linked ?x ?y - item) (lit ?x - item) (special ?x - item)
               (marked ?x - item))
  (:action neg :parameters (?x - item) :precondition (not (broken ?x)) :effect (marked ?x))
  (:action diff :parameters (?x ?y - item) :precondition (not (= ?x ?y)) :effect (linked ?x ?y))
  (:action same :parameters (?x ?y - item) :precondition (= ?x ?y) :effect (marked ?x))
  (:action some :parameters (?x - item)
    :precondition (exists (?y - item) (linked ?x ?y)) :effect (marked ?x))
  (:action all :parameters (?x - item)
    :precondition (forall (?y - item) (imply (linked ?x ?y) (lit ?y))) :effect (marked ?x))
  (:action any :parameters (?x - item)
    :precondition (or (lit ?x) (special ?x)) :effect (marked ?x))))";

const char* kFeaturesProblem = R"((define (problem f) (:domain features)
  (:objects i1 i2 i3 - item)
  (:init (broken i2) (linked i1 i3) (linked i2 i1) (lit i3) (special i3))
  (:goal (and))))";

TEST(PddlValidator, NegativePreconditions) {
  Task t(kFeatures, kFeaturesProblem);
  EXPECT_TRUE(t.check("(neg i1)").valid);
  const ValidationResult r = t.check("(neg i2)");
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.reason, "step 1 (neg i2): precondition (not (broken i2)) is false");
}

TEST(PddlValidator, EqualityPreconditions) {
  Task t(kFeatures, kFeaturesProblem);
  EXPECT_TRUE(t.check("(diff i1 i2)").valid);
  EXPECT_TRUE(t.check("(same i2 i2)").valid);
  EXPECT_EQ(t.check("(diff i1 i1)").reason, "step 1 (diff i1 i1): precondition (not (= i1 i1)) is false");
  EXPECT_EQ(t.check("(same i1 i2)").reason, "step 1 (same i1 i2): precondition (= i1 i2) is false");
}

TEST(PddlValidator, ExistentialPreconditions) {
  Task t(kFeatures, kFeaturesProblem);
  EXPECT_TRUE(t.check("(some i1)").valid);
  const ValidationResult r = t.check("(some i3)");
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.reason, "step 1 (some i3): precondition (exists (?y - item) (linked i3 ?y)) is false");
  // An earlier step can provide the witness.
  const ValidationResult later = t.check("(diff i3 i2)\n(some i3)\n");
  EXPECT_TRUE(later.valid) << later.reason;
}

TEST(PddlValidator, UniversalPreconditionsReportTheCounterexample) {
  Task t(kFeatures, kFeaturesProblem);
  EXPECT_TRUE(t.check("(all i1)").valid);  // its one link, i3, is lit
  EXPECT_TRUE(t.check("(all i3)").valid);  // no links: vacuously true
  const ValidationResult r = t.check("(all i2)");
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.reason, "step 1 (all i2): precondition (lit i1) is false");
  // A new link to an unlit item breaks a precondition that held before.
  EXPECT_EQ(t.check("(all i1)\n(diff i1 i2)\n(all i1)\n").reason,
            "step 3 (all i1): precondition (lit i2) is false");
}

TEST(PddlValidator, DisjunctivePreconditions) {
  Task t(kFeatures, kFeaturesProblem);
  EXPECT_TRUE(t.check("(any i3)").valid);
  EXPECT_EQ(t.check("(any i1)").reason, "step 1 (any i1): precondition (or (lit i1) (special i1)) is false");
}

TEST(PddlValidator, QuantifiedGoalUsesGoalVariables) {
  Task t(kFeatures, R"((define (problem g) (:domain features)
    (:objects i1 i2 i3 - item)
    (:init (broken i2))
    (:goal (forall (?x - item) (marked ?x)))))");
  EXPECT_TRUE(t.check("(neg i1)\n(neg i3)\n(same i2 i2)\n").valid);
  const ValidationResult r = t.check("(neg i1)\n(neg i3)\n");
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.failed_step, 2);
  EXPECT_EQ(r.reason, "goal not satisfied: (marked i2) is false");
}

// ---------------------------------------------------------------- plan reading

TEST(PddlPlanReader, AcceptsStepPrefixesDurationsCommentsAndBlankLines) {
  const Plan p = read_plan_string(
      "0: (Pick-Up A)\n1.5 : (put-down a) [1]\n; a comment line\n\n  12:(pick-up b)   [2.5] ; trailing\r\n",
      "plan.txt");
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[0].action, "pick-up");
  ASSERT_EQ(p[0].args.size(), 1u);
  EXPECT_EQ(p[0].args[0], "a");
  EXPECT_EQ(p[1].action, "put-down");
  EXPECT_EQ(p[2].args[0], "b");
  EXPECT_EQ(p[0].loc.line, 1);
  EXPECT_EQ(p[0].loc.column, 4);
  EXPECT_EQ(p[1].loc.line, 2);
  EXPECT_EQ(p[1].loc.column, 7);
  EXPECT_EQ(p[2].loc.line, 5);
  EXPECT_EQ(p[2].loc.column, 6);
  EXPECT_EQ(p[2].loc.file, "plan.txt");
}

TEST(PddlPlanReader, PrefixedPlanValidates) {
  Task t(kBlocks, kSussman);
  const ValidationResult r = t.check(
      "0: (unstack c a) [1]\n1: (put-down c) [1]\n2: (pick-up b) [1]\n3: (stack b c) [1]\n"
      "4: (pick-up a) [1]\n5: (stack a b) [1]\n; cost = 6 (unit cost)\n");
  EXPECT_TRUE(r.valid) << r.reason;
  EXPECT_EQ(r.cost, 6.0);
}

// Runs the reader on `text` and returns the error it must throw.
ParseError plan_error(const std::string& text) {
  try {
    read_plan_string(text, "bad.plan");
  } catch (const ParseError& e) {
    return e;
  }
  ADD_FAILURE() << "no ParseError for: " << text;
  return ParseError({}, "none");
}

TEST(PddlPlanReader, MalformedLinesThrowWithLineAndColumn) {
  struct Case {
    const char* text;
    int line;
    int column;
    const char* expected;  // part of the message
  };
  const Case cases[] = {
      {"(unstack c a)\n(put-down c\n", 2, 12, "')'"},
      {"pick-up a\n", 1, 1, "'('"},
      {"(pick-up a)\n\n   0 (pick-up a)\n", 3, 6, "':'"},
      {"(pick-up a) [1\n", 1, 15, "']'"},
      {"(pick-up a) (put-down a)\n", 1, 13, "end of line"},
      {"()\n", 1, 2, "an action name"},
      {"(pick-up (a))\n", 1, 10, "an object name"},
      {"(pick-up a) []\n", 1, 14, "a duration"},
      {"x: (pick-up a)\n", 1, 1, "'('"},
  };
  for (const Case& c : cases) {
    const ParseError e = plan_error(c.text);
    EXPECT_EQ(e.location().file, "bad.plan") << c.text;
    EXPECT_EQ(e.location().line, c.line) << c.text;
    EXPECT_EQ(e.location().column, c.column) << c.text;
    EXPECT_TRUE(contains(e.message(), c.expected)) << c.text << " -> " << e.what();
  }
}

TEST(PddlPlanReader, ReadsFilesAndReportsUnreadableOnes) {
  const std::string path = ::testing::TempDir() + "/ctamp_validator_plan.txt";
  std::ofstream(path) << "(pick-up a)\n(stack a b)\n";
  const Plan p = read_plan_file(path);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[1].action, "stack");
  EXPECT_EQ(p[1].loc.file, path);
  EXPECT_EQ(p[1].loc.line, 2);

  ParseLimits tiny;
  tiny.max_file_bytes = 8;
  EXPECT_THROW(read_plan_file(path, tiny), ParseError);

  const std::string missing = ::testing::TempDir() + "/ctamp_no_such_plan.txt";
  try {
    read_plan_file(missing);
    ADD_FAILURE() << "no ParseError for a missing file";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.location().file, missing);
    EXPECT_EQ(e.location().line, 0);
  }
}

// ---------------------------------------------------------------- IPC benchmark

const char* kGripperPlan =
    "(pick ball1 rooma left)\n(pick ball2 rooma right)\n(move rooma roomb)\n"
    "(drop ball1 roomb left)\n(drop ball2 roomb right)\n(move roomb rooma)\n"
    "(pick ball3 rooma left)\n(pick ball4 rooma right)\n(move rooma roomb)\n"
    "(drop ball3 roomb left)\n(drop ball4 roomb right)\n";

TEST(PddlValidator, GripperProb01HandWrittenPlan) {
  const std::string dir = std::string(CTAMP_BENCH_DIR) + "/ipc/gripper";
  const Domain d = parse_domain_file(dir + "/domain.pddl");
  const Problem p = parse_problem_file(d, dir + "/prob01.pddl");
  const Plan plan = read_plan_string(kGripperPlan);
  ASSERT_EQ(plan.size(), 11u);
  const ValidationResult r = validate_plan(d, p, plan);
  EXPECT_TRUE(r.valid) << r.reason;
  EXPECT_EQ(r.cost, 11.0);

  Plan short_plan(plan.begin(), plan.end() - 1);
  const ValidationResult s = validate_plan(d, p, short_plan);
  EXPECT_FALSE(s.valid);
  EXPECT_EQ(s.failed_step, 10);
  EXPECT_EQ(s.reason, "goal not satisfied: (at ball4 roomb) is false");

  // A third ball does not fit: both grippers are full.
  Plan greedy = read_plan_string("(pick ball1 rooma left)\n(pick ball2 rooma right)\n(pick ball3 rooma left)\n");
  const ValidationResult g = validate_plan(d, p, greedy);
  EXPECT_EQ(g.failed_step, 2);
  EXPECT_EQ(g.reason, "step 3 (pick ball3 rooma left): precondition (free left) is false");
}

}  // namespace
