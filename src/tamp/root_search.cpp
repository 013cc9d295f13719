// The engine's root search: Traverse (tamp/traverse.hpp) over the root plan
// TP(s, goal), with a refiner that maps each action of the plan to its skill:
// a pick to fetch (drive to a stance, clear occluders, grasp), the arm back
// after it to stow, a place to place_on (carry to a stance over the surface,
// place, tuck), a drive to a location to drive_to (detour or relocations).
// The drives and arm motions that lead to a pick or a place are part of that
// skill, so the tree's actions are the plan's picks, stows, places and drives.
#include "engine.hpp"

namespace ctamp::tamp::detail {

std::string state_key(const State& s) {
  std::ostringstream k;
  k.precision(4);
  k << std::fixed << "q";
  for (Eigen::Index i = 0; i < s.q.size(); ++i) k << " " << s.q[i];
  for (const auto& [name, pose] : s.poses) {
    const Eigen::Vector3d p = pose.translation();
    k << " " << name << " " << p.x() << " " << p.y() << " " << p.z() << " "
      << std::atan2(pose.linear()(1, 0), pose.linear()(0, 0));
  }
  return k.str() + " held " + s.held;
}

class RootRefiner : public Refiner<State> {
 public:
  explicit RootRefiner(Engine& e) : e_(e) {}

  std::vector<Branch> done;  // Refinement::tag -> the skill's branch (its actions)

  std::optional<std::vector<TreeAction>> plan(const State& s) override {
    if (unmet(e_.goal_, e_.sc_.scene, {s.q[0], s.q[1], s.poses, s.held}).empty()) return std::vector<TreeAction>{};
    std::map<std::string, std::string> names;
    const auto p = e_.task_plan(e_.goal_problem(s, names), false);
    if (p.empty()) return std::nullopt;
    std::vector<TreeAction> out;
    bool held = !s.held.empty();
    for (const auto& [name, args] : p) {
      if (name == "pick") {
        out.push_back({"pick", {names.at(args[0])}});
        held = true;
      } else if (name == "place") {
        out.push_back({"place", {names.at(args[0]), names.at(args[1])}});  // the place's surface
        held = false;
      } else if (name == "move-arm" && args[1] == "tucked" && held) {
        out.push_back({"stow", {}});
      } else if (name == "move-base" && names.count(args[1])) {
        out.push_back({"move-base", {names.at(args[1])}});
      }
    }
    // A drive to a location before a later pick, place or drive is only a
    // waypoint (free in the symbolic costs when the robot stands there): the
    // skills plan their own drives.
    for (std::size_t k = out.size(); k-- > 0;) {
      const bool later = std::any_of(out.begin() + static_cast<std::ptrdiff_t>(k) + 1, out.end(),
                                     [](const TreeAction& x) { return x.name != "stow"; });
      if (out[k].name == "move-base" && later) out.erase(out.begin() + static_cast<std::ptrdiff_t>(k));
    }
    return out;
  }

  bool reached(const State& s) override {
    return unmet(e_.goal_, e_.sc_.scene, {s.q[0], s.q[1], s.poses, s.held}).empty();
  }

  // Admissible: the grasps and releases to come, and the drives between
  // them: each leg at least the gap between what the robot must stand near
  // (an object's position or a surface's region, within the reach, or a
  // location exactly), as boxes in the plane. An object's position is known
  // only for the first action: an earlier action may move any object (an
  // occluder cleared, a blocker relocated), so a later pick stands anywhere.
  double bound(const State& s, const std::vector<TreeAction>& rest) override {
    struct Area {
      Eigen::Vector2d lo, hi;
      double slack;
    };
    auto gap = [](const Area& a, const Area& b) {
      const Eigen::Vector2d d = (b.lo - a.hi).cwiseMax(a.lo - b.hi).cwiseMax(0.0);
      return std::max(0.0, d.norm() - a.slack - b.slack);
    };
    double b = 0.0;
    Area at{s.q.head<2>(), s.q.head<2>(), 0.0};
    const Area anywhere{{e_.sc_.scene.x_min, e_.sc_.scene.y_min}, {e_.sc_.scene.x_max, e_.sc_.scene.y_max}, 0.0};
    for (const TreeAction& a : rest) {
      Area next = at;
      if (a.name == "pick") {
        b += e_.effort_->action(motion::DiscreteAction::kGrasp);
        const Eigen::Vector2d p = s.poses.at(a.args[0]).translation().head<2>();
        next = &a == &rest.front() ? Area{p, p, kPickRadius} : anywhere;
      } else if (a.name == "place") {
        b += e_.effort_->action(motion::DiscreteAction::kRelease);
        for (const io::Surface& sf : e_.sc_.scene.surfaces) {
          if (sf.name == a.args[1]) next = {{sf.x_min, sf.y_min}, {sf.x_max, sf.y_max}, kPickRadius};
        }
      } else if (a.name == "move-base") {
        const Eigen::Vector2d p = e_.location_pose(a.args[0]).head<2>();
        next = {p, p, 0.0};
      }
      b += e_.drive_bound(gap(at, next));
      at = next;
    }
    return b;
  }

