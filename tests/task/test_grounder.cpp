// Tests of the grounder (GroundTask::ground) and of the ground task's state
// semantics. The counts of the inline domains are derived by hand in the
// comments next to them.

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "task_test_util.hpp"

using namespace ctamp::task;
using ctamp_task_test::ground_bench;
using ctamp_task_test::ground_text;
using ctamp_task_test::names;
using ctamp_task_test::ops_named;
using ctamp_task_test::state_of;
using ctamp_task_test::true_facts;
using Names = std::set<std::string>;

namespace {

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// ------------------------------------------------------------ static facts

const char* kRoads = R"((define (domain roads)
  (:requirements :strips :typing)
  (:types place)
  (:predicates (at ?p - place) (road ?a ?b - place) (visited ?p - place))
  (:action drive
    :parameters (?a ?b - place)
    :precondition (and (at ?a) (road ?a ?b))
    :effect (and (not (at ?a)) (at ?b) (visited ?b)))))";

// road is static (no action changes it). Reachable: at p1 (init), then
// drive p1 p2, drive p2 p3, drive p3 p1 -> at p2, at p3, visited p1..p3.
// drive p4 p5 has a true static precondition but at p4 is unreachable.
// => 6 facts, 3 operators; without pruning also drive p4 p5, at p4, at p5, visited p5.
const char* kRoadsProblem = R"((define (problem roads1) (:domain roads)
  (:objects p1 p2 p3 p4 p5 - place)
  (:init (at p1) (road p1 p2) (road p2 p3) (road p3 p1) (road p4 p5))
  (:goal (visited p3))))";

TEST(Grounder, CompilesStaticFactsAway) {
  const auto t = ground_text(kRoads, kRoadsProblem);
  EXPECT_EQ(t->num_facts(), 6);
  EXPECT_EQ(t->num_operators(), 3);
  Names ops;
  for (const Operator& op : t->operators()) {
    ops.insert(op.name);
    EXPECT_EQ(op.pre_pos.size(), 1u) << op.name << ": the static road precondition must be compiled away";
    EXPECT_TRUE(op.pre_neg.empty());
    EXPECT_TRUE(op.cond.empty());
    EXPECT_EQ(op.cost, 1.0);
    EXPECT_FALSE(op.artificial);
    EXPECT_EQ(op.args.size(), 2u);
  }
  EXPECT_EQ(ops, (Names{"(drive p1 p2)", "(drive p2 p3)", "(drive p3 p1)"}));
  EXPECT_TRUE(ops_named(*t, "(drive p1 p3)").empty());  // static precondition false
  EXPECT_TRUE(ops_named(*t, "(drive p4 p5)").empty());  // unreachable

  // The drive p1 p2 operator in detail.
  const auto d12 = ops_named(*t, "(drive p1 p2)");
  ASSERT_EQ(d12.size(), 1u);
  const Operator& op = t->op(d12[0]);
  EXPECT_EQ(op.action, t->domain().find_action("drive"));
  EXPECT_EQ(op.args, (std::vector<int>{t->problem().find_object("p1"), t->problem().find_object("p2")}));
  EXPECT_EQ(names(*t, op.pre_pos), (Names{"(at p1)"}));
  EXPECT_EQ(names(*t, op.add), (Names{"(at p2)", "(visited p2)"}));
  EXPECT_EQ(names(*t, op.del), (Names{"(at p1)"}));

  // Static atoms are not facts, but static_holds knows them.
  const int road = t->domain().find_predicate("road");
  const int p1 = t->problem().find_object("p1"), p2 = t->problem().find_object("p2"),
            p3 = t->problem().find_object("p3");
  EXPECT_EQ(t->find_fact("(road p1 p2)"), -1);
  EXPECT_TRUE(t->static_holds(road, {p1, p2}));
  EXPECT_FALSE(t->static_holds(road, {p1, p3}));
  EXPECT_EQ(t->stats().static_facts, 4u);
  EXPECT_EQ(t->find_fact("(at p4)"), -1);  // unreachable
  EXPECT_EQ(true_facts(*t, t->initial_state()), (Names{"(at p1)"}));
  EXPECT_EQ(names(*t, t->goal().pos), (Names{"(visited p3)"}));
  EXPECT_TRUE(t->goal().neg.empty());
  EXPECT_FALSE(t->goal().impossible);
  EXPECT_FALSE(t->has_negative_conditions());
  EXPECT_FALSE(t->has_conditional_effects());
  EXPECT_TRUE(t->unit_cost());
  EXPECT_FALSE(t->uses_action_costs());
}

TEST(Grounder, WithoutPruningKeepsOperatorsUnreachableFromInit) {
  GroundingOptions opt;
  opt.prune_unreachable = false;
  const auto t = ground_text(kRoads, kRoadsProblem, opt);
  EXPECT_EQ(t->num_operators(), 4);
  EXPECT_EQ(t->num_facts(), 9);
  EXPECT_EQ(ops_named(*t, "(drive p4 p5)").size(), 1u);
  EXPECT_TRUE(ops_named(*t, "(drive p1 p3)").empty());  // statics still filter
  EXPECT_GE(t->find_fact("(at p4)"), 0);
  EXPECT_EQ(true_facts(*t, t->initial_state()), (Names{"(at p1)"}));
}

// ------------------------------------------------------------ negative preconditions

// faulty is static, broken fluent (smash adds it).
// switch-on l1, switch-on l2 (no positive precondition: both grounded),
// smash l1, smash l2, test l1 (test l2 has the true static (faulty l2) negated) => 5 ops.
// Facts: on l1, on l2, broken l1, broken l2, tested l1 => 5.
const char* kLamps = R"((define (domain lamps)
  (:requirements :strips :negative-preconditions)
  (:predicates (on ?x) (broken ?x) (faulty ?x) (tested ?x))
  (:action switch-on :parameters (?x)
    :precondition (and (not (on ?x)) (not (broken ?x)))
    :effect (on ?x))
  (:action smash :parameters (?x)
    :precondition (on ?x)
    :effect (and (broken ?x) (not (on ?x))))
  (:action test :parameters (?x)
    :precondition (and (on ?x) (not (faulty ?x)))
    :effect (tested ?x))))";

