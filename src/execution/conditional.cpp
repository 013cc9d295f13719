#include "ctamp/execution/conditional.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "ctamp/execution/world.hpp"
#include "ctamp/io/world_builder.hpp"
#include "ctamp/robot/kinematics.hpp"

namespace ctamp::execution {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A push or pull is a base motion with the object sliding along.
bool is_motion(const tamp::SolvedAction& a) {
  return a.name == "move-base" || a.name == "move-arm" || a.slide;
}

std::string fmt(double v) {
  if (!std::isfinite(v)) return "inf";
  std::ostringstream s;
  s.precision(2);
  s << std::fixed << v;
  return s.str();
}

}  // namespace

std::string to_string(StepStatus s) {
  switch (s) {
    case StepStatus::kOk: return "ok";
    case StepStatus::kCollision: return "collision";
    case StepStatus::kGraspFailed: return "grasp failed";
    case StepStatus::kNotHolding: return "not holding";
  }
  return "?";
}

const io::SceneObject* WorldState::find(const std::string& name) const {
  for (const auto& o : objects)
    if (o.name == name) return &o;
  return nullptr;
}

io::SceneObject* WorldState::find(const std::string& name) {
  for (auto& o : objects)
    if (o.name == name) return &o;
  return nullptr;
}

WorldState initial_state(const io::LoadedScene& scene) {
  WorldState s;
  s.q = scene.q_start;
  s.objects = scene.scene.objects;
  return s;
}

io::LoadedScene rebase(const io::LoadedScene& base, const WorldState& state) {
  io::LoadedScene out = base;
  out.scene.objects = state.objects;
  out.scene.robot.base = {state.q[0], state.q[1], state.q[2]};
  out.q_start = state.q;
  out.warnings.clear();
  // What is no longer in the world goes; the workspace's edges stay.
  std::vector<std::string> edges;
  for (const auto& e : io::workspace_edges(base.scene)) edges.push_back(e.name);
  for (const auto& name : base.world.object_names()) {
    if (!state.find(name) && std::find(edges.begin(), edges.end(), name) == edges.end()) out.world.remove_object(name);
  }
  for (const auto& o : state.objects) {
    if (out.world.has_object(o.name)) {
      out.world.set_pose(o.name, o.pose);
    } else {
      out.world.add_object(o.name, o.shape, o.pose, o.movable);
    }
  }
  return out;
}

WorldState state_after(const io::LoadedScene& base, const WorldState& start,
                       const std::vector<tamp::SolvedAction>& actions, std::size_t count) {
  WorldState s = start;
  robot::KinematicsData data = base.model->make_data();
  auto tool_at = [&](const Eigen::VectorXd& q) {
    robot::forward_kinematics(*base.model, q, data);
    return data.link_poses[base.groups.tool_link];
  };
  geometry::Isometry in_tool = geometry::Isometry::Identity();
  if (!s.held.empty()) {
    if (const auto* o = s.find(s.held)) in_tool = tool_at(s.q).inverse() * o->pose;
  }
  for (std::size_t i = 0; i < std::min(count, actions.size()); ++i) {
    const auto& a = actions[i];
    if (is_motion(a) && !a.path.empty()) {
      s.q = a.path.back();
      if (!s.held.empty()) {
        if (auto* o = s.find(s.held)) o->pose = tool_at(s.q) * in_tool;
      }
      if (a.slide) {
        if (auto* o = s.find(a.object)) o->pose = a.object_pose;
      }
    } else if (a.name == "pick") {
      s.held = a.object;
      if (const auto* o = s.find(a.object)) in_tool = tool_at(s.q).inverse() * o->pose;
    } else if (a.name == "place") {
      if (auto* o = s.find(a.object)) o->pose = a.object_pose;
      s.held.clear();
    }
  }
  return s;
}

int ConditionalPlan::uncovered() const {
  int n = 0;
  for (const auto& b : branches)
    for (const auto& d : b.decisions) n += d.child < 0;
  return n;
}

