// findPossibleActions / findEffectStates by sliding an object over the floor,
// Stilman's NAMO primitives: a push (the robot behind the object drives
// forward with it) or a pull (the robot in front of it backs away with it in
// tow). The object moves rigidly with the base along a straight line, by the
// least distance that takes it off the motion's lazy path; the whole sweep is
// checked, the object against everything, the robot against everything but it.
#include "../engine.hpp"

namespace ctamp::tamp::detail {

namespace {

constexpr double kGravity = 9.81;  // m/s^2
// The slide's resolution (m): the object and the robot are checked at every
// step of the way, and the distance is a whole number of steps.
constexpr double kSlideStep = 0.05;
// The longest slide tried (m). Further than this the object is better carried,
// or the way is better found round it.
constexpr double kMaxSlide = 2.5;
// Slides that do not clear the lazy path are offered every kPartialStep up to
// kMaxPartial (m): enough to take an object out of a doorway, and which is
// least is for the way on to tell.
constexpr double kPartialStep = 0.5;
constexpr double kMaxPartial = 1.5;
// A clearing slide is also offered this much longer (m), where free.
constexpr double kClearMargin = 0.3;
// Gap (m) between the robot and the face it works on at contact: the bodies
// do not overlap in the model (a bumper's give, the fingers' reach).
constexpr double kContactGap = 0.02;
// The farthest the robot's base centre stands from a face it slides (m):
// the contact search looks no further.
constexpr double kMaxStandoff = 2.0;
// How far the robot backs off a face it let go of (m): room to turn.
constexpr double kBackOff = 0.25;
// An object rests on the floor when its lowest point is this close to z = 0 (m).
constexpr double kFloorTolerance = 0.02;

double yaw_of(const Isometry& p) { return std::atan2(p.linear()(1, 0), p.linear()(0, 0)); }

// The directions the object may slide in (world frame, unit): a box's four
// face normals; any other shape, eight directions from its own x axis.
std::vector<Eigen::Vector2d> slide_directions(const geometry::Shape& shape, const Isometry& pose) {
  const int n = shape.type == geometry::Shape::Type::kBox ? 4 : 8;
  std::vector<Eigen::Vector2d> out;
  for (int k = 0; k < n; ++k) {
    const double a = yaw_of(pose) + 2.0 * M_PI * k / n;
    out.emplace_back(std::cos(a), std::sin(a));
  }
  return out;
}

// How far the upright object reaches from its centre along the unit `u` (m).
double reach_along(const geometry::Shape& shape, const Isometry& pose, const Eigen::Vector2d& u) {
  if (shape.type == geometry::Shape::Type::kCylinder || shape.type == geometry::Shape::Type::kSphere) return shape.radius;
  const Eigen::Vector3d h = shape.half_extents();
  const Eigen::Vector2d ax = pose.linear().block<2, 1>(0, 0), ay = pose.linear().block<2, 1>(0, 1);
  return std::abs(u.dot(ax)) * h.x() + std::abs(u.dot(ay)) * h.y();
}

}  // namespace

bool Engine::may_slide(const io::SceneObject& o, Slide how) const {
  if (!opt_.slides || !o.movable || !(how == Slide::kPush ? o.pushable : o.pullable)) return false;
  if (!skills_.find(how == Slide::kPush ? "push" : "pull")) return false;  // a domain without the action
  if (std::find(placed_for_goal_.begin(), placed_for_goal_.end(), o.name) != placed_for_goal_.end()) return false;
  if (o.ways_given || !o.graspable) return true;
  // `movable: true`: slid only when no grasp fits the gripper.
  try {
    return robot::grasps_for(o.shape).empty();
  } catch (const std::exception&) {
    return true;
  }
}

bool Engine::movable_at_all(const State& s, const std::string& object) const {
  const io::SceneObject* o = sc_.scene.find_object(object);
  if (!o || !o->movable || !s.poses.count(object)) return false;
  if (picked_up_at_all(*o)) return true;
  if (!may_slide(*o, Slide::kPush) && !may_slide(*o, Slide::kPull)) return false;
  return why_not_slid(*o, s.poses.at(object), "slid").empty();
}

bool Engine::picked_up_at_all(const io::SceneObject& o) const {
  if (!user_actions_.empty()) return true;  // a user's skill may move what the shipped ones cannot
  if (!o.graspable) return false;
  try {
    return !robot::grasps_for(o.shape).empty();
  } catch (const std::exception&) {
    return false;
  }
}

std::string Engine::why_not_slid(const io::SceneObject& o, const Isometry& pose, const std::string& verb) const {
  const double bottom = pose.translation().z() - o.shape.half_extents().z();
  if (pose.linear()(2, 2) < 0.999 || std::abs(bottom) > kFloorTolerance) {
    return o.name + ": not upright on the floor, cannot be " + verb;
  }
  const double drag = o.friction * o.mass * kGravity, force = sc_.scene.robot.push_force;
  if (drag >= force) {
    return o.name + ": too heavy to " + verb.substr(0, verb.size() - 2) + " (sliding friction " +
           std::to_string(std::lround(drag)) + " N, the robot exerts at most " + std::to_string(std::lround(force)) + " N)";
  }
  return "";
}

std::unique_ptr<motion::RobotMotion> Engine::alone_with(const State& s, const std::string& object) const {
  auto m = motion_for(s);
  for (const std::string& n : m->world().object_names()) {
    if (n != object) m->world().remove_object(n);
  }
  return m;
}

// The robot faces the object: behind it for a push, in front of it for a
// pull, at the nearest stand-off where it clears the object (searched with
// the object alone in the world: the rest is checked along the slide).
std::optional<Eigen::VectorXd> Engine::contact_pose(const State& s, const std::string& object, const Eigen::Vector2d& u,
                                                    Slide how, const motion::RobotMotion& alone) const {
  const Isometry pose = s.poses.at(object);
  const Eigen::Vector2d side = how == Slide::kPush ? -u : u, p = pose.translation().head<2>();
  Eigen::VectorXd c = s.q;
  c[2] = std::atan2(-side.y(), -side.x());
  auto at = [&](double t) {
    c.head<2>() = p + side * t;
    return c;
  };
  double lo = reach_along(sc_.scene.find_object(object)->shape, pose, u), hi = lo + kMaxStandoff;
  if (!alone.valid(at(hi), CheckMode::kAll, false)) return std::nullopt;
  while (hi - lo > 1e-3) {
    const double mid = 0.5 * (lo + hi);
    (alone.valid(at(mid), CheckMode::kAll, false) ? hi : lo) = mid;
  }
  return at(hi + kContactGap);
}

// Why one step of a slide (the object at `moved`, the robot at `q`) is not
// free, or "" when it is: the object inside the workspace and touching
// nothing, the robot touching nothing but it.
std::string Engine::slide_step_blocked(motion::RobotMotion& m, const motion::RobotMotion& without, const std::string& object,
                                       const Isometry& moved, const Eigen::VectorXd& q, bool first, std::string* hit) const {
  const io::SceneObject& so = *sc_.scene.find_object(object);
  const Eigen::Vector2d o = moved.translation().head<2>();
  const double rx = reach_along(so.shape, moved, {1.0, 0.0}), ry = reach_along(so.shape, moved, {0.0, 1.0});
  const io::Scene& sc = sc_.scene;
  if (o.x() - rx < sc.x_min || o.x() + rx > sc.x_max || o.y() - ry < sc.y_min || o.y() + ry > sc.y_max ||
      !in_workspace(q.head<3>(), 0.0)) {
    return "it would leave the workspace";
  }
  m.world().set_pose(object, moved);
  // Where it starts it may touch a wall or a neighbour: a slide away from
  // them is still one (the first step is checked, not the start).
  if (const auto touching = m.world().objects_touching(object); !first && !touching.empty()) {
    if (hit) *hit = touching.front();
    return "it would hit " + touching.front();
  }
  if (!without.valid(q, CheckMode::kAll, first)) return first ? "no room to stand at its face" : "the robot would hit something on the way";
  return "";
}

std::vector<Engine::SlideLine> Engine::slide_lines(const State& s, const std::string& object, const Eigen::Vector2d& u,
                                                  Slide how, const std::function<bool(const Isometry&)>& off, bool partial,
                                                  std::string& why, std::string* hit) {
  std::vector<SlideLine> out;
  auto alone = alone_with(s, object);
  const std::optional<Eigen::VectorXd> contact = contact_pose(s, object, u, how, *alone);
  if (!contact) return why = "no stand-off clears it", out;
  // Step along u until the object is out of the way (`off`). A slide that
  // never is (an object in a doorway pushed through, a sofa pulled out of
  // one) still may open the way round it: with `partial`, those up to
  // kMaxPartial are offered.
  auto m = motion_for(s);
  motion::RobotMotion without(sc_.model, sc_.groups, m->world(), limits_);
  without.world().remove_object(object);
  const Isometry pose = s.poses.at(object);
  const int partial_every = static_cast<int>(std::lround(kPartialStep / kSlideStep));
  double clear_at = 0.0;  // the least slide that clears the path, once found
  for (int k = 0; k * kSlideStep <= kMaxSlide + 1e-9; ++k) {
    const double d = k * kSlideStep;
    SlideLine line{*contact, *contact, pose, d, false, ""};
    line.object_end.translation().head<2>() += d * u;
    line.end.head<2>() += d * u;
    if (why = slide_step_blocked(*m, without, object, line.object_end, line.end, k == 0, hit); !why.empty()) break;
    if (k == 0) continue;
    if (clear_at > 0) {
      // Past the least clearing slide by kClearMargin, free all the way: also
      // offered, since the way on from where the robot then stands is not the
      // lazy path it was cleared of.
      if (d < clear_at + kClearMargin - 1e-9) continue;
      line.clears = true;
      out.push_back(line);
      return out;
    }
    line.clears = off(line.object_end);
    if (line.clears) {
      out.assign(1, line);
      clear_at = d;
    } else if (partial && d <= kMaxPartial + 1e-9 && k % partial_every == 0) {
      out.push_back(line);
    }
  }
  if (clear_at > 0) return out;
  if (why.empty()) why = "it stays on the path";
  return out;
}

std::vector<Branch> Engine::slide_aside(const State& s, const Blocker& blocker, Slide how, int parent, double budget) {
  std::vector<Branch> out;
  const std::string& object = blocker.object;
  const char* verb = how == Slide::kPush ? "push" : "pull";
  const io::SceneObject* so = sc_.scene.find_object(object);
  if (!so || !may_slide(*so, how)) return out;
  const Isometry pose = s.poses.at(object);
  if (std::string why = why_not_slid(*so, pose, std::string(verb) + "ed"); !why.empty()) {
    failures_.push_back(why);
    return out;
  }
  // Off the lazy path: the robot along it meets the object no more. Partial
  // slides only for an object still where the scene has it (once moved, a
  // slide must clear the path: else the branches slide it back and forth).
  auto alone = alone_with(s, object);
  auto off_path = [&](const Isometry& moved) {
    alone->world().set_pose(object, moved);
    return !alone->touches_movables(blocker.path);
  };
  const bool partial = pose.isApprox(so->pose, 1e-9);
  for (const Eigen::Vector2d& u : slide_directions(so->shape, pose)) {
    std::string why, hit;
    if (out_of_budget(why)) break;
    const std::vector<SlideLine> lines = slide_lines(s, object, u, how, off_path, partial, why, &hit);
    const bool clears = !lines.empty() && lines.back().clears;
    if (!clears) {
      trace("%s %s along (%.2f, %.2f): %zu slides not off the path (%s)", verb, object.c_str(), u.x(), u.y(), lines.size(),
            why.c_str());
    }
    for (const SlideLine& line : lines) {
      if (Branch b = slide(s, object, line, how, parent, budget, blocker.target); b.cost < kInf) out.push_back(std::move(b));
    }
    // Stilman's order: another movable stops the slide; it goes first.
    const io::SceneObject* other = hit.empty() || hit == object ? nullptr : sc_.scene.find_object(hit);
    if (!clears && other && other->movable && s.poses.count(hit) && !clearing_sweep_) {
      for (Branch& b : clear_sweep(s, blocker, how, u, hit, parent, budget)) out.push_back(std::move(b));
    }
  }
  return out;
}

std::vector<Branch> Engine::clear_sweep(const State& s, const Blocker& blocker, Slide how, const Eigen::Vector2d& u,
                                        const std::string& other, int parent, double budget) {
  std::vector<Branch> out;
  const io::SceneObject& mo = *sc_.scene.find_object(other);
  if (!movable_at_all(s, other)) return out;
  // `other` is out of the way once the object, slid along u as far as a
  // slide goes, touches it nowhere.
  auto pair = alone_with(s, blocker.object);
  pair->world().add_object(other, mo.shape, s.poses.at(other), true);
  const Isometry from = s.poses.at(blocker.object);
  auto off_sweep = [&](const Isometry& moved) {
    pair->world().set_pose(other, moved);
    for (int k = 0; k * kSlideStep <= kMaxSlide + 1e-9; ++k) {
      Isometry p = from;
      p.translation().head<2>() += k * kSlideStep * u;
      pair->world().set_pose(blocker.object, p);
      if (!pair->world().objects_touching(blocker.object).empty()) return false;
    }
    return true;
  };
  const ScopedFlag inside(clearing_sweep_);
  for (const Slide first_how : {Slide::kPush, Slide::kPull}) {
    if (!may_slide(mo, first_how)) continue;
    for (const Eigen::Vector2d& v : slide_directions(mo.shape, s.poses.at(other))) {
      std::string why;
      for (const SlideLine& line : slide_lines(s, other, v, first_how, off_sweep, false, why)) {
        Branch first = slide(s, other, line, first_how, parent, budget, blocker.target);
        if (first.cost == kInf) continue;
        for (Branch& then : slide_aside(first.end, blocker, how, first.node, budget - first.cost)) {
          then.cost += first.cost;
          then.actions.insert(then.actions.begin(), first.actions.begin(), first.actions.end());
          then.moved.insert(then.moved.begin(), other);
          out.push_back(std::move(then));
        }
      }
    }
  }
  trace("%s cleared off the sweep of %s first: %zu ways", other.c_str(), blocker.object.c_str(), out.size());
  return out;
}

// The timing of a slide: the push speed, and the acceleration the force left
// over after friction gives the object (at most the base's own).
motion::TimingModel Engine::slide_timing(const io::SceneObject& o) const {
  const double drag = o.friction * o.mass * kGravity, force = sc_.scene.robot.push_force;
  const double accel = o.mass > 0 ? std::min(limits_.base_linear_acceleration, (force - drag) / o.mass)
                                  : limits_.base_linear_acceleration;
  return motion::TimingModel::planar_base(std::min(sc_.scene.robot.push_speed, limits_.base_linear_velocity), accel,
                                          limits_.base_angular_velocity, limits_.base_angular_acceleration);
}

// The robot from `s` straight back by kBackOff, away from the face it faces,
// if that is free (cost inf otherwise).
Branch Engine::back_off(const State& s, const std::string& object) {
  Branch b;
  Eigen::VectorXd to = s.q;
  to.head<2>() -= kBackOff * Eigen::Vector2d(std::cos(s.q[2]), std::sin(s.q[2]));
  auto m = motion_for(s);
  const int n = static_cast<int>(std::ceil(kBackOff / kSlideStep));
  for (int k = 1; k <= n; ++k) {
    if (!m->valid(s.q + (to - s.q) * (static_cast<double>(k) / n), CheckMode::kAll, false)) return b;
  }
  const motion::Trajectory t = motion::time_parameterize({s.q.head<3>(), to.head<3>()}, m->timing(motion::Group::kBase));
  b.cost = effort_->motion(t, {});
  b.actions.push_back({"move-base", {"current", "clear-of-" + object}, t.duration(), b.cost, {s.q, to}, t, {},
                       Isometry::Identity()});
  b.end = s;
  b.end.q = to;
  return b;
}

Branch Engine::slide(const State& s, const std::string& object, const SlideLine& line, Slide how, int parent,
                     double budget, const Eigen::VectorXd& target) {
  Branch b;
  const std::string verb = how == Slide::kPush ? "push" : "pull";
  const io::SceneObject& so = *sc_.scene.find_object(object);
  const motion::Trajectory slide = motion::time_parameterize({line.contact.head<3>(), line.end.head<3>()}, slide_timing(so));
  const double contact = grasp_effort() + release_effort();
  const double effort = effort_->motion(slide, {0.0, so.friction * so.mass * kGravity}) + contact;
  const double rest = effort + effort_bound(line.end, target);
  if (effort_bound(s.q, line.contact) + rest >= budget) {
    ++sol_.stats.branches_pruned;
    return b;
  }
  auto m = motion_for(s);
  auto drive = query(*m, motion::Group::kBase, s.q, line.contact.head<3>(), CheckMode::kAll, 0.0,
                     kShortLook * opt_.query_time, budget - rest);
  if (!drive.exact()) {
    trace("%s %s %.2f m: no way to its face (%s)", verb.c_str(), object.c_str(), line.distance,
          motion::to_string(drive.status).c_str());
    return b;
  }
  b.cost = drive.effort + effort;
  b.actions.push_back({"move-base", {"current", verb + "-" + object}, drive.trajectory.duration(), drive.effort, drive.path,
                       drive.trajectory, {}, Isometry::Identity()});
  // Its duration counts making and breaking contact, as a grasp and a release do.
  const double contact_time = sc_.scene.durations.grasp + sc_.scene.durations.release;
  b.actions.push_back({verb, {object}, slide.duration() + contact_time, effort, {line.contact, line.end}, slide, object,
                       line.object_end, true});
  b.end = s;
  b.end.q = line.end;
  b.end.poses[object] = line.object_end;
  b.moved.push_back(object);
  // Contact over, the robot backs off: standing 2 cm from the face, it could
  // not turn without touching it.
  if (auto back = back_off(b.end, object); back.cost < kInf) {
    b.cost += back.cost;
    b.end = back.end;
    b.actions.push_back(std::move(back.actions.front()));
  }
  b.node = add_node(verb + "ed " + object, b.cost, parent, verb + "(" + object + ")");
  trace("%s %s %.2f m to (%.2f, %.2f): cost %.2f", verb.c_str(), object.c_str(), line.distance,
        line.object_end.translation().x(), line.object_end.translation().y(), b.cost);
  return b;
}

}  // namespace ctamp::tamp::detail
