// The engine's symbolic problems are built as ASTs (src/tamp/problem_builder.hpp):
// one is grounded and solved by the task planner, and a domain without what the
// engine needs is told what it lacks.
#include <gtest/gtest.h>

#include "../../src/tamp/problem_builder.hpp"
#include "ctamp/pddl/parser.hpp"
#include "ctamp/task/search.hpp"

namespace ctamp::tamp::detail {
namespace {

pddl::Domain shipped() { return pddl::parse_domain_file(std::string(CTAMP_PDDL_DIR) + "/mobile_manipulator/domain.pddl"); }

TEST(ProblemBuilder, AProblemOfTheShippedDomainIsSolved) {
  const pddl::Domain d = shipped();
  ProblemBuilder pb(d, "carry");
  for (const char* b : {"here", "there"}) pb.object(b, "base-pose");
  pb.object("old", "place");
  pb.object("slot", "place");
  pb.object("Cup.1", "item");  // any scene name: nothing is parsed
  pb.object("table", "surface");
  EXPECT_EQ(pb.object("here", "base-pose"), pb.object("here", "base-pose"));
  pb.fact("robot-at", {"here"});
  pb.fact("arm-at", {"tucked"});
  pb.fact("hand-empty", {});
  pb.fact("item-at", {"Cup.1", "old"});
  pb.fact("reachable", {"old", "here"});
  pb.fact("reachable", {"slot", "there"});
  pb.fact("place-free", {"slot"});
  pb.fact("in-region", {"slot", "table"});
  for (const char* a : {"here", "there"}) {
    for (const char* b : {"here", "there"}) pb.cost("drive-cost", {a, b}, std::string(a) == b ? 0.0 : 4.0);
  }
  pb.cost("arm-cost", {"tucked", "extended"}, 2.0);
  pb.cost("arm-cost", {"extended", "tucked"}, 2.0);
  pb.cost("arm-cost", {"tucked", "tucked"}, 0.0);
  pb.cost("arm-cost", {"extended", "extended"}, 0.0);
  for (const char* p : {"old", "slot"}) {
    pb.cost("grasp-cost", {p}, 1.0);
    pb.cost("release-cost", {p}, 1.0);
  }
  pb.goal("on", {"Cup.1", "table"});
  const auto task = task::GroundTask::ground(d, pb.problem());
  task::SearchOptions so;
  so.algorithm = task::SearchAlgorithm::kAStar;
  so.heuristic = task::HeuristicKind::kLmCut;
  const task::SearchResult r = task::search(*task, so);
  ASSERT_EQ(r.status, task::SearchStatus::kSolved);
  // Arm out, pick, arm in, drive, arm out, place: 2 + 1 + 2 + 4 + 2 + 1.
  EXPECT_DOUBLE_EQ(r.cost, 12.0);
  EXPECT_EQ(r.plan.size(), 6u);
}

TEST(ProblemBuilder, WhatTheDomainLacksIsNamed) {
  const pddl::Domain d = pddl::parse_domain_string(
      "(define (domain tiny) (:requirements :strips :typing) (:types base-pose) (:predicates (robot-at ?b - base-pose)))",
      "tiny.pddl");
  ProblemBuilder pb(d, "p");
  pb.object("here", "base-pose");
  try {
    pb.object("can", "item");
    ADD_FAILURE() << "an unknown type was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("tiny.pddl: the domain declares no type 'item'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(pb.fact("hand-empty", {}), std::invalid_argument);
  EXPECT_THROW(pb.fact("robot-at", {}), std::invalid_argument);            // wrong arity
  EXPECT_THROW(pb.object("here", "object"), std::invalid_argument);        // one name, two types
  EXPECT_THROW(pb.cost("drive-cost", {"here", "here"}, 1.0), std::invalid_argument);
  EXPECT_THROW(pb.fact("robot-at", {"nowhere"}), std::logic_error);       // undeclared object
}

}  // namespace
}  // namespace ctamp::tamp::detail
