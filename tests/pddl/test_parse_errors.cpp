// Malformed PDDL inputs: every case checks the exact place (file, line, column)
// and the wording of the ParseError, so a regression in either shows up here.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <functional>
#include <string>

#include "ctamp/pddl/parser.hpp"

using namespace ctamp::pddl;

namespace {

const char* const kFile = "bad.pddl";

// What a ParseError must look like. `message` is a substring of message();
// expected()/found() are compared exactly (empty where the parser sets none).
struct Want {
  int line;
  int column;
  std::string message;
  std::string expected;
  std::string found;
  std::string file = kFile;
};

void expect_error(const std::function<void()>& parse, const Want& w) {
  try {
    parse();
  } catch (const ParseError& e) {
    EXPECT_EQ(e.location().file, w.file);
    EXPECT_EQ(e.location().line, w.line);
    EXPECT_EQ(e.location().column, w.column);
    EXPECT_NE(e.message().find(w.message), std::string::npos) << "message: " << e.message();
    EXPECT_EQ(e.expected(), w.expected);
    EXPECT_EQ(e.found(), w.found);
    // what() is "file:line:col: error: message".
    EXPECT_EQ(std::string(e.what()), e.location().str() + ": error: " + e.message());
    return;
  }
  ADD_FAILURE() << "no ParseError was thrown";
}

void domain_error(const std::string& text, const Want& w, const ParseLimits& limits = {}) {
  expect_error([&] { parse_domain_string(text, kFile, limits); }, w);
}

// The domain every problem case is read against.
const char* const kWorld = R"((define (domain world)
  (:requirements :strips :typing :action-costs)
  (:types room item - object robot)
  (:constants hall - room)
  (:predicates (at ?r - robot ?x - room)
               (holding ?r - robot ?i - item)
               (free ?r - robot)
               (near ?x - (either room item)))
  (:functions (total-cost) - number
              (dist ?a ?b - room) - number)
  (:action move
    :parameters (?r - robot ?from ?to - room)
    :precondition (at ?r ?from)
    :effect (and (at ?r ?to) (not (at ?r ?from))
                 (increase (total-cost) (dist ?from ?to)))))
)";

const Domain& world() {
  static const Domain d = parse_domain_string(kWorld, "world.pddl");
  return d;
}

void problem_error(const std::string& text, const Want& w, const ParseLimits& limits = {}) {
  expect_error([&] { parse_problem_string(world(), text, kFile, limits); }, w);
}

}  // namespace

// ---------------------------------------------------------------- sanity

TEST(PddlParseErrors, TheDomainAndAValidProblemParse) {
  // Guards the fixtures: the problem cases below must fail only where intended.
  ASSERT_NO_THROW(world());
  EXPECT_NO_THROW(parse_problem_string(world(), R"((define (problem p1)
  (:domain world)
  (:objects r1 - robot box - item kitchen - room)
  (:init (free r1) (at r1 hall) (near box) (= (dist hall kitchen) 3))
  (:goal (and (at r1 kitchen) (holding r1 box)))
  (:metric minimize (total-cost))))",
                                       kFile));
}

// ---------------------------------------------------------------- empty and truncated input

TEST(PddlParseErrors, EmptyDomainFile) {
  domain_error("", {1, 1, "expected '(define (domain NAME) ...)', found end of input",
                    "'(define (domain NAME) ...)'", "end of input"});
}

TEST(PddlParseErrors, EmptyProblemFile) {
  problem_error("", {1, 1, "expected '(define (problem NAME) ...)', found end of input",
                     "'(define (problem NAME) ...)'", "end of input"});
}

TEST(PddlParseErrors, WhitespaceAndCommentsOnly) {
  // End of input is the start of line 5 (after the last newline).
  domain_error("  \n; just a comment\n\t\n   ; (define (domain x))\n",
               {5, 1, "found end of input", "'(define (domain NAME) ...)'", "end of input"});
}

TEST(PddlParseErrors, EndOfInputAfterATrailingCommentIsAtTheEndOfTheComment) {
  // "   ; note" has 9 characters: the input ends at column 10 of line 2.
  problem_error("\n   ; note", {2, 10, "found end of input", "'(define (problem NAME) ...)'", "end of input"});
}

