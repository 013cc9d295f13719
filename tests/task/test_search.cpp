// Tests of the task planner's search (ctamp::task::search) and heuristics:
// plans validated by the independent lifted validator, optimality against an
// exhaustive uniform-cost search written here, admissibility, unsolvability,
// search views (other start states and goals), limits, statistics, determinism.

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>
#include <queue>
#include <set>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "../common/sample_pddl.hpp"
#include "../common/time_factor.hpp"
#include "task_test_util.hpp"

using namespace ctamp::task;
using ctamp::Termination;
using ctamp_task_test::expect_valid_plan;
using ctamp_task_test::ground_bench;
using ctamp_task_test::ground_text;
using ctamp_task_test::metric_cost;
using ctamp_task_test::ops_named;
using ctamp_task_test::replay;
using ctamp_task_test::state_of;
using ctamp_task_test::TaskPtr;

namespace {

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

const char* alg_name(SearchAlgorithm a) {
  switch (a) {
    case SearchAlgorithm::kFF: return "ff";
    case SearchAlgorithm::kGBFS: return "gbfs";
    case SearchAlgorithm::kWAStar: return "wastar";
    case SearchAlgorithm::kAnytime: return "anytime";
    case SearchAlgorithm::kAStar: return "astar";
  }
  return "?";
}
const char* h_name(HeuristicKind h) {
  switch (h) {
    case HeuristicKind::kFF: return "ff";
    case HeuristicKind::kAdd: return "add";
    case HeuristicKind::kMax: return "max";
    case HeuristicKind::kLmCut: return "lmcut";
    case HeuristicKind::kBlind: return "blind";
  }
  return "?";
}

const SearchAlgorithm kAllAlgorithms[] = {SearchAlgorithm::kFF, SearchAlgorithm::kGBFS, SearchAlgorithm::kWAStar,
                                          SearchAlgorithm::kAnytime, SearchAlgorithm::kAStar};
const HeuristicKind kRelaxedHeuristics[] = {HeuristicKind::kFF, HeuristicKind::kAdd, HeuristicKind::kMax,
                                            HeuristicKind::kLmCut};

SearchOptions options(SearchAlgorithm a, HeuristicKind h) {
  SearchOptions o;
  o.algorithm = a;
  o.heuristic = h;
  return o;
}

// ------------------------------------------------------------ exhaustive search

struct StateHash {
  std::size_t operator()(const State& s) const {
    std::size_t h = 0xcbf29ce484222325ull;
    for (std::uint64_t w : s.words()) h = (h ^ static_cast<std::size_t>(w)) * 0x100000001b3ull + (h >> 31);
    return h;
  }
};

/// Uniform-cost search (Dijkstra) over GroundTask::applicable/apply from `init`
/// to `goal`, with the task's metric costs. Returns kInfinity if no plan exists.
double uniform_cost_optimum(const GroundTask& t, const State& init, const Goal& goal, std::size_t max_states = 2000000) {
  std::unordered_map<State, double, StateHash> dist;
  using Entry = std::pair<double, State>;
  auto cmp = [](const Entry& a, const Entry& b) { return a.first > b.first; };
  std::priority_queue<Entry, std::vector<Entry>, decltype(cmp)> open(cmp);
  dist.emplace(init, 0.0);
  open.push({0.0, init});
  while (!open.empty()) {
    const Entry e = open.top();
    open.pop();
    if (e.first > dist[e.second]) continue;
    if (t.satisfies(e.second, goal)) return e.first;
    for (OpId o = 0; o < t.num_operators(); ++o) {
      if (!t.applicable(e.second, o)) continue;
      State c = t.apply(e.second, o);
      const double d = e.first + metric_cost(t, o);
      auto it = dist.find(c);
      if (it == dist.end() || d < it->second) {
        dist[c] = d;
        open.push({d, std::move(c)});
      }
    }
    if (dist.size() > max_states) {
      ADD_FAILURE() << "state space too large for the exhaustive check";
      return -1.0;
    }
  }
  return kInfinity;
}

/// The whole reachable state space with h* (optimal cost to the goal) per state,
/// by a backward Dijkstra from the goal states over the explicit graph.
struct StateSpace {
  std::vector<State> states;  // states[0] = init
  std::vector<double> hstar;
};

StateSpace explore(const GroundTask& t, const State& init, const Goal& goal, std::size_t max_states = 200000) {
  StateSpace sp;
  std::unordered_map<State, int, StateHash> id;
  std::vector<std::vector<std::pair<int, double>>> pred;  // reverse edges
  id.emplace(init, 0);
  sp.states.push_back(init);
  pred.emplace_back();
  for (std::size_t i = 0; i < sp.states.size(); ++i) {
    for (OpId o = 0; o < t.num_operators(); ++o) {
      if (!t.applicable(sp.states[i], o)) continue;
      State c = t.apply(sp.states[i], o);
      auto it = id.find(c);
      int cid;
      if (it == id.end()) {
        cid = static_cast<int>(sp.states.size());
        id.emplace(c, cid);
        sp.states.push_back(std::move(c));
        pred.emplace_back();
      } else {
        cid = it->second;
      }
      pred[static_cast<std::size_t>(cid)].push_back({static_cast<int>(i), metric_cost(t, o)});
    }
    if (sp.states.size() > max_states) {
      ADD_FAILURE() << "state space too large for the exhaustive check";
      break;
    }
  }
  sp.hstar.assign(sp.states.size(), kInfinity);
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  for (std::size_t i = 0; i < sp.states.size(); ++i) {
    if (t.satisfies(sp.states[i], goal)) {
      sp.hstar[i] = 0.0;
      open.push({0.0, static_cast<int>(i)});
    }
  }
  while (!open.empty()) {
    const auto [d, s] = open.top();
    open.pop();
    if (d > sp.hstar[static_cast<std::size_t>(s)]) continue;
    for (const auto& [p, c] : pred[static_cast<std::size_t>(s)]) {
      if (d + c < sp.hstar[static_cast<std::size_t>(p)]) {
        sp.hstar[static_cast<std::size_t>(p)] = d + c;
        open.push({d + c, p});
      }
    }
  }
  return sp;
}

// ------------------------------------------------------------ inline instances

// A line of rooms r1..r5 (walk costs 1 either way) and a teleport r1 -> r5 costing 5.
// Optimum 4: a plan either teleports (>= 5) or walks across each of the 4 gaps (>= 4).
const char* kLine = R"((define (domain line)
  (:requirements :strips :action-costs)
  (:predicates (at ?r) (step ?a ?b) (jump ?a ?b))
  (:functions (total-cost) - number)
  (:action walk :parameters (?a ?b)
    :precondition (and (at ?a) (step ?a ?b))
    :effect (and (not (at ?a)) (at ?b) (increase (total-cost) 1)))
  (:action teleport :parameters (?a ?b)
    :precondition (and (at ?a) (jump ?a ?b))
    :effect (and (not (at ?a)) (at ?b) (increase (total-cost) 5)))))";
const char* kLineProblem = R"((define (problem line5) (:domain line)
  (:objects r1 r2 r3 r4 r5)
  (:init (at r1) (step r1 r2) (step r2 r3) (step r3 r4) (step r4 r5)
         (step r2 r1) (step r3 r2) (step r4 r3) (step r5 r4) (jump r1 r5) (= (total-cost) 0))
  (:goal (at r5))
  (:metric minimize (total-cost))))";

// The Sussman anomaly in the 4-operator blocks world. Optimum 6: each of a, b
// and c must leave its place, and moving a block takes two actions (take, put).
using ctamp::test::kBlocks;
using ctamp::test::kSussman;

// A weighted DAG: s->t 10; s->a->b->t 2+2+2 = 6; s->c->t 3+4 = 7. The only
// three paths cost 10, 6 and 7: the optimum 6 takes the most steps (3).
const char* kGraph = R"((define (domain graph)
  (:requirements :strips :typing :action-costs)
  (:types node)
  (:predicates (at ?n - node) (edge ?a ?b - node))
  (:functions (total-cost) - number (w ?a ?b - node) - number)
  (:action go :parameters (?a ?b - node)
    :precondition (and (at ?a) (edge ?a ?b))
    :effect (and (not (at ?a)) (at ?b) (increase (total-cost) (w ?a ?b))))))";
const char* kGraphProblem = R"((define (problem dag) (:domain graph)
  (:objects s a b c t - node)
  (:init (at s) (edge s t) (edge s a) (edge a b) (edge b t) (edge s c) (edge c t)
         (= (w s t) 10) (= (w s a) 2) (= (w a b) 2) (= (w b t) 2) (= (w s c) 3) (= (w c t) 4)
         (= (total-cost) 0))
  (:goal (at t))
  (:metric minimize (total-cost))))";