const char* kLampsProblem = R"((define (problem lamps1) (:domain lamps)
  (:objects l1 l2)
  (:init (broken l2) (faulty l2))
  (:goal (tested l1))))";

TEST(Grounder, NegativePreconditions) {
  const auto t = ground_text(kLamps, kLampsProblem);
  EXPECT_EQ(t->num_operators(), 5);
  EXPECT_EQ(t->num_facts(), 5);
  EXPECT_TRUE(t->has_negative_conditions());
  EXPECT_TRUE(ops_named(*t, "(test l2)").empty());
  EXPECT_EQ(t->find_fact("(faulty l2)"), -1);
  EXPECT_EQ(t->find_fact("(tested l2)"), -1);

  const auto on1 = ops_named(*t, "(switch-on l1)"), on2 = ops_named(*t, "(switch-on l2)");
  ASSERT_EQ(on1.size(), 1u);
  ASSERT_EQ(on2.size(), 1u);
  EXPECT_TRUE(t->op(on1[0]).pre_pos.empty());
  EXPECT_EQ(names(*t, t->op(on1[0]).pre_neg), (Names{"(on l1)", "(broken l1)"}));
  const auto test1 = ops_named(*t, "(test l1)");
  ASSERT_EQ(test1.size(), 1u);
  EXPECT_TRUE(t->op(test1[0]).pre_neg.empty()) << "the static negative literal must be compiled away";
  EXPECT_EQ(names(*t, t->op(test1[0]).pre_pos), (Names{"(on l1)"}));

  // applicable honours negative preconditions.
  const State s0 = t->initial_state();
  EXPECT_TRUE(t->applicable(s0, on1[0]));
  EXPECT_FALSE(t->applicable(s0, on2[0])) << "(broken l2) holds";
  const State s1 = t->apply(s0, on1[0]);
  EXPECT_FALSE(t->applicable(s1, on1[0])) << "(on l1) holds now";
  EXPECT_TRUE(t->applicable(s1, test1[0]));
  EXPECT_EQ(true_facts(*t, s1), (Names{"(on l1)", "(broken l2)"}));
}

// ------------------------------------------------------------ equality

// Objects: the constant home, then a b (3 objects). at a in init; move
// reaches at home, at b. move: ordered pairs of distinct objects = 6;
// self: ?x = ?y, 3; go-home: ?x != home, 2 => 11 ops. Facts: at x3, mark x3 => 6.
const char* kEq = R"((define (domain eq)
  (:requirements :strips :equality)
  (:constants home)
  (:predicates (at ?x) (mark ?x))
  (:action move :parameters (?from ?to)
    :precondition (and (at ?from) (not (= ?from ?to)))
    :effect (and (not (at ?from)) (at ?to)))
  (:action self :parameters (?x ?y)
    :precondition (and (at ?x) (= ?x ?y))
    :effect (mark ?y))
  (:action go-home :parameters (?x)
    :precondition (and (at ?x) (not (= ?x home)))
    :effect (and (not (at ?x)) (at home)))))";

const char* kEqProblem = R"((define (problem eq1) (:domain eq)
  (:objects a b)
  (:init (at a))
  (:goal (mark b))))";

TEST(Grounder, Equality) {
  const auto t = ground_text(kEq, kEqProblem);
  EXPECT_EQ(t->num_operators(), 11);
  EXPECT_EQ(t->num_facts(), 6);
  for (const char* n : {"(move a a)", "(move b b)", "(move home home)", "(self a b)", "(go-home home)"}) {
    EXPECT_TRUE(ops_named(*t, n).empty()) << n;
  }
  for (const char* n : {"(move a b)", "(move b home)", "(self a a)", "(self home home)", "(go-home b)"}) {
    EXPECT_EQ(ops_named(*t, n).size(), 1u) << n;
  }
  for (const Operator& op : t->operators()) {
    EXPECT_TRUE(op.pre_neg.empty()) << op.name << ": (in)equalities are not facts";
    EXPECT_EQ(op.pre_pos.size(), 1u) << op.name;
  }
}

// ------------------------------------------------------------ disjunction

// go splits into two schemas, (p ?x) and (q ?x): p o1 -> go o1; q o1, q o2 ->
// go o1, go o2. wipe: o1 o2 o3 (no precondition). => 6 ops, 3 schemas.
// Facts: p o1, q o1, q o2 (init), r o1, r o2 => 5 (deletes of unreached facts add none).
const char* kDisj = R"((define (domain disj)
  (:requirements :strips :disjunctive-preconditions)
  (:predicates (p ?x) (q ?x) (r ?x))
  (:action go :parameters (?x)
    :precondition (or (p ?x) (q ?x))
    :effect (r ?x))
  (:action wipe :parameters (?x)
    :precondition (and)
    :effect (and (not (p ?x)) (not (q ?x))))))";

const char* kDisjProblem = R"((define (problem disj1) (:domain disj)
  (:objects o1 o2 o3)
  (:init (p o1) (q o1) (q o2))
  (:goal (and (r o1) (r o2)))))";

TEST(Grounder, DisjunctivePreconditionsSplitIntoSeveralOperators) {
  const auto t = ground_text(kDisj, kDisjProblem);
  EXPECT_EQ(t->num_operators(), 6);
  const auto go1 = ops_named(*t, "(go o1)");
  ASSERT_EQ(go1.size(), 2u);
  std::set<Names> pres;
  for (OpId o : go1) {
    pres.insert(names(*t, t->op(o).pre_pos));
    EXPECT_EQ(names(*t, t->op(o).add), (Names{"(r o1)"}));
  }
  EXPECT_EQ(pres, (std::set<Names>{{"(p o1)"}, {"(q o1)"}}));
  const auto go2 = ops_named(*t, "(go o2)");
  ASSERT_EQ(go2.size(), 1u);
  EXPECT_EQ(names(*t, t->op(go2[0]).pre_pos), (Names{"(q o2)"}));
  EXPECT_TRUE(ops_named(*t, "(go o3)").empty());
  EXPECT_EQ(ops_named(*t, "(wipe o3)").size(), 1u);

  // Either disjunct suffices in a state.
  const State only_q = state_of(*t, {"(q o1)"});
  int applicable = 0;
  for (OpId o : go1) applicable += t->applicable(only_q, o) ? 1 : 0;
  EXPECT_EQ(applicable, 1);
}