TEST(PddlParseErrors, DomainTruncatedInsideAnActionEffect) {
  // Line 5 "    :effect (p" is 14 characters, so the input ends at column 15.
  domain_error(R"((define (domain d)
  (:predicates (p ?x))
  (:action a
    :parameters (?x)
    :effect (p)",
               {5, 15, "expected a term (a ?variable or an object name), found end of input",
                "a term (a ?variable or an object name)", "end of input"});
}

TEST(PddlParseErrors, DomainTruncatedInsideAPrecondition) {
  domain_error(R"((define (domain d)
  (:predicates (p ?x))
  (:action a
    :parameters (?x)
    :precondition (and (p ?x)
)",
               {6, 1, "expected '(' starting a condition, found end of input", "'(' starting a condition",
                "end of input"});
}

TEST(PddlParseErrors, ProblemTruncatedInInit) {
  // Line 5 "         (at r1" is 15 characters.
  problem_error(R"((define (problem p1)
  (:domain world)
  (:objects r1 - robot)
  (:init (free r1)
         (at r1)",
                {5, 16, "expected a term", "a term (a ?variable or an object name)", "end of input"});
}

// ---------------------------------------------------------------- parentheses and bytes

TEST(PddlParseErrors, ExtraClosingParenthesis) {
  // Line 4: the 4th ')' (column 18) closes nothing.
  domain_error(R"((define (domain d)
  (:predicates (p))
  (:action a :parameters ()
    :effect (p))))
)",
               {4, 18, "unbalanced ')': no matching '('", "", "')'"});
}

TEST(PddlParseErrors, MissingClosingParenthesisOfTheDomain) {
  domain_error(R"((define (domain d)
  (:predicates (p))
  (:action a
    :effect (p))
)",
               {5, 1, "expected ')' closing the domain definition, found end of input",
                "')' closing the domain definition", "end of input"});
}

TEST(PddlParseErrors, MissingClosingParenthesisOfPredicates) {
  // Without the ')' the parser reads "(:action" as a predicate declaration; it must
  // point at ':action' (line 3, column 4) rather than at the action's name.
  domain_error(R"((define (domain d)
  (:predicates (p)
  (:action a
    :effect (p)))
)",
               {3, 4, "expected a predicate name, found ':action'", "a predicate name", "':action'"});
}

TEST(PddlParseErrors, MissingClosingParenthesisOfInit) {
  problem_error(R"((define (problem p1)
  (:domain world)
  (:objects r1 - robot)
  (:init (free r1)
  (:goal (free r1)))
)",
                {5, 4, "expected a predicate name, found ':goal'", "a predicate name", "':goal'"});
}

TEST(PddlParseErrors, TextAfterTheDomainDefinition) {
  domain_error("(define (domain d))\n  (:predicates (p))\n",
               {2, 3, "expected end of input after the domain definition, found '('",
                "end of input after the domain definition", "'('"});
}

TEST(PddlParseErrors, BinaryJunk) {
  const char raw[] = "(define (domain d)\n  \x00\x01\xff)\n";
  domain_error(std::string(raw, sizeof raw - 1),
               {2, 3, "unexpected character byte 0x00 (not valid in PDDL)", "", "byte 0x00"});
}

TEST(PddlParseErrors, Utf8ByteOrderMark) {
  domain_error("\xef\xbb\xbf(define (domain d))", {1, 1, "unexpected character byte 0xef", "", "byte 0xef"});
}

TEST(PddlParseErrors, PrintableCharacterThatCannotStartAToken) {
  // Line 2 "  (:predicates (p \"x\"))": the quote is at column 19.
  domain_error("(define (domain d)\n  (:predicates (p \"x\")))",
               {2, 19, "unexpected character '\"'", "", "'\"'"});
}

// ---------------------------------------------------------------- unknown types

TEST(PddlParseErrors, UnknownTypeInPredicate) {
  // Line 5: 18 spaces, "?y - blok" -> 'blok' at column 24.
  domain_error(R"((define (domain d)
  (:requirements :typing)
  (:types block)
  (:predicates (on ?x - block
                  ?y - blok)))
)",
               {5, 24, "unknown type 'blok'", "a declared type", "'blok'"});
}