// Zero-cost actions: take-key costs 0 (no increase under the metric).
// Optimum 2: enter (1) is needed, and open needs unlock (1) or smash (3).
const char* kKeys = R"((define (domain keys)
  (:requirements :strips :action-costs)
  (:predicates (has-key) (open) (inside))
  (:functions (total-cost) - number)
  (:action take-key :parameters () :precondition (and) :effect (has-key))
  (:action unlock :parameters () :precondition (has-key) :effect (and (open) (increase (total-cost) 1)))
  (:action smash :parameters () :precondition (and) :effect (and (open) (increase (total-cost) 3)))
  (:action enter :parameters () :precondition (open) :effect (and (inside) (increase (total-cost) 1)))))";
const char* kKeysProblem = R"((define (problem keys1) (:domain keys)
  (:init (= (total-cost) 0))
  (:goal (inside))
  (:metric minimize (total-cost))))";

// Conditional effects: one action (both, after prepare) achieves two goals.
// Optimum 4 (prepare 2 + both 2); direct costs 5; spoil only deletes the conditions.
const char* kTwin = R"((define (domain twin)
  (:requirements :strips :conditional-effects :action-costs)
  (:predicates (p) (c1) (c2) (g1) (g2))
  (:functions (total-cost) - number)
  (:action prepare :parameters () :precondition (and) :effect (and (p) (increase (total-cost) 2)))
  (:action both :parameters () :precondition (p)
    :effect (and (when (c1) (g1)) (when (c2) (g2)) (increase (total-cost) 2)))
  (:action direct :parameters () :precondition (and) :effect (and (g1) (g2) (increase (total-cost) 5)))
  (:action spoil :parameters () :precondition (and)
    :effect (and (not (c1)) (not (c2)) (increase (total-cost) 1)))))";
const char* kTwinProblem = R"((define (problem twin1) (:domain twin)
  (:init (c1) (c2) (= (total-cost) 0))
  (:goal (and (g1) (g2)))
  (:metric minimize (total-cost))))";

struct Inline {
  const char* name;
  const char* domain;
  const char* problem;
  double optimum;  // proven by hand above
};

const Inline kOptimalInline[] = {
    {"line", kLine, kLineProblem, 4.0},
    {"sussman", kBlocks, kSussman, 6.0},
    {"dag", kGraph, kGraphProblem, 6.0},
    {"keys", kKeys, kKeysProblem, 2.0},
};

// ------------------------------------------------------------ the algorithm x heuristic matrix

struct Bench {
  const char* dir;
  const char* problem;
  double optimum;  // optimal cost, from an exhaustive uniform-cost search run offline
};

// gripper-1 (11) and blocks-6-0 (12) are also checked by the exhaustive test below.
const Bench kMatrixInstances[] = {
    {"gripper", "prob01.pddl", 11},           {"blocks", "probBLOCKS-6-0.pddl", 12},
    {"miconic-simpleadl", "s5-0.pddl", 14},   {"elevators-sat08", "p01.pddl", 52},
    {"woodworking-sat08", "p01.pddl", 110},   {"logistics", "problogistics-6-0.pddl", 25},
};

class SearchMatrix : public ::testing::TestWithParam<Bench> {};

TEST_P(SearchMatrix, EveryAlgorithmAndHeuristicFindsAValidPlan) {
  const Bench& b = GetParam();
  const TaskPtr t = ground_bench(b.dir, b.problem);
  for (SearchAlgorithm a : kAllAlgorithms) {
    for (HeuristicKind h : kRelaxedHeuristics) {
      const bool elevators = std::string(b.dir) == "elevators-sat08";
      if (a == SearchAlgorithm::kAStar && h == HeuristicKind::kMax && elevators) continue;  // ~5 s; lmcut covers it
      SCOPED_TRACE(std::string(alg_name(a)) + "/" + h_name(h));
      SearchOptions o = options(a, h);
      if (a == SearchAlgorithm::kAnytime) {
        // Bounded so that the test does not depend on the machine's speed much
        // (the first plan with LM-cut takes over 2 s under the sanitizers).
        o.termination = Termination::after_seconds(2.0 * ctamp::test_support::time_scale());
        o.termination.set_max_expansions(100000);
      }
      const SearchResult r = search(*t, o);
      expect_valid_plan(*t, r);
      EXPECT_GE(r.cost, b.optimum - 1e-9) << "cheaper than the optimum";
      if (a == SearchAlgorithm::kAStar && (h == HeuristicKind::kLmCut || h == HeuristicKind::kMax)) {
        EXPECT_NEAR(r.cost, b.optimum, 1e-9) << "A* with an admissible heuristic must be optimal";
      }
      if (a == SearchAlgorithm::kAnytime) {
        EXPECT_GE(r.stats.plans_found, 1u);
      }
    }
  }
}

TEST_P(SearchMatrix, AnytimeIsNoWorseThanItsFirstGreedyPlan) {
  const Bench& b = GetParam();
  const TaskPtr t = ground_bench(b.dir, b.problem);
  const SearchResult g = search(*t, options(SearchAlgorithm::kGBFS, HeuristicKind::kFF));
  SearchOptions o = options(SearchAlgorithm::kAnytime, HeuristicKind::kFF);
  o.termination = Termination::after_seconds(2.0 * ctamp::test_support::time_scale());
  o.termination.set_max_expansions(100000);
  const SearchResult r = search(*t, o);
  ASSERT_EQ(g.status, SearchStatus::kSolved);
  expect_valid_plan(*t, r);
  EXPECT_LE(r.cost, g.cost + 1e-9);
}

TEST_P(SearchMatrix, WithoutHelpfulActions) {
  const Bench& b = GetParam();
  const TaskPtr t = ground_bench(b.dir, b.problem);
  for (SearchAlgorithm a : {SearchAlgorithm::kFF, SearchAlgorithm::kGBFS, SearchAlgorithm::kWAStar}) {
    SCOPED_TRACE(alg_name(a));
    SearchOptions o = options(a, HeuristicKind::kFF);
    o.helpful_actions = false;
    const SearchResult r = search(*t, o);
    expect_valid_plan(*t, r);
  }
}

TEST_P(SearchMatrix, GreedyWithAndWithoutLandmarks) {
  const Bench& b = GetParam();
  const TaskPtr t = ground_bench(b.dir, b.problem);
  for (bool landmarks : {true, false}) {
    SCOPED_TRACE(landmarks ? "landmarks" : "no landmarks");
    SearchOptions o = options(SearchAlgorithm::kGBFS, HeuristicKind::kFF);
    o.landmarks = landmarks;
    const SearchResult r = search(*t, o);
    ASSERT_EQ(r.status, SearchStatus::kSolved);
    expect_valid_plan(*t, r);
  }
}

TEST_P(SearchMatrix, FFWithAndWithoutGoalAgenda) {
  const Bench& b = GetParam();
  const TaskPtr t = ground_bench(b.dir, b.problem);
  for (bool agenda : {true, false}) {
    SCOPED_TRACE(agenda ? "goal agenda" : "no goal agenda");
    SearchOptions o = options(SearchAlgorithm::kFF, HeuristicKind::kFF);
    o.goal_agenda = agenda;
    const SearchResult r = search(*t, o);
    expect_valid_plan(*t, r);
    EXPECT_GE(r.cost, b.optimum - 1e-9);
    if (!agenda) {
      EXPECT_EQ(r.stats.agenda_entries, 1);
    }
    EXPECT_GE(r.stats.agenda_entries, 1);
  }
}

