#include "ctamp/execution/executor.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <sstream>

#include "ctamp/motion/robot_motion.hpp"
#include "ctamp/pddl/parser.hpp"
#include "ctamp/robot/kinematics.hpp"
#include "ctamp/tamp/plan_check.hpp"
#include "ctamp/tamp/goal.hpp"

namespace ctamp::execution {

namespace {

using Clock = std::chrono::steady_clock;

// A push or pull (is_slide) is a base motion with its object sliding along.
bool is_slide(const tamp::SolvedAction& a) { return a.slide; }
bool is_motion(const tamp::SolvedAction& a) { return a.name == "move-base" || a.name == "move-arm" || is_slide(a); }

std::string xy(const geometry::Isometry& p) {
  std::ostringstream s;
  s.precision(2);
  s << std::fixed << "(" << p.translation().x() << ", " << p.translation().y() << ")";
  return s.str();
}


class Executor {
 public:
  Executor(const io::LoadedScene& scene, World& world, const ExecutionOptions& options)
      : scene_(scene), world_(world), opt_(options), touch_(touch_links(*scene.model, scene.groups)) {
    const auto tucked = scene.poses.find("tucked");
    opt_.solver.tucked = tucked != scene.poses.end() ? tucked->second : scene.q_start;
    opt_.solver.slides = opt_.solver.slides && world.can_slide();
    belief_ = initial_state(scene);
  }

  ExecutionReport run();

 private:
  const std::vector<tamp::SolvedAction>& acts() const {
    return plan_.branches[static_cast<std::size_t>(branch_)].plan.actions;
  }
  void event(std::size_t action, const std::string& kind, const std::string& what) {
    rep_.events.push_back({time_, action, kind, what, belief_.q[0], belief_.q[1]});
  }
  bool is_contingency_object(const std::string& name) const {
    for (const auto& c : scene_.scene.contingencies)
      if (c.object.name == name) return true;
    return false;
  }
  bool integrate(const Observation& obs, std::size_t idx);
  // `mid_action`: action idx has started, so a decision at idx is behind.
  std::string hand_problem(std::size_t idx, bool mid_action) const;
  bool holds(const Decision& d) const;
  std::size_t horizon(std::size_t idx, bool mid_action) const;
  std::string check(std::size_t idx, const Eigen::VectorXd& q_now, std::size_t next_waypoint, bool mid_action);
  bool replan(const std::string& reason, std::size_t idx);
  std::string run_motion(const tamp::SolvedAction& a, std::size_t idx, ExecutedAction& ex);
  std::string run_hand(const tamp::SolvedAction& a, std::size_t idx, ExecutedAction& ex);
  void finish(ExecutedAction& ex, double duration, double effort, bool completed);
  bool fail(const std::string& why) {
    rep_.succeeded = false;
    rep_.message = why;
    return false;
  }
  std::string goal_problem() const;