TEST(PddlParseErrors, UnknownTypeInParameters) {
  domain_error(R"((define (domain d)
  (:requirements :typing)
  (:types block)
  (:predicates (clear ?x - block))
  (:action pick
    :parameters (?b - blocks)
    :effect (clear ?b)))
)",
               {6, 23, "unknown type 'blocks'", "a declared type", "'blocks'"});
}

TEST(PddlParseErrors, UnknownTypeInObjects) {
  problem_error(R"((define (problem p1)
  (:domain world)
  (:objects r1 - robot
            box - crate)
  (:init (free r1))
  (:goal (free r1)))
)",
                {4, 19, "unknown type 'crate'", "a declared type", "'crate'"});
}

TEST(PddlParseErrors, UnknownTypeInsideEither) {
  // An `either` list is located at its '(' (line 3, column 19).
  domain_error(R"((define (domain d)
  (:types block)
  (:constants t - (either block tabel)))
)",
               {3, 19, "unknown type 'tabel'", "a declared type", "'tabel'"});
}

// ---------------------------------------------------------------- undefined names

TEST(PddlParseErrors, UndefinedPredicateInPrecondition) {
  domain_error(R"((define (domain d)
  (:predicates (p ?x))
  (:action a
    :parameters (?x)
    :precondition (and (p ?x)
                       (q ?x))
    :effect (p ?x)))
)",
               {6, 25, "undefined predicate 'q'", "", "'q'"});
}

TEST(PddlParseErrors, UndefinedPredicateInEffect) {
  domain_error(R"((define (domain d)
  (:predicates (p ?x))
  (:action a
    :parameters (?x)
    :effect (and (p ?x) (not (r ?x)))))
)",
               {5, 31, "undefined predicate 'r'", "", "'r'"});
}

TEST(PddlParseErrors, FunctionUsedAsPredicate) {
  domain_error(R"((define (domain d)
  (:predicates (p))
  (:functions (fuel) - number)
  (:action a
    :precondition (fuel)
    :effect (p)))
)",
               {5, 20, "'fuel' is a function, not a predicate", "", "'fuel'"});
}

TEST(PddlParseErrors, UndefinedPredicateInInit) {
  problem_error(R"((define (problem p1)
  (:domain world)
  (:objects r1 - robot)
  (:init (free r1)
         (busy r1))
  (:goal (free r1)))
)",
                {5, 11, "undefined predicate 'busy'", "", "'busy'"});
}

TEST(PddlParseErrors, UndefinedPredicateInGoal) {
  problem_error(R"((define (problem p1)
  (:domain world)
  (:objects r1 - robot)
  (:init (free r1))
  (:goal (and (free r1)
              (happy r1))))
)",
                {6, 16, "undefined predicate 'happy'", "", "'happy'"});
}

TEST(PddlParseErrors, UndeclaredConstantInAction) {
  domain_error(R"((define (domain d)
  (:constants table)
  (:predicates (on ?x ?y))
  (:action a
    :parameters (?x)
    :effect (on ?x floor)))
)",
               {6, 20, "undeclared constant 'floor'", "", "'floor'"});
}

TEST(PddlParseErrors, UndeclaredObjectInInit) {
  problem_error(R"((define (problem p1)
  (:domain world)
  (:objects r1 - robot)
  (:init (free r1)
         (at r2 hall))
  (:goal (free r1)))
)",
                {5, 14, "undeclared object 'r2'", "", "'r2'"});
}

TEST(PddlParseErrors, UndeclaredObjectInGoal) {
  problem_error(R"((define (problem p1)
  (:domain world)
  (:objects r1 - robot)
  (:init (free r1))
  (:goal (at r1 kitchen)))
)",
                {5, 17, "undeclared object 'kitchen'", "", "'kitchen'"});
}

