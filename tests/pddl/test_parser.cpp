#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "ctamp/pddl/parser.hpp"

using namespace ctamp::pddl;

namespace {
const char* kTinyDomain = R"((define (domain Tiny)
  (:requirements :strips :typing :action-costs)
  (:types block - object small - block)
  (:constants Table - object)
  (:predicates (on ?x - block ?y - object) (clear ?x - object))
  (:functions (total-cost) - number (w ?b - block) - number)
  (:action Move
    :parameters (?b - block ?from ?to - object)
    :precondition (and (on ?b ?from) (clear ?b) (clear ?to) (not (= ?to ?b)))
    :effect (and (on ?b ?to) (not (on ?b ?from)) (clear ?from) (not (clear ?to))
                 (increase (total-cost) (w ?b)))))
)";
}  // namespace

TEST(PddlParser, ParsesTypesConstantsAndCaseInsensitiveNames) {
  Domain d = parse_domain_string(kTinyDomain, "tiny.pddl");
  EXPECT_EQ(d.name, "tiny");
  ASSERT_EQ(d.types.size(), 3u);
  EXPECT_TRUE(d.is_subtype(d.find_type("small"), d.find_type("block")));
  EXPECT_FALSE(d.is_subtype(d.find_type("block"), d.find_type("small")));
  ASSERT_EQ(d.constants.size(), 1u);
  EXPECT_EQ(d.constants[0].name, "table");
  ASSERT_EQ(d.actions.size(), 1u);
  const Action& a = d.actions[0];
  EXPECT_EQ(a.name, "move");
  EXPECT_EQ(a.num_params, 3);
  EXPECT_EQ(a.precondition.kind, Formula::Kind::kAnd);
  EXPECT_EQ(a.precondition.children.size(), 4u);
  EXPECT_EQ(a.precondition.children[3].kind, Formula::Kind::kNot);
  EXPECT_EQ(a.precondition.children[3].children[0].kind, Formula::Kind::kEquals);
  EXPECT_GE(d.total_cost_function, 0);
  ASSERT_EQ(a.effect.children.size(), 5u);
  EXPECT_EQ(a.effect.children[4].kind, Effect::Kind::kIncrease);
  EXPECT_EQ(a.effect.children[4].cost.kind, CostExpr::Kind::kFunction);
}

TEST(PddlParser, ProblemObjectsIncludeDomainConstantsFirst) {
  Domain d = parse_domain_string(kTinyDomain, "tiny.pddl");
  Problem p = parse_problem_string(d, R"((define (problem P1) (:domain tiny)
    (:objects A B - block C - small)
    (:init (on a table) (on b a) (on c table) (clear b) (clear c) (= (w a) 2) (= (w b) 1) (= (w c) 3))
    (:goal (and (on a b)))
    (:metric minimize (total-cost))))",
                                   "p1.pddl");
  ASSERT_EQ(p.objects.size(), 4u);
  EXPECT_EQ(p.objects[0].name, "table");
  EXPECT_EQ(p.find_object("c"), 3);
  EXPECT_TRUE(p.object_has_type(d, 3, {d.find_type("block")}));
  EXPECT_EQ(p.init.size(), 5u);
  EXPECT_EQ(p.init_functions.size(), 3u);
  EXPECT_TRUE(p.minimize_total_cost);
  EXPECT_EQ(to_string(d, p, p.init[1]), "(on b a)");
}

TEST(PddlParser, QuantifiersGetTheirOwnVariableSlots) {
  Domain d = parse_domain_string(R"((define (domain q) (:requirements :adl)
    (:predicates (p ?x) (q ?x ?y))
    (:action a :parameters (?x)
      :precondition (forall (?y) (imply (p ?y) (exists (?z) (q ?y ?z))))
      :effect (forall (?y) (when (p ?y) (not (p ?y)))))))");
  const Action& a = d.actions[0];
  EXPECT_EQ(a.num_params, 1);
  EXPECT_EQ(a.variables.size(), 4u);  // ?x, ?y (pre), ?z, ?y (effect)
  EXPECT_EQ(a.precondition.kind, Formula::Kind::kForall);
  EXPECT_EQ(a.effect.kind, Effect::Kind::kForall);
  EXPECT_EQ(a.effect.children[0].kind, Effect::Kind::kWhen);
}

TEST(PddlParser, ParsesFromAFile) {
  const std::string path = ::testing::TempDir() + "/ctamp_tiny_domain.pddl";
  std::ofstream(path) << kTinyDomain;
  Domain d = parse_domain_file(path);
  EXPECT_EQ(d.file, path);
  EXPECT_EQ(d.predicates.size(), 2u);
}

TEST(PddlParser, EveryBenchmarkInstanceParses) {
  const std::string base = std::string(CTAMP_BENCH_DIR) + "/ipc";
  std::ifstream list(base + "/instances.tsv");
  ASSERT_TRUE(list) << "missing " << base << "/instances.tsv";
  std::string line;
  int count = 0;
  while (std::getline(list, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    std::string dir, dom, prob;
    ss >> dir >> dom >> prob;
    Domain d = parse_domain_file(base + "/" + dir + "/" + dom);
    Problem p = parse_problem_file(d, base + "/" + dir + "/" + prob);
    EXPECT_FALSE(p.init.empty()) << dir << "/" << prob;
    ++count;
  }
  EXPECT_EQ(count, 60);
}