INSTANTIATE_TEST_SUITE_P(Ipc, SearchMatrix, ::testing::ValuesIn(kMatrixInstances),
                         [](const ::testing::TestParamInfo<Bench>& i) {
                           std::string n = std::string(i.param.dir) + "_" + i.param.problem;
                           for (char& c : n) {
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return n;
                         });

// ------------------------------------------------------------ optimality

TEST(SearchOptimal, AStarMatchesHandProvenOptima) {
  for (const Inline& in : kOptimalInline) {
    SCOPED_TRACE(in.name);
    const TaskPtr t = ground_text(in.domain, in.problem);
    for (HeuristicKind h : {HeuristicKind::kLmCut, HeuristicKind::kMax, HeuristicKind::kBlind}) {
      SCOPED_TRACE(h_name(h));
      const SearchResult r = search(*t, options(SearchAlgorithm::kAStar, h));
      expect_valid_plan(*t, r);
      EXPECT_NEAR(r.cost, in.optimum, 1e-9);
    }
  }
}

TEST(SearchOptimal, CheapestPlanHasMoreStepsThanShortest) {
  const TaskPtr line = ground_text(kLine, kLineProblem);
  const SearchResult r = search(*line, options(SearchAlgorithm::kAStar, HeuristicKind::kLmCut));
  expect_valid_plan(*line, r);
  EXPECT_EQ(r.plan.size(), 4u);
  for (OpId o : r.plan) EXPECT_EQ(line->op(o).name.rfind("(walk", 0), 0u) << line->op(o).name;

  const TaskPtr dag = ground_text(kGraph, kGraphProblem);
  const SearchResult d = search(*dag, options(SearchAlgorithm::kAStar, HeuristicKind::kLmCut));
  expect_valid_plan(*dag, d);
  EXPECT_EQ(format_plan(*dag, d.plan), "(go s a)\n(go a b)\n(go b t)\n");
}

TEST(SearchOptimal, CostModes) {
  const TaskPtr t = ground_text(kLine, kLineProblem);
  SearchOptions o = options(SearchAlgorithm::kAStar, HeuristicKind::kLmCut);
  o.cost_mode = SearchOptions::CostMode::kUnit;  // count actions: the teleport wins
  const SearchResult unit = search(*t, o);
  expect_valid_plan(*t, unit);
  EXPECT_EQ(unit.plan.size(), 1u);
  EXPECT_NEAR(unit.cost, 5.0, 1e-9) << "cost is reported under the metric";
  o.cost_mode = SearchOptions::CostMode::kCosts;
  const SearchResult costs = search(*t, o);
  expect_valid_plan(*t, costs);
  EXPECT_NEAR(costs.cost, 4.0, 1e-9);
}

// Exhaustive instances: benchmark tasks small enough for uniform-cost search.
struct Exhaustive {
  std::string name;
  TaskPtr task;
};
std::vector<Exhaustive> exhaustive_instances(bool with_conditional_effects) {
  std::vector<Exhaustive> v;
  v.push_back({"gripper-1", ground_bench("gripper", "prob01.pddl")});
  v.push_back({"blocks-6-0", ground_bench("blocks", "probBLOCKS-6-0.pddl")});
  v.push_back({"woodworking-1", ground_bench("woodworking-sat08", "p01.pddl")});
  for (const Inline& in : kOptimalInline) v.push_back({in.name, ground_text(in.domain, in.problem)});
  if (with_conditional_effects) {
    v.push_back({"miconic-s1-0", ground_bench("miconic-simpleadl", "s1-0.pddl")});
    v.push_back({"miconic-s5-0", ground_bench("miconic-simpleadl", "s5-0.pddl")});
  }
  return v;
}

TEST(SearchOptimal, AStarMatchesExhaustiveUniformCostSearch) {
  for (const Exhaustive& e : exhaustive_instances(true)) {
    SCOPED_TRACE(e.name);
    const GroundTask& t = *e.task;
    const double opt = uniform_cost_optimum(t, t.initial_state(), t.goal());
    ASSERT_TRUE(std::isfinite(opt));
    const StateSpace sp = explore(t, t.initial_state(), t.goal());
    EXPECT_NEAR(sp.hstar[0], opt, 1e-9) << "the two exhaustive searches disagree";
    for (HeuristicKind h : {HeuristicKind::kLmCut, HeuristicKind::kMax}) {
      SCOPED_TRACE(h_name(h));
      const SearchResult r = search(t, options(SearchAlgorithm::kAStar, h));
      expect_valid_plan(t, r);
      EXPECT_NEAR(r.cost, opt, 1e-9);
    }
  }
}

// A* from other start states of the same task (views) against h*.
TEST(SearchOptimal, AStarFromOtherStatesMatchesExhaustiveOptimum) {
  for (const Exhaustive& e : exhaustive_instances(false)) {
    SCOPED_TRACE(e.name);
    const GroundTask& t = *e.task;
    const StateSpace sp = explore(t, t.initial_state(), t.goal());
    const std::size_t n = sp.states.size();
    for (std::size_t k : {n / 4, n / 2, (3 * n) / 4, n - 1}) {
      SCOPED_TRACE("state " + std::to_string(k));
      for (HeuristicKind h : {HeuristicKind::kLmCut, HeuristicKind::kMax}) {
        SCOPED_TRACE(h_name(h));
        const SearchResult r = search(t, sp.states[k], t.goal(), options(SearchAlgorithm::kAStar, h));
        if (sp.hstar[k] == kInfinity) {
          EXPECT_EQ(r.status, SearchStatus::kUnsolvable);
          continue;
        }
        ASSERT_EQ(r.status, SearchStatus::kSolved) << r.message;
        EXPECT_NEAR(replay(t, sp.states[k], t.goal(), r.plan), sp.hstar[k], 1e-9);
        EXPECT_NEAR(r.cost, sp.hstar[k], 1e-9);
      }
    }
  }
}

// h(s) <= h*(s) on every reachable state, and h = infinity only on dead ends.
void expect_admissible(const GroundTask& t, HeuristicKind kind) {
  const StateSpace sp = explore(t, t.initial_state(), t.goal());
  const auto h = make_heuristic(t, kind, /*use_costs=*/true);
  EXPECT_TRUE(h->admissible());
  int violations = 0;
  for (std::size_t i = 0; i < sp.states.size(); ++i) {
    const double v = h->evaluate(sp.states[i], t.goal());
    if (sp.hstar[i] == kInfinity) continue;
    if (v > sp.hstar[i] + 1e-9 && violations++ < 3) {
      ADD_FAILURE() << h_name(kind) << " = " << v << " > h* = " << sp.hstar[i] << " in state " << i
                    << (i == 0 ? " (the initial state)" : "");
    }
    if (t.satisfies(sp.states[i], t.goal())) {
      EXPECT_EQ(v, 0.0);
    }
  }
  EXPECT_EQ(violations, 0);
}

TEST(Admissibility, HMaxNeverExceedsTheOptimum) {
  for (const Exhaustive& e : exhaustive_instances(true)) {
    SCOPED_TRACE(e.name);
    expect_admissible(*e.task, HeuristicKind::kMax);
  }
  const TaskPtr twin = ground_text(kTwin, kTwinProblem);
  expect_admissible(*twin, HeuristicKind::kMax);
}

TEST(Admissibility, LmCutNeverExceedsTheOptimum) {
  for (const Exhaustive& e : exhaustive_instances(false)) {
    SCOPED_TRACE(e.name);
    expect_admissible(*e.task, HeuristicKind::kLmCut);
  }
}

TEST(Admissibility, LmCutWithConditionalEffects) {
  const TaskPtr twin = ground_text(kTwin, kTwinProblem);
  expect_admissible(*twin, HeuristicKind::kLmCut);
  expect_admissible(*ground_bench("miconic-simpleadl", "s5-0.pddl"), HeuristicKind::kLmCut);
}

TEST(SearchOptimal, AStarLmCutOptimalWithConditionalEffects) {
  const TaskPtr t = ground_text(kTwin, kTwinProblem);
  EXPECT_NEAR(uniform_cost_optimum(*t, t->initial_state(), t->goal()), 4.0, 1e-9);
  const SearchResult r = search(*t, options(SearchAlgorithm::kAStar, HeuristicKind::kLmCut));
  expect_valid_plan(*t, r);
  EXPECT_NEAR(r.cost, 4.0, 1e-9);
}

TEST(SearchOptimal, AStarMaxOptimalWithConditionalEffects) {
  const TaskPtr t = ground_text(kTwin, kTwinProblem);
  EXPECT_NEAR(uniform_cost_optimum(*t, t->initial_state(), t->goal()), 4.0, 1e-9);
  const SearchResult r = search(*t, options(SearchAlgorithm::kAStar, HeuristicKind::kMax));
  expect_valid_plan(*t, r);
  EXPECT_NEAR(r.cost, 4.0, 1e-9);
  EXPECT_EQ(format_plan(*t, r.plan), "(prepare)\n(both)\n");
}

// ------------------------------------------------------------ unsolvable

// treasure needs (magic), which nothing adds: unreachable even in the relaxation.
const char* kTreasure = R"((define (domain treasure)
  (:requirements :strips :conditional-effects)
  (:predicates (at ?r) (door ?a ?b) (magic) (treasure))
  (:action go :parameters (?a ?b)
    :precondition (and (at ?a) (door ?a ?b))
    :effect (and (not (at ?a)) (at ?b)))
  (:action dig :parameters (?r)
    :precondition (at ?r)
    :effect (and (not (magic)) (when (magic) (treasure))))))";