// p and q are fluent (wipe deletes them) but only p o1 and q o2 hold initially:
// go o3 is unreachable in the relaxation, so are (r o3), (s o3) and use o3.
// Reachable: go o1, go o2, wipe x3, use o1, use o2 = 7 ops;
// p o1, q o2, r o1, r o2, s o1, s o2 = 6 facts.
const char* kDisjChain = R"((define (domain disj)
  (:requirements :strips :disjunctive-preconditions)
  (:predicates (p ?x) (q ?x) (r ?x) (s ?x))
  (:action go :parameters (?x)
    :precondition (or (p ?x) (q ?x))
    :effect (r ?x))
  (:action wipe :parameters (?x)
    :precondition (and)
    :effect (and (not (p ?x)) (not (q ?x))))
  (:action use :parameters (?x)
    :precondition (r ?x)
    :effect (s ?x))))";

const char* kDisjChainProblem = R"((define (problem disj2) (:domain disj)
  (:objects o1 o2 o3)
  (:init (p o1) (q o2))
  (:goal (s o1))))";

TEST(Grounder, DisjunctivePreconditionsPruneUnreachableOperators) {
  const auto t = ground_text(kDisjChain, kDisjChainProblem);
  EXPECT_TRUE(ops_named(*t, "(go o3)").empty());
  EXPECT_TRUE(ops_named(*t, "(use o3)").empty());
  EXPECT_EQ(t->find_fact("(r o3)"), -1);
  EXPECT_EQ(t->find_fact("(s o3)"), -1);
  EXPECT_EQ(t->num_operators(), 7);
  EXPECT_EQ(t->num_facts(), 6);
}

// ------------------------------------------------------------ quantified preconditions

// needed is static (j1, j2). do: 3 ops. finish: forall over jobs -> one op
// needing done j1..j3. start: exists -> one op per witness, 3 ops.
// idle: not exists -> one op with done j1..j3 negated.
// finish-needed: forall (imply (needed ?j) (done ?j)) -> needs done j1 and done j2.
// Facts: done x3, ready, started, checked, fresh => 7.
const char* kQuant = R"((define (domain quant)
  (:requirements :strips :typing :negative-preconditions :universal-preconditions
                 :existential-preconditions :disjunctive-preconditions)
  (:types job)
  (:predicates (done ?j - job) (needed ?j - job) (ready) (started) (checked) (fresh))
  (:action do :parameters (?j - job) :precondition (and) :effect (done ?j))
  (:action finish :parameters ()
    :precondition (forall (?j - job) (done ?j))
    :effect (ready))
  (:action start :parameters ()
    :precondition (exists (?j - job) (done ?j))
    :effect (started))
  (:action idle :parameters ()
    :precondition (not (exists (?j - job) (done ?j)))
    :effect (fresh))
  (:action finish-needed :parameters ()
    :precondition (forall (?j - job) (imply (needed ?j) (done ?j)))
    :effect (checked))))";

const char* kQuantProblem = R"((define (problem quant1) (:domain quant)
  (:objects j1 j2 j3 - job)
  (:init (needed j1) (needed j2))
  (:goal (and (ready) (checked)))))";

TEST(Grounder, UniversalAndExistentialPreconditions) {
  const auto t = ground_text(kQuant, kQuantProblem);
  EXPECT_EQ(t->num_facts(), 7);
  EXPECT_EQ(ops_named(*t, "(do j1)").size(), 1u);
  EXPECT_EQ(ops_named(*t, "(do j3)").size(), 1u);

  const auto finish = ops_named(*t, "(finish)");
  ASSERT_EQ(finish.size(), 1u);
  EXPECT_EQ(names(*t, t->op(finish[0]).pre_pos), (Names{"(done j1)", "(done j2)", "(done j3)"}));

  const auto start = ops_named(*t, "(start)");
  ASSERT_EQ(start.size(), 3u);
  std::set<Names> witnesses;
  for (OpId o : start) witnesses.insert(names(*t, t->op(o).pre_pos));
  EXPECT_EQ(witnesses, (std::set<Names>{{"(done j1)"}, {"(done j2)"}, {"(done j3)"}}));

  const auto idle = ops_named(*t, "(idle)");
  ASSERT_EQ(idle.size(), 1u);
  EXPECT_TRUE(t->op(idle[0]).pre_pos.empty());
  EXPECT_EQ(names(*t, t->op(idle[0]).pre_neg), (Names{"(done j1)", "(done j2)", "(done j3)"}));

  // finish-needed: some operator needs exactly done j1 and done j2, and none
  // needs less (the static needed facts select j1 and j2).
  const auto fn = ops_named(*t, "(finish-needed)");
  ASSERT_FALSE(fn.empty());
  bool exact = false;
  for (OpId o : fn) {
    const Names pre = names(*t, t->op(o).pre_pos);
    exact = exact || pre == Names{"(done j1)", "(done j2)"};
    EXPECT_TRUE(pre.count("(done j1)") && pre.count("(done j2)")) << "finish-needed without a needed job";
  }
  EXPECT_TRUE(exact);

  // Semantics in states.
  const State d1 = state_of(*t, {"(done j1)", "(done j2)"});
  bool any_fn = false;
  for (OpId o : fn) any_fn = any_fn || t->applicable(d1, o);
  EXPECT_TRUE(any_fn);
  EXPECT_FALSE(t->applicable(d1, finish[0]));
  EXPECT_FALSE(t->applicable(d1, idle[0]));
  EXPECT_TRUE(t->applicable(t->initial_state(), idle[0]));
}