  const io::LoadedScene& scene_;
  World& world_;
  ExecutionOptions opt_;
  std::vector<int> touch_;
  ExecutionReport rep_;
  WorldState belief_;
  ConditionalPlan plan_;
  tamp::Session session_;  // the nominal plans' KTree: a replan reuses its valid edges
  int refused_at_once_ = 0;  // replanned plans the monitor refused before the robot moved
  int branch_ = 0;
  std::string expected_held_;
  std::string sliding_;  // the object a push or pull is moving with the base: seen moving as expected
  double time_ = 0.0;
};

// Folds an observation into the world model. Objects are only ever added or
// moved, never forgotten: one out of sensor range stays where it was last seen.
bool Executor::integrate(const Observation& obs, std::size_t idx) {
  bool changed = false;
  belief_.q = obs.q;
  for (const auto& o : obs.objects) {
    if (std::find(rep_.ever_seen.begin(), rep_.ever_seen.end(), o.name) == rep_.ever_seen.end())
      rep_.ever_seen.push_back(o.name);
    io::SceneObject* b = belief_.find(o.name);
    if (!b) {
      belief_.objects.push_back(o);
      event(idx, is_contingency_object(o.name) ? "contemplated" : "seen",
            "new " + std::string(o.movable ? "movable" : "static") + " object " + o.name + " at " + xy(o.pose));
      changed = true;
      continue;
    }
    const double moved = (b->pose.translation() - o.pose.translation()).norm();
    const bool in_hand = o.name == obs.held || o.name == belief_.held || o.name == sliding_;
    if (!in_hand && moved > opt_.pose_tolerance) {
      event(idx, "seen", o.name + " is not where it was believed: at " + xy(o.pose) + ", " + std::to_string(moved).substr(0, 4) +
                             " m from " + xy(b->pose));
      changed = true;
    }
    b->pose = o.pose;
  }
  if (obs.held != belief_.held) changed = true;
  belief_.held = obs.held;
  return changed;
}

// The hand differs from what the plan expects, and no branch is waiting for it.
std::string Executor::hand_problem(std::size_t idx, bool mid_action) const {
  if (belief_.held == expected_held_) return "";
  if (belief_.held.empty()) return expected_held_ + " fell from the gripper";
  if (is_contingency_object(belief_.held) && expected_held_.empty()) {
    // Contemplated: fine if a decision still ahead in this branch has a branch for it.
    for (const auto& d : plan_.branches[static_cast<std::size_t>(branch_)].decisions) {
      const auto& c = scene_.scene.contingencies[static_cast<std::size_t>(d.contingency)];
      const bool ahead = mid_action ? d.action > idx : d.action >= idx;
      if (ahead && c.type == io::Contingency::Type::kGripperNotEmpty && c.object.name == belief_.held && d.child >= 0)
        return "";
    }
  }
  return "the gripper holds " + belief_.held + (expected_held_.empty() ? "" : " instead of " + expected_held_);
}

bool Executor::holds(const Decision& d) const {
  const auto& c = scene_.scene.contingencies[static_cast<std::size_t>(d.contingency)];
  if (c.type == io::Contingency::Type::kGripperNotEmpty) return belief_.held == c.object.name;
  const io::SceneObject* o = belief_.find(c.object.name);
  return o && (o->pose.translation() - c.object.pose.translation()).norm() <= 0.1;
}

// The plan is checked up to the first decision whose event has been seen: the
// branch taken there replaces the rest.
// Only a decision that has a branch counts: without one the event is checked like any other.
std::size_t Executor::horizon(std::size_t idx, bool mid_action) const {
  std::size_t end = acts().size();
  for (const auto& d : plan_.branches[static_cast<std::size_t>(branch_)].decisions) {
    const bool ahead = mid_action ? d.action > idx : d.action >= idx;
    if (ahead && d.child >= 0 && holds(d)) end = std::min(end, d.action);
  }
  return end;
}

// Look-ahead: can the rest of the plan run in the world model? The arm's
// approach to a pick and its retreat from a place may touch that object, as
// the planner allowed.
std::string Executor::check(std::size_t idx, const Eigen::VectorXd& q_now, std::size_t next_waypoint, bool mid_action) {
  const std::size_t end = horizon(idx, mid_action);
  const io::LoadedScene ls = rebase(scene_, belief_);
  motion::RobotMotion rm(ls.model, ls.groups, ls.world);
  robot::KinematicsData data = ls.model->make_data();
  auto fk = [&](const Eigen::VectorXd& q) -> const std::vector<geometry::Isometry>& {
    robot::forward_kinematics(*ls.model, q, data);
    return data.link_poses;
  };
  const std::string& held = belief_.held;
  if (!held.empty() && rm.world().has_object(held)) rm.world().attach(held, ls.groups.tool_link, fk(q_now), touch_);
  tamp::PlanCheck pc;
  pc.begin = idx;
  pc.end = end;
  pc.next_waypoint = next_waypoint;
  pc.step = opt_.step;
  return tamp::plan_conflict(ls, rm, held, q_now, acts(), pc);
}

bool Executor::replan(const std::string& reason, std::size_t idx) {
  event(idx, "unexpected", reason);
  ++rep_.replans;
  if (rep_.replans > opt_.max_attempts) {
    return fail("gave up after " + std::to_string(opt_.max_attempts) + " replans; the last event: " + reason);
  }
  if (opt_.solver.stop.stop_requested()) return fail("stopped on request");
  const auto t0 = Clock::now();
  ConditionalPlan p;
  tamp::SolverOptions so = opt_.solver;
  if (opt_.reuse_placements) {
    for (const PlanBranch& b : plan_.branches) {
      const auto& acts = b.plan.actions;
      for (std::size_t i = 0; i < acts.size(); ++i) {
        if (acts[i].name != "place" || acts[i].object.empty()) continue;
        tamp::PlacementHint h;
        h.pose = acts[i].object_pose;
        for (std::size_t k = i; k-- > 0;) {  // where the last motion before the release ended
          if (!acts[k].path.empty()) {
            h.robot = acts[k].path.back();
            break;
          }
        }
        // The branches of a conditional plan share their placements: one try each.
        auto& list = so.placement_hints[acts[i].object];
        const bool known = std::any_of(list.begin(), list.end(), [&](const tamp::PlacementHint& o) {
          return (o.pose.translation() - h.pose.translation()).norm() < 0.01 &&
                 Eigen::AngleAxisd(o.pose.linear().transpose() * h.pose.linear()).angle() < 0.02;
        });
        if (!known) list.push_back(h);
      }
    }
  }
  // The plan just made was refused by the monitor before the robot moved: a
  // replan from the same state with the same seed, tree and cached answers
  // would make it again. The monitor checks the world more finely than the
  // planner's motions were checked in places (a carried object swung close to
  // a wall); so another seed, and the session's tree and answers set aside.
  if (!rep_.replan_log.empty() && rep_.replan_log.back().time == time_) {
    refused_at_once_ += 1;
    so.seed += static_cast<std::uint64_t>(refused_at_once_);
    session_ = tamp::Session();
    event(idx, "replan", "the new plan was refused at once: planning again with seed " + std::to_string(so.seed));
  }
  try {
    p = plan_conditional(scene_, belief_, so, opt_.max_depth, opt_.reuse_tree ? &session_ : nullptr);
  } catch (const std::exception& e) {
    return fail("replanning after \"" + reason + "\" failed: " + e.what());
  }
  ReplanRecord r;
  r.time = time_;
  r.reason = reason;
  r.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  r.status = p.branches.empty() ? "none" : tamp::to_string(p.branches[0].plan.status);
  r.planned_effort = p.solved() ? p.branches[0].plan.total_effort : 0.0;
  r.reused_edges = p.branches.empty() ? 0 : p.branches[0].plan.stats.reused_edges;
  rep_.replan_log.push_back(r);
  event(idx, "replan", "replanned in " + std::to_string(r.seconds).substr(0, 5) + " s: " + r.status +
                           (r.reused_edges > 0 ? ", " + std::to_string(r.reused_edges) + " steps reused" : ""));
  if (!p.solved()) {
    return fail("replanning after \"" + reason + "\" found no plan (" + r.status +
                "): " + (p.branches.empty() ? std::string() : p.branches[0].plan.message));
  }
  plan_ = std::move(p);
  branch_ = 0;
  expected_held_ = belief_.held;
  world_.on_plan(acts());
  return true;
}

std::string Executor::goal_problem() const {
  const tamp::Goal goal = tamp::parse_goal(scene_.scene, pddl::parse_domain_file(scene_.scene.task.domain));
  tamp::GoalCheckState st;
  st.x = belief_.q[0];
  st.y = belief_.q[1];
  st.held = belief_.held;
  for (const auto& o : belief_.objects) {
    if (o.movable) st.poses[o.name] = o.pose;
  }
  std::string why;
  for (const std::string& m : tamp::unmet(goal, scene_.scene, st)) why += (why.empty() ? "" : "; ") + m;
  return why;
}

// A motion executed step by step, monitored at every step; returns why it
// stopped ("" when it ran to its end).
std::string Executor::run_motion(const tamp::SolvedAction& a, std::size_t idx, ExecutedAction& ex) {
  const auto& times = a.trajectory.times();
  double contact = 0.0;
  if (is_slide(a)) {
    // Making and breaking contact: the part of its duration that is not the motion.
    contact = std::max(0.0, a.duration - a.trajectory.duration());
    time_ += contact;
    sliding_ = a.object;
  }
  ex.duration = contact;
  const bool timed = times.size() == a.path.size();
  Eigen::VectorXd q = belief_.q;
  std::string stop;
  for (std::size_t k = 1; k < a.path.size() && stop.empty(); ++k) {
    const auto steps = tamp::densify(q, a.path[k], opt_.step);
    const double seg = timed ? times[k] - times[k - 1] : a.duration / static_cast<double>(a.path.size() - 1);
    for (const auto& p : steps) {
      const double dt = seg / static_cast<double>(steps.size());
      const StepStatus st = is_slide(a) ? world_.slide_to(p, a.object, dt) : world_.move_to(p, dt);
      if (st != StepStatus::kOk) {  // the robot did not move: no time, no effort
        stop = "the robot was stopped: " + to_string(st);
        break;
      }
      time_ += dt;
      ex.duration += dt;
      ex.base_trace.push_back(p.head<3>());
      q = p;
      if (integrate(world_.observe(), idx)) {
        stop = hand_problem(idx, true);
        if (stop.empty()) stop = check(idx, q, k + ((p - a.path[k]).norm() < 1e-12 ? 1 : 0), true);
        if (!stop.empty()) break;
      }
    }
  }
  sliding_.clear();
  const double duration = ex.duration;
  finish(ex, 0.0, a.duration > 0 ? a.effort * std::min(1.0, duration / a.duration) : a.effort, stop.empty());
  return stop;
}

// A grasp or a release; returns why the plan cannot go on ("" when it can).
std::string Executor::run_hand(const tamp::SolvedAction& a, std::size_t idx, ExecutedAction& ex) {
  const StepStatus st = a.name == "pick" ? world_.grasp(a.object, a.duration) : world_.release(a.duration);
  time_ += a.duration;
  integrate(world_.observe(), idx);
  finish(ex, a.duration, a.effort, st == StepStatus::kOk);
  if (a.name == "pick" && (st != StepStatus::kOk || belief_.held != a.object)) {
    return "the grasp of " + a.object + " failed (" + to_string(st) + ")";
  }
  expected_held_ = a.name == "pick" ? a.object : std::string();
  return "";
}

// The action into the report: `duration` seconds more than it stepped (the
// clock is advanced by the caller), its effort, whether it ran to its end.
void Executor::finish(ExecutedAction& ex, double duration, double effort, bool completed) {
  ex.duration += duration;
  ex.effort = effort;
  ex.completed = completed;
  rep_.executed.push_back(ex);
  rep_.executed_time += ex.duration;
  rep_.executed_effort += ex.effort;
}

ExecutionReport Executor::run() {
  try {
    plan_ = plan_conditional(scene_, belief_, opt_.solver, opt_.max_depth, opt_.reuse_tree ? &session_ : nullptr);
  } catch (const std::exception& e) {
    fail(std::string("no plan: ") + e.what());
    rep_.belief = belief_;
    return rep_;
  }
  rep_.first_plan = plan_;
  if (!plan_.solved()) {
    rep_.message = "no plan: " + (plan_.branches.empty() ? std::string("nothing planned") : plan_.branches[0].plan.message);
    rep_.belief = belief_;
    return rep_;
  }
  rep_.planned_effort = plan_.branches[0].plan.total_effort;
  rep_.expected_effort = plan_.expected_effort();
  rep_.worst_effort = plan_.worst_effort();
  world_.on_plan(acts());
  std::size_t idx = 0;
  bool ok = true;
  int guard = 0;
  for (; ok && guard < 100000; ++guard) {
    if (opt_.solver.stop.stop_requested()) {
      ok = fail("stopped on request");
      break;
    }
    if (idx >= acts().size()) {
      const std::string why = goal_problem();
      if (why.empty()) {
        rep_.succeeded = true;
        rep_.message = "goal reached";
        break;
      }
      ok = replan("the plan ended but " + why, idx);
      idx = 0;
      continue;
    }
    const tamp::SolvedAction& a = acts()[idx];
    world_.begin_action(a);
    integrate(world_.observe(), idx);
    // A contemplated event: take the branch planned for it.
    bool switched = false;
    for (const auto& d : plan_.branches[static_cast<std::size_t>(branch_)].decisions) {
      if (d.action != idx || !holds(d)) continue;
      if (d.child < 0) continue;  // no branch: the monitor below replans
      event(idx, "branch", d.condition);
      rep_.branches_taken.push_back(d.condition);
      branch_ = d.child;
      expected_held_ = belief_.held;
      world_.on_plan(acts());
      idx = 0;
      switched = true;
      break;
    }
    if (switched) continue;
    std::string why = hand_problem(idx, false);
    if (why.empty()) why = check(idx, belief_.q, 1, false);
    if (!why.empty()) {
      ok = replan(why, idx);
      idx = 0;
      continue;
    }
    ExecutedAction ex;
    ex.name = a.name;
    ex.args = a.args;
    ex.start = time_;
    std::string stop;
    if (is_motion(a)) {
      stop = run_motion(a, idx, ex);
    } else if (a.name == "pick" || a.name == "place") {
      stop = run_hand(a, idx, ex);
    } else {  // a user skill's action (tamp/skill.hpp): work in place for its duration
      time_ += a.duration;
      finish(ex, a.duration, a.effort, true);
    }
    if (!stop.empty()) {
      ok = replan(stop, idx);
      idx = 0;
      continue;
    }
    ++idx;
  }
  if (ok && !rep_.succeeded && guard >= 100000) fail("step limit reached (100000 actions)");
  rep_.belief = belief_;
  return rep_;
}

}  // namespace

ExecutionReport execute(const io::LoadedScene& scene, World& world, const ExecutionOptions& options) {
  // Base poses are read as the first three coordinates, as the engine does.
  if (scene.groups.base_joint < 0 || scene.model->joints()[scene.groups.base_joint].q_index != 0) {
    throw std::invalid_argument("execution needs a robot whose planar base joint comes first in the configuration");
  }
  Executor e(scene, world, options);
  return e.run();
}

}  // namespace ctamp::execution