const char* kTreasureProblem = R"((define (problem t1) (:domain treasure)
  (:objects r1 r2)
  (:init (at r1) (door r1 r2) (door r2 r1))
  (:goal (and (at r2) (treasure)))))";

// gold is fluent (f deletes it) but nothing adds it.
const char* kNoAdd = R"((define (domain noadd)
  (:requirements :strips)
  (:predicates (a) (b) (gold))
  (:action f :parameters () :precondition (a) :effect (and (b) (not (gold))))))";
const char* kNoAddProblem = R"((define (problem n1) (:domain noadd)
  (:init (a))
  (:goal (and (b) (gold)))))";

// One-way doors r1 -> r2 -> r3: seeing r3 is relaxed-reachable, but then the
// agent can never return to r1.
const char* kOneWay = R"((define (domain oneway)
  (:requirements :strips)
  (:predicates (at ?r) (door ?a ?b) (seen ?r))
  (:action go :parameters (?a ?b)
    :precondition (and (at ?a) (door ?a ?b))
    :effect (and (not (at ?a)) (at ?b) (seen ?b)))))";
const char* kOneWayProblem = R"((define (problem ow1) (:domain oneway)
  (:objects r1 r2 r3)
  (:init (at r1) (door r1 r2) (door r2 r3))
  (:goal (and (seen r3) (at r1)))))";

// A single token is consumed by either use: both goals need it.
const char* kToken = R"((define (domain token)
  (:requirements :strips)
  (:predicates (token) (done1) (done2))
  (:action use1 :parameters () :precondition (token) :effect (and (not (token)) (done1)))
  (:action use2 :parameters () :precondition (token) :effect (and (not (token)) (done2)))))";
const char* kTokenProblem = R"((define (problem tk1) (:domain token)
  (:init (token))
  (:goal (and (done1) (done2)))))";

void expect_unsolvable_everywhere(const GroundTask& t, bool relaxed_proof) {
  for (SearchAlgorithm a : kAllAlgorithms) {
    for (HeuristicKind h : {HeuristicKind::kFF, HeuristicKind::kMax, HeuristicKind::kLmCut}) {
      SCOPED_TRACE(std::string(alg_name(a)) + "/" + h_name(h));
      const SearchResult r = search(t, options(a, h));
      EXPECT_EQ(r.status, SearchStatus::kUnsolvable) << to_string(r.status) << ": " << r.message;
      EXPECT_TRUE(r.plan.empty());
      if (relaxed_proof) {
        EXPECT_EQ(r.stats.expansions, 0u) << "relaxed reachability proves it without search";
      }
      if (!relaxed_proof && a == SearchAlgorithm::kFF) {
        EXPECT_TRUE(r.stats.ehc_failed);
      }
    }
  }
}

TEST(SearchUnsolvable, GoalUnreachableInTheRelaxation) {
  const TaskPtr t = ground_text(kTreasure, kTreasureProblem);
  EXPECT_EQ(uniform_cost_optimum(*t, t->initial_state(), t->goal()), kInfinity);
  expect_unsolvable_everywhere(*t, true);
  if (!t->goal().impossible) {
    const SearchResult r = search(*t, options(SearchAlgorithm::kGBFS, HeuristicKind::kFF));
    EXPECT_TRUE(contains(r.message, "relaxation")) << r.message;
  }
}

TEST(SearchUnsolvable, GoalFactThatNoActionAdds) {
  const TaskPtr t = ground_text(kNoAdd, kNoAddProblem);
  expect_unsolvable_everywhere(*t, true);
  // Without pruning the fact exists and the search itself must prove it.
  GroundingOptions opt;
  opt.prune_unreachable = false;
  const TaskPtr u = ground_text(kNoAdd, kNoAddProblem, opt);
  ASSERT_GE(u->find_fact("(gold)"), 0);
  EXPECT_FALSE(u->goal().impossible);
  expect_unsolvable_everywhere(*u, true);
  const SearchResult r = search(*u, options(SearchAlgorithm::kFF, HeuristicKind::kFF));
  EXPECT_TRUE(contains(r.message, "relaxation")) << r.message;
}

TEST(SearchUnsolvable, OneWayDoor) {
  const TaskPtr t = ground_text(kOneWay, kOneWayProblem);
  const auto h = make_heuristic(*t, HeuristicKind::kMax, false);
  EXPECT_LT(h->evaluate(t->initial_state(), t->goal()), kInfinity) << "must be relaxed-solvable";
  EXPECT_EQ(uniform_cost_optimum(*t, t->initial_state(), t->goal()), kInfinity);
  expect_unsolvable_everywhere(*t, false);
}

TEST(SearchUnsolvable, ConsumedResourceNeededTwice) {
  const TaskPtr t = ground_text(kToken, kTokenProblem);
  const auto h = make_heuristic(*t, HeuristicKind::kFF, false);
  EXPECT_LT(h->evaluate(t->initial_state(), t->goal()), kInfinity) << "must be relaxed-solvable";
  EXPECT_EQ(uniform_cost_optimum(*t, t->initial_state(), t->goal()), kInfinity);
  expect_unsolvable_everywhere(*t, false);
}

// ------------------------------------------------------------ views

TEST(SearchViews, OtherInitialStateAndGoalOnOneGroundedTask) {
  const TaskPtr t = ground_bench("gripper", "prob01.pddl");
  const State init = state_of(*t, {"(at-robby roomb)", "(at ball1 roomb)", "(at ball2 rooma)", "(carry ball3 left)",
                                   "(at ball4 roomb)", "(free right)"});
  Goal goal;
  for (const char* f : {"(at ball1 rooma)", "(at ball3 rooma)", "(carry ball4 right)"}) {
    const FactId id = t->find_fact(f);
    ASSERT_GE(id, 0) << f;
    goal.pos.push_back(id);
  }
  goal.neg.push_back(t->find_fact("(at-robby rooma)"));  // end in roomb
  ASSERT_GE(goal.neg[0], 0);
  ASSERT_FALSE(t->satisfies(init, goal));
  const double opt = uniform_cost_optimum(*t, init, goal);
  ASSERT_TRUE(std::isfinite(opt));
  for (SearchAlgorithm a : kAllAlgorithms) {
    for (HeuristicKind h : kRelaxedHeuristics) {
      SCOPED_TRACE(std::string(alg_name(a)) + "/" + h_name(h));
      const SearchResult r = search(*t, init, goal, options(a, h));
      ASSERT_EQ(r.status, SearchStatus::kSolved) << r.message;
      const double c = replay(*t, init, goal, r.plan);
      EXPECT_NEAR(c, r.cost, 1e-9);
      EXPECT_GE(r.cost, opt - 1e-9);
      if (a == SearchAlgorithm::kAStar && (h == HeuristicKind::kLmCut || h == HeuristicKind::kMax)) {
        EXPECT_NEAR(r.cost, opt, 1e-9);
      }
    }
  }
  // The task's own view is unchanged by the calls above.
  expect_valid_plan(*t, search(*t, options(SearchAlgorithm::kFF, HeuristicKind::kFF)));
}

TEST(SearchViews, GoalAlreadyHoldsAndImpossibleGoal) {
  const TaskPtr t = ground_bench("gripper", "prob01.pddl");
  Goal here;
  here.pos.push_back(t->find_fact("(at ball1 rooma)"));
  here.neg.push_back(t->find_fact("(at-robby roomb)"));
  Goal impossible = here;
  impossible.impossible = true;
  for (SearchAlgorithm a : kAllAlgorithms) {
    SCOPED_TRACE(alg_name(a));
    const SearchResult u = search(*t, t->initial_state(), impossible, options(a, HeuristicKind::kFF));
    EXPECT_EQ(u.status, SearchStatus::kUnsolvable) << u.message;
    const SearchResult r = search(*t, t->initial_state(), here, options(a, HeuristicKind::kFF));
    EXPECT_EQ(r.status, SearchStatus::kSolved) << r.message;
    EXPECT_TRUE(r.plan.empty());
    EXPECT_EQ(r.cost, 0.0);
  }
}

// No operator is ever applicable (q never holds); the initial state is a goal state.
const char* kStill = R"((define (domain still)
  (:requirements :strips)
  (:predicates (p) (q))
  (:action make-p :parameters () :precondition (q) :effect (p))))";
const char* kStillProblem = R"((define (problem still1) (:domain still)
  (:init (p))
  (:goal (p))))";