TEST(PddlParseErrors, UndefinedVariableInAction) {
  domain_error(R"((define (domain d)
  (:predicates (p ?x))
  (:action a
    :parameters (?x)
    :precondition (p ?y)
    :effect (p ?x)))
)",
               {5, 22, "undefined variable '?y'", "", "'?y'"});
}

TEST(PddlParseErrors, QuantifiedVariableUsedOutsideItsScope) {
  // ?z is bound only inside the exists; the second use (line 6, column 27) is free.
  domain_error(R"((define (domain d)
  (:predicates (p ?x))
  (:action a
    :parameters (?x)
    :precondition (and (exists (?z) (p ?z))
                       (p ?z))
    :effect (p ?x)))
)",
               {6, 27, "undefined variable '?z'", "", "'?z'"});
}

TEST(PddlParseErrors, UndefinedVariableInGoal) {
  problem_error(R"((define (problem p1)
  (:domain world)
  (:objects r1 - robot)
  (:init (free r1))
  (:goal (free ?r)))
)",
                {5, 16, "undefined variable '?r'", "", "'?r'"});
}

TEST(PddlParseErrors, VariableInInit) {
  problem_error(R"((define (problem p1)
  (:domain world)
  (:objects r1 - robot)
  (:init (free ?r1))
  (:goal (free r1)))
)",
                {4, 16, "variable '?r1' is not allowed here (ground atoms only)", "", "'?r1'"});
}

// ---------------------------------------------------------------- wrong arity

TEST(PddlParseErrors, WrongArityInPrecondition) {
  domain_error(R"((define (domain d)
  (:predicates (on ?x ?y))
  (:action a
    :parameters (?x ?y)
    :precondition (on ?x)
    :effect (on ?x ?y)))
)",
               {5, 20, "wrong number of arguments for predicate 'on': expected 2, found 1", "2 arguments",
                "1 arguments"});
}

TEST(PddlParseErrors, WrongArityInEffect) {
  domain_error(R"((define (domain d)
  (:predicates (on ?x ?y))
  (:action a
    :parameters (?x ?y)
    :effect (not (on ?x ?y ?x))))
)",
               {5, 19, "wrong number of arguments for predicate 'on': expected 2, found 3", "2 arguments",
                "3 arguments"});
}

TEST(PddlParseErrors, WrongArityInInit) {
  problem_error(R"((define (problem p1)
  (:domain world)
  (:objects r1 - robot)
  (:init (free r1)
         (at r1))
  (:goal (free r1)))
)",
                {5, 11, "wrong number of arguments for predicate 'at': expected 2, found 1", "2 arguments",
                 "1 arguments"});
}

TEST(PddlParseErrors, WrongArityInGoal) {
  problem_error(R"((define (problem p1)
  (:domain world)
  (:objects r1 - robot)
  (:init (free r1))
  (:goal (and (free r1)
              (free r1 hall))))
)",
                {6, 16, "wrong number of arguments for predicate 'free': expected 1, found 2", "1 arguments",
                 "2 arguments"});
}

TEST(PddlParseErrors, WrongArityOfAFunctionInInit) {
  problem_error(R"((define (problem p1)
  (:domain world)
  (:objects r1 - robot)
  (:init (free r1)
         (= (dist hall) 4))
  (:goal (free r1)))
)",
                {5, 14, "wrong number of arguments for function 'dist': expected 2, found 1", "", ""});
}

// ---------------------------------------------------------------- type errors

TEST(PddlParseErrors, ObjectOfTheWrongTypeInInit) {
  // The second argument of 'at' must be a room; the error points at it (column 17).
  problem_error(R"((define (problem p1)
  (:domain world)
  (:objects r1 - robot)
  (:init (free r1)
         (at r1 r1))
  (:goal (free r1)))
)",
                {5, 17, "argument 2 of 'at' ('r1') does not have the declared type 'room'", "", ""});
}

TEST(PddlParseErrors, ObjectOutsideAnEitherTypeInInit) {
  problem_error(R"((define (problem p1)
  (:domain world)
  (:objects r1 - robot)
  (:init (near hall)
         (near r1))
  (:goal (free r1)))
)",
                {5, 16, "argument 1 of 'near' ('r1') does not have the declared type 'room' or 'item'", "", ""});
}

