// The engine's common steps: TP calls, the refinement of a symbolic
// relocation plan, tucking the arm, and the run from the start state.
#include "engine.hpp"
#include "problem_builder.hpp"
#include "ctamp/tamp/plan_check.hpp"

namespace ctamp::tamp::detail {

Engine::Engine(const io::LoadedScene& sc, const SolverOptions& opt) : sc_(sc), opt_(opt), rng_(opt.seed) {
  deadline_ = opt.stop.sub(opt.time_limit);
  motion::ActionTimes times;
  times.grasp = sc.scene.durations.grasp;
  times.release = sc.scene.durations.release;
  const int channels = 3 + static_cast<int>(sc.groups.arm_joints.size());
  effort_ = motion::make_effort_model(opt.effort, channels, times);
  limits_.base_linear_velocity = sc.scene.robot.base_linear_velocity;
  limits_.base_angular_velocity = sc.scene.robot.base_angular_velocity;
  limits_.base_linear_acceleration = sc.scene.robot.base_linear_acceleration;
  limits_.base_angular_acceleration = sc.scene.robot.base_angular_acceleration;
  // Per-joint velocity overrides of the scene replace the URDF limits of the arm.
  if (!sc.scene.robot.velocity_limits.empty()) {
    const Eigen::VectorXd urdf = sc.model->velocity_limits();
    for (int j : sc.groups.arm_joints) {
      const robot::Joint& joint = sc.model->joints()[j];
      const auto it = sc.scene.robot.velocity_limits.find(joint.name);
      limits_.arm_velocity_override.push_back(it != sc.scene.robot.velocity_limits.end() ? it->second
                                                                                       : urdf[joint.q_index]);
    }
  }
  domain_ = pddl::parse_domain_file(sc.scene.task.domain);
  for (const char* a : {"move-base", "move-arm", "pick", "place"}) {
    if (domain_.find_action(a) < 0) {
      throw std::invalid_argument(sc.scene.task.domain + ": the domain has no action '" + a +
                                  "' (the skills are bound by name: move-base, move-arm, pick, place)");
    }
  }
  add_builtin_skills(*this, domain_, skills_);
  if (opt.skills) {
    user_actions_ = opt.skills->actions();
    skills_.merge(*opt.skills);
  }
  for (const std::string& a : skills_.actions()) {
    if (domain_.find_action(a) < 0) {
      throw std::invalid_argument(sc.scene.task.domain + ": a skill is registered for '" + a + "', which the domain has no action of");
    }
  }
  for (const pddl::Action& a : domain_.actions) {
    if (!skills_.find(a.name)) {
      throw std::invalid_argument(sc.scene.task.domain + ": the domain's action '" + a.name +
                                  "' has no skill (register one in SolverOptions::skills)");
    }
  }
  // Bad names in the goal are bad input, found before any planning.
  goal_ = parse_goal(sc.scene, domain_, user_actions_);
  for (const auto& o : sc.scene.objects) {
    if (o.movable) start_.poses[o.name] = o.pose;
  }
  start_.q = sc.q_start;
  start_.held = opt.held_object;
  if (!start_.held.empty()) {
    const io::SceneObject* h = sc.scene.find_object(start_.held);
    if (!h || !h->movable) throw std::invalid_argument("held object '" + start_.held + "' is not a movable object of the scene");
  }
  // The arm's rest for driving: the caller's, else the scene's named pose, else the start arm.
  const auto named = [&](const char* pose, const Eigen::VectorXd& fallback) {
    const auto it = sc.poses.find(pose);
    return it != sc.poses.end() ? it->second : fallback;
  };
  tucked_ = opt.tucked.size() == sc.q_start.size() ? opt.tucked : named("tucked", sc.q_start);
  carry_ = named("carry", tucked_);
  touch_links_ = robot::touch_links(*sc.model, sc.groups);
}

// The symbolic problem of relocating `object` from place p-old to p-new: picked
// from `pick_base`, placed from `place_base`; bases[0] is where the robot is.
// Drive costs are the straight-line bounds, arm and hand costs estimates: the
// refinement measures the real ones.
void Engine::add_arm_costs(ProblemBuilder& pb) const {
  // s, tucked <-> extended: an estimate; the refinement measures the real motion.
  constexpr double kArmEstimate = 2.0;  // s
  pb.cost("arm-cost", {"tucked", "extended"}, to_micro(effort_->dwell(kArmEstimate)));
  pb.cost("arm-cost", {"extended", "tucked"}, to_micro(effort_->dwell(kArmEstimate)));
  pb.cost("arm-cost", {"tucked", "tucked"}, 0.0);
  pb.cost("arm-cost", {"extended", "extended"}, 0.0);
}

void Engine::add_place_costs(ProblemBuilder& pb, const std::string& place) const {
  pb.cost("grasp-cost", {place}, to_micro(effort_->action(motion::DiscreteAction::kGrasp)));
  pb.cost("release-cost", {place}, to_micro(effort_->action(motion::DiscreteAction::kRelease)));
}

pddl::Problem Engine::relocation_problem(const std::string& object,
                                         const std::vector<std::pair<std::string, Eigen::VectorXd>>& bases,
                                         const std::string& pick_base, const std::string& place_base) const {
  ProblemBuilder pb(domain_, "relocate");
  for (const auto& b : bases) pb.object(b.first, "base-pose");
  pb.object("p-old", "place");
  pb.object("p-new", "place");
  pb.object(object, "item");
  pb.fact("robot-at", {bases.front().first});
  pb.fact("arm-at", {"tucked"});
  pb.fact("hand-empty", {});
  pb.fact("item-at", {object, "p-old"});
  pb.fact("place-free", {"p-new"});
  pb.fact("reachable", {"p-old", pick_base});
  pb.fact("reachable", {"p-new", place_base});
  for (const auto& [na, qa] : bases) {
    for (const auto& [nb, qb] : bases) pb.cost("drive-cost", {na, nb}, to_micro(base_bound(qa, qb)));
  }
  add_arm_costs(pb);
  for (const char* p : {"p-old", "p-new"}) add_place_costs(pb, p);
  pb.goal("item-at", {object, "p-new"});
  pb.goal("arm-at", {"tucked"});
  pb.goal("hand-empty", {});
  return pb.problem();
}


// One symbolic relocation plan being refined (Engine::refine_plan): what it
// refines and where it has got to.
struct Engine::PlanRefinement {
  const std::vector<std::pair<std::string, std::vector<std::string>>>& plan;
  const std::map<std::string, Eigen::VectorXd>& bases;
  const Eigen::VectorXd& pick_q;
  const Eigen::VectorXd& place_q;
  const std::string& object;
  motion::RobotMotion& rm;
  Eigen::VectorXd& q;
  Branch& b;
  std::vector<SharedMotion>* shared;
  const RefineLimits& limits;
  double carried = 0.0;
  bool placed = false, held = false, carried_to = false;  // carried_to: driven with the object
};

// Refines a symbolic relocation plan: move-base by full queries, move-arm to the
// IK answer of the next pick or place (or back to tucked), pick attaches, place
// detaches. Where the arm is not yet at the configuration a pick or place
// needs (both are "extended" symbolically), an arm motion is inserted.
bool Engine::refine_plan(const std::vector<std::pair<std::string, std::vector<std::string>>>& plan,
                         const std::map<std::string, Eigen::VectorXd>& bases, const Eigen::VectorXd& pick_q,
                         const Eigen::VectorXd& place_q, const std::string& object, motion::RobotMotion& rm,
                         Eigen::VectorXd& q, Branch& b, std::vector<SharedMotion>* shared,
                         const RefineLimits& limits) {
  PlanRefinement p{plan, bases, pick_q, place_q, object, rm, q, b, shared, limits};
  b.cost = 0.0;
  for (std::size_t k = 0; k < plan.size(); ++k) {
    const auto& [name, args] = plan[k];
    if (name == "move-base") {
      if (!refine_drive(p, args)) return false;
    } else if (name == "move-arm") {
      if (!refine_arm_action(p, k)) return false;
    } else if (name == "pick" || name == "place") {
      if (!refine_hand(p, name, args)) return false;
    }
  }
  return true;
}

motion::RobotMotionResult Engine::planned_motion(PlanRefinement& p, motion::Group g, const Eigen::VectorXd& goal,
                                                 bool ignore_object) {
  // The short look is for the place's arm motions only: the pick's are the
  // same for every placement, and cutting them short would lose them all.
  const double seconds = g == motion::Group::kArm && (p.carried_to || p.placed) ? p.limits.arm_seconds : -1.0;
  // A drive before the place: `tail` is still to come after it.
  const double max_effort = g == motion::Group::kBase && !p.placed ? p.limits.cap - p.b.cost - p.limits.tail : kInf;
  const bool share = p.shared && !p.placed;
  if (share) {
    for (const SharedMotion& m : *p.shared) {
      if (m.group == g && m.ignore_object == ignore_object && m.held == p.held && m.from.size() == p.q.size() &&
          m.goal.size() == goal.size() &&
          (m.from - p.q).norm() < 1e-12 && (m.goal - goal).norm() < 1e-12) {
        return m.result;
      }
    }
  }
  motion::RobotMotionResult r;
  if (ignore_object) {
    motion::RobotMotion without(sc_.model, sc_.groups, p.rm.world(), limits_);
    without.world().remove_object(p.object);
    r = query(without, g, p.q, goal, CheckMode::kAll, p.carried, seconds, max_effort);
  } else {
    r = query(p.rm, g, p.q, goal, CheckMode::kAll, p.carried, seconds, max_effort);
  }
  if (share && r.exact()) p.shared->push_back({g, p.q, goal, ignore_object, p.held, r});
  return r;
}

bool Engine::refine_arm_to(PlanRefinement& p, const Eigen::VectorXd& goal_q, bool ignore_object, const std::string& from,
                           const std::string& to) {
  motion::RobotMotion& rm = p.rm;
  if ((rm.extract(motion::Group::kArm, p.q) - rm.extract(motion::Group::kArm, goal_q)).norm() < 1e-9) return true;
  const motion::RobotMotionResult r = planned_motion(p, motion::Group::kArm, rm.extract(motion::Group::kArm, goal_q), ignore_object);
  if (!r.exact()) {
    failures_.push_back(p.object + ": no arm motion to " + to + " (" + motion::to_string(r.status) + ")");
    return false;
  }
  SolvedAction act{"move-arm", {from, to}, r.trajectory.duration(), r.effort, r.path, r.trajectory, {}, Isometry::Identity()};
  p.b.cost += act.effort;
  p.b.actions.push_back(std::move(act));
  p.q = r.path.back();
  return true;
}

bool Engine::refine_drive(PlanRefinement& p, const std::vector<std::string>& args) {
  const auto it = p.bases.find(args[1]);
  if (it == p.bases.end()) return false;
  const Eigen::VectorXd target = it->second.head<3>();
  if ((p.q.head<3>() - target).norm() < 1e-9) return true;
  const motion::RobotMotionResult r = planned_motion(p, motion::Group::kBase, target, false);
  if (!r.exact()) {
    if (r.status == motion::MotionStatus::kTooLong) {
      trace("relocation of %s stopped: the drive to %s is too long to beat c*", p.object.c_str(), args[1].c_str());
      ++sol_.stats.branches_pruned;
      return false;
    }
    failures_.push_back(p.object + ": no collision-free base motion to " + args[1]);
    return false;
  }
  SolvedAction act{"move-base", args, r.trajectory.duration(), r.effort, r.path, r.trajectory, {}, Isometry::Identity()};
  p.b.cost += act.effort;
  p.b.actions.push_back(std::move(act));
  p.q = r.path.back();
  p.carried_to = p.carried_to || p.held;
  // With the arm tucked, before the place: all of `tail` (out to the place,
  // the release, back to tucked, which the problem's goal asks) is to come.
  const bool tucked_now =
      (p.rm.extract(motion::Group::kArm, p.q) - p.rm.extract(motion::Group::kArm, tucked_)).norm() < 1e-9;
  if (!p.placed && tucked_now && p.b.cost + p.limits.tail >= p.limits.cap) {
    trace("relocation of %s stopped after the drive to %s (%.2f + %.2f to come >= %.2f)", p.object.c_str(),
          args[1].c_str(), p.b.cost, p.limits.tail, p.limits.cap);
    ++sol_.stats.branches_pruned;
    return false;
  }
  return true;
}

bool Engine::refine_arm_action(PlanRefinement& p, std::size_t k) {
  const auto& plan = p.plan;
  const std::vector<std::string>& args = plan[k].second;
  // Extended means the IK answer of the next pick or place; tucked the start arm.
  Eigen::VectorXd goal_q = tucked_;
  bool next_pick = false;
  if (args[1] == "extended") {
    for (std::size_t j = k + 1; j < plan.size(); ++j) {
      if (plan[j].first == "pick") goal_q = p.pick_q, next_pick = true;
      if (plan[j].first == "place") goal_q = p.place_q;
      if (plan[j].first == "pick" || plan[j].first == "place") break;
    }
  }
  goal_q.head<3>() = p.q.head<3>();
  // The fingers close on the object: the approach before a pick and the
  // retreat after a place may touch it, so those motions ignore it.
  const bool retreat = args[1] == "tucked" && k > 0 && plan[k - 1].first == "place";
  return refine_arm_to(p, goal_q, next_pick || retreat, args[0], args[1]);
}

bool Engine::refine_hand(PlanRefinement& p, const std::string& name, const std::vector<std::string>& args) {
  const bool pick = name == "pick";
  Eigen::VectorXd need = pick ? p.pick_q : p.place_q;
  need.head<3>() = p.q.head<3>();
  if (!refine_arm_to(p, need, pick, "extended", "extended")) return false;
  robot::KinematicsData data = sc_.model->make_data();
  robot::forward_kinematics(*sc_.model, p.q, data);
  SolvedAction act;
  act.name = name;
  act.args = args;
  act.object = p.object;
  if (pick) {
    const io::SceneObject* so = sc_.scene.find_object(p.object);
    p.rm.world().attach(p.object, sc_.groups.tool_link, data.link_poses, touch_links_);
    p.held = true;
    p.carried = so ? so->mass : 0.0;
    act.duration = sc_.scene.durations.grasp;
    act.effort = effort_->action(motion::DiscreteAction::kGrasp);
  } else {
    p.rm.world().detach(p.object, data.link_poses);
    p.carried = 0.0;
    p.placed = true;
    act.object_pose = p.rm.world().pose(p.object);
    act.duration = sc_.scene.durations.release;
    act.effort = effort_->action(motion::DiscreteAction::kRelease);
  }
  p.b.cost += act.effort;
  p.b.actions.push_back(std::move(act));
  return true;
}


// Replanning may start with the arm out (an action was interrupted): tuck it
// before anything else, as every skill starts from the tucked arm.
Branch Engine::tuck(const State& s) {
  Branch b;
  auto rm = motion_for(s);
  // An interrupted action may leave the hand against an object (one just
  // dropped or missed): the retreat may touch it, as after a place.
  {
    robot::KinematicsData data = sc_.model->make_data();
    robot::forward_kinematics(*sc_.model, s.q, data);
    for (const auto& name : rm->world().touching_movables(data.link_poses)) rm->world().remove_object(name);
  }
  Eigen::VectorXd goal_q = tucked_;
  goal_q.head<3>() = s.q.head<3>();
  auto r = query(*rm, motion::Group::kArm, s.q, rm->extract(motion::Group::kArm, goal_q), CheckMode::kAll);
  if (!r.exact()) {
    failures_.push_back("no arm motion back to tucked from the start configuration");
    return b;
  }
  b.cost = r.effort;
  b.actions.push_back({"move-arm", {"current", "tucked"}, r.trajectory.duration(), r.effort, r.path, r.trajectory, {}, Isometry::Identity()});
  b.end = s;
  b.end.q = r.path.back();
  return b;
}


std::vector<Branch> Engine::ready_prefixes() {
  Branch ready;
  ready.cost = 0.0;
  ready.end = start_;
  const std::vector<std::string> placed = goal_.placed_objects();
  const bool keep_held = !start_.held.empty() && (goal_.held_object() == start_.held ||
                                                  std::find(placed.begin(), placed.end(), start_.held) != placed.end());
  if (keep_held) return {stow(start_, -1)};  // the goal wants it in the hand or elsewhere: carried
  if (!start_.held.empty()) {
    // Where it is put down decides what follows (down in the doorway, it is
    // in the way again): the cheapest places, each searched on.
    std::vector<Branch> all;
    const Branch best = put_down(start_, &all);
    if (all.empty()) all.push_back(best);
    std::stable_sort(all.begin(), all.end(), [](const Branch& x, const Branch& y) { return x.cost < y.cost; });
    all.resize(std::min(all.size(), static_cast<std::size_t>(std::max(1, opt_.placements_per_object))));
    return all;
  }
  const Eigen::VectorXd arm = start_.q - tucked_;
  bool out = false;
  for (int j : sc_.groups.arm_joints) out = out || std::fabs(arm[sc_.model->joints()[j].q_index]) > 1e-6;
  return {out ? tuck(start_) : ready};
}

Solution Engine::run_after(const State& from, const Branch& prefix, double incumbent, Clock::time_point t0) {
  sol_.actions.clear();
  sol_.moved_objects.clear();
  sol_.total_effort = kInf;
  sol_.final_state = {};
  root_incumbent_ = incumbent - prefix.cost;
  Solution s = run_plan(prefix.end, t0);
  if (!prefix.actions.empty()) {
    // The prefix's motions (a tuck, a stow, a put-down) swept like the plan's.
    std::vector<SolvedAction> ready = prefix.actions;
    double change = 0.0;
    if (s.status == Status::kSolved) {
      if (std::string why = sweep_plan(from, ready, change); !why.empty()) {
        s.status = Status::kLimitReached;
        s.message = "the plan found cannot be kept: " + why;
      }
    }
    s.actions.insert(s.actions.begin(), ready.begin(), ready.end());
    std::vector<std::string> moved = prefix.moved;
    add_moved(moved, s.moved_objects);
    s.moved_objects = std::move(moved);
    if (s.status == Status::kSolved) s.total_effort += prefix.cost + change;
  }
  return s;
}

Solution Engine::run() {
  const auto t0 = Clock::now();
  const State start = start_;
  std::vector<Branch> prefixes = ready_prefixes();
  sol_.ktree.clear();  // stow may have added a node before the root
  std::optional<Solution> best;
  for (const Branch& prefix : prefixes) {
    if (prefix.cost == kInf) continue;
    start_ = prefix.end;
    const double incumbent = best && best->status == Status::kSolved ? std::min(initial_incumbent_, best->total_effort)
                                                                      : initial_incumbent_;
    Solution s = run_after(start, prefix, incumbent, t0);
    if (!best || (s.status == Status::kSolved && (best->status != Status::kSolved || s.total_effort < best->total_effort)))
      best = std::move(s);
    if (opt_.stop.stop_requested() || deadline_.should_stop()) break;
  }
  if (!best) {
    start_ = start;
    std::string why;
    return finish(out_of_budget(why) ? Status::kLimitReached : Status::kUnsolvable,
                  "the robot cannot get ready from its start configuration", t0);
  }
  best->stats = sol_.stats;  // the work of every prefix's search
  best->stats.total_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return *best;
}

}  // namespace ctamp::tamp::detail