TEST(SearchViews, WeightedAStarWhenTheStartIsAGoal) {
  const TaskPtr t = ground_text(kStill, kStillProblem);
  ASSERT_TRUE(t->satisfies(t->initial_state(), t->goal()));
  for (SearchAlgorithm a : kAllAlgorithms) {
    SCOPED_TRACE(alg_name(a));
    const SearchResult r = search(*t, options(a, HeuristicKind::kFF));
    EXPECT_EQ(r.status, SearchStatus::kSolved) << r.message;
    EXPECT_TRUE(r.plan.empty());
  }
  const TaskPtr g = ground_bench("gripper", "prob01.pddl");
  Goal here;
  here.pos.push_back(g->find_fact("(at ball1 rooma)"));
  const SearchResult r = search(*g, g->initial_state(), here, options(SearchAlgorithm::kWAStar, HeuristicKind::kFF));
  EXPECT_EQ(r.status, SearchStatus::kSolved) << r.message;
  EXPECT_TRUE(r.plan.empty());
}

TEST(SearchViews, TrivialTaskWithoutOperators) {
  // The same task for the algorithms that handle it.
  const TaskPtr t = ground_text(kStill, kStillProblem);
  EXPECT_EQ(t->num_operators(), 0);
  for (SearchAlgorithm a : {SearchAlgorithm::kFF, SearchAlgorithm::kGBFS, SearchAlgorithm::kAnytime,
                            SearchAlgorithm::kAStar}) {
    SCOPED_TRACE(alg_name(a));
    const SearchResult r = search(*t, options(a, HeuristicKind::kFF));
    EXPECT_EQ(r.status, SearchStatus::kSolved) << r.message;
    EXPECT_TRUE(r.plan.empty());
    EXPECT_EQ(r.cost, 0.0);
  }
}

TEST(SearchViews, StartStateTheProblemNeverReaches) {
  // Grounded without pruning, the task also covers the disconnected part of the map.
  const char* roads = R"((define (domain roads)
  (:requirements :strips)
  (:predicates (at ?p) (road ?a ?b))
  (:action drive :parameters (?a ?b)
    :precondition (and (at ?a) (road ?a ?b))
    :effect (and (not (at ?a)) (at ?b)))))";
  const char* problem = R"((define (problem r) (:domain roads)
  (:objects p1 p2 p3 p4 p5)
  (:init (at p1) (road p1 p2) (road p2 p3) (road p4 p5) (road p5 p3))
  (:goal (at p3))))";
  GroundingOptions opt;
  opt.prune_unreachable = false;
  const TaskPtr t = ground_text(roads, problem, opt);
  const State init = state_of(*t, {"(at p4)"});
  Goal goal;
  goal.pos.push_back(t->find_fact("(at p3)"));
  for (SearchAlgorithm a : kAllAlgorithms) {
    SCOPED_TRACE(alg_name(a));
    const SearchResult r = search(*t, init, goal, options(a, HeuristicKind::kFF));
    ASSERT_EQ(r.status, SearchStatus::kSolved) << r.message;
    EXPECT_EQ(format_plan(*t, r.plan), "(drive p4 p5)\n(drive p5 p3)\n");
    replay(*t, init, goal, r.plan);
  }
  // With pruning the fact does not exist at all.
  EXPECT_EQ(ground_text(roads, problem)->find_fact("(at p4)"), -1);
}

TEST(SearchViews, ComplexGoalsAreSolvedWithoutArtificialSteps) {
  const char* roads = R"((define (domain roads)
  (:requirements :strips :disjunctive-preconditions :existential-preconditions)
  (:predicates (at ?p) (road ?a ?b) (visited ?p))
  (:action drive :parameters (?a ?b)
    :precondition (and (at ?a) (road ?a ?b))
    :effect (and (not (at ?a)) (at ?b) (visited ?b)))))";
  for (const char* goal : {"(or (visited p4) (and (visited p2) (at p1)))",
                           "(exists (?x) (and (visited ?x) (road ?x p4)))"}) {
    SCOPED_TRACE(goal);
    const TaskPtr t = ground_text(roads, std::string(R"((define (problem r) (:domain roads)
  (:objects p1 p2 p3 p4)
  (:init (at p1) (road p1 p2) (road p2 p1) (road p2 p3) (road p3 p4))
  (:goal )") + goal + "))");
    for (SearchAlgorithm a : kAllAlgorithms) {
      SCOPED_TRACE(alg_name(a));
      const SearchResult r = search(*t, options(a, a == SearchAlgorithm::kAStar ? HeuristicKind::kLmCut
                                                                                 : HeuristicKind::kFF));
      expect_valid_plan(*t, r);
      if (a == SearchAlgorithm::kAStar) {
        EXPECT_EQ(r.plan.size(), 2u);  // p1->p2->p1, or p1->p2->p3
      }
    }
  }
}

// ------------------------------------------------------------ termination

TEST(SearchTermination, ExpansionLimitOfOne) {
  const TaskPtr t = ground_bench("blocks", "probBLOCKS-6-0.pddl");
  for (SearchAlgorithm a : kAllAlgorithms) {
    SCOPED_TRACE(alg_name(a));
    SearchOptions o = options(a, a == SearchAlgorithm::kAStar ? HeuristicKind::kLmCut : HeuristicKind::kFF);
    o.termination.set_max_expansions(1);
    const SearchResult r = search(*t, o);
    EXPECT_EQ(r.status, SearchStatus::kLimitReached) << r.message;
    EXPECT_TRUE(r.plan.empty());
    EXPECT_TRUE(contains(r.message, "expansion")) << r.message;
    EXPECT_LE(r.stats.expansions, 1u);
  }
}

TEST(SearchTermination, StopRequestedBeforeSearch) {
  const TaskPtr t = ground_bench("blocks", "probBLOCKS-6-0.pddl");
  for (SearchAlgorithm a : kAllAlgorithms) {
    SCOPED_TRACE(alg_name(a));
    SearchOptions o = options(a, HeuristicKind::kFF);
    Termination copy = o.termination;  // copies share the flag
    copy.request_stop();
    ASSERT_TRUE(o.termination.stop_requested());
    const SearchResult r = search(*t, o);
    EXPECT_EQ(r.status, SearchStatus::kLimitReached) << r.message;
    EXPECT_TRUE(r.plan.empty());
    EXPECT_TRUE(contains(r.message, "stop")) << r.message;
  }
}

TEST(SearchTermination, TimeLimitsOnlyChangeTheStatus) {
  const TaskPtr t = ground_bench("logistics", "problogistics-12-0.pddl");
  for (SearchAlgorithm a : kAllAlgorithms) {
    SCOPED_TRACE(alg_name(a));
    SearchOptions o = options(a, a == SearchAlgorithm::kAStar ? HeuristicKind::kLmCut : HeuristicKind::kFF);
    o.termination = Termination::after_seconds(1e-6);
    const SearchResult r = search(*t, o);
    EXPECT_NE(r.status, SearchStatus::kUnsolvable) << "a time limit is not a proof: " << r.message;
    if (r.status == SearchStatus::kSolved) {
      expect_valid_plan(*t, r);
    } else {
      EXPECT_TRUE(r.plan.empty());
      EXPECT_TRUE(contains(r.message, "time")) << r.message;
    }
  }
  // A generous limit on an easy instance.
  const TaskPtr g = ground_bench("gripper", "prob01.pddl");
  for (SearchAlgorithm a : kAllAlgorithms) {
    SCOPED_TRACE(alg_name(a));
    SearchOptions o = options(a, HeuristicKind::kFF);
    o.termination = Termination::after_seconds(120.0);
    expect_valid_plan(*g, search(*g, o));
  }
}

TEST(SearchTermination, MemoryLimit) {
  const TaskPtr t = ground_bench("blocks", "probBLOCKS-6-0.pddl");
  for (SearchAlgorithm a : kAllAlgorithms) {
    SCOPED_TRACE(alg_name(a));
    SearchOptions o = options(a, HeuristicKind::kFF);
    o.max_memory_bytes = 1;
    const SearchResult r = search(*t, o);
    EXPECT_EQ(r.status, SearchStatus::kLimitReached) << r.message;
    EXPECT_TRUE(contains(r.message, "memory")) << r.message;
  }
}

// ------------------------------------------------------------ statistics and determinism