// ------------------------------------------------------------ conditional effects

// at and likes-light are static; in, lit fluent.
// toggle r1: when lit -> not lit; when not lit -> lit (precondition (at r1) compiled away).
// cheer r1 (needs lit r1): for each person p with (likes-light p) (static: ann, cid):
// when (in p r1) -> (happy p); bob gets no effect. (when (lit r1) (glow r1)) is implied
// by the precondition. enter: 3 ops. refresh r1: deletes and adds lit.
// => 6 ops; facts: lit r1, in x3, happy ann, happy cid, glow r1 => 7.
const char* kCond = R"((define (domain cond)
  (:requirements :strips :typing :negative-preconditions :conditional-effects)
  (:types room person)
  (:predicates (at ?r - room) (lit ?r - room) (glow ?r - room) (in ?p - person ?r - room)
               (happy ?p - person) (likes-light ?p - person))
  (:action toggle :parameters (?r - room)
    :precondition (at ?r)
    :effect (and (when (lit ?r) (not (lit ?r)))
                 (when (not (lit ?r)) (lit ?r))))
  (:action cheer :parameters (?r - room)
    :precondition (and (at ?r) (lit ?r))
    :effect (and (forall (?p - person) (when (and (in ?p ?r) (likes-light ?p)) (happy ?p)))
                 (when (lit ?r) (glow ?r))))
  (:action enter :parameters (?p - person ?r - room)
    :precondition (and)
    :effect (in ?p ?r))
  (:action refresh :parameters (?r - room)
    :precondition (lit ?r)
    :effect (and (not (lit ?r)) (lit ?r)))))";

const char* kCondProblem = R"((define (problem cond1) (:domain cond)
  (:objects r1 - room ann bob cid - person)
  (:init (at r1) (likes-light ann) (likes-light cid))
  (:goal (and (happy ann) (happy cid)))))";

// The union of a conditional effect list, keyed by condition.
struct CondSummary {
  Names pre_pos, pre_neg, add, del;
  bool operator<(const CondSummary& o) const {
    return std::tie(pre_pos, pre_neg, add, del) < std::tie(o.pre_pos, o.pre_neg, o.add, o.del);
  }
  bool operator==(const CondSummary& o) const {
    return std::tie(pre_pos, pre_neg, add, del) == std::tie(o.pre_pos, o.pre_neg, o.add, o.del);
  }
};
std::vector<CondSummary> summarise(const GroundTask& t, const Operator& op) {
  // Merge entries with the same condition (a grounder may keep one entry per literal).
  std::map<std::pair<Names, Names>, CondSummary> by;
  for (const ConditionalEffect& ce : op.cond) {
    CondSummary& s = by[{names(t, ce.pre_pos), names(t, ce.pre_neg)}];
    s.pre_pos = names(t, ce.pre_pos);
    s.pre_neg = names(t, ce.pre_neg);
    for (const auto& n : names(t, ce.add)) s.add.insert(n);
    for (const auto& n : names(t, ce.del)) s.del.insert(n);
  }
  std::vector<CondSummary> out;
  for (auto& kv : by) out.push_back(kv.second);
  return out;
}

TEST(Grounder, ConditionalEffects) {
  const auto t = ground_text(kCond, kCondProblem);
  EXPECT_TRUE(t->has_conditional_effects());
  EXPECT_TRUE(t->has_negative_conditions());  // toggle's (not (lit r1)) condition
  EXPECT_EQ(t->num_operators(), 6);
  EXPECT_EQ(t->num_facts(), 7);
  EXPECT_EQ(t->find_fact("(happy bob)"), -1);

  const auto toggle = ops_named(*t, "(toggle r1)");
  ASSERT_EQ(toggle.size(), 1u);
  const Operator& tg = t->op(toggle[0]);
  EXPECT_TRUE(tg.pre_pos.empty());
  EXPECT_TRUE(tg.add.empty());
  EXPECT_TRUE(tg.del.empty());
  const std::vector<CondSummary> tgc = summarise(*t, tg);
  ASSERT_EQ(tgc.size(), 2u);
  const CondSummary off{{"(lit r1)"}, {}, {}, {"(lit r1)"}};
  const CondSummary on{{}, {"(lit r1)"}, {"(lit r1)"}, {}};
  EXPECT_TRUE((tgc[0] == off && tgc[1] == on) || (tgc[0] == on && tgc[1] == off));

  const auto cheer = ops_named(*t, "(cheer r1)");
  ASSERT_EQ(cheer.size(), 1u);
  const Operator& ch = t->op(cheer[0]);
  EXPECT_EQ(names(*t, ch.pre_pos), (Names{"(lit r1)"}));
  const std::vector<CondSummary> chc = summarise(*t, ch);
  // Two person effects; the glow effect may stay conditional (on lit r1) or be
  // made unconditional because the precondition implies it.
  std::set<CondSummary> person;
  bool glow = names(*t, ch.add).count("(glow r1)") > 0;
  for (const CondSummary& c : chc) {
    if (c.add.count("(glow r1)")) {
      EXPECT_EQ(c.pre_pos, (Names{"(lit r1)"}));
      glow = true;
    } else {
      person.insert(c);
    }
  }
  EXPECT_TRUE(glow);
  EXPECT_EQ(person, (std::set<CondSummary>{{{"(in ann r1)"}, {}, {"(happy ann)"}, {}},
                                           {{"(in cid r1)"}, {}, {"(happy cid)"}, {}}}));
}