TEST(PddlParseErrors, ConstantOfTheWrongTypeInAction) {
  domain_error(R"((define (domain d)
  (:requirements :typing)
  (:types block place)
  (:constants table - place)
  (:predicates (clear ?b - block))
  (:action a
    :effect (clear table)))
)",
               {7, 20, "argument 1 of 'clear' ('table') does not have the declared type 'block'", "", ""});
}

// ---------------------------------------------------------------- duplicates

TEST(PddlParseErrors, DuplicatePredicate) {
  // Names are case-insensitive: (P ?y) repeats (p ?x).
  domain_error(R"((define (domain d)
  (:predicates (p ?x)
               (q)
               (P ?y)))
)",
               {4, 17, "duplicate predicate 'p'", "", "'p'"});
}

TEST(PddlParseErrors, DuplicateAction) {
  domain_error(R"((define (domain d)
  (:predicates (p))
  (:action a :effect (p))
  (:action A :effect (not (p))))
)",
               {4, 12, "duplicate action 'a'", "", "'a'"});
}

TEST(PddlParseErrors, DuplicateObject) {
  problem_error(R"((define (problem p1)
  (:domain world)
  (:objects r1 r2 - robot
            R1 - robot)
  (:init (free r1))
  (:goal (free r1)))
)",
                {4, 13, "duplicate object 'r1'", "", "'r1'"});
}

TEST(PddlParseErrors, ObjectRepeatingADomainConstant) {
  problem_error(R"((define (problem p1)
  (:domain world)
  (:objects r1 - robot
            hall - room)
  (:init (free r1))
  (:goal (free r1)))
)",
                {4, 13, "duplicate object 'hall'", "", "'hall'"});
}

TEST(PddlParseErrors, DuplicateConstant) {
  domain_error(R"((define (domain d)
  (:constants a b
              c a))
)",
               {3, 17, "duplicate constant 'a'", "", "'a'"});
}

TEST(PddlParseErrors, DuplicateParameter) {
  domain_error(R"((define (domain d)
  (:predicates (p ?x))
  (:action a
    :parameters (?x ?y
                 ?x)
    :effect (p ?x)))
)",
               {5, 18, "duplicate parameter '?x'", "", "'?x'"});
}

TEST(PddlParseErrors, DuplicateType) {
  domain_error(R"((define (domain d)
  (:requirements :typing)
  (:types block room - object
          block))
)",
               {4, 11, "duplicate type 'block'", "", "'block'"});
}

TEST(PddlParseErrors, DuplicateGoal) {
  problem_error(R"((define (problem p1)
  (:domain world)
  (:objects r1 - robot)
  (:init (free r1))
  (:goal (free r1))
  (:goal (at r1 hall)))
)",
                {6, 4, "duplicate ':goal'", "", "':goal'"});
}

// ---------------------------------------------------------------- unsupported requirements

namespace {
// (:requirements :strips <req>) with <req> on line 3, column 18.
void unsupported_requirement(const std::string& req) {
  SCOPED_TRACE(req);
  domain_error("(define (domain d)\n  (:requirements :strips\n                 " + req + "))\n",
               {3, 18, "unsupported requirement '" + req + "'", "one of :strips :typing ... :action-costs",
                "'" + req + "'"});
}
}  // namespace

TEST(PddlParseErrors, UnsupportedRequirementDurativeActions) { unsupported_requirement(":durative-actions"); }
TEST(PddlParseErrors, UnsupportedRequirementNumericFluents) { unsupported_requirement(":numeric-fluents"); }
TEST(PddlParseErrors, UnsupportedRequirementDerivedPredicates) { unsupported_requirement(":derived-predicates"); }
TEST(PddlParseErrors, UnsupportedRequirementFluents) { unsupported_requirement(":fluents"); }

TEST(PddlParseErrors, UnsupportedRequirementInProblem) {
  problem_error(R"((define (problem p1)
  (:domain world)
  (:requirements :timed-initial-literals)
  (:init)
  (:goal (and)))
)",
                {3, 18, "unsupported requirement ':timed-initial-literals'", "one of :strips :typing ... :action-costs",
                 "':timed-initial-literals'"});
}