TEST(SearchStats, AreFilledIn) {
  const TaskPtr t = ground_bench("blocks", "probBLOCKS-6-0.pddl");
  for (SearchAlgorithm a : kAllAlgorithms) {
    SCOPED_TRACE(alg_name(a));
    SearchOptions o = options(a, a == SearchAlgorithm::kAStar ? HeuristicKind::kLmCut : HeuristicKind::kFF);
    const SearchResult r = search(*t, o);
    expect_valid_plan(*t, r);
    EXPECT_GT(r.stats.expansions, 0u);
    EXPECT_GT(r.stats.evaluations, 0u);
    EXPECT_GE(r.stats.generated, r.stats.expansions);
    EXPECT_GT(r.stats.initial_h, 0.0);
    if (a == SearchAlgorithm::kAStar) {
      EXPECT_LE(r.stats.initial_h, 12.0 + 1e-9);  // LM-cut <= the optimum 12
    }
    EXPECT_GE(r.stats.seconds, 0.0);
    EXPECT_GT(r.stats.search_memory_bytes, 0u);
    EXPECT_GT(r.stats.peak_rss_bytes, 0u);
    if (a == SearchAlgorithm::kAnytime) {
      EXPECT_GE(r.stats.plans_found, 1u);
    }
  }
}

TEST(SearchDeterminism, TwoRunsGiveTheIdenticalPlan) {
  const std::pair<const char*, const char*> instances[] = {
      {"blocks", "probBLOCKS-6-0.pddl"}, {"logistics", "problogistics-6-0.pddl"}, {"miconic-simpleadl", "s5-0.pddl"}};
  for (const auto& [dir, prob] : instances) {
    SCOPED_TRACE(dir);
    const TaskPtr t1 = ground_bench(dir, prob);
    const TaskPtr t2 = ground_bench(dir, prob);  // grounding is deterministic too
    for (SearchAlgorithm a : kAllAlgorithms) {
      SCOPED_TRACE(alg_name(a));
      SearchOptions o = options(a, a == SearchAlgorithm::kAStar ? HeuristicKind::kLmCut : HeuristicKind::kFF);
      // Anytime: an expansion budget instead of a clock keeps it deterministic.
      if (a == SearchAlgorithm::kAnytime) o.termination.set_max_expansions(5000);
      const SearchResult r1 = search(*t1, o);
      const SearchResult r2 = search(*t1, o);
      const SearchResult r3 = search(*t2, o);
      ASSERT_EQ(r1.status, SearchStatus::kSolved) << r1.message;
      EXPECT_EQ(r1.plan, r2.plan);
      EXPECT_EQ(r1.stats.expansions, r2.stats.expansions);
      EXPECT_EQ(format_plan(*t1, r1.plan), format_plan(*t2, r3.plan));
    }
  }
}

TEST(SearchNames, ParseAndPrint) {
  EXPECT_EQ(parse_search_algorithm("ff"), SearchAlgorithm::kFF);
  EXPECT_EQ(parse_search_algorithm("gbfs"), SearchAlgorithm::kGBFS);
  EXPECT_EQ(parse_search_algorithm("wastar"), SearchAlgorithm::kWAStar);
  EXPECT_EQ(parse_search_algorithm("anytime"), SearchAlgorithm::kAnytime);
  EXPECT_EQ(parse_search_algorithm("astar"), SearchAlgorithm::kAStar);
  EXPECT_THROW(parse_search_algorithm("dijkstra"), std::invalid_argument);
  EXPECT_EQ(parse_heuristic("ff"), HeuristicKind::kFF);
  EXPECT_EQ(parse_heuristic("add"), HeuristicKind::kAdd);
  EXPECT_EQ(parse_heuristic("max"), HeuristicKind::kMax);
  EXPECT_EQ(parse_heuristic("lmcut"), HeuristicKind::kLmCut);
  EXPECT_EQ(parse_heuristic("blind"), HeuristicKind::kBlind);
  EXPECT_THROW(parse_heuristic("hmax"), std::invalid_argument);
  EXPECT_EQ(to_string(SearchStatus::kSolved), "solved");
  EXPECT_EQ(to_string(SearchStatus::kUnsolvable), "unsolvable");
  EXPECT_EQ(to_string(SearchStatus::kLimitReached), "limit reached");
}

TEST(SearchFormat, PlanRoundTripsThroughThePlanReader) {
  const TaskPtr t = ground_text(kBlocks, kSussman);
  const SearchResult r = search(*t, options(SearchAlgorithm::kAStar, HeuristicKind::kLmCut));
  ASSERT_EQ(r.status, SearchStatus::kSolved);
  const std::string text = format_plan(*t, r.plan);
  const ctamp::pddl::Plan plan = ctamp::pddl::read_plan_string(text);
  ASSERT_EQ(plan.size(), r.plan.size());
  for (std::size_t i = 0; i < plan.size(); ++i) {
    std::string n = "(" + plan[i].action;
    for (const std::string& a : plan[i].args) n += " " + a;
    EXPECT_EQ(n + ")", t->op(r.plan[i]).name);
  }
}

}  // namespace

// ------------------------------------------------------------ goal agenda

namespace {

std::vector<std::set<std::string>> agenda_names(const GroundTask& t, const std::vector<std::vector<FactId>>& agenda) {
  std::vector<std::set<std::string>> out;
  for (const auto& e : agenda) out.push_back(ctamp_task_test::names(t, e));
  return out;
}

// Every positive goal fact in exactly one entry, no other fact.
void expect_partition(const GroundTask& t, const Goal& g, const std::vector<std::vector<FactId>>& agenda) {
  std::vector<FactId> all;
  for (const auto& e : agenda) {
    EXPECT_FALSE(e.empty());
    all.insert(all.end(), e.begin(), e.end());
  }
  std::vector<FactId> goals = g.pos;
  std::sort(all.begin(), all.end());
  std::sort(goals.begin(), goals.end());
  EXPECT_EQ(all, goals) << "in " << t.problem().name;
}

const char* kTowerProblem = R"((define (problem tower) (:domain blocks)
  (:objects a b c d)
  (:init (clear a) (clear b) (clear c) (clear d) (ontable a) (ontable b) (ontable c) (ontable d) (handempty))
  (:goal (and (on a b) (on b c) (on c d)))))";

}  // namespace

TEST(GoalAgenda, TowerIsBuiltFromTheBottomUp) {
  // (on b c) cannot be achieved once (on a b) holds without unstacking a (c is
  // clear only when nothing is on it and b must be held): it comes first.
  const TaskPtr t = ground_text(kBlocks, kTowerProblem);
  const auto agenda = goal_agenda(*t, t->initial_state(), t->goal());
  expect_partition(*t, t->goal(), agenda);
  const std::vector<std::set<std::string>> want = {{"(on c d)"}, {"(on b c)"}, {"(on a b)"}};
  EXPECT_EQ(agenda_names(*t, agenda), want);
}

TEST(GoalAgenda, SussmanOrdersTheLowerGoalFirst) {
  const TaskPtr t = ground_text(kBlocks, kSussman);
  const auto agenda = goal_agenda(*t, t->initial_state(), t->goal());
  const std::vector<std::set<std::string>> want = {{"(on b c)"}, {"(on a b)"}};
  EXPECT_EQ(agenda_names(*t, agenda), want);
  // FF mode follows it and still finds a valid plan.
  const SearchResult r = search(*t, options(SearchAlgorithm::kFF, HeuristicKind::kFF));
  expect_valid_plan(*t, r);
  EXPECT_EQ(r.stats.agenda_entries, 2);
}

TEST(GoalAgenda, IndependentGoalsFormOneEntry) {
  // Gripper: every (at ball room) can be achieved whatever the others are.
  const TaskPtr t = ground_bench("gripper", "prob01.pddl");
  const auto agenda = goal_agenda(*t, t->initial_state(), t->goal());
  expect_partition(*t, t->goal(), agenda);
  EXPECT_EQ(agenda.size(), 1u);
}

TEST(GoalAgenda, PartitionsTheGoalOnBenchmarksAndConditionalEffects) {
  const std::pair<const char*, const char*> instances[] = {
      {"blocks", "probBLOCKS-40-0.pddl"}, {"logistics", "problogistics-12-0.pddl"},
      {"elevators-sat08", "p08.pddl"},    {"miconic-simpleadl", "s10-0.pddl"},
      {"depot", "pfile5.pddl"},           {"woodworking-sat08", "p08.pddl"}};
  for (const auto& [dir, prob] : instances) {
    SCOPED_TRACE(dir);
    const TaskPtr t = ground_bench(dir, prob);
    expect_partition(*t, t->goal(), goal_agenda(*t, t->initial_state(), t->goal()));
  }
  const TaskPtr twin = ground_text(kTwin, kTwinProblem);
  expect_partition(*twin, twin->goal(), goal_agenda(*twin, twin->initial_state(), twin->goal()));
  // From another start state and to another goal (a view).
  const TaskPtr blocks = ground_bench("blocks", "probBLOCKS-10-0.pddl");
  Goal g;
  g.pos = {blocks->goal().pos.begin(), blocks->goal().pos.begin() + 3};
  expect_partition(*blocks, g, goal_agenda(*blocks, blocks->initial_state(), g));
}