TEST(GroundTask, ApplyConditionalEffectsReadTheOldState) {
  const auto t = ground_text(kCond, kCondProblem);
  const OpId toggle = ops_named(*t, "(toggle r1)").at(0);
  const OpId cheer = ops_named(*t, "(cheer r1)").at(0);
  const State dark = t->initial_state();
  EXPECT_TRUE(true_facts(*t, dark).empty());
  const State lit = t->apply(dark, toggle);
  EXPECT_EQ(true_facts(*t, lit), (Names{"(lit r1)"}));
  // If the second condition read the new state, the lamp would stay lit.
  EXPECT_EQ(true_facts(*t, t->apply(lit, toggle)), Names{});
  EXPECT_EQ(t->apply(t->apply(lit, toggle), toggle), lit);

  EXPECT_FALSE(t->applicable(dark, cheer));
  const State s = state_of(*t, {"(lit r1)", "(in ann r1)", "(in bob r1)"});
  ASSERT_TRUE(t->applicable(s, cheer));
  EXPECT_EQ(true_facts(*t, t->apply(s, cheer)),
            (Names{"(lit r1)", "(in ann r1)", "(in bob r1)", "(happy ann)", "(glow r1)"}));
  // The input state is unchanged (apply is a pure function).
  EXPECT_EQ(true_facts(*t, s), (Names{"(lit r1)", "(in ann r1)", "(in bob r1)"}));
}

TEST(GroundTask, AddWinsOverDelete) {
  const auto t = ground_text(kCond, kCondProblem);
  const OpId refresh = ops_named(*t, "(refresh r1)").at(0);
  const Operator& op = t->op(refresh);
  EXPECT_EQ(names(*t, op.add), (Names{"(lit r1)"}));
  const State s = state_of(*t, {"(lit r1)", "(in cid r1)"});
  ASSERT_TRUE(t->applicable(s, refresh));
  EXPECT_EQ(true_facts(*t, t->apply(s, refresh)), (Names{"(lit r1)", "(in cid r1)"}));
}

// A miconic instance from the benchmarks: stop's effects are quantified and
// conditional, with the static destin/origin conditions compiled away.
TEST(Grounder, MiconicConditionalEffects) {
  const auto t = ground_bench("miconic-simpleadl", "s1-0.pddl");
  // stop f0, stop f1, up f0 f1, down f1 f0; lift-at f0/f1, boarded p0, served p0.
  ASSERT_EQ(t->num_operators(), 4);
  ASSERT_EQ(t->num_facts(), 4);
  const Operator& stop0 = t->op(ops_named(*t, "(stop f0)").at(0));  // destin p0 f0
  const Operator& stop1 = t->op(ops_named(*t, "(stop f1)").at(0));  // origin p0 f1
  EXPECT_EQ(names(*t, stop0.pre_pos), (Names{"(lift-at f0)"}));
  EXPECT_EQ(summarise(*t, stop0),
            (std::vector<CondSummary>{{{"(boarded p0)"}, {}, {"(served p0)"}, {"(boarded p0)"}}}));
  EXPECT_EQ(summarise(*t, stop1), (std::vector<CondSummary>{{{}, {"(served p0)"}, {"(boarded p0)"}, {}}}));
  EXPECT_TRUE(ops_named(*t, "(up f1 f0)").empty());
  EXPECT_TRUE(ops_named(*t, "(down f0 f1)").empty());
}

// ------------------------------------------------------------ action costs

const char* kCosts = R"((define (domain costs)
  (:requirements :strips :action-costs)
  (:predicates (at ?x) (road ?a ?b) (honked) (waited))
  (:functions (total-cost) - number (len ?a ?b) - number)
  (:action drive :parameters (?a ?b)
    :precondition (and (at ?a) (road ?a ?b))
    :effect (and (not (at ?a)) (at ?b) (increase (total-cost) (len ?a ?b))))
  (:action honk :parameters ()
    :precondition (and)
    :effect (and (honked) (increase (total-cost) 3)))
  (:action honk-twice :parameters ()
    :precondition (honked)
    :effect (and (waited) (increase (total-cost) 2) (increase (total-cost) 4)))
  (:action wait :parameters ()
    :precondition (and)
    :effect (waited))))";

std::string costs_problem(const std::string& extra_init, bool metric) {
  return std::string(R"((define (problem costs1) (:domain costs)
  (:objects a b c)
  (:init (at a) (road a b) (road b c) (= (len a b) 7) (= (len b c) 2) (= (total-cost) 0) )") +
         extra_init + ")\n  (:goal (at c))" + (metric ? "\n  (:metric minimize (total-cost))" : "") + ")";
}

TEST(Grounder, ActionCostsFromConstantsAndStaticFunctions) {
  const auto t = ground_text(kCosts, costs_problem("", true));
  EXPECT_TRUE(t->uses_action_costs());
  EXPECT_FALSE(t->unit_cost());
  const std::map<std::string, double> expected{
      {"(drive a b)", 7.0}, {"(drive b c)", 2.0}, {"(honk)", 3.0}, {"(honk-twice)", 6.0}, {"(wait)", 0.0}};
  ASSERT_EQ(t->num_operators(), static_cast<int>(expected.size()));
  for (const auto& [name, cost] : expected) {
    const auto ids = ops_named(*t, name);
    ASSERT_EQ(ids.size(), 1u) << name;
    EXPECT_DOUBLE_EQ(t->op(ids[0]).cost, cost) << name;
  }
}

TEST(Grounder, NoMetricMeansUnitCost) {
  const auto t = ground_text(kCosts, costs_problem("", false));
  EXPECT_FALSE(t->uses_action_costs());
  EXPECT_TRUE(t->unit_cost());
  ASSERT_EQ(t->num_operators(), 5);
  for (const Operator& op : t->operators()) EXPECT_DOUBLE_EQ(op.cost, 1.0) << op.name;
}

TEST(Grounder, MissingCostFunctionValueThrowsNamingIt) {
  // (drive c a) is reachable but (len c a) has no value.
  try {
    ground_text(kCosts, costs_problem("(road c a)", true));
    FAIL() << "expected GroundingError";
  } catch (const GroundingError& e) {
    EXPECT_TRUE(contains(e.what(), "(len c a)")) << e.what();
  }
  // Without a metric the cost is never evaluated.
  EXPECT_NO_THROW(ground_text(kCosts, costs_problem("(road c a)", false)));
}

// ------------------------------------------------------------ goals

std::string roads_goal(const std::string& goal) {
  return R"((define (problem roads2) (:domain roads)
  (:objects p1 p2 p3 p4 p5 - place)
  (:init (at p1) (road p1 p2) (road p2 p3) (road p3 p1) (road p4 p5))
  (:goal )" + goal + "))";
}

