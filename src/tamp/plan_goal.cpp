// The root plan of a goal: TP(s0, sG) on the symbolic bridge of the scene
// (the goal's objects at their places, a slot on each goal surface, a stance
// per place, drive costs from straight-line bounds), then each of its actions
// refined by its skill: a pick by fetch (drive to a stance, clear occluders,
// grasp), the arm back after it by stow, a place by place_on (carry to a
// stance over the surface, place, tuck), a drive to a location by Traverse
// over the base motion (detour or relocations). The drives and arm motions
// of the plan that lead to a pick or place are part of that skill.
#include "engine.hpp"

namespace ctamp::tamp::detail {

namespace {

// A base pose of the symbolic problem: a point, and how far from it the
// robot may stand (0 for a location, the reach for a stance).
struct BridgePose {
  std::string name;
  Eigen::Vector2d at;
  double slack = 0.0;
};

}  // namespace

double Engine::carried_mass(const State& s) const {
  const io::SceneObject* o = s.held.empty() ? nullptr : sc_.scene.find_object(s.held);
  return o ? o->mass : 0.0;
}

State Engine::moved_to(const State& s, const Eigen::VectorXd& q) const {
  State out = s;
  out.q = q;
  if (s.held.empty()) return out;
  robot::KinematicsData before = sc_.model->make_data(), after = sc_.model->make_data();
  robot::forward_kinematics(*sc_.model, s.q, before);
  robot::forward_kinematics(*sc_.model, q, after);
  const Isometry in_tool = before.link_poses[sc_.groups.tool_link].inverse() * s.poses.at(s.held);
  out.poses[s.held] = after.link_poses[sc_.groups.tool_link] * in_tool;
  return out;
}

std::string Engine::goal_problem(const State& s, std::map<std::string, std::string>& names) const {
  constexpr double kArmEstimate = 2.0;  // s, tucked <-> extended; the refinement measures the real one
  std::vector<BridgePose> poses{{"bp-now", s.q.head<2>(), 0.0}};
  std::ostringstream objects, init, goal;
  std::map<std::string, std::string> id;  // scene name -> symbol
  auto symbol = [&](const std::string& scene_name, const char* prefix) {
    auto [it, fresh] = id.emplace(std::string(prefix) + ":" + scene_name, "");
    if (fresh) {
      it->second = prefix + std::to_string(id.size());
      names[it->second] = scene_name;
    }
    return it->second;
  };
  init << "(robot-at bp-now) (arm-at tucked)" << (s.held.empty() ? " (hand-empty)" : "");
  for (const GoalAtom& a : goal_.atoms) {
    if (a.kind == GoalAtom::Kind::kRobotAt) {
      const std::string l = symbol(a.location, "loc");
      for (const io::Location& loc : sc_.scene.locations) {
        if (loc.name == a.location) poses.push_back({l, Eigen::Vector2d(loc.base->x, loc.base->y), 0.0});
      }
      objects << " " << l << " - base-pose";
      goal << " (robot-at " << l << ")";
    } else if (a.kind == GoalAtom::Kind::kHandEmpty) {
      goal << " (hand-empty)";
    } else {
      const std::string o = symbol(a.object, "obj");
      goal << (a.kind == GoalAtom::Kind::kHolding ? " (holding " + o + ")" : " (on " + o + " " + symbol(a.surface, "srf") + ")");
    }
  }
  // Every object the goal names: where it is now, and a slot on each surface it should rest on.
  for (const auto& [key, sym] : id) {
    if (key.rfind("obj:", 0) != 0) continue;
    const std::string& name = names.at(sym);
    objects << " " << sym << " - item";
    if (s.held == name) {
      init << " (holding " << sym << ")";
      continue;
    }
    const Isometry& pose = s.poses.at(name);
    const std::string now = "now-" + sym;
    objects << " " << now << " - place bp-" << now << " - base-pose";
    init << " (item-at " << sym << " " << now << ") (reachable " << now << " bp-" << now << ")";
    poses.push_back({"bp-" + now, pose.translation().head<2>(), kPickRadius});
    for (const GoalAtom& a : goal_.atoms) {
      if (a.kind != GoalAtom::Kind::kOn || a.object != name) continue;
      const io::Surface* sf = nullptr;
      for (const io::Surface& x : sc_.scene.surfaces) sf = x.name == a.surface ? &x : sf;
      const std::string srf = symbol(a.surface, "srf"), slot = srf + "-" + sym;
      if (rests_on(sc_.scene.find_object(name)->shape, pose, *sf)) init << " (in-region " << now << " " << srf << ") (on " << sym << " " << srf << ")";
      objects << " " << slot << " - place bp-" << slot << " - base-pose";
      init << " (place-free " << slot << ") (in-region " << slot << " " << srf << ") (reachable " << slot << " bp-" << slot << ")";
      // The stance stands within reach of the surface's nearest point.
      const Eigen::Vector2d lo(sf->x_min, sf->y_min), hi(sf->x_max, sf->y_max);
      poses.push_back({"bp-" + slot, s.q.head<2>().cwiseMax(lo).cwiseMin(hi), kPickRadius});
    }
  }
  for (const auto& [key, sym] : id) {
    if (key.rfind("srf:", 0) == 0) objects << " " << sym << " - surface";
  }
  for (const BridgePose& a : poses) {
    for (const BridgePose& b : poses) {
      const double d = a.name == b.name ? 0.0 : drive_bound(std::max(0.0, (a.at - b.at).norm() - a.slack - b.slack));
      init << " (= (drive-cost " << a.name << " " << b.name << ") " << fmt(d) << ")";
    }
  }
  init << " (= (arm-cost tucked extended) " << kArmEstimate << ") (= (arm-cost extended tucked) " << kArmEstimate
       << ") (= (arm-cost tucked tucked) 0) (= (arm-cost extended extended) 0)";
  // Grasp and release costs for every place (now-* and slots alike).
  std::ostringstream costs;
  for (const BridgePose& b : poses) {
    if (b.name.rfind("bp-", 0) != 0 || b.name == "bp-now") continue;
    const std::string place = b.name.substr(3);
    costs << " (= (grasp-cost " << place << ") " << fmt(effort_->action(motion::DiscreteAction::kGrasp))
          << ") (= (release-cost " << place << ") " << fmt(effort_->action(motion::DiscreteAction::kRelease)) << ")";
  }
  std::ostringstream pr;
  pr << "(define (problem goal) (:domain " << domain_.name << ")\n(:objects bp-now - base-pose" << objects.str()
     << ")\n(:init " << init.str() << costs.str() << ")\n(:goal (and" << goal.str()
     << "))\n(:metric minimize (total-cost)))";
  return pr.str();
}

Solution Engine::finish(Status st, const std::string& msg, Clock::time_point t0) {
  sol_.status = st;
  if (!msg.empty()) {
    sol_.message = msg;
    if (!failures_.empty()) sol_.message += ". Tried: ";
    for (std::size_t i = 0; i < failures_.size(); ++i) sol_.message += (i ? "; " : "") + failures_[i];
  }
  sol_.stats.total_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  sol_.stats.ktree_nodes = static_cast<int>(sol_.ktree.size());
  return sol_;
}

Solution Engine::run_plan(const State& start, Clock::time_point t0) {
  std::map<std::string, std::string> names;
  const std::string problem = goal_problem(start, names);
  trace("root problem: %s", problem.c_str());
  const auto plan = task_plan(problem, false);
  const int root = add_node("start", 0.0, -1, "");
  std::string why;
  if (plan.empty()) {
    // No plan and no action needed are told apart by the goal's check.
    GoalCheckState now{start.q[0], start.q[1], start.poses, start.held};
    if (unmet(goal_, sc_.scene, now).empty()) {
      sol_.final_state = final_state_of(start);
      sol_.total_effort = 0.0;
      return finish(Status::kSolved, "the goal holds at the start", t0);
    }
    if (out_of_budget(why)) return finish(Status::kLimitReached, "no task plan for the goal yet: " + why, t0);
    return finish(Status::kUnsolvable, "the task planner found no plan for the goal " + sc_.scene.task.goal, t0);
  }
  State s = start;
  int node = root;
  double total = 0.0;
  for (std::size_t k = 0; k < plan.size(); ++k) {
    const auto& [name, args] = plan[k];
    Branch b;
    std::string what;
    queries_ = 0;  // SolverOptions::max_attempts is per action of the root plan
    if (name == "pick") {
      what = "pick " + names.at(args[0]);
      b = fetch(s, names.at(args[0]), node);
    } else if (name == "place") {
      // The slot "srfJ-objK" lies on surface srfJ.
      what = "place " + names.at(args[0]) + " on " + names.at(args[1].substr(0, args[1].find('-')));
      b = place_on(s, names.at(args[1].substr(0, args[1].find('-'))), node);
    } else if (name == "move-arm" && args[1] == "tucked" && !s.held.empty()) {
      what = "stow " + s.held;
      b = stow(s, node);
    } else if (name == "move-base" && names.count(args[1])) {
      what = "move-base to " + names.at(args[1]);
      b = drive_to(s, names.at(args[1]), node);
    } else {
      continue;  // a drive to a stance or an arm motion: part of the next pick's or place's skill
    }
    trace("root plan action %zu (%s): %s", k + 1, what.c_str(), b.cost < kInf ? "refined" : "no refinement");
    if (b.cost == kInf) {
      return finish(out_of_budget(why) ? Status::kLimitReached : Status::kUnsolvable, "no refinement of " + what, t0);
    }
    total += b.cost;
    for (auto& a : b.actions) sol_.actions.push_back(std::move(a));
    sol_.moved_objects.insert(sol_.moved_objects.end(), b.moved.begin(), b.moved.end());
    s = b.end;
    node = b.node;
  }
  for (int n = node; n >= 0;) {
    sol_.ktree[n].on_solution = true;
    n = sol_.ktree[n].parents.empty() ? -1 : sol_.ktree[n].parents.front();
  }
  sol_.final_state = final_state_of(s);
  const auto missed = unmet(goal_, sc_.scene, {s.q[0], s.q[1], s.poses, s.held});
  if (!missed.empty()) {
    // An alternative moved an object off its goal, or a place landed off its surface.
    std::string m;
    for (const auto& x : missed) m += (m.empty() ? "" : "; ") + x;
    return finish(Status::kUnsolvable, "the refined plan misses the goal: " + m, t0);
  }
  sol_.total_effort = total;
  return finish(Status::kSolved, "", t0);
}

// After a pick: the arm back to tucked with the object in the hand, for the
// drive. Where the object does not fit there (it would hit the robot), the
// robot drives with the arm as it is (no action, no cost).
Branch Engine::stow(const State& s, int parent) {
  Branch b;
  b.cost = 0.0;
  b.end = s;
  b.node = parent;
  auto rm = motion_for(s);
  Eigen::VectorXd goal_q = tucked_;
  goal_q.head<3>() = s.q.head<3>();
  if ((rm->extract(motion::Group::kArm, s.q) - rm->extract(motion::Group::kArm, goal_q)).norm() < 1e-9) return b;
  if (!rm->valid(moved_to(s, goal_q).q, CheckMode::kAll)) {
    trace("stow %s: the tucked arm would collide holding it; carried with the arm out", s.held.c_str());
    return b;
  }
  auto r = query(*rm, motion::Group::kArm, s.q, rm->extract(motion::Group::kArm, goal_q), CheckMode::kAll, carried_mass(s));
  if (!r.exact()) {
    trace("stow %s: no arm motion to tucked (%s); carried with the arm out", s.held.c_str(), motion::to_string(r.status).c_str());
    return b;
  }
  b.cost = r.effort;
  b.actions.push_back({"move-arm", {"extended", "tucked"}, r.trajectory.duration(), r.effort, r.path, r.trajectory, {},
                       Isometry::Identity()});
  b.end = moved_to(s, r.path.back());
  b.node = add_node("holding " + s.held + ", arm tucked", r.effort, parent, "move-arm");
  return b;
}

Branch Engine::place_on(const State& s, const std::string& surface, int parent) {
  const io::Surface* sf = nullptr;
  for (const io::Surface& x : sc_.scene.surfaces) sf = x.name == surface ? &x : sf;
  robot::KinematicsData data = sc_.model->make_data();
  robot::forward_kinematics(*sc_.model, s.q, data);
  const Isometry obj_in_tool = data.link_poses[sc_.groups.tool_link].inverse() * s.poses.at(s.held);
  const std::string obj = s.held;
  Branch b = carry_and_put_down(s, obj_in_tool, sf);
  if (b.cost == kInf) return b;
  placed_for_goal_.push_back(obj);
  b.node = add_node(obj + " on " + surface, b.cost, parent, "place(" + obj + ")");
  return b;
}

Branch Engine::drive_to(const State& s, const std::string& location, int parent) {
  Eigen::VectorXd target(3);
  for (const io::Location& l : sc_.scene.locations) {
    if (l.name == location) target << l.base->x, l.base->y, std::remainder(l.base->yaw, 2.0 * M_PI);
  }
  incumbent_ = kInf;
  return refine_move(s, target, 0, 0.0, parent, location);
}

}  // namespace ctamp::tamp::detail