TEST(GoalAgenda, LetsHillClimbingSolveBlocks40) {
  // Without the agenda EHC gets lost on the 40-block tower and the greedy
  // fallback needs far more than this budget; with it EHC alone succeeds.
  const TaskPtr t = ground_bench("blocks", "probBLOCKS-40-0.pddl");
  SearchOptions o = options(SearchAlgorithm::kFF, HeuristicKind::kFF);
  o.termination.set_max_expansions(50000);
  const SearchResult r = search(*t, o);
  expect_valid_plan(*t, r);
  EXPECT_FALSE(r.stats.ehc_failed);
  EXPECT_GT(r.stats.agenda_entries, 1);
}

// ------------------------------------------------------------ cost-aware anytime rounds

TEST(SearchAnytime, ProvesTheOptimumOnASmallCostInstance) {
  // woodworking-sat08 p01: the cheapest plan costs 110; the bounded rounds find
  // it and then exhaust the space under the bound, which ends the search early.
  const TaskPtr t = ground_bench("woodworking-sat08", "p01.pddl");
  SearchOptions o = options(SearchAlgorithm::kAnytime, HeuristicKind::kFF);
  o.termination = Termination::after_seconds(30.0);
  const SearchResult r = search(*t, o);
  ASSERT_EQ(r.status, SearchStatus::kSolved);
  expect_valid_plan(*t, r);
  EXPECT_NEAR(r.cost, 110.0, 1e-9);
  EXPECT_GE(r.stats.plans_found, 1u);
  EXPECT_FALSE(contains(r.message, "stopped"));
}

TEST(SearchAnytime, ReportsEachImprovingPlan) {
  // woodworking p01: the first (unit-cost) plan costs 115, more than the
  // optimum 110, so the cost-aware rounds improve on it and then prove the
  // optimum.
  const TaskPtr t = ground_bench("woodworking-sat08", "p01.pddl");
  SearchOptions o = options(SearchAlgorithm::kAnytime, HeuristicKind::kFF);
  o.termination.set_max_expansions(200000);
  const SearchResult r = search(*t, o);
  expect_valid_plan(*t, r);
  ASSERT_GE(r.stats.improvements.size(), 2u);
  EXPECT_EQ(r.stats.improvements.size(), r.stats.plans_found);
  for (std::size_t i = 1; i < r.stats.improvements.size(); ++i) {
    EXPECT_LT(r.stats.improvements[i].cost, r.stats.improvements[i - 1].cost);
    EXPECT_GE(r.stats.improvements[i].seconds, r.stats.improvements[i - 1].seconds);
  }
  EXPECT_NEAR(r.stats.improvements.back().cost, r.cost, 1e-9);
  EXPECT_NEAR(r.cost, 110.0, 1e-9);
  EXPECT_FALSE(contains(r.message, "stopped"));
  // Other modes report no improvements.
  const SearchResult ff = search(*t, options(SearchAlgorithm::kFF, HeuristicKind::kFF));
  EXPECT_TRUE(ff.stats.improvements.empty());
}

TEST(SearchAnytime, CostAwareRoundsBeatTheUnitCostFirstPlan) {
  // transport p22: FF's mode with unit costs finds a plan of cost 1056; the
  // rounds after it (greedy and weighted A* on h_FF with cost + 1 and the
  // cost-weighted landmark count, greedy with unit costs, sharing expansion
  // budgets, all pruned by the incumbent's cost) reach lama-first's 700 within
  // a small budget. An expansion budget keeps it deterministic.
  const TaskPtr t = ground_bench("transport-sat08", "p22.pddl");
  const SearchResult first = search(*t, options(SearchAlgorithm::kFF, HeuristicKind::kFF));
  expect_valid_plan(*t, first);
  SearchOptions o = options(SearchAlgorithm::kAnytime, HeuristicKind::kFF);
  o.termination.set_max_expansions(3000);
  const SearchResult r = search(*t, o);
  expect_valid_plan(*t, r);
  ASSERT_GE(r.stats.improvements.size(), 2u);
  // The first plan is FF mode's, less what action elimination drops from it.
  std::vector<OpId> trimmed = first.plan;
  const double saved = eliminate_redundant_actions(*t, t->initial_state(), t->goal(), trimmed, true);
  EXPECT_NEAR(r.stats.improvements.front().cost, first.cost - saved, 1e-9);
  EXPECT_LT(r.cost, first.cost);
  EXPECT_LE(r.cost, 700.0 + 1e-9);
}

TEST(SearchAnytime, MemoryLimitKeepsTheIncumbent) {
  // The rounds after the first plan run out of a small memory budget (the open
  // lists count too); the plan found so far is returned.
  const TaskPtr t = ground_bench("elevators-sat08", "p01.pddl");
  SearchOptions o = options(SearchAlgorithm::kAnytime, HeuristicKind::kFF);
  o.max_memory_bytes = std::size_t{2} << 20;
  const SearchResult r = search(*t, o);
  expect_valid_plan(*t, r);
  EXPECT_TRUE(contains(r.message, "memory")) << r.message;
  EXPECT_GE(r.stats.plans_found, 1u);
  // Checked before each expansion: one expansion's growth (a vector doubling) may overshoot.
  EXPECT_LE(r.stats.search_memory_bytes, 2 * o.max_memory_bytes);
}

TEST(HeuristicCostOffset, DominatesUnitAndPlainCosts) {
  const TaskPtr t = ground_bench("woodworking-sat08", "p01.pddl");
  for (HeuristicKind k : {HeuristicKind::kAdd, HeuristicKind::kMax}) {
    SCOPED_TRACE(h_name(k));
    const auto plus_one = make_heuristic_cost_offset(*t, k, 1.0);
    const auto costs = make_heuristic(*t, k, true);
    const auto unit = make_heuristic(*t, k, false);
    const double hp = plus_one->evaluate(t->initial_state(), t->goal());
    EXPECT_GE(hp, costs->evaluate(t->initial_state(), t->goal()) - 1e-9);
    EXPECT_GE(hp, unit->evaluate(t->initial_state(), t->goal()) - 1e-9);
    EXPECT_LT(hp, kInfinity);
  }
  // h_FF with the offset still finds relaxed plans and helpful actions.
  const auto ff = make_heuristic_cost_offset(*t, HeuristicKind::kFF, 1.0);
  EXPECT_GT(ff->evaluate(t->initial_state(), t->goal()), 0.0);
  EXPECT_FALSE(ff->helpful().empty());
}


// ------------------------------------------------------------ action elimination

namespace {
OpId op_named(const GroundTask& t, const std::string& name) {
  for (OpId o = 0; o < t.num_operators(); ++o) {
    if (t.op(o).name == name) return o;
  }
  ADD_FAILURE() << "no operator " << name;
  return -1;
}
}  // namespace

// A detour out and back is dropped with the way back it alone made applicable.
TEST(ActionElimination, DropsADetourWithTheActionsThatNeedIt) {
  const TaskPtr t = ground_text(kGraph, R"((define (problem loop) (:domain graph)
  (:objects s a t - node)
  (:init (at s) (edge s a) (edge a s) (edge s t) (= (w s a) 2) (= (w a s) 2) (= (w s t) 10) (= (total-cost) 0))
  (:goal (at t)) (:metric minimize (total-cost))))");
  std::vector<OpId> plan{op_named(*t, "(go s a)"), op_named(*t, "(go a s)"), op_named(*t, "(go s t)")};
  EXPECT_DOUBLE_EQ(eliminate_redundant_actions(*t, t->initial_state(), t->goal(), plan, true), 4.0);
  ASSERT_EQ(plan.size(), 1u);
  EXPECT_EQ(t->op(plan[0]).name, "(go s t)");
  // Nothing left to drop: the plan and the saving stay as they are.
  EXPECT_DOUBLE_EQ(eliminate_redundant_actions(*t, t->initial_state(), t->goal(), plan, true), 0.0);
  EXPECT_EQ(plan.size(), 1u);
}