// ---------------------------------------------------------------- unsupported constructs

TEST(PddlParseErrors, DurativeActionSection) {
  domain_error(R"((define (domain d)
  (:predicates (p))
  (:durative-action fly
    :parameters ()
    :duration (= ?duration 1)))
)",
               {3, 4, "unsupported construct ':durative-action'", "", "':durative-action'"});
}

TEST(PddlParseErrors, DerivedSection) {
  domain_error(R"((define (domain d)
  (:predicates (p) (q))
  (:derived (q) (p)))
)",
               {3, 4, "unsupported construct ':derived'", "", "':derived'"});
}

TEST(PddlParseErrors, NumericComparisonInPrecondition) {
  domain_error(R"((define (domain d)
  (:predicates (p))
  (:functions (fuel) - number)
  (:action a
    :precondition (and (p)
                       (< (fuel) 3))
    :effect (not (p))))
)",
               {6, 25, "unsupported construct: numeric comparison '<'", "", "'<'"});
}

TEST(PddlParseErrors, DecreaseEffect) {
  domain_error(R"((define (domain d)
  (:predicates (p))
  (:functions (fuel) - number)
  (:action a
    :effect (decrease (fuel) 1)))
)",
               {5, 14, "unsupported construct 'decrease'", "", "'decrease'"});
}

TEST(PddlParseErrors, AssignEffect) {
  domain_error(R"((define (domain d)
  (:predicates (p))
  (:functions (fuel) - number)
  (:action a
    :effect (and (p) (assign (fuel) 1))))
)",
               {5, 23, "unsupported construct 'assign'", "", "'assign'"});
}

TEST(PddlParseErrors, IncreaseOfAFunctionOtherThanTotalCost) {
  domain_error(R"((define (domain d)
  (:predicates (p))
  (:functions (total-cost) - number (fuel) - number)
  (:action a
    :effect (increase (fuel) 1)))
)",
               {5, 24, "unsupported construct: 'increase' of 'fuel'", "", "'fuel'"});
}

TEST(PddlParseErrors, IncreaseOfAnUndeclaredTotalCost) {
  domain_error(R"((define (domain d)
  (:predicates (p))
  (:action a
    :effect (and (p)
                 (increase (total-cost) 1))))
)",
               {5, 29, "unsupported construct: 'increase' of 'total-cost'", "", "'total-cost'"});
}

TEST(PddlParseErrors, MetricMaximize) {
  problem_error(R"((define (problem p1)
  (:domain world)
  (:objects r1 - robot)
  (:init (free r1))
  (:goal (free r1))
  (:metric maximize (total-cost)))
)",
                {6, 12, "unsupported metric 'maximize'", "", "'maximize'"});
}

TEST(PddlParseErrors, NumberOutOfRangeInInit) {
  // A 400-digit value overflows a double; it must be a ParseError at the number.
  const std::string huge(400, '9');
  problem_error("(define (problem p1)\n  (:domain world)\n  (:init (= (dist hall hall) " + huge +
                    "))\n  (:goal (and)))\n",
                {3, 30, "number '" + huge + "' is out of range", "", "'" + huge + "'"});
}

// ---------------------------------------------------------------- wrong kind of file

TEST(PddlParseErrors, ProblemForADifferentDomain) {
  problem_error(R"((define (problem p1)
  (:domain other)
  (:init)
  (:goal (and)))
)",
                {2, 12, "problem is for domain 'other' but the domain is 'world'", "", "'other'"});
}

TEST(PddlParseErrors, ProblemFileWhereADomainIsExpected) {
  domain_error(R"(; a problem, not a domain
(define
  (problem p1)
  (:domain world))
)",
               {3, 4, "this is a problem file, but a domain was expected", "", "'problem'"});
}

TEST(PddlParseErrors, DomainFileWhereAProblemIsExpected) {
  expect_error([] { parse_problem_string(world(), kWorld, kFile); },
               {1, 10, "this is a domain file, but a problem was expected", "", "'domain'"});
}