std::string ConditionalPlan::to_dot() const {
  std::ostringstream o;
  o << "digraph conditional_plan {\n  rankdir=LR;\n  node [shape=box, fontname=\"Helvetica\"];\n";
  for (const auto& b : branches) {
    o << "  b" << b.id << " [label=\"" << (b.parent < 0 ? std::string("nominal") : b.condition) << "\\n"
      << b.plan.actions.size() << " actions, effort " << fmt(b.plan.total_effort) << "\\nexpected " << fmt(b.expected_effort)
      << ", worst " << fmt(b.worst_effort) << "\"" << (b.plan.status == tamp::Status::kSolved ? "" : ", color=red") << "];\n";
    for (const auto& d : b.decisions) {
      const std::string at = d.action < b.plan.actions.size() ? b.plan.actions[d.action].name : std::string("end");
      if (d.child >= 0) {
        o << "  b" << b.id << " -> b" << d.child << " [label=\"before action " << d.action << " (" << at << "): "
          << d.condition << ", p=" << fmt(d.probability) << "\"];\n";
      } else {
        o << "  u" << b.id << "_" << d.action << "_" << d.contingency << " [label=\"no plan\", color=red];\n  b" << b.id << " -> u"
          << b.id << "_" << d.action << "_" << d.contingency << " [label=\"" << d.condition << "\", color=red];\n";
      }
    }
  }
  o << "}\n";
  return o.str();
}

namespace {

struct Planner {
  const io::LoadedScene& scene;
  tamp::SolverOptions options;
  int max_depth;
  // The nominal plan's session, else one of the conditional plan's own: every
  // branch is a solve of it, so that a contingency's branch (the world with one
  // object more) takes the motion queries whose answers that object leaves
  // standing, and the task planner's groundings.
  tamp::Session* session;
  ConditionalPlan out;

  // Index of the arm motion that leaves the tucked pose towards the pick at
  // `pick`: there the hand is free of everything, so an event can be checked.
  static std::size_t approach_of(const std::vector<tamp::SolvedAction>& acts, std::size_t pick) {
    std::size_t d = pick;
    while (d > 0 && acts[d - 1].name == "move-arm") {
      --d;
      if (!acts[d].args.empty() && acts[d].args[0] == "tucked") break;
    }
    return d;
  }

  // The contingencies that may happen along a branch's plan `acts` from
  // `start` (not those already `used` on the way there), each where the
  // executor checks it, in action order.
  std::vector<Decision> decisions_of(const std::vector<tamp::SolvedAction>& acts, const WorldState& start,
                                     const std::vector<int>& used) const {
    std::vector<Decision> decisions;
    // An occluder is seen when the robot is about to manipulate: checked
    // before the first pick, since clearing the others depends on it too.
    std::size_t first_pick = acts.size();
    for (std::size_t i = 0; i < acts.size() && first_pick == acts.size(); ++i)
      if (acts[i].name == "pick") first_pick = approach_of(acts, i);
    for (std::size_t i = 0; i < acts.size(); ++i) {
      if (acts[i].name != "pick") continue;
      const std::size_t approach = approach_of(acts, i);
      for (std::size_t c = 0; c < scene.scene.contingencies.size(); ++c) {
        const auto& con = scene.scene.contingencies[c];
        if (std::count(used.begin(), used.end(), static_cast<int>(c)) || start.find(con.object.name)) continue;
        if (con.type == io::Contingency::Type::kOccluded && con.target != acts[i].object) continue;
        Decision dec;
        dec.action = con.type == io::Contingency::Type::kOccluded ? first_pick : approach;
        dec.contingency = static_cast<int>(c);
        dec.probability = con.probability;
        dec.condition = con.type == io::Contingency::Type::kGripperNotEmpty
                            ? "gripper holds " + con.object.name
                            : con.target + " occluded by " + con.object.name;
        const bool dup = std::any_of(decisions.begin(), decisions.end(), [&](const Decision& x) {
          return x.action == dec.action && x.contingency == dec.contingency;
        });
        if (!dup) decisions.push_back(dec);
      }
    }
    // In action order: the executor meets them so, and the costs multiply so.
    std::stable_sort(decisions.begin(), decisions.end(),
                     [](const Decision& x, const Decision& y) { return x.action < y.action; });
    return decisions;
  }