std::vector<OpId> artificial_ops(const GroundTask& t) {
  std::vector<OpId> out;
  for (OpId o = 0; o < t.num_operators(); ++o) {
    if (t.op(o).artificial) out.push_back(o);
  }
  return out;
}

TEST(Grounder, DisjunctiveGoalCompilesToArtificialOperators) {
  const auto t = ground_text(kRoads, roads_goal("(or (visited p3) (and (visited p2) (not (at p1))))"));
  ASSERT_EQ(t->goal().pos.size(), 1u);
  EXPECT_TRUE(t->goal().neg.empty());
  EXPECT_FALSE(t->goal().impossible);
  const FactId g = t->goal().pos[0];
  EXPECT_EQ(t->fact_name(g), "(ctamp-goal-reached)");
  EXPECT_EQ(t->find_fact("(ctamp-goal-reached)"), g);
  EXPECT_FALSE(t->initial_state().test(g));
  const auto art = artificial_ops(*t);
  ASSERT_EQ(art.size(), 2u);  // one per disjunct
  std::set<std::pair<Names, Names>> pres;
  for (OpId o : art) {
    const Operator& op = t->op(o);
    EXPECT_EQ(op.name, "(ctamp-goal-reached)");
    EXPECT_EQ(op.action, -1);
    EXPECT_DOUBLE_EQ(op.cost, 0.0);
    EXPECT_EQ(op.add, (std::vector<FactId>{g}));
    pres.insert({names(*t, op.pre_pos), names(*t, op.pre_neg)});
  }
  EXPECT_EQ(pres, (std::set<std::pair<Names, Names>>{{{"(visited p3)"}, {}}, {{"(visited p2)"}, {"(at p1)"}}}));
  EXPECT_EQ(t->num_operators(), 5);  // 3 drives + 2 artificial
}

TEST(Grounder, ExistentialGoalCompilesToArtificialOperators) {
  // Only p3 has a road to p1: one witness survives the static filter.
  const auto t = ground_text(kRoads, roads_goal("(exists (?p - place) (and (visited ?p) (road ?p p1)))"));
  ASSERT_EQ(t->goal().pos.size(), 1u);
  EXPECT_EQ(t->fact_name(t->goal().pos[0]), "(ctamp-goal-reached)");
  const auto art = artificial_ops(*t);
  ASSERT_EQ(art.size(), 1u);
  EXPECT_EQ(names(*t, t->op(art[0]).pre_pos), (Names{"(visited p3)"}));
  // Searching it yields a plan without the artificial operator.
  SearchOptions o;
  const SearchResult r = search(*t, o);
  ctamp_task_test::expect_valid_plan(*t, r);
  EXPECT_EQ(r.plan.size(), 2u);  // drive p1 p2, drive p2 p3
}

TEST(Grounder, UniversalGoalOverReachableFactsIsAPlainConjunction) {
  const auto t = ground_text(kRoads, R"((define (problem roads3) (:domain roads)
  (:objects p1 p2 p3 - place)
  (:init (at p1) (road p1 p2) (road p2 p3) (road p3 p1))
  (:goal (and (forall (?p - place) (visited ?p)) (not (at p2))))))");
  EXPECT_FALSE(t->goal().impossible);
  const Goal& g = t->goal();
  // forall over objects expands to a ground conjunction: no artificial operator needed.
  EXPECT_EQ(names(*t, g.pos), (Names{"(visited p1)", "(visited p2)", "(visited p3)"}));
  EXPECT_EQ(names(*t, g.neg), (Names{"(at p2)"}));
  EXPECT_TRUE(artificial_ops(*t).empty());
  EXPECT_FALSE(t->satisfies(state_of(*t, {"(visited p1)", "(visited p2)", "(visited p3)", "(at p2)"}), g));
  EXPECT_FALSE(t->satisfies(state_of(*t, {"(visited p1)", "(visited p3)", "(at p3)"}), g));
  EXPECT_TRUE(t->satisfies(state_of(*t, {"(visited p1)", "(visited p2)", "(visited p3)", "(at p1)"}), g));
}

TEST(Grounder, GoalWithFalseStaticFactIsImpossible) {
  for (const char* goal : {"(and (visited p3) (road p1 p3))", "(and (visited p2) (not (road p1 p2)))",
                           "(visited p4)" /* fluent but unreachable */,
                           "(forall (?p - place) (visited ?p))" /* includes p4, p5 */}) {
    SCOPED_TRACE(goal);
    const auto t = ground_text(kRoads, roads_goal(goal));
    EXPECT_TRUE(t->goal().impossible);
    EXPECT_FALSE(t->satisfies(t->initial_state(), t->goal()));
    for (SearchAlgorithm a : {SearchAlgorithm::kFF, SearchAlgorithm::kAStar}) {
      SearchOptions o;
      o.algorithm = a;
      o.heuristic = a == SearchAlgorithm::kAStar ? HeuristicKind::kLmCut : HeuristicKind::kFF;
      const SearchResult r = search(*t, o);
      EXPECT_EQ(r.status, SearchStatus::kUnsolvable) << r.message;
      EXPECT_TRUE(r.plan.empty());
    }
  }
  // A true static fact in the goal is simply dropped.
  const auto t = ground_text(kRoads, roads_goal("(and (visited p3) (road p1 p2))"));
  EXPECT_FALSE(t->goal().impossible);
  EXPECT_EQ(names(*t, t->goal().pos), (Names{"(visited p3)"}));
}

// ------------------------------------------------------------ lookups and states

