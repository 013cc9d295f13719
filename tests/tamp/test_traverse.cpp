// KTree and Traverse over a scripted refiner: states are names, plans,
// refinements and bounds are given by the test, so that every decision of the
// branch and bound can be checked: pruning against c*, plans that meet in one
// node, the attempt budget, a branch that is cheaper only after a relocation,
// and a replan from a new node that reuses the tree's edges.
#include <gtest/gtest.h>

#include <map>

#include "ctamp/tamp/traverse-inl.hpp"

namespace ctamp::tamp {
namespace {

struct Outcome {
  std::string to;
  double cost;
  bool replan = false;
};

class Scripted : public Refiner<std::string> {
 public:
  std::map<std::string, std::vector<TreeAction>> plans;          // TP(state, goal); a missing state: no plan
  std::map<std::string, std::vector<Outcome>> outcomes;          // "state|action" -> its refinements
  std::map<std::string, double> bounds;                          // per state, of whatever is left (default 0)
  std::vector<std::string> refined;                              // "state|action" of every refine call
  std::map<std::string, bool> invalid;                           // "state|action" edges not to reuse

  std::optional<std::vector<TreeAction>> plan(const std::string& s) override {
    const auto it = plans.find(s);
    if (it == plans.end()) return std::nullopt;
    return it->second;
  }
  double bound(const std::string& s, const std::vector<TreeAction>&) override {
    const auto it = bounds.find(s);
    return it == bounds.end() ? 0.0 : it->second;
  }
  std::vector<Refinement<std::string>> refine(const std::string& s, const TreeAction& a, double, std::string& why,
                                              FailureReason& reason) override {
    const std::string k = s + "|" + a.text();
    refined.push_back(k);
    std::vector<Refinement<std::string>> out;
    for (const Outcome& o : outcomes[k]) out.push_back({o.to, o.to, o.cost, o.replan});
    if (out.empty()) why = "nothing for " + k, reason = FailureReason::kSampling;
    return out;
  }
  bool reusable(const std::string& from, const TreeAction& a, const Refinement<std::string>&) override {
    return !invalid[from + "|" + a.text()];
  }
};

TreeAction act(const std::string& name) { return {name, {}}; }

// The names of the nodes the solution passes, start excluded.
std::vector<std::string> through(const KTree<std::string>& t, const TraverseResult& r) {
  std::vector<std::string> out;
  for (int e : r.edges) out.push_back(t.node(t.edge(e).to).state);
  return out;
}

TEST(Traverse, TheCheapestCompletePlanWinsAndDearBranchesArePruned) {
  Scripted s;
  // s0 --a--> {x (cost 1), y (cost 5)}; then --b--> from x costs 10, from y costs 1.
  s.plans = {{"s0", {act("a"), act("b")}}};
  s.outcomes["s0|(a)"] = {{"x", 1}, {"y", 5}, {"z", 9}};
  s.outcomes["x|(b)"] = {{"gx", 10}};
  s.outcomes["y|(b)"] = {{"gy", 1}};
  s.outcomes["z|(b)"] = {{"gz", 0}};
  s.bounds = {{"x", 2}, {"y", 1}, {"z", 1}};
  KTree<std::string> t;
  const int root = t.add_root("s0", "s0");
  const TraverseResult r = traverse(t, root, s, TraverseOptions{});
  ASSERT_TRUE(r.solved) << r.why;
  EXPECT_DOUBLE_EQ(r.cost, 6.0);
  EXPECT_EQ(through(t, r), (std::vector<std::string>{"y", "gy"}));
  // Visited in order of cost + bound: x (3) first gives c* = 11, then y gives 6;
  // z (9 + 1 >= 6) is pruned without refining its b.
  EXPECT_EQ(std::count(s.refined.begin(), s.refined.end(), "z|(b)"), 0);
  EXPECT_EQ(r.pruned, 1);
  EXPECT_EQ(t.node(r.goal_node).cost, 6.0);
}

TEST(Traverse, AnIncumbentPrunesBeforeAnyRefinement) {
  Scripted s;
  s.plans = {{"s0", {act("a")}}};
  s.outcomes["s0|(a)"] = {{"g", 4}};
  s.bounds = {{"s0", 3}};
  KTree<std::string> t;
  const TraverseResult r = traverse(t, t.add_root("s0", "s0"), s, TraverseOptions{}, 3.0);
  EXPECT_FALSE(r.solved);
  EXPECT_TRUE(s.refined.empty());
  EXPECT_EQ(r.pruned, 1);
  ASSERT_EQ(t.num_edges(), 1);
  EXPECT_EQ(t.edge(0).status, EdgeStatus::kPruned);
}

TEST(Traverse, PlansThatMeetShareOneNodeWithSeveralParents) {
  Scripted s;
  // Two ways to m: via p (1 + 3, found first) and via q (2 + 1, cheaper).
  // m's rest is refined once; the second way in reuses it.
  s.plans = {{"s0", {act("a"), act("b"), act("c")}}};
  s.outcomes["s0|(a)"] = {{"p", 1}, {"q", 2}};
  s.outcomes["p|(b)"] = {{"m", 3}};
  s.outcomes["q|(b)"] = {{"m", 1}};
  s.outcomes["m|(c)"] = {{"g", 2}};
  KTree<std::string> t;
  const TraverseResult r = traverse(t, t.add_root("s0", "s0"), s, TraverseOptions{});
  ASSERT_TRUE(r.solved);
  EXPECT_DOUBLE_EQ(r.cost, 5.0);
  const int m = t.find("m");
  ASSERT_GE(m, 0);
  EXPECT_EQ(t.node(m).in_edges.size(), 2u);  // a parent via p and one via q
  EXPECT_DOUBLE_EQ(t.node(m).cost, 3.0);
  EXPECT_EQ(std::count(s.refined.begin(), s.refined.end(), "m|(c)"), 1);
  EXPECT_EQ(r.reused, 1);
  EXPECT_EQ(through(t, r), (std::vector<std::string>{"q", "m", "g"}));
}

TEST(Traverse, MaxAttemptsBoundsTheWorkAndKeepsTheBestSoFar) {
  Scripted s;
  s.plans = {{"s0", {act("a"), act("b")}}};
  s.outcomes["s0|(a)"] = {{"x", 1}, {"y", 2}};
  s.outcomes["x|(b)"] = {{"gx", 10}};
  s.outcomes["y|(b)"] = {{"gy", 1}};
  KTree<std::string> t;
  TraverseOptions o;
  o.max_attempts = 2;  // a, then b from x: y's b is never refined
  const TraverseResult r = traverse(t, t.add_root("s0", "s0"), s, o);
  EXPECT_TRUE(r.solved);
  EXPECT_TRUE(r.exhausted);
  EXPECT_DOUBLE_EQ(r.cost, 11.0);
  EXPECT_EQ(r.attempts, 2);
  o.max_attempts = 1;
  KTree<std::string> t2;
  const TraverseResult r2 = traverse(t2, t2.add_root("s0", "s0"), s, o);
  EXPECT_FALSE(r2.solved);
  EXPECT_EQ(r2.reason, FailureReason::kBudget);
  EXPECT_NE(r2.why.find("work budget ran out (1 refinements)"), std::string::npos) << r2.why;
}

TEST(Traverse, ABranchCheaperOnlyAfterARelocationWins) {
  Scripted s;
  // The drive is a 30 s detour, or the blocker is moved (8 s) and the rest
  // re-planned from there: a 10 s drive.
  s.plans = {{"s0", {act("drive")}}, {"moved", {act("drive")}}};
  s.outcomes["s0|(drive)"] = {{"at-goal-detour", 30}, {"moved", 8, true}};
  s.outcomes["moved|(drive)"] = {{"at-goal", 10}};
  s.bounds = {{"moved", 10}};
  KTree<std::string> t;
  const TraverseResult r = traverse(t, t.add_root("s0", "s0"), s, TraverseOptions{});
  ASSERT_TRUE(r.solved);
  EXPECT_DOUBLE_EQ(r.cost, 18.0);
  EXPECT_EQ(through(t, r), (std::vector<std::string>{"moved", "at-goal"}));
  // Without the relocation outcome the detour is the plan.
  s.outcomes["s0|(drive)"] = {{"at-goal-detour", 30}};
  KTree<std::string> t2;
  EXPECT_DOUBLE_EQ(traverse(t2, t2.add_root("s0", "s0"), s, TraverseOptions{}).cost, 30.0);
}

TEST(Traverse, EveryRelocationIsABranchWhateverMaxChildrenKeeps) {
  Scripted s;
  // The drive: two detours (only the cheaper kept with max_children 1) and
  // two moves aside, both kept; the dearer move (9) is the one after which the
  // drive is short (2): 11 beats the cheap move's 4 + 10 and the detour's 20.
  // Node ids are in the order the branches were taken.
  s.plans = {{"s0", {act("drive")}}, {"moved-a", {act("drive")}}, {"moved-b", {act("drive")}}};
  s.outcomes["s0|(drive)"] = {{"detour", 20}, {"long-detour", 25}, {"moved-a", 4, true}, {"moved-b", 9, true}};
  s.outcomes["moved-a|(drive)"] = {{"at-goal-a", 10}};
  s.outcomes["moved-b|(drive)"] = {{"at-goal-b", 2}};
  KTree<std::string> t;
  TraverseOptions o;
  o.max_children = 1;
  const TraverseResult r = traverse(t, t.add_root("s0", "s0"), s, o);
  ASSERT_TRUE(r.solved) << r.why;
  EXPECT_DOUBLE_EQ(r.cost, 11.0);
  EXPECT_EQ(through(t, r), (std::vector<std::string>{"moved-b", "at-goal-b"}));
  EXPECT_EQ(r.attempts, 3);  // the drive, then the drive on from each move
  // The detour ends the plan: taken first (its cost is exact, c* 20 before
  // any move is refined on); the dearer detour is no branch at all.
  EXPECT_GE(t.find("detour"), 0);
  EXPECT_LT(t.find("long-detour"), 0);
  EXPECT_LT(t.find("detour"), t.find("moved-a"));
}

TEST(Traverse, AnActionThatChangesNothingLeadsOnFromTheSameNode) {
  Scripted s;
  s.plans = {{"s0", {act("noop"), act("a")}}};
  s.outcomes["s0|(noop)"] = {{"s0", 0}};
  s.outcomes["s0|(a)"] = {{"g", 2}};
  KTree<std::string> t;
  const TraverseResult r = traverse(t, t.add_root("s0", "s0"), s, TraverseOptions{});
  ASSERT_TRUE(r.solved) << r.why;
  EXPECT_DOUBLE_EQ(r.cost, 2.0);
  EXPECT_EQ(t.num_nodes(), 2);
}

TEST(Traverse, FailuresAreReportedWithTheirReason) {
  Scripted s;
  s.plans = {{"s0", {act("a"), act("b")}}};
  s.outcomes["s0|(a)"] = {{"x", 1}};
  KTree<std::string> t;
  const TraverseResult r = traverse(t, t.add_root("s0", "s0"), s, TraverseOptions{});
  EXPECT_FALSE(r.solved);
  EXPECT_EQ(r.reason, FailureReason::kSampling);
  ASSERT_EQ(r.failures.size(), 1u);
  EXPECT_EQ(r.failures[0], "nothing for x|(b)");
  Scripted none;  // no plan at all from the start
  KTree<std::string> t2;
  const TraverseResult r2 = traverse(t2, t2.add_root("s0", "s0"), none, TraverseOptions{});
  EXPECT_FALSE(r2.solved);
  EXPECT_NE(r2.why.find("no plan from the start"), std::string::npos);
}

TEST(Traverse, AReplanFromANewNodeReusesTheTreesEdges) {
  Scripted s;
  s.plans = {{"s0", {act("a"), act("b"), act("c")}}, {"obs", {act("a2"), act("b"), act("c")}}};
  s.outcomes["s0|(a)"] = {{"p", 1}};
  s.outcomes["p|(b)"] = {{"m", 1}};
  s.outcomes["m|(c)"] = {{"g", 2}};
  KTree<std::string> t;
  ASSERT_TRUE(traverse(t, t.add_root("s0", "s0"), s, TraverseOptions{}).solved);
  const std::size_t calls = s.refined.size();
  // An unexpected event: the robot is observed elsewhere; from there a2 leads
  // back into the tree at p, whose edges b and c are reused.
  s.outcomes["obs|(a2)"] = {{"p", 5}};
  const int obs = t.add_root("obs", "obs");
  const TraverseResult r = traverse(t, obs, s, TraverseOptions{});
  ASSERT_TRUE(r.solved) << r.why;
  EXPECT_DOUBLE_EQ(r.cost, 8.0);  // 5 + 1 + 2, although p cost 1 from s0
  EXPECT_EQ(s.refined.size(), calls + 1);  // only a2 was refined anew
  EXPECT_EQ(r.reused, 2);
  EXPECT_EQ(through(t, r), (std::vector<std::string>{"p", "m", "g"}));
  EXPECT_EQ(t.edge(r.edges.front()).from, obs);
  // An edge the refiner no longer trusts (the world changed) is refined again.
  s.invalid["m|(c)"] = true;
  const int obs2 = t.add_root("obs2", "obs2");
  s.plans["obs2"] = {act("a2"), act("b"), act("c")};
  s.outcomes["obs2|(a2)"] = {{"p", 5}};
  const std::size_t before = s.refined.size();
  ASSERT_TRUE(traverse(t, obs2, s, TraverseOptions{}).solved);
  EXPECT_EQ(s.refined.size(), before + 2);  // a2 and c
}

}  // namespace
}  // namespace ctamp::tamp