  std::vector<Refinement<State>> refine(const State& s, const TreeAction& a, double budget, std::string& why,
                                        FailureReason& reason) override {
    e_.queries_ = 0;  // SolverOptions::max_attempts is per refinement of a root-plan action
    e_.protect_placed(s);
    Branch b;
    std::string what;
    std::vector<Branch> alternatives;
    if (a.name == "pick") {
      what = "pick " + a.args[0];
      b = e_.fetch(s, a.args[0], s.export_node, &alternatives);
    } else if (a.name == "place") {
      what = "place " + a.args[0] + " on " + a.args[1];
      b = e_.place_on(s, a.args[1], s.export_node, &alternatives);
    } else if (a.name == "stow") {
      what = "stow " + s.held;
      b = e_.stow(s, s.export_node);
    } else {
      what = "move-base to " + a.args[0];
      b = e_.drive_to(s, a.args[0], s.export_node, budget);
    }
    e_.trace("root plan: %s %s", what.c_str(), b.cost < kInf ? "refined" : "not refined");
    if (b.cost == kInf) {
      why = "no refinement of " + what;
      std::string budget_why;
      reason = e_.out_of_budget(budget_why) ? FailureReason::kBudget : FailureReason::kSampling;
      return {};
    }
    if (alternatives.empty()) alternatives.push_back(std::move(b));
    // All of them: Traverse keeps the root_alternatives best by cost plus the bound of what follows.
    std::vector<Refinement<State>> out;
    for (Branch& alt : alternatives) {
      Refinement<State> r{alt.end, state_key(alt.end), alt.cost, false, static_cast<int>(done.size())};
      r.state.export_node = alt.node;
      done.push_back(std::move(alt));
      out.push_back(std::move(r));
    }
    return out;
  }

 private:
  Engine& e_;
};

Solution Engine::run_plan(const State& start, Clock::time_point t0) {
  KTree<State> tree;
  State s0 = start;
  s0.export_node = add_node("start", 0.0, -1, "");
  const int root = tree.add_root(s0, state_key(s0));
  RootRefiner refiner(*this);
  TraverseOptions to;
  to.max_attempts = opt_.max_refinements;
  to.max_children = opt_.root_alternatives;
  to.stop = deadline_;
  const TraverseResult r = traverse(tree, root, refiner, to);
  if (!r.solved) {
    std::string why;
    const bool budget = r.reason == FailureReason::kBudget || out_of_budget(why);
    std::string msg = r.why;
    if (msg.find("no plan from the start") != std::string::npos) {
      const bool limited = task_limited_;
      msg = (limited ? "the task planner found no plan within its budget for the goal " : "the task planner found no plan for the goal ") +
            sc_.scene.task.goal;
      return finish(limited || budget ? Status::kLimitReached : Status::kUnsolvable, msg + (why.empty() ? "" : ": " + why), t0);
    }
    return finish(budget ? Status::kLimitReached : Status::kUnsolvable, msg + (why.empty() ? "" : " (" + why + ")"), t0);
  }
  for (int e : r.edges) {
    Branch& b = refiner.done[static_cast<std::size_t>(tree.edge(e).tag)];
    for (auto& a : b.actions) sol_.actions.push_back(std::move(a));
    sol_.moved_objects.insert(sol_.moved_objects.end(), b.moved.begin(), b.moved.end());
    // The exported nodes of this branch: back from where it ended to where it began.
    const int began = tree.node(tree.edge(e).from).state.export_node;
    for (int n = b.node; n >= 0 && n != began;) {
      sol_.ktree[n].on_solution = true;
      n = sol_.ktree[n].parents.empty() ? -1 : sol_.ktree[n].parents.front();
    }
  }
  sol_.ktree[s0.export_node].on_solution = true;
  const State& end = tree.node(r.goal_node).state;
  sol_.final_state = final_state_of(end);
  const auto missed = unmet(goal_, sc_.scene, {end.q[0], end.q[1], end.poses, end.held});
  if (!missed.empty()) {
    // An alternative moved an object off its goal, or a place landed off its surface.
    std::string m;
    for (const auto& x : missed) m += (m.empty() ? "" : "; ") + x;
    return finish(Status::kUnsolvable, "the refined plan misses the goal: " + m, t0);
  }
  sol_.total_effort = r.cost;
  return finish(Status::kSolved, r.edges.empty() ? "the goal holds at the start" : "", t0);
}

}  // namespace ctamp::tamp::detail
