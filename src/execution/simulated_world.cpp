#include "ctamp/execution/simulated_world.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "ctamp/robot/kinematics.hpp"

namespace ctamp::execution {

namespace {

std::string at_xy(const geometry::Isometry& p) {
  std::ostringstream s;
  s.precision(2);
  s << std::fixed << "(" << p.translation().x() << ", " << p.translation().y() << ")";
  return s.str();
}

double yaw_of(const geometry::Isometry& p) { return std::atan2(p.linear()(1, 0), p.linear()(0, 0)); }

}  // namespace

SimulatedWorld::SimulatedWorld(const io::LoadedScene& truth, std::vector<io::FaultSpec> faults, SimulationOptions options)
    : base_(truth), world_(truth.world), state_(initial_state(truth)), options_(options), rng_(options.seed) {
  touch_ = touch_links(*truth.model, truth.groups);
  // The fingers and the palm they hang on close on what they grasp: the truth
  // world leaves their bodies out. A tool link that is the hand itself (no
  // palm between) stays, as the rest of the arm does.
  std::vector<geometry::RobotBody> bodies;
  for (const auto& b : truth.model->collision_bodies()) {
    const bool hand = b.link != truth.groups.tool_link && std::find(touch_.begin(), touch_.end(), b.link) != touch_.end();
    if (!hand) bodies.push_back(b);
  }
  world_.set_robot(std::move(bodies), truth.model->num_links());
  for (auto& f : faults) faults_.push_back({std::move(f), false});
  objects_ever_ = state_.objects;
  record(true);
}

// A sample when the period has passed since the last, or `always`, or when a
// fault has happened since (an object fell, appeared or moved).
void SimulatedWorld::record(bool always) {
  if (!(options_.record_period > 0)) return;
  const bool fault = log_.size() != recorded_faults_;
  if (!always && !fault && !recording_.empty() && time_ < recording_.back().time + options_.record_period) return;
  recorded_faults_ = log_.size();
  TruthSample t{time_, state_.q, {}, state_.held};
  for (const auto& o : state_.objects) {
    t.objects.emplace_back(o.name, o.pose);
    const bool known = std::any_of(objects_ever_.begin(), objects_ever_.end(), [&](const io::SceneObject& e) { return e.name == o.name; });
    if (!known) objects_ever_.push_back(o);
  }
  if (!recording_.empty() && recording_.back().time >= time_) recording_.pop_back();  // the later state at one instant
  recording_.push_back(std::move(t));
}

std::vector<geometry::Isometry> SimulatedWorld::link_poses(const Eigen::VectorXd& q) const {
  robot::KinematicsData data = base_.model->make_data();
  robot::forward_kinematics(*base_.model, q, data);
  return data.link_poses;
}

void SimulatedWorld::on_plan(const std::vector<tamp::SolvedAction>& actions) {
  plan_paths_.clear();
  cursor_ = -1;
  double total = 0.0;
  for (const auto& a : actions) {
    total += a.duration;
    plan_paths_.emplace_back();
    if (a.name == "move-base")
      for (const auto& q : a.path) plan_paths_.back().push_back(q.head<2>());
  }
  if (nominal_ < 0) nominal_ = total;
  fire_due(false);
}

void SimulatedWorld::begin_action(const tamp::SolvedAction& action) {
  ++cursor_;
  fire_due(action.name == "move-arm");
}

StepStatus SimulatedWorld::move_to(const Eigen::VectorXd& q, double dt) {
  const auto lp = link_poses(q);
  if (world_.robot_in_collision(lp, geometry::CheckMode::kAll)) {
    // The hand closing on an object (or leaving one) touches it: contacts with
    // a movable the tool is at are not simulated, any other contact stops the robot.
    bool blocked = world_.robot_in_collision(lp, geometry::CheckMode::kStaticOnly);
    const geometry::Isometry tool = lp[base_.groups.tool_link];
    for (const auto& name : world_.touching_movables(lp)) {
      const io::SceneObject* o = state_.find(name);
      blocked = blocked || !o || !within_grasp(tool, o->shape, o->pose, 0.1);
    }
    if (blocked) {
      fire_due(false);
      record(false);
      return StepStatus::kCollision;
    }
  }
  time_ += dt;  // only a step taken takes time
  state_.q = q;
  if (!state_.held.empty()) {
    if (auto* o = state_.find(state_.held)) o->pose = lp[base_.groups.tool_link] * in_tool_;
  }
  fire_due(false);
  record(false);
  return StepStatus::kOk;
}

StepStatus SimulatedWorld::slide_to(const Eigen::VectorXd& q, const std::string& object, double dt) {
  io::SceneObject* o = state_.find(object);
  if (!o || object == state_.held) return StepStatus::kCollision;
  // The object keeps its place in the base's frame.
  auto planar = [](const Eigen::VectorXd& c) {
    geometry::Isometry t = geometry::Isometry::Identity();
    t.translation() << c[0], c[1], 0.0;
    t.linear() = Eigen::AngleAxisd(c[2], Eigen::Vector3d::UnitZ()).toRotationMatrix();
    return t;
  };
  const geometry::Isometry before = o->pose, after = planar(q) * planar(state_.q).inverse() * before;
  world_.set_pose(object, after);
  if (!world_.objects_touching(object).empty()) {
    world_.set_pose(object, before);
    fire_due(false);
    return StepStatus::kCollision;
  }
  o->pose = after;
  // move_to may fire faults that add objects (and move this vector's
  // elements): `o` is not used past it.
  const StepStatus st = move_to(q, dt);
  if (st != StepStatus::kOk) {
    world_.set_pose(object, before);
    if (io::SceneObject* again = state_.find(object)) again->pose = before;
  }
  return st;
}

StepStatus SimulatedWorld::grasp(const std::string& object, double duration) {
  const StepStatus st = grasp_now(object, duration);
  record(true);
  return st;
}

StepStatus SimulatedWorld::grasp_now(const std::string& object, double duration) {
  time_ += duration;
  fire_due(false);
  if (!state_.held.empty()) return StepStatus::kGraspFailed;
  io::SceneObject* o = state_.find(object);
  if (!o || !o->graspable) return StepStatus::kGraspFailed;
  const auto lp = link_poses(state_.q);
  const geometry::Isometry tool = lp[base_.groups.tool_link];
  if (!within_grasp(tool, o->shape, o->pose, options_.grasp_margin)) return StepStatus::kGraspFailed;
  // Failures scripted for this object first, then those for any object.
  for (const std::string& key : {object, std::string()}) {
    auto it = grasp_failures_.find(key);
    if (it != grasp_failures_.end() && it->second > 0) {
      --it->second;
      return StepStatus::kGraspFailed;
    }
  }
  world_.attach(object, base_.groups.tool_link, lp, touch_);
  in_tool_ = tool.inverse() * o->pose;
  state_.held = object;
  return StepStatus::kOk;
}

StepStatus SimulatedWorld::release(double duration) {
  time_ += duration;
  StepStatus st = StepStatus::kNotHolding;
  if (!state_.held.empty()) {
    world_.detach(state_.held, link_poses(state_.q));
    state_.held.clear();
    st = StepStatus::kOk;
  }
  fire_due(false);
  record(true);
  return st;
}

Observation SimulatedWorld::observe() const {
  Observation obs;
  obs.q = state_.q;
  obs.held = state_.held;
  const Eigen::Vector2d base = state_.q.head<2>();
  for (const auto& o : state_.objects) {
    if (o.name == state_.held || (o.pose.translation().head<2>() - base).norm() <= options_.sensor_range) {
      obs.objects.push_back(o);
    }
  }
  return obs;
}

std::vector<InjectedFault> SimulatedWorld::pending() const {
  std::vector<InjectedFault> out;
  for (const auto& p : faults_) {
    if (!p.done) out.push_back({p.spec.type, time_, "never happened (nothing held, or no free place on the path ahead)", false});
  }
  return out;
}

// An object let go of (or knocked off) comes to rest upright on the highest
// surface below it, or on the floor, and slides out of anything it would overlap.
void SimulatedWorld::settle(const std::string& name) {
  io::SceneObject* o = state_.find(name);
  if (!o) return;
  const Eigen::Vector3d p = o->pose.translation();
  const double half = o->shape.half_extents().z();
  double z = half;
  std::string support;
  for (const auto& s : base_.scene.surfaces) {
    if (p.x() >= s.x_min && p.x() <= s.x_max && p.y() >= s.y_min && p.y() <= s.y_max && s.z <= p.z() && s.z + half > z) {
      z = s.z + half;
      support = s.object;
    }
  }
  geometry::Isometry rest = geometry::Isometry::Identity();
  rest.linear() = Eigen::AngleAxisd(yaw_of(o->pose), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  rest.translation() << p.x(), p.y(), z + 1e-3;
  const auto lp = link_poses(state_.q);
  Eigen::Vector2d away = p.head<2>() - state_.q.head<2>();
  away = away.norm() > 1e-6 ? away.normalized() : Eigen::Vector2d(1, 0);
  // The nearest free spot: rings of growing radius, away from the robot
  // first, then turning round to both sides. Sliding straight away alone
  // fails where that way is a wall (a drop in a doorway), and the object
  // would then rest inside the wall or the robot.
  for (int k = 0; k <= 30; ++k) {
    for (int turn = 0; turn < (k == 0 ? 1 : 8); ++turn) {
      const double angle = (turn % 2 ? -1.0 : 1.0) * M_PI / 4.0 * ((turn + 1) / 2);
      const Eigen::Vector2d dir = Eigen::Rotation2Dd(angle) * away;
      geometry::Isometry t = rest;
      t.translation().head<2>() += dir * (0.05 * k);
      world_.set_pose(name, t);
      auto touching = world_.objects_touching(name);
      touching.erase(std::remove(touching.begin(), touching.end(), support), touching.end());
      const auto robot = world_.touching_movables(lp);
      if (touching.empty() && std::find(robot.begin(), robot.end(), name) == robot.end()) {
        o->pose = t;
        return;
      }
    }
  }
  world_.set_pose(name, rest);
  o->pose = rest;
}

void SimulatedWorld::drop_held() {
  const std::string name = state_.held;
  world_.detach(name, link_poses(state_.q));
  state_.held.clear();
  settle(name);
}

bool SimulatedWorld::place_obstacle(io::SceneObject object, const io::FaultSpec& f, std::string& where) {
  if (state_.find(object.name)) {
    where = "an object named " + object.name + " already exists";
    return false;
  }
  const auto lp = link_poses(state_.q);
  auto free_at = [&](const geometry::Isometry& pose) {
    world_.add_object(object.name, object.shape, pose, object.movable);
    const bool ok = world_.objects_touching(object.name).empty() && !world_.robot_in_collision(lp, geometry::CheckMode::kAll);
    if (!ok) world_.remove_object(object.name);
    return ok;
  };
  std::vector<geometry::Isometry> candidates;
  if (f.has_pose) {
    candidates.push_back(object.pose);
  } else {
    // On the base path still ahead: the rest of the current action's (from the
    // point nearest the robot) and those of the actions after it, `ahead` m on.
    std::vector<Eigen::Vector2d> ahead_path;
    std::size_t near = 0;
    const std::size_t first = static_cast<std::size_t>(std::max(cursor_, 0));
    for (std::size_t a = first; a < plan_paths_.size(); ++a) {
      for (const auto& p : plan_paths_[a]) {
        if (a == first && (p - state_.q.head<2>()).norm() < (ahead_path.empty() ? 1e18 : (ahead_path[near] - state_.q.head<2>()).norm()))
          near = ahead_path.size();
        ahead_path.push_back(p);
      }
    }
    if (ahead_path.empty()) ahead_path.push_back(state_.q.head<2>());
    // Preferred distance first, then further on, then closer (never under 0.6 m).
    std::vector<double> wants;
    for (int k = 0; k < 8; ++k) wants.push_back(f.ahead + 0.25 * k);
    for (double d = f.ahead - 0.2; d >= 0.6; d -= 0.2) wants.push_back(d);
    for (double want : wants) {
      double walked = 0.0;
      for (std::size_t i = near; i + 1 < ahead_path.size(); ++i) {
        const Eigen::Vector2d a = ahead_path[i], b = ahead_path[i + 1];
        const double len = (b - a).norm();
        if (walked + len >= want && len > 1e-9) {
          const Eigen::Vector2d c = a + (b - a) * ((want - walked) / len);
          if ((c - ahead_path.back()).norm() < 1.0) break;  // the goal stays reachable
          geometry::Isometry t = geometry::Isometry::Identity();
          t.linear() = Eigen::AngleAxisd(std::atan2((b - a).y(), (b - a).x()), Eigen::Vector3d::UnitZ()).toRotationMatrix();
          t.translation() << c.x(), c.y(), object.shape.half_extents().z() + 1e-3;
          candidates.push_back(t);
          break;
        }
        walked += len;
      }
    }
  }
  for (const auto& pose : candidates) {
    if (free_at(pose)) {
      object.pose = pose;
      where = object.name + " appeared at " + at_xy(pose);
      state_.objects.push_back(object);
      return true;
    }
  }
  where = candidates.empty() ? "no base path ahead to put " + object.name + " on" : "no free place for " + object.name;
  return false;
}

void SimulatedWorld::fire_due(bool arm_motion_starts) {
  if (nominal_ < 0) return;
  using T = io::FaultSpec::Type;
  for (auto& p : faults_) {
    if (p.done || time_ + 1e-9 < p.spec.at * nominal_) continue;
    const io::FaultSpec& f = p.spec;
    InjectedFault log{f.type, time_, "", false};
    switch (f.type) {
      case T::kDrop:
        if (state_.held.empty()) continue;  // waits until something is carried
        log.what = state_.held;
        drop_held();
        log.what += " fell at " + at_xy(state_.find(log.what)->pose);
        log.injected = true;
        break;
      case T::kPoseNoise: {
        io::SceneObject* o = state_.find(f.target);
        if (!o || o->name == state_.held) {
          log.what = f.target + ": no such object on the floor to displace";
          break;
        }
        // The object must really be able to stand there: an offset that would put it
        // into something is halved (up to three times), else the fault does not happen.
        const geometry::Isometry before = o->pose;
        std::string support;
        for (const auto& sf : base_.scene.surfaces) {
          const Eigen::Vector3d c = before.translation();
          if (c.x() >= sf.x_min && c.x() <= sf.x_max && c.y() >= sf.y_min && c.y() <= sf.y_max) support = sf.object;
        }
        for (double scale = 1.0; scale > 0.1 && !log.injected; scale *= 0.5) {
          geometry::Isometry t = before;
          t.translation().x() += scale * f.dx;
          t.translation().y() += scale * f.dy;
          t.linear() = Eigen::AngleAxisd(scale * f.dyaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * t.linear();
          world_.set_pose(o->name, t);
          auto touching = world_.objects_touching(o->name);
          touching.erase(std::remove(touching.begin(), touching.end(), support), touching.end());
          const auto robot = world_.touching_movables(link_poses(state_.q));
          if (touching.empty() && std::find(robot.begin(), robot.end(), o->name) == robot.end()) {
            o->pose = t;
            log.what = o->name + " is really at " + at_xy(t);
            log.injected = true;
          }
        }
        if (!log.injected) {
          world_.set_pose(o->name, before);
          log.what = o->name + ": no free pose at that offset";
        }
        break;
      }
      case T::kGraspFail:
        grasp_failures_[f.target] += f.count;
        log.what = "the next " + std::to_string(f.count) + " grasps" + (f.target.empty() ? "" : " of " + f.target) + " fail";
        log.injected = true;
        break;
      case T::kNewStatic:
      case T::kNewMovable:
        log.injected = place_obstacle(*f.object, f, log.what);
        // No free spot on the path ahead yet: try again as the robot moves on.
        if (!log.injected && !f.has_pose) continue;
        break;
      case T::kGripperNotEmpty: {
        if (!arm_motion_starts || !state_.held.empty()) continue;
        io::SceneObject o = *f.object;
        robot::GraspOptions go;
        go.side = false;
        std::vector<geometry::Isometry> grasps;
        try {
          grasps = robot::grasps_for(o.shape, go);
        } catch (const std::exception&) {
        }
        if (grasps.empty() || state_.find(o.name)) {
          log.what = o.name + " cannot be put in the hand";
          break;
        }
        const auto lp = link_poses(state_.q);
        o.pose = lp[base_.groups.tool_link] * grasps.front().inverse();
        world_.add_object(o.name, o.shape, o.pose, true);
        world_.attach(o.name, base_.groups.tool_link, lp, touch_);
        in_tool_ = grasps.front().inverse();
        state_.objects.push_back(o);
        state_.held = o.name;
        log.what = o.name + " is in the gripper";
        log.injected = true;
        break;
      }
    }
    p.done = true;
    log_.push_back(log);
  }
}

Accounting account(const WorldState& belief, const WorldState& truth, const std::vector<std::string>& ever_seen,
                   double tolerance) {
  Accounting a;
  for (const auto& t : truth.objects) {
    const bool seen = std::find(ever_seen.begin(), ever_seen.end(), t.name) != ever_seen.end();
    const io::SceneObject* b = belief.find(t.name);
    if (!b) {
      if (seen) a.problems.push_back(t.name + ": seen but missing from the world model");
      continue;
    }
    if (seen && (b->pose.translation() - t.pose.translation()).norm() > tolerance) {
      a.problems.push_back(t.name + ": believed at " + at_xy(b->pose) + " but is at " + at_xy(t.pose));
    }
  }
  for (const auto& b : belief.objects) {
    if (!truth.find(b.name)) a.problems.push_back(b.name + ": in the world model but not in the world");
  }
  if (belief.held != truth.held) {
    a.problems.push_back("believed to hold '" + belief.held + "' but holds '" + truth.held + "'");
  }
  a.ok = a.problems.empty();
  return a;
}

}  // namespace ctamp::execution