// Two ways to open the door in one plan: the dearer one (smash, 3) is dropped,
// not the first one met (unlock, 1); with unit costs either saves one action.
TEST(ActionElimination, DropsTheDearestRedundantAction) {
  const TaskPtr t = ground_text(kKeys, kKeysProblem);
  const std::vector<OpId> both{op_named(*t, "(take-key)"), op_named(*t, "(unlock)"), op_named(*t, "(smash)"),
                               op_named(*t, "(enter)")};
  std::vector<OpId> plan = both;
  EXPECT_DOUBLE_EQ(eliminate_redundant_actions(*t, t->initial_state(), t->goal(), plan, true), 3.0);
  ASSERT_EQ(plan.size(), 3u);
  EXPECT_EQ(t->op(plan[1]).name, "(unlock)");
  // Unit costs: one of the two openings goes, and the key stays only if unlock does.
  plan = both;
  EXPECT_DOUBLE_EQ(eliminate_redundant_actions(*t, t->initial_state(), t->goal(), plan, false), 2.0);
  EXPECT_EQ(plan.size(), 2u);  // smash, enter: the key and the unlock both dropped
}

TEST(ActionElimination, RejectsAPlanThatIsNotValid) {
  const TaskPtr t = ground_text(kKeys, kKeysProblem);
  std::vector<OpId> inapplicable{op_named(*t, "(unlock)"), op_named(*t, "(enter)")};
  EXPECT_THROW(eliminate_redundant_actions(*t, t->initial_state(), t->goal(), inapplicable, true), std::invalid_argument);
  std::vector<OpId> short_of_goal{op_named(*t, "(smash)")};
  EXPECT_THROW(eliminate_redundant_actions(*t, t->initial_state(), t->goal(), short_of_goal, true), std::invalid_argument);
  std::vector<OpId> bad_id{t->num_operators()};
  EXPECT_THROW(eliminate_redundant_actions(*t, t->initial_state(), t->goal(), bad_id, true), std::invalid_argument);
}

// ------------------------------------------------------------ plan neighbourhood graph search

namespace {
// The plan s-p-q-t costs 9; a shortcut s-q (2) joins two of its states, and
// the route s-r-t (1 + 1) passes a state the plan never visits.
const char* kShortcutsProblem = R"((define (problem shortcuts) (:domain graph)
  (:objects s p q r t - node)
  (:init (at s) (edge s p) (edge p q) (edge q t) (edge s q) (edge s r) (edge r t)
         (= (w s p) 3) (= (w p q) 3) (= (w q t) 3) (= (w s q) 2) (= (w s r) 1) (= (w r t) 1)
         (= (total-cost) 0))
  (:goal (at t))
  (:metric minimize (total-cost))))";

// The plan s-p-q-t of kShortcutsProblem.
std::vector<OpId> long_way(const GroundTask& t) {
  return {op_named(t, "(go s p)"), op_named(t, "(go p q)"), op_named(t, "(go q t)")};
}

SearchResult as_result(const NeighbourhoodResult& n, const GroundTask& t) {
  SearchResult r;
  r.status = SearchStatus::kSolved;
  r.plan = n.plan;
  r.cost = replay(t, t.initial_state(), t.goal(), n.plan);
  return r;
}
}  // namespace

TEST(PlanNeighbourhood, SmallLimitFindsOnlyShortcutsBetweenPlanStates) {
  const TaskPtr t = ground_text(kGraph, kShortcutsProblem);
  const std::vector<OpId> plan = long_way(*t);
  // Four states: the plan's own, so only edges among them count.
  const NeighbourhoodResult n =
      plan_neighbourhood_search(*t, t->initial_state(), t->goal(), plan, 4, SearchOptions{});
  EXPECT_TRUE(n.improved);
  EXPECT_FALSE(n.complete);
  EXPECT_FALSE(n.stopped);
  EXPECT_EQ(n.states, 4u);
  EXPECT_DOUBLE_EQ(n.cost, 5.0);
  ASSERT_EQ(n.plan.size(), 2u);
  EXPECT_EQ(t->op(n.plan[0]).name, "(go s q)");
  expect_valid_plan(*t, as_result(n, *t));
}

TEST(PlanNeighbourhood, LargeLimitCoversTheSpaceAndFindsTheOptimum) {
  const TaskPtr t = ground_text(kGraph, kShortcutsProblem);
  const std::vector<OpId> plan = long_way(*t);
  const NeighbourhoodResult n =
      plan_neighbourhood_search(*t, t->initial_state(), t->goal(), plan, 1000, SearchOptions{});
  EXPECT_TRUE(n.improved);
  EXPECT_TRUE(n.complete);
  EXPECT_EQ(n.states, 5u);
  EXPECT_DOUBLE_EQ(n.cost, uniform_cost_optimum(*t, t->initial_state(), t->goal()));
  EXPECT_DOUBLE_EQ(n.cost, 2.0);
  expect_valid_plan(*t, as_result(n, *t));
  // From the optimum nothing is cheaper: the plan comes back unchanged.
  const NeighbourhoodResult again =
      plan_neighbourhood_search(*t, t->initial_state(), t->goal(), n.plan, 1000, SearchOptions{});
  EXPECT_FALSE(again.improved);
  EXPECT_TRUE(again.complete);
  EXPECT_EQ(again.plan, n.plan);
  EXPECT_DOUBLE_EQ(again.cost, 2.0);
}

TEST(PlanNeighbourhood, UnitCostsCountActions) {
  const TaskPtr t = ground_text(kGraph, kShortcutsProblem);
  const std::vector<OpId> plan = long_way(*t);
  SearchOptions o;
  o.cost_mode = SearchOptions::CostMode::kUnit;
  const NeighbourhoodResult n = plan_neighbourhood_search(*t, t->initial_state(), t->goal(), plan, 1000, o);
  EXPECT_TRUE(n.improved);
  EXPECT_DOUBLE_EQ(n.cost, 2.0);
  EXPECT_EQ(n.plan.size(), 2u);
}

TEST(PlanNeighbourhood, ImprovesGreedyPlansOnABenchmark) {
  // Every plan it returns is valid and no dearer than its input, on a real
  // instance with costs; and it can be stopped.
  const TaskPtr t = ground_bench("elevators-sat08", "p01.pddl");
  const SearchResult g = search(*t, options(SearchAlgorithm::kGBFS, HeuristicKind::kFF));
  ASSERT_EQ(g.status, SearchStatus::kSolved);
  SearchOptions o;
  const NeighbourhoodResult n = plan_neighbourhood_search(*t, t->initial_state(), t->goal(), g.plan, 20000, o);
  EXPECT_FALSE(n.stopped);
  // The greedy plan (cost 86) has cheaper variants within 20000 states.
  EXPECT_TRUE(n.improved);
  EXPECT_LT(n.cost, g.cost - 1e-9);
  EXPECT_GT(n.stats.expansions, 0u);
  EXPECT_GE(n.states, 20000u);
  expect_valid_plan(*t, as_result(n, *t));
  o.termination.request_stop();
  const NeighbourhoodResult s = plan_neighbourhood_search(*t, t->initial_state(), t->goal(), g.plan, 20000, o);
  EXPECT_TRUE(s.stopped);
  EXPECT_FALSE(s.improved);
  EXPECT_EQ(s.plan, g.plan);
}

TEST(PlanNeighbourhood, NothingIsCheaperThanAFreePlan) {
  // The start is a goal: the empty plan costs 0, and so does any plan of free actions.
  const TaskPtr t = ground_text(kKeys, R"((define (problem free) (:domain keys)
  (:init (inside) (= (total-cost) 0)) (:goal (inside)) (:metric minimize (total-cost))))");
  const std::vector<OpId> free_plan{op_named(*t, "(take-key)")};
  const NeighbourhoodResult n =
      plan_neighbourhood_search(*t, t->initial_state(), t->goal(), free_plan, 100, SearchOptions{});
  EXPECT_FALSE(n.improved);
  EXPECT_EQ(n.plan, free_plan);
  EXPECT_DOUBLE_EQ(n.cost, 0.0);
}

TEST(PlanNeighbourhood, RejectsAPlanThatIsNotValid) {
  const TaskPtr t = ground_text(kGraph, kShortcutsProblem);
  const State init = t->initial_state();
  EXPECT_THROW(plan_neighbourhood_search(*t, init, t->goal(), {op_named(*t, "(go p q)")}, 100, SearchOptions{}),
               std::invalid_argument);
  EXPECT_THROW(plan_neighbourhood_search(*t, init, t->goal(), {op_named(*t, "(go s p)")}, 100, SearchOptions{}),
               std::invalid_argument);
  EXPECT_THROW(plan_neighbourhood_search(*t, init, t->goal(), {t->num_operators()}, 100, SearchOptions{}),
               std::invalid_argument);
}