TEST(GroundTask, FindFactByNameAndById) {
  const auto t = ground_text(kRoads, kRoadsProblem);
  const FactId f = t->find_fact("(at p2)");
  ASSERT_GE(f, 0);
  EXPECT_EQ(t->fact_name(f), "(at p2)");
  EXPECT_EQ(t->find_fact("(AT P2)"), f);  // PDDL is case-insensitive
  EXPECT_EQ(t->find_fact("  ( at   p2 ) "), f);
  const int at = t->domain().find_predicate("at");
  EXPECT_EQ(t->find_fact(at, {t->problem().find_object("p2")}), f);
  EXPECT_EQ(t->fact(f).predicate, at);
  EXPECT_EQ(t->fact(f).args, (std::vector<int>{t->problem().find_object("p2")}));
  EXPECT_EQ(t->find_fact("(at nowhere)"), -1);
  EXPECT_EQ(t->find_fact("(flying p1)"), -1);
  EXPECT_EQ(t->find_fact(""), -1);
  EXPECT_EQ(t->find_fact("(ctamp-goal-reached)"), -1);  // a simple goal has no artificial fact
  // Every fact's name maps back to it.
  for (FactId g = 0; g < t->num_facts(); ++g) EXPECT_EQ(t->find_fact(t->fact_name(g)), g);
}

TEST(GroundTask, MakeStateHoldsExactlyTheGivenFacts) {
  const auto t = ground_text(kRoads, kRoadsProblem);
  const FactId a2 = t->find_fact("(at p2)"), v3 = t->find_fact("(visited p3)");
  const State s = t->make_state({a2, v3});
  EXPECT_EQ(true_facts(*t, s), (Names{"(at p2)", "(visited p3)"}));
  EXPECT_EQ(t->make_state({t->find_fact("(at p1)")}), t->initial_state());
  EXPECT_EQ(true_facts(*t, t->make_state({})), Names{});
  EXPECT_EQ(t->make_state({a2, a2}), t->make_state({a2}));
  EXPECT_GE(s.words().size() * 64, static_cast<std::size_t>(t->num_facts()));
  EXPECT_TRUE(t->satisfies(s, t->goal()));
  EXPECT_FALSE(t->satisfies(t->initial_state(), t->goal()));
  // apply in a made state
  const OpId d23 = ops_named(*t, "(drive p2 p3)").at(0);
  const OpId d12 = ops_named(*t, "(drive p1 p2)").at(0);
  EXPECT_TRUE(t->applicable(s, d23));
  EXPECT_FALSE(t->applicable(s, d12));
  EXPECT_EQ(true_facts(*t, t->apply(s, d23)), (Names{"(at p3)", "(visited p3)"}));
}

// ------------------------------------------------------------ limits

TEST(Grounder, MaxOperatorsExceededThrows) {
  GroundingOptions opt;
  opt.limits.max_operators = 2;  // the task has 3
  try {
    ground_text(kRoads, kRoadsProblem, opt);
    FAIL() << "expected GroundingError";
  } catch (const GroundingError& e) {
    EXPECT_TRUE(contains(e.what(), "operators")) << e.what();
    EXPECT_TRUE(contains(e.what(), "2")) << e.what();
  }
  opt.limits.max_operators = 3;
  EXPECT_EQ(ground_text(kRoads, kRoadsProblem, opt)->num_operators(), 3);
}

TEST(Grounder, MaxFactsExceededThrows) {
  GroundingOptions opt;
  opt.limits.max_facts = 3;  // 6 reachable facts
  EXPECT_THROW(ground_text(kRoads, kRoadsProblem, opt), GroundingError);
}

TEST(Grounder, LimitOnABenchmarkInstance) {
  GroundingOptions opt;
  opt.limits.max_operators = 1000;  // blocks-10 has 220, blocks-40 has 3280
  EXPECT_NO_THROW(ground_bench("blocks", "probBLOCKS-10-0.pddl", "domain.pddl", opt));
  EXPECT_THROW(ground_bench("blocks", "probBLOCKS-40-0.pddl", "domain.pddl", opt), GroundingError);
}

TEST(Grounder, TerminationStopsGrounding) {
  GroundingOptions opt;
  opt.termination = ctamp::Termination::after_seconds(600.0);
  EXPECT_EQ(ground_bench("blocks", "probBLOCKS-10-0.pddl", "domain.pddl", opt)->num_operators(), 220);
  // A stop request (as SIGINT in ctamp-task, or an engine's cancelled query) ends it with its own error.
  opt.termination.request_stop();
  try {
    ground_bench("blocks", "probBLOCKS-10-0.pddl", "domain.pddl", opt);
    FAIL() << "expected GroundingStopped";
  } catch (const GroundingStopped& e) {
    EXPECT_TRUE(contains(e.what(), "stopped")) << e.what();
  }
  // A deadline already past.
  GroundingOptions late;
  late.termination.set_time_limit(1e-9);
  EXPECT_THROW(ground_bench("blocks", "probBLOCKS-10-0.pddl", "domain.pddl", late), GroundingStopped);
}

// ------------------------------------------------------------ benchmark counts

struct Counts {
  int facts, operators;
};