  int expand(const WorldState& start, int parent, const std::string& condition, std::vector<int> used, int depth) {
    PlanBranch b;
    b.id = static_cast<int>(out.branches.size());
    b.parent = parent;
    b.condition = condition;
    b.start = start;
    tamp::SolverOptions o = options;
    o.held_object = start.held;
    b.plan = session->solve(rebase(scene, start), o);
    out.branches.push_back(b);
    const int id = b.id;
    if (b.plan.status != tamp::Status::kSolved || depth >= max_depth) return id;
    std::vector<Decision> decisions = decisions_of(out.branches[static_cast<std::size_t>(id)].plan.actions, start, used);
    std::vector<Decision> kept;
    for (auto& dec : decisions) {
      if (options.stop.stop_requested()) {
        kept.push_back(dec);  // not planned: reported as uncovered
        continue;
      }
      const auto& con = scene.scene.contingencies[static_cast<std::size_t>(dec.contingency)];
      WorldState s = state_after(scene, start, out.branches[static_cast<std::size_t>(id)].plan.actions, dec.action);
      io::SceneObject obj = con.object;
      if (con.type == io::Contingency::Type::kGripperNotEmpty) {
        if (!s.held.empty()) continue;  // the plan itself holds something here: the event cannot happen
        // In the hand as a top grasp would hold it.
        robot::GraspOptions go;
        go.side = false;
        std::vector<geometry::Isometry> grasps;
        try {
          grasps = robot::grasps_for(obj.shape, go);
        } catch (const std::exception&) {
        }
        if (grasps.empty()) continue;  // not holdable: the event cannot happen
        robot::KinematicsData data = scene.model->make_data();
        robot::forward_kinematics(*scene.model, s.q, data);
        obj.pose = data.link_poses[scene.groups.tool_link] * grasps.front().inverse();
        s.held = obj.name;
      }
      s.objects.push_back(obj);
      if (con.type == io::Contingency::Type::kOccluded) {
        // The plan itself may have put something where the occluder would
        // stand: then the event cannot happen in that state.
        const io::LoadedScene ls = rebase(scene, s);
        std::vector<std::string> touching = ls.world.objects_touching(obj.name);
        for (const auto& sf : scene.scene.surfaces)
          touching.erase(std::remove(touching.begin(), touching.end(), sf.object), touching.end());
        if (!touching.empty()) continue;
      }
      std::vector<int> u = used;
      u.push_back(dec.contingency);
      dec.child = expand(s, id, dec.condition, u, depth + 1);
      PlanBranch& child = out.branches[static_cast<std::size_t>(dec.child)];
      if (child.plan.status != tamp::Status::kSolved) {
        child.expected_effort = child.worst_effort = kInf;
        dec.child = -1;
      }
      kept.push_back(dec);
    }
    out.branches[static_cast<std::size_t>(id)].decisions = kept;
    return id;
  }

  // Expected and worst effort, leaves first: the executor meets the decisions
  // in order and leaves the branch at the first event that happens.
  void cost(int id) {
    PlanBranch& b = out.branches[static_cast<std::size_t>(id)];
    for (const auto& d : b.decisions)
      if (d.child >= 0) cost(d.child);
    if (b.plan.status != tamp::Status::kSolved) {
      b.expected_effort = b.worst_effort = kInf;
      return;
    }
    std::vector<double> prefix(b.plan.actions.size() + 1, 0.0);
    for (std::size_t i = 0; i < b.plan.actions.size(); ++i) prefix[i + 1] = prefix[i] + b.plan.actions[i].effort;
    // Prepended actions (tuck, put down) are part of total_effort as well.
    double stay = 1.0, expected = 0.0, worst = b.plan.total_effort;
    for (const auto& d : b.decisions) {
      const double child = d.child >= 0 ? out.branches[static_cast<std::size_t>(d.child)].expected_effort : kInf;
      const double child_worst = d.child >= 0 ? out.branches[static_cast<std::size_t>(d.child)].worst_effort : kInf;
      // An event that cannot happen (or can no longer: a certain one came first) costs nothing.
      if (d.probability <= 0.0 || stay <= 0.0) continue;
      expected += stay * d.probability * (prefix[d.action] + child);
      worst = std::max(worst, prefix[d.action] + child_worst);
      stay *= 1.0 - d.probability;
    }
    b.expected_effort = expected + stay * b.plan.total_effort;
    b.worst_effort = worst;
  }
};

}  // namespace

ConditionalPlan plan_conditional(const io::LoadedScene& scene, const WorldState& start,
                                 const tamp::SolverOptions& options, int max_depth, tamp::Session* session) {
  const auto t0 = std::chrono::steady_clock::now();
  tamp::Session own;
  Planner p{scene, options, max_depth, session ? session : &own, {}};
  p.expand(start, -1, "", {}, 0);
  p.cost(0);
  p.out.planning_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return p.out;
}

}  // namespace ctamp::execution