TEST(PddlParseErrors, MissingGoal) {
  // Located at the ')' that closes the problem (line 4, column 20).
  problem_error(R"((define (problem p1)
  (:domain world)
  (:objects r1 - robot)
  (:init (free r1)))
)",
                {4, 20, "problem has no ':goal' section", "", ""});
}

TEST(PddlParseErrors, MissingInit) {
  problem_error(R"((define (problem p1)
  (:domain world)
  (:objects r1 - robot)
  (:goal (free r1))
)
)",
                {5, 1, "problem has no ':init' section", "", ""});
}

// ---------------------------------------------------------------- limits

TEST(PddlParseErrors, NestingDeeperThanTheConfiguredLimit) {
  // The 5th open parenthesis is the '(' of (p) on line 4, column 29.
  ParseLimits limits;
  limits.max_nesting_depth = 4;
  domain_error(R"((define (domain d)
  (:predicates (p))
  (:action a
    :precondition (and (and (p)))))
)",
               {4, 29, "nesting deeper than the limit of 4 parentheses", "", "'('"}, limits);
}

TEST(PddlParseErrors, NestingDeeperThanTheDefaultLimit) {
  const ParseLimits defaults;
  const int depth = defaults.max_nesting_depth;
  const std::string text = "; deep\n" + std::string(static_cast<std::size_t>(depth) + 10, '(');
  domain_error(text, {2, depth + 1, "nesting deeper than the limit of " + std::to_string(depth) + " parentheses", "",
                      "'('"});
}

TEST(PddlParseErrors, DomainStringOverTheSizeLimit) {
  const std::string text = "(define (domain d))";  // 19 bytes
  ParseLimits limits;
  limits.max_file_bytes = text.size();
  EXPECT_NO_THROW(parse_domain_string(text, kFile, limits));  // exactly at the limit is fine
  domain_error(text + "\n", {0, 0, "input is over the limit of 19 bytes", "", ""}, limits);
}

TEST(PddlParseErrors, ProblemStringOverTheSizeLimit) {
  ParseLimits limits;
  limits.max_file_bytes = 8;
  problem_error("(define (problem p) (:domain world) (:init) (:goal (and)))",
                {0, 0, "input is over the limit of 8 bytes", "", ""}, limits);
}

TEST(PddlParseErrors, DomainFileOverTheSizeLimit) {
  const std::string path = ::testing::TempDir() + "ctamp_parse_errors_big.pddl";
  {
    std::ofstream out(path, std::ios::binary);
    out << "(define (domain d)\n" << std::string(100, ' ') << ")\n";
  }
  ParseLimits limits;
  limits.max_file_bytes = 50;
  expect_error([&] { parse_domain_file(path, limits); },
               {0, 0, "file is 121 bytes, over the limit of 50 bytes", "", "", path});
  std::remove(path.c_str());
}

// ---------------------------------------------------------------- files

TEST(PddlParseErrors, MissingDomainFile) {
  const std::string path = "/nonexistent-ctamp-dir/missing-domain.pddl";
  expect_error([&] { parse_domain_file(path); }, {0, 0, "cannot open", "", "", path});
}

TEST(PddlParseErrors, MissingProblemFile) {
  const std::string path = "/nonexistent-ctamp-dir/missing-problem.pddl";
  expect_error([&] { parse_problem_file(world(), path); }, {0, 0, "cannot open", "", "", path});
}

TEST(PddlParseErrors, DirectoryGivenAsDomainFile) {
  // Must not report the directory's bogus seek size as "file is ... bytes".
  const std::string path = ::testing::TempDir();
  expect_error([&] { parse_domain_file(path); }, {0, 0, "it is a directory", "", "", path});
}

TEST(PddlParseErrors, ErrorsInAFileNameThePath) {
  const std::string path = ::testing::TempDir() + "ctamp_parse_errors_undef.pddl";
  {
    std::ofstream out(path, std::ios::binary);
    out << "(define (domain d)\n  (:predicates (p))\n  (:action a :effect (q)))\n";
  }
  expect_error([&] { parse_domain_file(path); }, {3, 23, "undefined predicate 'q'", "", "'q'", path});
  std::remove(path.c_str());
}