// Recorded from the grounder (relaxed-reachability pruning, statics compiled
// away). Hand checks: miconic s1-0: stop f0/f1, up f0 f1, down f1 f0 = 4 ops;
// lift-at x2, boarded, served = 4 facts. gripper prob01 (4 balls, 2 rooms,
// 2 grippers): move 2x2 + pick 4x2x2 + drop 4x2x2 = 36 ops; at-robby 2, at 8,
// free 2, carry 8 = 20 facts. blocks-6: pick-up 6, put-down 6, stack 36,
// unstack 36 = 84 ops; on 36, ontable 6, clear 6, holding 6, handempty = 55
// facts. miconic s5-0 (10 floors, 5 passengers): stop 10, up 45, down 45 = 100;
// lift-at 10, boarded 5, served 5 = 20.
const std::map<std::pair<std::string, std::string>, Counts>& benchmark_counts() {
  static const std::map<std::pair<std::string, std::string>, Counts> table{
      {{"blocks", "probBLOCKS-6-0.pddl"}, {55, 84}},
      {{"blocks", "probBLOCKS-10-0.pddl"}, {131, 220}},
      {{"blocks", "probBLOCKS-15-0.pddl"}, {271, 480}},
      {{"blocks", "probBLOCKS-25-0.pddl"}, {701, 1300}},
      {{"blocks", "probBLOCKS-40-0.pddl"}, {1721, 3280}},
      {{"logistics", "problogistics-6-0.pddl"}, {48, 84}},
      {{"logistics", "problogistics-12-0.pddl"}, {168, 320}},
      {{"logistics", "problogistics-20-0.pddl"}, {511, 1302}},
      {{"logistics", "problogistics-35-0.pddl"}, {1464, 4800}},
      {{"logistics", "problogistics-50-0.pddl"}, {2975, 13651}},
      {{"gripper", "prob01.pddl"}, {20, 36}},
      {{"gripper", "prob05.pddl"}, {52, 100}},
      {{"gripper", "prob10.pddl"}, {92, 180}},
      {{"gripper", "prob15.pddl"}, {132, 260}},
      {{"gripper", "prob20.pddl"}, {172, 340}},
      {{"depot", "pfile1.pddl"}, {46, 90}},
      {{"depot", "pfile5.pddl"}, {238, 858}},
      {{"depot", "pfile10.pddl"}, {198, 900}},
      {{"depot", "pfile15.pddl"}, {644, 4182}},
      {{"depot", "pfile20.pddl"}, {758, 6166}},
      {{"driverlog", "pfile1.pddl"}, {32, 88}},
      {{"driverlog", "pfile5.pddl"}, {57, 168}},
      {{"driverlog", "pfile10.pddl"}, {111, 516}},
      {{"driverlog", "pfile15.pddl"}, {332, 2592}},
      {{"driverlog", "pfile20.pddl"}, {1296, 15696}},
      {{"rovers", "p01.pddl"}, {35, 63}},
      {{"rovers", "p10.pddl"}, {125, 382}},
      {{"rovers", "p20.pddl"}, {480, 3976}},
      {{"rovers", "p30.pddl"}, {1171, 10500}},
      {{"rovers", "p40.pddl"}, {3027, 32437}},
      {{"satellite", "p01-pfile1.pddl"}, {17, 59}},
      {{"satellite", "p05-pfile5.pddl"}, {81, 527}},
      {{"satellite", "p10-pfile10.pddl"}, {197, 1869}},
      {{"satellite", "p20-pfile20.pddl"}, {438, 4562}},
      {{"satellite", "p30-HC-pfile10.pddl"}, {2577, 241343}},
      {{"miconic-simpleadl", "s1-0.pddl"}, {4, 4}},
      {{"miconic-simpleadl", "s5-0.pddl"}, {20, 100}},
      {{"miconic-simpleadl", "s10-0.pddl"}, {40, 400}},
      {{"miconic-simpleadl", "s20-0.pddl"}, {80, 1600}},
      {{"miconic-simpleadl", "s30-0.pddl"}, {120, 3600}},
      {{"visitall", "problem12.pddl"}, {288, 528}},
      {{"visitall", "problem14.pddl"}, {392, 728}},
      {{"visitall", "problem16.pddl"}, {512, 960}},
      {{"visitall", "problem20.pddl"}, {800, 1520}},
      {{"visitall", "problem30.pddl"}, {1800, 3480}},
      {{"elevators-sat08", "p01.pddl"}, {86, 480}},
      {{"elevators-sat08", "p08.pddl"}, {177, 1180}},
      {{"elevators-sat08", "p15.pddl"}, {382, 3192}},
      {{"elevators-sat08", "p22.pddl"}, {520, 6060}},
      {{"elevators-sat08", "p30.pddl"}, {1240, 15276}},
      {{"transport-sat08", "p01.pddl"}, {34, 184}},
      {{"transport-sat08", "p08.pddl"}, {884, 21136}},
      {{"transport-sat08", "p15.pddl"}, {435, 7596}},
      {{"transport-sat08", "p22.pddl"}, {90, 828}},
      {{"transport-sat08", "p30.pddl"}, {1540, 39304}},
      {{"woodworking-sat08", "p01.pddl"}, {39, 138}},
      {{"woodworking-sat08", "p08.pddl"}, {597, 5712}},
      {{"woodworking-sat08", "p15.pddl"}, {308, 2127}},
      {{"woodworking-sat08", "p22.pddl"}, {108, 698}},
      {{"woodworking-sat08", "p30.pddl"}, {756, 7366}},
  };
  return table;
}

struct Instance {
  std::string dir, domain, problem;
};

std::vector<Instance> read_instances() {
  std::vector<Instance> out;
  std::ifstream in(std::string(CTAMP_BENCH_DIR) + "/ipc/instances.tsv");
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    Instance i;
    std::getline(ss, i.dir, '\t');
    std::getline(ss, i.domain, '\t');
    std::getline(ss, i.problem, '\t');
    if (!i.problem.empty() && i.problem.back() == '\r') i.problem.pop_back();
    out.push_back(i);
  }
  return out;
}

TEST(GrounderBenchmarks, FactAndOperatorCountsMatchTheRecordedTable) {
  const std::vector<Instance> instances = read_instances();
  ASSERT_EQ(instances.size(), benchmark_counts().size()) << "instances.tsv and the table disagree";
  for (const Instance& i : instances) {
    SCOPED_TRACE(i.dir + "/" + i.problem);
#ifndef NDEBUG
    if (i.problem == "p30-HC-pfile10.pddl") continue;  // 241k operators: too slow unoptimised
#endif
    const auto it = benchmark_counts().find({i.dir, i.problem});
    ASSERT_NE(it, benchmark_counts().end()) << "not in the recorded table";
    const auto t = ground_bench(i.dir, i.problem, i.domain);
    EXPECT_EQ(t->num_facts(), it->second.facts);
    EXPECT_EQ(t->num_operators(), it->second.operators);
    // Structural invariants of every ground task.
    EXPECT_EQ(t->initial_state().words().size(), static_cast<std::size_t>((t->num_facts() + 63) / 64));
    EXPECT_FALSE(t->goal().impossible);
    for (FactId f : t->goal().pos) {
      EXPECT_GE(f, 0);
      EXPECT_LT(f, t->num_facts());
    }
  }
}

}  // namespace
