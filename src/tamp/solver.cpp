// Traverse on a KTree (Castaman et al., Alg. 1-3), for navigation among movable
// objects: each move-base edge is refined by a lazy query (its effort is the
// admissible bound, its contacts the candidate obstacles) and a full query
// (the detour); each blocking object spawns relocation branches whose symbolic
// part comes from the task planner (TP(v, s): pick it, carry it, place it) and
// whose remainder is Traverse again from the new state (TP(s, child)).
// The lazy bound prunes; the incumbent c* is the best complete plan found.
#include "ctamp/tamp/solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <optional>
#include <random>
#include <sstream>

#include "ctamp/motion/effort.hpp"
#include "ctamp/motion/robot_motion.hpp"
#include "ctamp/pddl/parser.hpp"
#include "ctamp/robot/kinematics.hpp"
#include "ctamp/task/search.hpp"

namespace ctamp::tamp {

namespace {

using geometry::CheckMode;
using geometry::Isometry;
using Clock = std::chrono::steady_clock;

constexpr double kInf = std::numeric_limits<double>::infinity();
// The farthest a base pose stands from an object it picks or places (m).
constexpr double kPickRadius = 1.1;
// Exploratory queries (choosing a pick base, trying an approach, the way on
// from a placement) get this fraction of SolverOptions::query_time: enough for
// the grid or a clear approach, and a candidate that needs more is not worth
// the whole budget. A fraction, so that a caller scaling query_time (a slow
// machine, a sanitizer build) scales them too.
constexpr double kShortLook = 0.2;

struct State {
  Eigen::VectorXd q;
  std::map<std::string, Isometry> poses;  // movable objects
  std::string held;                       // in the gripper (only at a replanning start)
};

// Where a refinement stops early: once its cost so far plus `tail` (what
// is still to come after a drive with the arm tucked, before the place)
// reaches `cap`; arm motions planned for at most `arm_seconds` (s; <= 0:
// the query time).
struct RefineLimits {
  double cap = kInf;
  double tail = 0.0;
  double arm_seconds = -1.0;
};

struct Branch {
  double cost = kInf;
  std::vector<SolvedAction> actions;
  State end;
  std::vector<std::string> moved;
  int node = -1;
};

// The turn about the vertical (rad) that maps an upright shape onto itself; 0
// for any turn (a cylinder), 2 pi for none known (a mesh).
double symmetry_period(const geometry::Shape& shape) {
  switch (shape.type) {
    case geometry::Shape::Type::kBox:
      return std::abs(shape.box_size.x() - shape.box_size.y()) < 1e-9 ? M_PI / 2 : M_PI;
    case geometry::Shape::Type::kCylinder:
    case geometry::Shape::Type::kSphere:
      return 0.0;
    default:
      return 2.0 * M_PI;
  }
}

// Distance (m) in the plane from p to the polyline of the base path's (x, y).
double distance_to_path(const std::vector<Eigen::VectorXd>& path, const Eigen::Vector2d& p) {
  double best = kInf;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const Eigen::Vector2d a = path[i].head<2>();
    if (i + 1 == path.size()) {
      best = std::min(best, (p - a).norm());
      break;
    }
    const Eigen::Vector2d b = path[i + 1].head<2>(), ab = b - a;
    const double t = ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
    best = std::min(best, (p - (a + t * ab)).norm());
  }
  return best;
}

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(6);
  s << std::fixed << v;
  return s.str();
}

class Engine {
 public:
  Engine(const io::LoadedScene& sc, const SolverOptions& opt) : sc_(sc), opt_(opt), rng_(opt.seed) {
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
    for (const auto& o : sc.scene.objects) {
      if (o.movable) start_.poses[o.name] = o.pose;
    }
    start_.q = sc.q_start;
    start_.held = opt.held_object;
    if (!start_.held.empty()) {
      const io::SceneObject* h = sc.scene.find_object(start_.held);
      if (!h || !h->movable) throw std::invalid_argument("held object '" + start_.held + "' is not a movable object of the scene");
    }
    tucked_ = opt.tucked.size() == sc.q_start.size() ? opt.tucked : sc.q_start;
    for (int l = 0; l < sc.model->num_links(); ++l) {
      const std::string& n = sc.model->links()[l].name;
      if (n.find("finger") != std::string::npos || n.find("palm") != std::string::npos) touch_links_.push_back(l);
    }
  }

  Solution run();

 private:
  Solution run_goal(Clock::time_point t0);
  Branch put_down(const State& s);
  Branch carry_and_put_down(const State& s, const Isometry& obj_in_tool);
  // From q (the object held, attached in rm's world): the arm out to place_q,
  // the release, the arm back to tucked. Appends to b; false (with `why`) if
  // an arm motion fails.
  bool place_held(motion::RobotMotion& rm, const std::string& obj, const Eigen::VectorXd& q, const Eigen::VectorXd& place_q,
                  const std::string& on, Branch& b, std::string& why);
  Branch tuck(const State& s);
  template <typename... Args>
  void trace(const char* format, Args... args) const {
    if (!opt_.trace) return;
    char line[512];
    std::snprintf(line, sizeof line, format, args...);
    opt_.trace(line);
  }
  bool out_of_budget(std::string& why) const {
    if (opt_.stop.stop_requested()) return why = "stopped on request", true;
    if (deadline_.should_stop()) return why = "time limit reached", true;
    if (queries_ >= opt_.max_attempts) return why = "maximum number of motion queries reached", true;
    return false;
  }

  // A motion layer whose world has the state's object poses.
  std::unique_ptr<motion::RobotMotion> motion_for(const State& s) const {
    geometry::CollisionWorld w = sc_.world;
    for (const auto& [name, pose] : s.poses) w.set_pose(name, pose);
    if (!s.held.empty()) {
      robot::KinematicsData data = sc_.model->make_data();
      robot::forward_kinematics(*sc_.model, s.q, data);
      w.attach(s.held, sc_.groups.tool_link, data.link_poses, touch_links_);
    }
    auto m = std::make_unique<motion::RobotMotion>(sc_.model, sc_.groups, std::move(w), limits_);
    m->set_base_bounds(sc_.scene.x_min, sc_.scene.x_max, sc_.scene.y_min, sc_.scene.y_max);
    return m;
  }

  motion::RobotMotionResult query(const motion::RobotMotion& m, motion::Group g, const Eigen::VectorXd& from,
                                  const Eigen::VectorXd& goal, CheckMode mode, double carried = 0.0,
                                  double seconds = -1.0, double max_effort = kInf) {
    ++queries_;
    ++sol_.stats.motion_queries;
    if (mode == CheckMode::kStaticOnly) ++sol_.stats.lazy_queries;
    motion::MotionQuery q;
    q.planner = opt_.planner;
    q.termination = deadline_.sub(seconds > 0 ? std::min(seconds, opt_.query_time) : opt_.query_time);
    // Under the time effort a base motion longer than `max_effort` times the
    // top speed cannot cost less than `max_effort`: the grid may prove every path so.
    if (g == motion::Group::kBase && opt_.effort == "time" && max_effort < kInf) {
      q.max_length = std::max(0.0, max_effort) * limits_.base_linear_velocity;
    }
    const auto t0 = Clock::now();
    auto r = m.plan(g, from, goal, mode, q, *effort_, {carried});
    sol_.stats.motion_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
    trace("query %s %s: %s, effort %.2f, %.2f s", g == motion::Group::kBase ? "base" : g == motion::Group::kArm ? "arm" : "body",
          mode == CheckMode::kAll ? "full" : "lazy", motion::to_string(r.status).c_str(), r.effort,
          std::chrono::duration<double>(Clock::now() - t0).count());
    sol_.stats.collision_checks += r.validity_checks;
    // Refused before any planning (a start or goal in collision, found by two
    // checks): not an attempt. In clutter most grasps are first tried this
    // way, and 20 cups round a can spent an eighth of the attempts on them.
    if (r.status == motion::MotionStatus::kInvalidStart || r.status == motion::MotionStatus::kInvalidGoal) --queries_;
    return r;
  }

  double base_bound(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const {
    return motion::base_motion_lower_bound(a.head<3>(), b.head<3>(),
                                           motion::TimingModel::planar_base(limits_.base_linear_velocity,
                                                                            limits_.base_linear_acceleration,
                                                                            limits_.base_angular_velocity,
                                                                            limits_.base_angular_acceleration));
  }

  // True if `p` lies in the scene's workspace, at least `margin` (m) inside its edges.
  bool in_workspace(const Eigen::Vector3d& p, double margin) const {
    return p.x() >= sc_.scene.x_min + margin && p.x() <= sc_.scene.x_max - margin && p.y() >= sc_.scene.y_min + margin &&
           p.y() <= sc_.scene.y_max - margin;
  }

  // An admissible bound of the effort of a base motion, for pruning: the
  // straight-line time under the time effort; no bound (0) under energy.
  double effort_bound(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const {
    return opt_.effort == "time" ? base_bound(a, b) : 0.0;
  }

  // Admissible, for pruning: the arm's straight joint-space motion at its
  // limits, under the time effort (any path between the two is no faster);
  // 0 under energy.
  double arm_bound(const motion::RobotMotion& m, const Eigen::VectorXd& a, const Eigen::VectorXd& b) const {
    if (opt_.effort != "time") return 0.0;
    const Eigen::VectorXd from = m.extract(motion::Group::kArm, a);
    Eigen::VectorXd to = m.extract(motion::Group::kArm, b);
    for (std::size_t k = 0; k < sc_.groups.arm_joints.size() && static_cast<Eigen::Index>(k) < to.size(); ++k) {
      const auto i = static_cast<Eigen::Index>(k);
      if (sc_.model->joints()[sc_.groups.arm_joints[k]].type == robot::Joint::Type::kContinuous) {
        to[i] = from[i] + std::remainder(to[i] - from[i], 2.0 * M_PI);  // the short way round
      }
    }
    return motion::time_parameterize({from, to}, m.timing(motion::Group::kArm)).duration();
  }

  // Admissible: driving `d` metres in a straight line at the base's limits.
  double drive_bound(double d) const {
    if (!(d > 0.0)) return 0.0;
    Eigen::VectorXd a = Eigen::VectorXd::Zero(3), b = Eigen::VectorXd::Zero(3);
    b[0] = d;
    return effort_bound(a, b);
  }

  int add_node(const std::string& label, double cost, int parent, const std::string& edge) {
    KTreeNode n;
    n.id = static_cast<int>(sol_.ktree.size());
    n.label = label;
    n.cost = cost;
    if (parent >= 0) n.parents.push_back(parent);
    n.edge = edge;
    sol_.ktree.push_back(n);
    return n.id;
  }

  std::vector<std::pair<std::string, std::vector<std::string>>> task_plan(const std::string& problem);
  Branch refine_move(const State& s, const Eigen::VectorXd& target, int depth, double cost_so_far, int parent,
                     const std::string& target_name);
  std::vector<Branch> relocate(const State& s, const std::string& object, const std::vector<Eigen::VectorXd>& lazy_path,
                               int parent, const Eigen::VectorXd& target, double cost_so_far);
  Solution run_fetch(const std::string& target, Clock::time_point t0);
  bool grasp_from(const std::string& target, const robot::BaseSample& cand, Branch& total);
  std::string relocation_problem(const std::string& object,
                                 const std::vector<std::pair<std::string, Eigen::VectorXd>>& bases,
                                 const std::string& pick_base, const std::string& place_base) const;
  Branch clear_on_surface(const State& s, const std::string& blocker, const std::string& target,
                          const std::vector<Eigen::VectorXd>& arm_path, int parent,
                          std::vector<std::string>* approach_blocked_by = nullptr);
  // The motions a relocation's refinements share: every placement of one
  // object from one pick stance starts with the same drive to the pick, arm
  // motion out and retreat with the object; planned once, not per placement.
  // Only motions before the place are kept (the world is the same up to it).
  struct SharedMotion {
    motion::Group group;
    Eigen::VectorXd from, goal;
    bool ignore_object;
    bool held;  // after the pick: the object moves with the hand
    motion::RobotMotionResult result;
  };
  bool refine_plan(const std::vector<std::pair<std::string, std::vector<std::string>>>& plan,
                   const std::map<std::string, Eigen::VectorXd>& bases, const Eigen::VectorXd& pick_q,
                   const Eigen::VectorXd& place_q, const std::string& object, motion::RobotMotion& rm,
                   Eigen::VectorXd& q, Branch& b, std::vector<SharedMotion>* shared = nullptr,
                   const RefineLimits& limits = {});

  const io::LoadedScene& sc_;
  SolverOptions opt_;
  std::mt19937_64 rng_;
  // Pick stances sampled for an object at a pose, the arm as it drove there.
  struct PickStances {
    std::string object;
    Isometry pose;
    Eigen::VectorXd arm;
    std::vector<robot::BaseSample> samples;
  };
  std::vector<PickStances> pick_cache_;
  Termination deadline_;
  std::unique_ptr<motion::EffortModel> effort_;
  motion::MotionLimits limits_;
  pddl::Domain domain_;
  State start_;
  Eigen::VectorXd tucked_;
  std::vector<int> touch_links_;
  int queries_ = 0;
  Solution sol_;
  double incumbent_ = kInf;  // c*: best complete plan of the edge being refined
  std::vector<std::string> failures_;
};

std::vector<std::pair<std::string, std::vector<std::string>>> Engine::task_plan(const std::string& text) {
  ++sol_.stats.task_planner_calls;
  const auto t0 = Clock::now();
  const pddl::Problem p = pddl::parse_problem_string(domain_, text, "<tamp problem>");
  task::GroundingOptions go;
  go.termination = deadline_.sub(5.0);
  std::shared_ptr<const task::GroundTask> task;
  try {
    task = task::GroundTask::ground(domain_, p, go);
  } catch (const task::GroundingStopped&) {
    // The deadline, a stop request or this call's 5 s cap: no plan, as for a
    // search cut short (a caller that finds the budget left reports no plan).
    sol_.stats.task_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
    return {};
  }
  task::SearchOptions so;
  so.algorithm = task::SearchAlgorithm::kAStar;  // the symbolic problems are small: take the optimum
  so.heuristic = task::HeuristicKind::kLmCut;
  so.termination = deadline_.sub(5.0);
  const auto r = task::search(*task, so);
  sol_.stats.task_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
  std::vector<std::pair<std::string, std::vector<std::string>>> out;
  if (r.status != task::SearchStatus::kSolved) return out;
  for (task::OpId o : r.plan) {
    const auto& op = task->op(o);
    std::vector<std::string> args;
    for (int a : op.args) args.push_back(p.objects[a].name);
    out.emplace_back(domain_.actions[op.action].name, args);
  }
  return out;
}

// The symbolic problem of relocating `object` from place p-old to p-new: picked
// from `pick_base`, placed from `place_base`; bases[0] is where the robot is.
// Drive costs are the straight-line bounds, arm and hand costs estimates: the
// refinement measures the real ones.
std::string Engine::relocation_problem(const std::string& object,
                                       const std::vector<std::pair<std::string, Eigen::VectorXd>>& bases,
                                       const std::string& pick_base, const std::string& place_base) const {
  constexpr double kArmEstimate = 2.0;  // s, tucked <-> extended
  std::ostringstream pr;
  pr << "(define (problem relocate) (:domain " << domain_.name << ")\n(:objects";
  for (const auto& b : bases) pr << " " << b.first;
  pr << " - base-pose p-old p-new - place " << object << " - item)\n(:init (robot-at " << bases.front().first
     << ") (arm-at tucked) (hand-empty) (item-at " << object << " p-old) (place-free p-new) (reachable p-old " << pick_base
     << ") (reachable p-new " << place_base << ")\n";
  for (const auto& [na, qa] : bases) {
    for (const auto& [nb, qb] : bases) pr << " (= (drive-cost " << na << " " << nb << ") " << fmt(base_bound(qa, qb)) << ")";
  }
  pr << " (= (arm-cost tucked extended) " << kArmEstimate << ") (= (arm-cost extended tucked) " << kArmEstimate
     << ") (= (arm-cost tucked tucked) 0) (= (arm-cost extended extended) 0)";
  for (const char* p : {"p-old", "p-new"}) {
    pr << " (= (grasp-cost " << p << ") " << fmt(effort_->action(motion::DiscreteAction::kGrasp)) << ") (= (release-cost "
       << p << ") " << fmt(effort_->action(motion::DiscreteAction::kRelease)) << ")";
  }
  pr << ")\n(:goal (and (item-at " << object << " p-new) (arm-at tucked) (hand-empty)))\n(:metric minimize (total-cost)))";
  return pr.str();
}

// TP(v, s) for one blocking object: pick it from a sampled base pose, carry it
// to a sampled placement away from the lazy path, place it, tuck the arm.
std::vector<Branch> Engine::relocate(const State& s, const std::string& object,
                                     const std::vector<Eigen::VectorXd>& lazy_path, int parent,
                                     const Eigen::VectorXd& target, double cost_so_far) {
  std::vector<Branch> best;
  const io::SceneObject* so = sc_.scene.find_object(object);
  if (!so || !so->graspable) {
    failures_.push_back(object + ": not graspable");
    return best;
  }
  std::vector<Isometry> grasps;
  try {
    grasps = robot::grasps_for(so->shape);
  } catch (const std::exception& e) {
    failures_.push_back(object + ": " + e.what());
    return best;
  }
  if (grasps.empty()) {
    failures_.push_back(object + ": no grasp fits the gripper");
    return best;
  }
  auto m = motion_for(s);
  const Isometry pose = s.poses.at(object);
  // Sibling branches (other placements of the object moved before) meet this
  // object where it was: its pick stances are sampled once and checked again
  // against the objects as they now stand.
  const Eigen::VectorXd arm_now = m->extract(motion::Group::kArm, s.q);
  std::vector<robot::BaseSample> picks;
  PickStances* cached = nullptr;
  for (PickStances& ps : pick_cache_) {
    if (ps.object == object && ps.pose.isApprox(pose, 1e-12) && ps.arm.size() == arm_now.size() &&
        (ps.arm - arm_now).norm() < 1e-12) {
      cached = &ps;
      break;
    }
  }
  if (cached) {
    motion::RobotMotion without(sc_.model, sc_.groups, m->world(), limits_);
    without.world().remove_object(object);
    for (const robot::BaseSample& b : cached->samples) {
      if (without.valid(b.q, CheckMode::kAll)) picks.push_back(b);
    }
  }
  if (picks.empty()) {
    picks = robot::sample_base_poses(*sc_.model, sc_.groups, m->world(), object, pose, grasps, s.q, rng_, 6, 1200, 0.45,
                                     kPickRadius, &deadline_);
    if (cached) {
      cached->samples = picks;
    } else {
      pick_cache_.push_back({object, pose, arm_now, picks});
    }
  }
  if (picks.empty()) {
    failures_.push_back(object + ": no collision-free base pose reaches a grasp");
    return best;
  }
  std::sort(picks.begin(), picks.end(), [&](const robot::BaseSample& a, const robot::BaseSample& b) {
    return base_bound(s.q, a.q) < base_bound(s.q, b.q);
  });
  // Samples on the far side of a wall are as good geometrically but cost a
  // detour to get to: keep the one the robot drives to at the least effort
  // (full queries, nearest first, until the straight-line bound of the next
  // cannot beat the best so far).
  robot::BaseSample pick;
  bool reachable = false;
  double pick_effort = kInf, pick_rank = kInf;
  motion::RobotMotionResult pick_drive;  // the refinements drive to the pick on it
  int tried = 0, too_long = 0;
  const double grasp_release =
      effort_->action(motion::DiscreteAction::kGrasp) + effort_->action(motion::DiscreteAction::kRelease);
  for (const auto& cand : picks) {
    if (tried >= 4 || base_bound(s.q, cand.q) >= pick_rank) break;
    // The sampler ignores the target itself; the base must not stand on it.
    Eigen::VectorXd tucked_here = s.q;
    tucked_here.head<3>() = cand.q.head<3>();
    if (!m->valid(tucked_here, CheckMode::kAll) || !m->valid(cand.q, CheckMode::kStaticOnly)) continue;
    ++tried;
    // A short look each: the grid answers a reachable pick at once, and a pick
    // boxed in by other objects is not worth the planner's whole budget.
    // Ranked with the arm's way out to the grasp and back: a posture far from
    // tucked costs seconds each way, more than a few metres of driving.
    const double arm_there = arm_bound(*m, s.q, cand.q) + arm_bound(*m, cand.q, tucked_);
    // Wanted only if it could rank first, and the relocation through it still beat c*.
    const double useful = std::min(pick_rank - arm_there, incumbent_ - cost_so_far - arm_there - grasp_release -
                                                             effort_bound(cand.q, target));
    auto r = query(*m, motion::Group::kBase, s.q, cand.q.head<3>(), CheckMode::kAll, 0.0, kShortLook * opt_.query_time,
                   useful);
    if (r.status == motion::MotionStatus::kTooLong) ++too_long;
    if (r.exact() && r.effort + arm_there < pick_rank) {
      pick = cand;
      pick_effort = r.effort;
      pick_drive = r;
      pick_rank = r.effort + arm_there;
      reachable = true;
    }
  }
  if (!reachable) {
    if (too_long > 0 && too_long == tried) {
      trace("prune relocating %s: every drive to its picks is too long to beat c* %.2f", object.c_str(), incumbent_);
      ++sol_.stats.branches_pruned;
    } else {
      failures_.push_back(object + ": no reachable base pose to grasp it from");
    }
    return best;
  }
  // What every placement adds at least: the grasp and the release. With the
  // drive to the pick and the straight line on from it, already beaten?
  // And the arm: out to the grasp and back to tucked for the drive.
  const double hand = grasp_release + arm_bound(*m, s.q, pick.q) + arm_bound(*m, pick.q, tucked_);
  if (cost_so_far + pick_effort + hand + effort_bound(pick.q, target) >= incumbent_) {
    trace("prune relocating %s at its pick (%.2f + %.2f + %.2f + bound %.2f >= c* %.2f)", object.c_str(), cost_so_far,
          pick_effort, hand, effort_bound(pick.q, target), incumbent_);
    ++sol_.stats.branches_pruned;
    return best;
  }
  // Placements: free floor away from the swept lazy path, reachable with the same grasp.
  const double keep_out = 0.5 + so->shape.half_extents().head<2>().norm();
  // Near the object first: far placements cost more carrying than they can save.
  std::uniform_real_distribution<double> ur(0.8, 2.5), uang(-M_PI, M_PI), uyaw(-M_PI, M_PI);
  struct Candidate {
    Isometry place;
    robot::BaseSample drop;
    bool hinted;        // an earlier plan's placement: always refined
    double way_on;      // lazy effort of the way on from the drop (or its straight line, if more)
    double bound;       // to rank, and compare with a refined relocation plus its way on
    double admissible;  // to prune against c*: the drive to the pick as planned (every refinement reuses it), straight lines on; `hand` added there
  };
  std::vector<Candidate> candidates;
  int found = 0;
  // Placements of this object that an earlier plan used (SolverOptions::placement_hints)
  // are tried first, each under the same checks as a fresh sample; upright ones only.
  // Each gets three tries: the drop base is sampled, and one on the far side
  // of the object would find it in its own way on.
  auto yaw_of = [](const Isometry& p) { return std::atan2(p.linear()(1, 0), p.linear()(0, 0)); };
  std::vector<PlacementHint> hints;
  if (auto h = opt_.placement_hints.find(object); h != opt_.placement_hints.end()) {
    for (const PlacementHint& ph : h->second) {
      if (ph.pose.linear()(2, 2) < 0.999) continue;
      PlacementHint upright{Isometry::Identity(), ph.robot};
      upright.pose.translation() = ph.pose.translation();
      upright.pose.linear() = Eigen::AngleAxisd(yaw_of(ph.pose), Eigen::Vector3d::UnitZ()).toRotationMatrix();
      hints.push_back(std::move(upright));
    }
  }
  const bool object_upright = pose.linear()(2, 2) > 0.999;
  constexpr int kTriesPerHint = 3;
  std::vector<char> hint_taken(hints.size(), 0);
  const int hint_tries = kTriesPerHint * static_cast<int>(hints.size());
  const int max_attempts = 300 + hint_tries;
  // With a reused placement still valid, a few fresh samples beside it are
  // enough: that is where the replan saves its time.
  int wanted = 6 * opt_.placements_per_object;
  for (int attempt = 0; attempt < max_attempts && found < wanted; ++attempt) {
    std::string why;
    if (out_of_budget(why)) break;
    Isometry place = Isometry::Identity();
    const bool hinted = attempt < hint_tries;
    const std::size_t hint = hinted ? static_cast<std::size_t>(attempt / kTriesPerHint) : 0;
    auto dropped = [&](const char* why) {
      if (hinted) {
        trace("placement hint for %s at (%.2f, %.2f) dropped: %s", object.c_str(), place.translation().x(),
              place.translation().y(), why);
      }
    };
    if (hinted && hint_taken[hint]) continue;
    if (hinted) {
      // An earlier plan's placement: only its floor position and yaw are
      // kept, at the object's current height (a dropped object lies lower).
      place = hints[hint].pose;
      place.translation().z() = pose.translation().z();
    } else {
      const double r = ur(rng_), ang = uang(rng_);
      place.translation() << pose.translation().x() + r * std::cos(ang), pose.translation().y() + r * std::sin(ang),
          pose.translation().z();
      place.linear() = Eigen::AngleAxisd(uyaw(rng_), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    }
    if (!in_workspace(place.translation(), 0.3)) {
      dropped("outside the workspace");
      continue;
    }
    if (distance_to_path(lazy_path, place.translation().head<2>()) < keep_out) {
      dropped("too near the path");
      continue;
    }
    // Before any IK: the drop stands within reach of the placement, so the
    // carry and the drive on are at least the straight lines less that reach.
    {
      const Eigen::Vector2d at = place.translation().head<2>();
      const double carry = std::max(0.0, (at - pick.q.head<2>()).norm() - kPickRadius);
      const double on = std::max(0.0, (target.head<2>() - at).norm() - kPickRadius);
      if (cost_so_far + pick_effort + hand + drive_bound(carry) + drive_bound(on) >= incumbent_) {
        dropped("cannot beat c*");
        continue;
      }
    }
    State s2 = s;
    s2.poses[object] = place;
    auto m2 = motion_for(s2);
    if (!m2->world().objects_touching(object).empty()) {
      dropped("not free");
      continue;
    }
    std::vector<robot::BaseSample> places;
    // A stance (base and arm taken from `stance`, the other joints as they are
    // now) is reused when it holds the object at `place` in the pick's grasp
    // and is free; the fingers touch the object at the release, so it is left
    // out, as the sampler does.
    auto reuse_stance = [&](const Eigen::VectorXd& stance) {
      Eigen::VectorXd q = s.q;
      q.head<3>() = stance.head<3>();
      for (int i : robot::arm_q_indices(*sc_.model, sc_.groups)) q[i] = stance[i];
      robot::KinematicsData data = sc_.model->make_data();
      robot::forward_kinematics(*sc_.model, q, data);
      const Isometry held = data.link_poses[sc_.groups.tool_link] * grasps[pick.grasp].inverse();
      // Held the other way round by a symmetric grasp (a box turned half a
      // turn fills the same space): the placement is taken as held.
      if ((held.translation() - place.translation()).norm() >= 1e-3) return false;
      const bool upright = held.linear()(2, 2) > 0.9999 && place.linear()(2, 2) > 0.9999;
      const double period = upright ? symmetry_period(so->shape) : 2.0 * M_PI;
      const double turn = upright ? std::remainder(yaw_of(held) - yaw_of(place), period > 0 ? period : 1.0)
                                  : Eigen::AngleAxisd(held.linear().transpose() * place.linear()).angle();
      if (period > 0 && std::abs(turn) >= 1e-2) return false;
      place.linear() = held.linear();
      motion::RobotMotion without(sc_.model, sc_.groups, m2->world(), limits_);
      without.world().remove_object(object);
      if (!without.valid(q, CheckMode::kAll)) return false;
      places.push_back({q[0], q[1], q[2], q, pick.grasp});
      return true;
    };
    // The earlier plan's stance: the KTree state reused as it was. Only on a
    // hint's first try (the later ones look further), within the reach the
    // prunes assume.
    if (hinted && attempt % kTriesPerHint == 0 && hints[hint].robot.size() == s.q.size() &&
        (hints[hint].robot.head<2>() - place.translation().head<2>()).norm() <= kPickRadius &&
        reuse_stance(hints[hint].robot)) {
      trace("placement hint for %s at (%.2f, %.2f): the earlier stance still holds", object.c_str(),
            place.translation().x(), place.translation().y());
    }
    // The pick's stance carried along with the object (both upright on the
    // same floor): the arm holds it there exactly as it did at the pick, so
    // no IK is needed, only the collision check. Sampling with IK is the
    // fallback, and the most expensive step of a relocation.
    // A hint's later tries sample (a base elsewhere round the same placement).
    if (places.empty() && object_upright && (!hinted || attempt % kTriesPerHint == 0)) {
      const double turn = yaw_of(place) - yaw_of(pose);
      const Eigen::Rotation2Dd rot(turn);
      Eigen::VectorXd carried = pick.q;
      carried.head<2>() = place.translation().head<2>() + rot * (pick.q.head<2>() - pose.translation().head<2>());
      carried[2] = std::remainder(pick.q[2] + turn, 2.0 * M_PI);
      // The robot arrives with the arm tucked: a stance where that collides is left to the sampler.
      Eigen::VectorXd tucked_there = s.q;
      tucked_there.head<3>() = carried.head<3>();
      if (m2->valid(tucked_there, CheckMode::kAll)) reuse_stance(carried);
    }
    if (places.empty()) {
      places = robot::sample_base_poses(*sc_.model, sc_.groups, m2->world(), object, place, {grasps[pick.grasp]}, s.q,
                                        rng_, 1, 40, 0.45, kPickRadius, &deadline_);
    }
    if (places.empty()) {
      dropped("no base pose reaches it");
      continue;
    }
    {
      Eigen::VectorXd tucked_there = s.q;
      tucked_there.head<3>() = places.front().q.head<3>();
      if (!m2->valid(tucked_there, CheckMode::kAll)) {
        dropped("its base pose collides with the arm tucked");
        continue;
      }
    }
    const double place_arm = arm_bound(*m2, tucked_, places.front().q) + arm_bound(*m2, places.front().q, tucked_);
    if (cost_so_far + pick_effort + effort_bound(pick.q, places.front().q) + place_arm +
            effort_bound(places.front().q, target) + hand >=
        incumbent_) {
      dropped("cannot beat c*");
      continue;  // not worth the lazy query below
    }
    double way_on_effort = 0.0;
    // The placement must also stay clear of the way on from where it is dropped
    // (the lazy path from there; past the first 0.8 m, where the robot stands
    // beside it anyway), or the next level finds it in the way again.
    {
      Eigen::VectorXd tucked_there = s.q;
      tucked_there.head<3>() = places.front().q.head<3>();
      auto on = query(*m2, motion::Group::kBase, tucked_there, target, CheckMode::kStaticOnly, 0.0,
                      0.5 * kShortLook * opt_.query_time);
      way_on_effort = on.exact() ? on.effort : 0.0;
      std::vector<Eigen::VectorXd> way = on.exact() ? on.path : std::vector<Eigen::VectorXd>{tucked_there, target};
      const double clear = 0.35 + so->shape.half_extents().head<2>().norm();
      const Eigen::Vector2d from = places.front().q.head<2>(), c = place.translation().head<2>();
      bool in_way = false;
      for (std::size_t w = 0; w + 1 < way.size() && !in_way; ++w) {
        const Eigen::Vector2d a = way[w].head<2>(), d = way[w + 1].head<2>() - a;
        const int n = std::max(1, static_cast<int>(std::ceil(d.norm() / 0.05)));
        for (int k = 0; k <= n && !in_way; ++k) {
          const Eigen::Vector2d p = a + d * (static_cast<double>(k) / n);
          in_way = (p - from).norm() > 0.8 && (p - c).norm() < clear;
        }
      }
      if (in_way) {
        dropped("in the way on from its drop");
        continue;
      }
    }
    ++found;
    if (hinted) {
      hint_taken[hint] = 1;
      wanted = std::min(wanted, std::max(2 * opt_.placements_per_object, found));
    }
    // The way on from the drop is known (the lazy path above): its effort is
    // a far better guess than the straight line when a wall stands between.
    // The drive to the pick is known too (its full query above).
    const double carry = base_bound(pick.q, places.front().q);
    const double way_on = std::max(base_bound(places.front().q, target), way_on_effort);
    candidates.push_back({place, places.front(), hinted, way_on, pick_effort + hand + carry + place_arm + way_on,
                          pick_effort + effort_bound(pick.q, places.front().q) + place_arm +
                              effort_bound(places.front().q, target)});
  }
  // Refine the most promising placements first: the lazy bound of the whole
  // detour through each (drive to the pick, carry, drive on to the target).
  std::sort(candidates.begin(), candidates.end(),
            [](const Candidate& x, const Candidate& y) { return x.bound < y.bound; });
  // At least placements_per_object of them, and on while a candidate's bound
  // could still beat the best refined so far: a placement that looks close may
  // be dear to carry the object to (a narrow passage with a wide load).
  double best_refined = kInf;
  int refined = 0;
  // The drive to the pick, the arm out and back: the same for every placement.
  std::vector<SharedMotion> shared{{motion::Group::kBase, s.q, pick.q.head<3>(), false, false, pick_drive}};
  for (const Candidate& cand : candidates) {
    // Sorted by bound: once one cannot beat the best refined, no later fresh one can.
    if (refined >= opt_.placements_per_object && cand.bound >= best_refined && !cand.hinted) continue;
    if (cost_so_far + cand.admissible + hand >= incumbent_) {
      ++sol_.stats.branches_pruned;
      continue;
    }
    ++refined;
    const robot::BaseSample& drop = cand.drop;
    // The symbolic part: TP(v, s) on the generated problem.
    const std::string problem =
        relocation_problem(object, {{"bp-cur", s.q}, {"bp-pick", pick.q}, {"bp-place", drop.q}}, "bp-pick", "bp-place");
    const auto plan = task_plan(problem);
    if (plan.empty()) {
      failures_.push_back(object + ": the task planner found no relocation plan");
      continue;
    }
    // Refine every action of the symbolic plan geometrically.
    auto rm = motion_for(s);
    Branch b;
    Eigen::VectorXd q = s.q;
    const std::map<std::string, Eigen::VectorXd> bases{{"bp-cur", s.q}, {"bp-pick", pick.q}, {"bp-place", drop.q}};
    // Stopped once it cannot beat c* with the arm's place and release, and the way on, still to come.
    const double tail = arm_bound(*rm, tucked_, drop.q) + arm_bound(*rm, drop.q, tucked_) +
                        effort_->action(motion::DiscreteAction::kRelease);
    // An arm motion the planner does not find at a short look is one of a
    // placement not worth the query time: there are others.
    const bool ok = refine_plan(plan, bases, pick.q, drop.q, object, *rm, q, b, &shared,
                                {incumbent_ - cost_so_far - effort_bound(drop.q, target), tail,
                                 kShortLook * opt_.query_time});
    if (!ok) continue;
    b.end = s;
    b.end.q = q;
    b.end.poses[object] = rm->world().pose(object);
    b.moved.push_back(object);
    b.node = add_node("moved " + object, b.cost, parent, "relocate(" + object + ")");
    trace("relocation of %s to (%.2f, %.2f): cost %.2f, robot ends at (%.2f, %.2f)", object.c_str(),
          cand.place.translation().x(), cand.place.translation().y(), b.cost, q[0], q[1]);
    best_refined = std::min(best_refined, b.cost + std::max(base_bound(b.end.q, target), cand.way_on));
    best.push_back(std::move(b));
  }
  if (found == 0) failures_.push_back(object + ": no free, reachable placement away from the path");
  return best;
}

// Refines a symbolic relocation plan: move-base by full queries, move-arm to the
// IK answer of the next pick or place (or back to tucked), pick attaches, place
// detaches. Where the arm is not yet at the configuration a pick or place
// needs (both are "extended" symbolically), an arm motion is inserted.
bool Engine::refine_plan(const std::vector<std::pair<std::string, std::vector<std::string>>>& plan,
                         const std::map<std::string, Eigen::VectorXd>& bases, const Eigen::VectorXd& pick_q,
                         const Eigen::VectorXd& place_q, const std::string& object, motion::RobotMotion& rm,
                         Eigen::VectorXd& q, Branch& b, std::vector<SharedMotion>* shared,
                         const RefineLimits& limits) {
  const io::SceneObject* so = sc_.scene.find_object(object);
  double carried = 0.0;
  b.cost = 0.0;
  bool placed = false, held = false, carried_to = false;  // carried_to: driven with the object
  // A full query, or the same one planned by an earlier refinement sharing `shared`.
  auto planned = [&](motion::Group g, const Eigen::VectorXd& goal, bool ignore_object) {
    // The short look is for the place's arm motions only: the pick's are the
    // same for every placement, and cutting them short would lose them all.
    const double seconds = g == motion::Group::kArm && (carried_to || placed) ? limits.arm_seconds : -1.0;
    // A drive before the place: `tail` is still to come after it.
    const double max_effort = g == motion::Group::kBase && !placed ? limits.cap - b.cost - limits.tail : kInf;
    const bool share = shared && !placed;
    if (share) {
      for (const SharedMotion& m : *shared) {
        if (m.group == g && m.ignore_object == ignore_object && m.held == held && m.from.size() == q.size() &&
            m.goal.size() == goal.size() &&
            (m.from - q).norm() < 1e-12 && (m.goal - goal).norm() < 1e-12) {
          return m.result;
        }
      }
    }
    motion::RobotMotionResult r;
    if (ignore_object) {
      motion::RobotMotion without(sc_.model, sc_.groups, rm.world(), limits_);
      without.world().remove_object(object);
      r = query(without, g, q, goal, CheckMode::kAll, carried, seconds, max_effort);
    } else {
      r = query(rm, g, q, goal, CheckMode::kAll, carried, seconds, max_effort);
    }
    if (share && r.exact()) shared->push_back({g, q, goal, ignore_object, held, r});
    return r;
  };
  auto arm_to = [&](const Eigen::VectorXd& goal_q, bool ignore_object, const std::string& from,
                    const std::string& to) -> bool {
    if ((rm.extract(motion::Group::kArm, q) - rm.extract(motion::Group::kArm, goal_q)).norm() < 1e-9) return true;
    const motion::RobotMotionResult r = planned(motion::Group::kArm, rm.extract(motion::Group::kArm, goal_q), ignore_object);
    if (!r.exact()) {
      failures_.push_back(object + ": no arm motion to " + to + " (" + motion::to_string(r.status) + ")");
      return false;
    }
    SolvedAction act{"move-arm", {from, to}, r.trajectory.duration(), r.effort, r.path, r.trajectory, {}, Isometry::Identity()};
    b.cost += act.effort;
    b.actions.push_back(std::move(act));
    q = r.path.back();
    return true;
  };
  for (std::size_t k = 0; k < plan.size(); ++k) {
    const auto& [name, args] = plan[k];
    if (name == "move-base") {
      const auto it = bases.find(args[1]);
      if (it == bases.end()) return false;
      const Eigen::VectorXd target = it->second.head<3>();
      if ((q.head<3>() - target).norm() < 1e-9) continue;
      const motion::RobotMotionResult r = planned(motion::Group::kBase, target, false);
      if (!r.exact()) {
        if (r.status == motion::MotionStatus::kTooLong) {
          trace("relocation of %s stopped: the drive to %s is too long to beat c*", object.c_str(), args[1].c_str());
          ++sol_.stats.branches_pruned;
          return false;
        }
        failures_.push_back(object + ": no collision-free base motion to " + args[1]);
        return false;
      }
      SolvedAction act{"move-base", args, r.trajectory.duration(), r.effort, r.path, r.trajectory, {}, Isometry::Identity()};
      b.cost += act.effort;
      b.actions.push_back(std::move(act));
      q = r.path.back();
      carried_to = carried_to || held;
      // With the arm tucked, before the place: all of `tail` (out to the place,
      // the release, back to tucked, which the problem's goal asks) is to come.
      const bool tucked_now =
          (rm.extract(motion::Group::kArm, q) - rm.extract(motion::Group::kArm, tucked_)).norm() < 1e-9;
      if (!placed && tucked_now && b.cost + limits.tail >= limits.cap) {
        trace("relocation of %s stopped after the drive to %s (%.2f + %.2f to come >= %.2f)", object.c_str(),
              args[1].c_str(), b.cost, limits.tail, limits.cap);
        ++sol_.stats.branches_pruned;
        return false;
      }
    } else if (name == "move-arm") {
      // Extended means the IK answer of the next pick or place; tucked the start arm.
      Eigen::VectorXd goal_q = tucked_;
      bool next_pick = false;
      if (args[1] == "extended") {
        for (std::size_t j = k + 1; j < plan.size(); ++j) {
          if (plan[j].first == "pick") goal_q = pick_q, next_pick = true;
          if (plan[j].first == "place") goal_q = place_q;
          if (plan[j].first == "pick" || plan[j].first == "place") break;
        }
      }
      goal_q.head<3>() = q.head<3>();
      // The fingers close on the object: the approach before a pick and the
      // retreat after a place may touch it, so those motions ignore it.
      const bool retreat = args[1] == "tucked" && k > 0 && plan[k - 1].first == "place";
      if (!arm_to(goal_q, next_pick || retreat, args[0], args[1])) return false;
    } else if (name == "pick" || name == "place") {
      const bool pick = name == "pick";
      Eigen::VectorXd need = pick ? pick_q : place_q;
      need.head<3>() = q.head<3>();
      if (!arm_to(need, pick, "extended", "extended")) return false;
      robot::KinematicsData data = sc_.model->make_data();
      robot::forward_kinematics(*sc_.model, q, data);
      SolvedAction act;
      act.name = name;
      act.args = args;
      act.object = object;
      if (pick) {
        rm.world().attach(object, sc_.groups.tool_link, data.link_poses, touch_links_);
        held = true;
        carried = so ? so->mass : 0.0;
        act.duration = sc_.scene.durations.grasp;
        act.effort = effort_->action(motion::DiscreteAction::kGrasp);
      } else {
        rm.world().detach(object, data.link_poses);
        carried = 0.0;
        placed = true;
        act.object_pose = rm.world().pose(object);
        act.duration = sc_.scene.durations.release;
        act.effort = effort_->action(motion::DiscreteAction::kRelease);
      }
      b.cost += act.effort;
      b.actions.push_back(std::move(act));
    }
  }
  return true;
}

Branch Engine::refine_move(const State& s, const Eigen::VectorXd& target, int depth, double cost_so_far, int parent,
                           const std::string& target_name) {
  Branch best;
  std::string why;
  if (out_of_budget(why)) {
    failures_.push_back(why);
    return best;
  }
  auto m = motion_for(s);
  auto lazy = query(*m, motion::Group::kBase, s.q, target, CheckMode::kStaticOnly);
  if (!lazy.exact()) {
    failures_.push_back("no path to " + target_name + " even ignoring movable objects (" + motion::to_string(lazy.status) + ")");
    return best;
  }
  // Prune: even the optimistic path cannot beat the incumbent.
  if (cost_so_far + lazy.effort >= incumbent_) {
    trace("depth %d: prune edge (%.2f + lazy %.2f >= c* %.2f)", depth, cost_so_far, lazy.effort, incumbent_);
    ++sol_.stats.branches_pruned;
    return best;
  }
  const bool blocked_by_movables = !lazy.blocking.empty();
  if (!blocked_by_movables) {
    // The lazy path touches no movable object: it is the real path.
    best.cost = lazy.effort;
    SolvedAction a{"move-base", {"current", target_name}, lazy.trajectory.duration(), lazy.effort, lazy.path, lazy.trajectory, {}, Isometry::Identity()};
    best.actions.push_back(std::move(a));
    best.end = s;
    best.end.q = lazy.path.back();
    best.node = add_node("at " + target_name, cost_so_far + best.cost, parent, "move-base");
    incumbent_ = std::min(incumbent_, cost_so_far + best.cost);
    return best;
  }
  // The detour, with full collision checking. In effort mode one that cannot
  // beat c* is not wanted (the baseline needs to know whether one exists).
  auto full = query(*m, motion::Group::kBase, s.q, target, CheckMode::kAll, 0.0, -1.0,
                    opt_.mode == Mode::kBlockedOnly ? kInf : incumbent_ - cost_so_far);
  if (full.exact()) {
    best.cost = full.effort;
    SolvedAction a{"move-base", {"current", target_name}, full.trajectory.duration(), full.effort, full.path, full.trajectory, {}, Isometry::Identity()};
    best.actions.push_back(std::move(a));
    best.end = s;
    best.end.q = full.path.back();
    best.node = add_node("at " + target_name + " (detour)", cost_so_far + best.cost, parent, "move-base");
    incumbent_ = std::min(incumbent_, cost_so_far + best.cost);
  } else if (full.status == motion::MotionStatus::kTooLong) {
    trace("depth %d: prune the detour (every path is too long to beat c* %.2f)", depth, incumbent_);
    ++sol_.stats.branches_pruned;
  } else {
    failures_.push_back("no detour to " + target_name + " (" + motion::to_string(full.status) + ")");
  }
  // Manipulation branches: in effort mode always (the paper's point), in the
  // baseline only when the detour failed.
  if (opt_.mode == Mode::kBlockedOnly && full.exact()) return best;
  if (depth >= opt_.max_relocations) return best;
  // The first object along the path that can be relocated; each of its
  // placements is a branch, most promising first (its cost plus the straight
  // line on to the target).
  std::vector<Branch> moves;
  for (const auto& contact : lazy.blocking) {
    // Before sampling anything: relocating it costs at least a grasp and a
    // release, and a drive that passes within reach of it (1.1 m) on the way.
    const Eigen::Vector2d a = s.q.head<2>(), o = s.poses.at(contact.object).translation().head<2>(), t = target.head<2>();
    double bound = effort_->action(motion::DiscreteAction::kGrasp) + effort_->action(motion::DiscreteAction::kRelease);
    if (opt_.effort == "time") {
      const double via = (o - a).norm() + (t - o).norm() - 2.0 * kPickRadius;
      bound += std::max(base_bound(s.q, target), via / limits_.base_linear_velocity);
    }
    if (cost_so_far + bound >= incumbent_) {
      trace("depth %d: prune relocating %s before sampling (%.2f + bound %.2f >= c* %.2f)", depth, contact.object.c_str(),
            cost_so_far, bound, incumbent_);
      ++sol_.stats.branches_pruned;
      continue;
    }
    moves = relocate(s, contact.object, lazy.path, parent, target, cost_so_far);
    if (!moves.empty()) break;
  }
  std::sort(moves.begin(), moves.end(), [&](const Branch& a, const Branch& b) {
    return a.cost + base_bound(a.end.q, target) < b.cost + base_bound(b.end.q, target);
  });
  for (Branch& moved : moves) {
    if (cost_so_far + moved.cost + effort_bound(moved.end.q, target) >= incumbent_) {
      trace("depth %d: prune relocation (%.2f + %.2f + bound %.2f >= c* %.2f)", depth, cost_so_far, moved.cost,
            effort_bound(moved.end.q, target), incumbent_);
      ++sol_.stats.branches_pruned;
      continue;
    }
    Branch rest = refine_move(moved.end, target, depth + 1, cost_so_far + moved.cost, moved.node, target_name);
    trace("depth %d: relocation %.2f then the rest %.2f (c* %.2f)", depth, moved.cost, rest.cost, incumbent_);
    if (rest.cost == kInf) continue;
    const double total = moved.cost + rest.cost;
    if (total < best.cost) {
      Branch b;
      b.cost = total;
      b.actions = moved.actions;
      b.actions.insert(b.actions.end(), rest.actions.begin(), rest.actions.end());
      b.end = rest.end;
      b.moved = moved.moved;
      b.moved.insert(b.moved.end(), rest.moved.begin(), rest.moved.end());
      b.node = rest.node;
      best = std::move(b);
    }
  }
  return best;
}

// TP(v, s) for an occluding object at the current base pose: pick it and place
// it elsewhere on its surface, away from the arm's lazy path to the target.
Branch Engine::clear_on_surface(const State& s, const std::string& blocker, const std::string& target,
                                const std::vector<Eigen::VectorXd>& arm_path, int parent,
                                std::vector<std::string>* approach_blocked_by) {
  Branch best;
  const io::SceneObject* so = sc_.scene.find_object(blocker);
  if (!so || !so->graspable) {
    failures_.push_back(blocker + ": occludes " + target + " but is not graspable");
    return best;
  }
  const Isometry pose = s.poses.at(blocker);
  const io::Surface* surface = nullptr;
  for (const auto& sf : sc_.scene.surfaces) {
    const Eigen::Vector3d p = pose.translation();
    if (p.x() >= sf.x_min && p.x() <= sf.x_max && p.y() >= sf.y_min && p.y() <= sf.y_max &&
        std::fabs(p.z() - so->shape.half_extents().z() - sf.z) < 0.02) {
      surface = &sf;
    }
  }
  if (!surface) {
    failures_.push_back(blocker + ": not standing on a surface of the scene");
    return best;
  }
  robot::GraspOptions go;
  go.top = so->shape.type != geometry::Shape::Type::kCylinder;  // cans and cups: side grasps
  std::vector<Isometry> grasps;
  try {
    grasps = robot::grasps_for(so->shape, go);
  } catch (const std::exception& e) {
    failures_.push_back(blocker + ": " + e.what());
    return best;
  }
  auto rm = motion_for(s);
  // Pick from here: an IK answer for a grasp whose arm pose is collision free
  // apart from the fingers touching the blocker.
  motion::RobotMotion without(sc_.model, sc_.groups, rm->world(), limits_);
  without.world().remove_object(blocker);
  Eigen::VectorXd pick_q;
  int grasp = -1;
  // The arm must also get there: an IK answer in an awkward posture may have
  // no collision-free approach, and every placement would then fail alike.
  std::optional<Eigen::VectorXd> first_ik;
  std::optional<std::pair<Eigen::VectorXd, int>> fallback;
  std::optional<motion::RobotMotionResult> pick_approach;  // the refinements' arm motion out to the pick
  // Each grasp gets a few IK answers: the first from the current arm, the
  // others from random ones, which end in other postures (elbow up or down,
  // wrist flipped). In clutter the first posture often sweeps through a
  // neighbour while another clears it.
  constexpr int kPosturesPerGrasp = 3;
  robot::IkOptions again;
  again.restarts = 3;
  const std::vector<int> arm_qi = robot::arm_q_indices(*sc_.model, sc_.groups);
  const Eigen::VectorXd lo = sc_.model->lower_limits(), hi = sc_.model->upper_limits();
  for (std::size_t gk = 0; gk < kPosturesPerGrasp * grasps.size() && grasp < 0; ++gk) {
    const std::size_t g = gk % grasps.size();
    Eigen::VectorXd seed = s.q;
    if (gk >= grasps.size()) {
      for (int i : arm_qi) {
        seed[i] = std::uniform_real_distribution<double>(std::isfinite(lo[i]) ? lo[i] : -M_PI,
                                                         std::isfinite(hi[i]) ? hi[i] : M_PI)(rng_);
      }
    }
    auto ik = robot::solve_ik(*sc_.model, sc_.groups, pose * grasps[g], seed, rng_,
                              gk < grasps.size() ? robot::IkOptions{} : again);
    if (!ik || !without.valid(*ik, CheckMode::kStaticOnly)) continue;
    if (!first_ik) first_ik = ik;
    if (!without.valid(*ik, CheckMode::kAll)) {
      // The grasp pose itself touches another movable: clearing that one first may open it.
      if (approach_blocked_by) {
        robot::KinematicsData data = sc_.model->make_data();
        robot::forward_kinematics(*sc_.model, *ik, data);
        for (const auto& o : without.world().touching_movables(data.link_poses)) approach_blocked_by->push_back(o);
      }
      continue;
    }
    if (!fallback) fallback = std::make_pair(*ik, static_cast<int>(g));
    std::string why;
    if (out_of_budget(why)) break;
    // A short look only: the fallback below keeps the full budget for the refinement.
    auto approach =
        query(without, motion::Group::kArm, s.q, without.extract(motion::Group::kArm, *ik), CheckMode::kAll, 0.0,
              kShortLook * opt_.query_time);
    if (approach.exact()) pick_q = *ik, grasp = static_cast<int>(g), pick_approach = approach;
  }
  // None with an approach found in time: the first collision-free one still
  // gets its chance in the refinement (with the planner's full budget).
  if (grasp < 0 && fallback) pick_q = fallback->first, grasp = fallback->second;
  if (grasp < 0) {
    // Tell the caller what stands in the way of the approach: an occluder of
    // the occluder, to be cleared first.
    if (first_ik && approach_blocked_by) {
      auto lazy = query(without, motion::Group::kArm, s.q, without.extract(motion::Group::kArm, *first_ik), CheckMode::kStaticOnly);
      if (lazy.exact()) {
        for (const auto& c : lazy.blocking) approach_blocked_by->push_back(c.object);
      }

    }
    failures_.push_back(blocker + ": no collision-free grasp from this base pose" + std::string(first_ik ? "" : " (no IK answer clear of the static objects)"));
    return best;
  }
  // Tool positions along the lazy arm path: the volume to keep clear.
  std::vector<Eigen::Vector3d> swept;
  {
    robot::KinematicsData data = sc_.model->make_data();
    for (const auto& qa : arm_path) {
      robot::forward_kinematics(*sc_.model, qa, data);
      swept.push_back(data.link_poses[sc_.groups.tool_link].translation());
    }
  }
  const double radius = so->shape.half_extents().head<2>().norm();
  const double reach = robot::arm_reach(*sc_.model, sc_.groups);
  Eigen::Vector3d shoulder;
  {
    robot::KinematicsData data = sc_.model->make_data();
    robot::forward_kinematics(*sc_.model, s.q, data);
    shoulder = data.link_poses[sc_.model->joints()[sc_.groups.arm_joints.front()].parent_link].translation();
  }
  // Places are drawn from the part of the surface the arm can reach from
  // here (the box round the reach's circle at the grasp's height): on a long
  // table most of a uniform draw over the whole top lies out of reach, and a
  // crowded one then ran out of attempts before finding a free place.
  // The reach test below is on the tool, a fixed offset from the object's
  // centre (the place keeps the object's orientation): the box follows it.
  const Eigen::Vector3d grasp_offset = pose.linear() * grasps[grasp].translation();
  const double grasp_dz = pose.translation().z() + grasp_offset.z() - shoulder.z();
  const double horizontal = std::sqrt(std::max(0.0, reach * reach - grasp_dz * grasp_dz));
  const Eigen::Vector2d centre = shoulder.head<2>() - grasp_offset.head<2>();
  const double px_min = std::max(surface->x_min + radius, centre.x() - horizontal),
               px_max = std::min(surface->x_max - radius, centre.x() + horizontal);
  const double py_min = std::max(surface->y_min + radius, centre.y() - horizontal),
               py_max = std::min(surface->y_max - radius, centre.y() + horizontal);
  if (!(px_min < px_max && py_min < py_max)) {
    failures_.push_back(blocker + ": no part of " + surface->name + " within the arm's reach from this base pose");
    return best;
  }
  std::uniform_real_distribution<double> ux(px_min, px_max), uy(py_min, py_max);
  // Placements whose refinement fails (the arm finds no way there in time)
  // are replaced by others, up to three times as many as wanted.
  int found = 0, refined = 0;
  std::vector<SharedMotion> shared;  // the arm out to the pick: the same for every place
  if (pick_approach) {
    shared.push_back({motion::Group::kArm, s.q, rm->extract(motion::Group::kArm, pick_q), true, false, *pick_approach});
  }
  for (int attempt = 0; attempt < 120 && refined < opt_.placements_per_object && found < 3 * opt_.placements_per_object;
       ++attempt) {
    std::string why;
    if (out_of_budget(why)) break;
    Isometry place = pose;
    place.translation().x() = ux(rng_);
    place.translation().y() = uy(rng_);
    const Eigen::Vector3d c = place.translation();
    if (c.x() - radius < surface->x_min || c.x() + radius > surface->x_max || c.y() - radius < surface->y_min ||
        c.y() + radius > surface->y_max) {
      continue;
    }
    bool near = false;
    for (const auto& t : swept) near = near || (t.head<2>() - c.head<2>()).norm() < radius + 0.12;
    near = near || (s.poses.at(target).translation().head<2>() - c.head<2>()).norm() < radius + 0.15;
    if (near) continue;
    State s2 = s;
    s2.poses[blocker] = place;
    auto m2 = motion_for(s2);
    if (!m2->world().objects_touching(blocker).empty()) {
      // Resting on the surface touches it; only other movables and walls count.
      bool bad = false;
      for (const auto& o : m2->world().objects_touching(blocker)) bad = bad || o != surface->object;
      if (bad) continue;
    }
    // Out of reach from here, or hard to reach: cheaper to draw another place
    // than to restart IK many times (places are plenty, the reach is not).
    if (((place * grasps[grasp]).translation() - shoulder).norm() > reach) continue;
    robot::IkOptions few;
    few.restarts = 4;
    auto ik = robot::solve_ik(*sc_.model, sc_.groups, place * grasps[grasp], pick_q, rng_, few);
    if (!ik) continue;
    motion::RobotMotion w2(sc_.model, sc_.groups, m2->world(), limits_);
    w2.world().remove_object(blocker);
    if (!w2.valid(*ik, CheckMode::kAll)) continue;
    {
      // Nor where the whole arm passes on that path, not just the tool: the
      // elbow sweeps wider, and an occluder put there blocks it again. Only
      // the blocker counts here (the others were in the way already).
      motion::RobotMotion only(sc_.model, sc_.groups, geometry::CollisionWorld{}, limits_);
      only.world().add_object(blocker, so->shape, place, true);
      if (!only.movables_along(arm_path).empty()) continue;
    }
    ++found;
    const std::string problem = relocation_problem(blocker, {{"bp-cur", s.q}}, "bp-cur", "bp-cur");
    const auto plan = task_plan(problem);
    if (plan.empty()) continue;
    auto rm2 = motion_for(s);
    Branch b;
    Eigen::VectorXd q = s.q;
    if (!refine_plan(plan, {{"bp-cur", s.q}}, pick_q, *ik, blocker, *rm2, q, b, &shared)) continue;
    b.end = s;
    b.end.q = q;
    b.end.poses[blocker] = rm2->world().pose(blocker);
    b.moved.push_back(blocker);
    b.node = add_node("cleared " + blocker, b.cost, parent, "relocate(" + blocker + ")");
    ++refined;
    if (b.cost < best.cost) best = std::move(b);
  }
  if (found == 0) failures_.push_back(blocker + ": no free, reachable place on " + surface->name);
  return best;
}

// From the base pose the drive in `total` reached: clear what occludes the
// arm's lazy path to `cand`'s grasp of the target, occluder after occluder,
// then grasp it, all appended to `total`. False when the grasp is not reached.
bool Engine::grasp_from(const std::string& target, const robot::BaseSample& cand, Branch& total) {
  State s = total.end;
  int node = total.node;
  bool ok = true;
  std::vector<Eigen::VectorXd> kept;  // the lazy arm path that the clearing so far made room along
  for (int depth = 0; ok; ++depth) {
    Eigen::VectorXd grasp_q = cand.q;
    grasp_q.head<3>() = s.q.head<3>();
    auto m = motion_for(s);
    motion::RobotMotion without(sc_.model, sc_.groups, m->world(), limits_);
    without.world().remove_object(target);
    // After a clearing, the same lazy path: its placements kept clear of
    // it, and a fresh one (another random tree) may run through them.
    motion::RobotMotionResult lazy;
    if (!kept.empty() && (kept.front() - s.q).norm() < 1e-9) {
      lazy.status = motion::MotionStatus::kExact;
      lazy.path = kept;
      lazy.blocking = without.movables_along(kept);
    } else {
      lazy = query(without, motion::Group::kArm, s.q, without.extract(motion::Group::kArm, grasp_q),
                   CheckMode::kStaticOnly);
    }
    if (lazy.exact()) kept = lazy.path;
    if (!lazy.exact()) {
      failures_.push_back("no arm path to the grasp of " + target + " even ignoring movables");
      ok = false;
      break;
    }
    auto full = query(without, motion::Group::kArm, s.q, without.extract(motion::Group::kArm, grasp_q), CheckMode::kAll);
    double direct = full.exact() ? full.effort : kInf;
    Branch cleared;
    if (!lazy.blocking.empty() && depth < opt_.max_relocations &&
        (opt_.mode == Mode::kEffort || !full.exact())) {
      // The first occluder that can be moved: one deeper in may only be
      // graspable once those in front of it are gone.
      // An occluder whose own approach is blocked puts its blockers on the
      // list: they are cleared first (objects deeper in are reached later).
      std::vector<std::string> candidates;
      for (const auto& contact : lazy.blocking) candidates.push_back(contact.object);
      for (std::size_t c = 0; c < candidates.size() && c < 8; ++c) {
        std::vector<std::string> behind;
        cleared = clear_on_surface(s, candidates[c], target, lazy.path, node, &behind);
        if (cleared.cost < kInf) break;
        for (const auto& o : behind) {
          if (o != target && std::find(candidates.begin(), candidates.end(), o) == candidates.end()) candidates.push_back(o);
        }
      }
    }
    if (direct <= cleared.cost || cleared.cost == kInf) {
      if (direct == kInf) {
        failures_.push_back("the arm cannot reach " + target + " past " +
                            (lazy.blocking.empty() ? std::string("the obstacles") : lazy.blocking.front().object));
        ok = false;
        break;
      }
      SolvedAction arm{"move-arm", {"tucked", "extended"}, full.trajectory.duration(), full.effort, full.path, full.trajectory, {}, Isometry::Identity()};
      SolvedAction pick;
      pick.name = "pick";
      pick.args = {target};
      pick.object = target;
      pick.duration = sc_.scene.durations.grasp;
      pick.effort = effort_->action(motion::DiscreteAction::kGrasp);
      total.cost += arm.effort + pick.effort;
      total.actions.push_back(std::move(arm));
      total.actions.push_back(std::move(pick));
      node = add_node("holding " + target, total.cost, node, "pick(" + target + ")");
      total.node = node;
      break;
    }
    total.cost += cleared.cost;
    total.actions.insert(total.actions.end(), cleared.actions.begin(), cleared.actions.end());
    total.moved.insert(total.moved.end(), cleared.moved.begin(), cleared.moved.end());
    s = cleared.end;
    node = cleared.node;
  }
  return ok;
}

// Goal (holding TARGET): drive to a base pose from which a grasp of the target
// is reachable (Traverse over the base motion), clear what occludes the arm's
// lazy path to the grasp, then grasp.
Solution Engine::run_fetch(const std::string& target, Clock::time_point t0) {
  auto finish = [&](Status st, const std::string& msg) {
    sol_.status = st;
    if (!msg.empty()) {
      sol_.message = msg + ". Tried: ";
      for (std::size_t i = 0; i < failures_.size(); ++i) sol_.message += (i ? "; " : "") + failures_[i];
    }
    sol_.stats.total_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    sol_.stats.ktree_nodes = static_cast<int>(sol_.ktree.size());
    return sol_;
  };
  const io::SceneObject* to = sc_.scene.find_object(target);
  if (!to || !to->graspable) return finish(Status::kUnsolvable, "'" + target + "' is not a graspable object of the scene");
  robot::GraspOptions go;
  go.top = to->shape.type != geometry::Shape::Type::kCylinder;
  std::vector<Isometry> grasps;
  try {
    grasps = robot::grasps_for(to->shape, go);
  } catch (const std::exception& e) {
    return finish(Status::kUnsolvable, target + ": " + e.what());
  }
  // Base poses from which a grasp is reachable when movables are ignored (lazy):
  // occluders are what the branches below deal with.
  geometry::CollisionWorld statics = sc_.world;
  for (const auto& [name, pose] : start_.poses) {
    if (name != target) statics.remove_object(name);
  }
  const int root = add_node("start", 0.0, -1, "");
  Branch best;
  // Rounds of four base poses each, until one of them leads to a grasp: in
  // clutter whether the occluders can be cleared from a base depends on it
  // (which grasps and postures reach them, which free places are in reach),
  // and a budget left unused proves nothing.
  constexpr int kFetchRounds = 4;
  bool any_sampled = false;
  for (int round = 0; round < kFetchRounds && best.cost == kInf; ++round) {
    std::string budget_why;
    if (out_of_budget(budget_why)) break;
    auto bases = robot::sample_base_poses(*sc_.model, sc_.groups, statics, target, start_.poses.at(target), grasps,
                                          start_.q, rng_, 4, 2400, 0.45, kPickRadius, &deadline_);
    if (bases.empty()) {
      // Sampling found none this round: the next round draws again. After
      // the last, still a sampling failure, not a proof (the message says so).
      std::string why;
      if (out_of_budget(why)) return finish(Status::kLimitReached, "no base pose reaches a grasp of " + target + " yet: " + why);
      failures_.push_back("round " + std::to_string(round + 1) + ": no base pose sampled reaches a grasp of " + target);
      if (round + 1 < kFetchRounds || any_sampled) continue;
      return finish(Status::kUnsolvable, "no base pose reaches a grasp of " + target + " (none sampled in " +
                                             std::to_string(kFetchRounds) + " rounds)");
    }
    any_sampled = true;
    if (round > 0) trace("fetch round %d: %zu more base poses for %s", round + 1, bases.size(), target.c_str());
    std::sort(bases.begin(), bases.end(), [&](const robot::BaseSample& a, const robot::BaseSample& b) {
      return base_bound(start_.q, a.q) < base_bound(start_.q, b.q);
    });
    for (const auto& cand : bases) {
      std::string why;
      if (out_of_budget(why)) break;
      if (best.cost < kInf && effort_bound(start_.q, cand.q) >= best.cost) {
        ++sol_.stats.branches_pruned;
        continue;
      }
      incumbent_ = best.cost;
      Branch drive = refine_move(start_, cand.q.head<3>(), 0, 0.0, root, "grasp pose of " + target);
      if (drive.cost == kInf) continue;
      if (grasp_from(target, cand, drive) && drive.cost < best.cost) best = std::move(drive);
    }
  }
  if (best.cost == kInf) {
    std::string why;
    return finish(out_of_budget(why) ? Status::kLimitReached : Status::kUnsolvable, "no way to grasp " + target);
  }
  sol_.actions = best.actions;
  sol_.moved_objects = best.moved;
  sol_.total_effort = best.cost;
  for (int n = best.node; n >= 0;) {
    sol_.ktree[n].on_solution = true;
    n = sol_.ktree[n].parents.empty() ? -1 : sol_.ktree[n].parents.front();
  }
  return finish(Status::kSolved, "");
}

Solution Engine::run_goal(Clock::time_point t0) {
  {
    // A goal that is not even a balanced s-expression is bad input, not an unsolvable task.
    int depth = 0;
    bool bad = sc_.scene.task.goal.find('(') == std::string::npos;
    for (char c : sc_.scene.task.goal) {
      depth += c == '(' ? 1 : c == ')' ? -1 : 0;
      bad = bad || depth < 0;
    }
    if (bad || depth != 0) {
      throw std::invalid_argument(sc_.scene.file + ": task.goal: unbalanced parentheses in the goal '" +
                                  sc_.scene.task.goal + "'");
    }
  }
  // The goal: a conjunction of (robot-at LOCATION) for now.
  std::string goal = sc_.scene.task.goal;
  {
    const std::string hk = "(holding ";
    const auto h = goal.find(hk);
    if (h != std::string::npos) {
      const auto e = goal.find(')', h);
      return run_fetch(goal.substr(h + hk.size(), e - h - hk.size()), t0);
    }
  }
  const std::string key = "(robot-at ";
  const auto at = goal.find(key);
  const auto close = at == std::string::npos ? std::string::npos : goal.find(')', at);
  if (at == std::string::npos || close == std::string::npos) {
    sol_.status = Status::kUnsolvable;
    sol_.message = "only goals of the form (robot-at LOCATION) or (holding OBJECT) are supported yet; got " + goal;
    return sol_;
  }
  const std::string loc = goal.substr(at + key.size(), close - at - key.size());
  const io::Location* target_loc = nullptr;
  for (const auto& l : sc_.scene.locations) {
    if (l.name == loc) target_loc = &l;
  }
  if (!target_loc || !target_loc->base) {
    sol_.status = Status::kUnsolvable;
    sol_.message = "goal location '" + loc + "' is not a location with a base pose in the scene";
    return sol_;
  }
  // TP(s0, sG): the symbolic plan of the root.
  std::ostringstream pr;
  pr << "(define (problem root) (:domain " << domain_.name << ")\n(:objects start " << loc
     << " - base-pose)\n(:init (robot-at start) (arm-at tucked) (hand-empty)"
     << " (= (drive-cost start " << loc << ") 1) (= (drive-cost " << loc << " start) 1) (= (drive-cost start start) 0) (= (drive-cost "
     << loc << " " << loc << ") 0) (= (arm-cost tucked extended) 1) (= (arm-cost extended tucked) 1) (= (arm-cost tucked tucked) 0)"
     << " (= (arm-cost extended extended) 0))\n(:goal " << goal << ")\n(:metric minimize (total-cost)))";
  std::vector<std::pair<std::string, std::vector<std::string>>> plan;
  try {
    plan = task_plan(pr.str());
  } catch (const pddl::ParseError& e) {
    // Bad input, not an unsolvable task: the caller reports it as such.
    throw std::invalid_argument(sc_.scene.file + ": task.goal: the goal cannot be read: " + e.what());
  }
  if (plan.empty()) {
    std::string why;
    if (out_of_budget(why)) {
      sol_.status = Status::kLimitReached;
      sol_.message = "no plan for the goal " + goal + ": " + why;
    } else {
      sol_.status = Status::kUnsolvable;
      sol_.message = "the task planner found no plan for the goal " + goal;
    }
    return sol_;
  }
  const int root = add_node("start", 0.0, -1, "");
  State s = start_;
  double total = 0.0;
  int node = root;
  for (const auto& [name, args] : plan) {
    if (name != "move-base") continue;  // the arm is tucked at the start and the goal
    Eigen::VectorXd target(3);
    target << target_loc->base->x, target_loc->base->y, target_loc->base->yaw;
    incumbent_ = kInf;
    Branch b = refine_move(s, target, 0, 0.0, node, args[1]);
    if (b.cost == kInf) {
      std::string why;
      sol_.status = out_of_budget(why) ? Status::kLimitReached : Status::kUnsolvable;
      sol_.message = "no refinement of move-base to " + args[1] + ". Tried: ";
      for (std::size_t i = 0; i < failures_.size(); ++i) sol_.message += (i ? "; " : "") + failures_[i];
      sol_.stats.total_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
      sol_.stats.ktree_nodes = static_cast<int>(sol_.ktree.size());
      return sol_;
    }
    total += b.cost;
    for (auto& a : b.actions) sol_.actions.push_back(std::move(a));
    sol_.moved_objects.insert(sol_.moved_objects.end(), b.moved.begin(), b.moved.end());
    for (int n = b.node; n >= 0;) {
      sol_.ktree[n].on_solution = true;
      n = sol_.ktree[n].parents.empty() ? -1 : sol_.ktree[n].parents.front();
    }
    s = b.end;
    node = b.node;
  }
  sol_.status = Status::kSolved;
  sol_.total_effort = total;
  sol_.stats.total_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  sol_.stats.ktree_nodes = static_cast<int>(sol_.ktree.size());
  return sol_;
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

// The gripper holds an object at the start (Figure 1 of the paper, "gripper not
// empty", or a replan while carrying): put it down upright beside the robot
// (the free floor, or a surface where the spot is over one), moving the arm
// only, then tuck the arm; where none of those is in the arm's reach,
// carry_and_put_down drives it elsewhere.
Branch Engine::put_down(const State& s) {
  Branch best;
  const std::string obj = s.held;
  const io::SceneObject* so = sc_.scene.find_object(obj);
  robot::KinematicsData data = sc_.model->make_data();
  robot::forward_kinematics(*sc_.model, s.q, data);
  const Isometry tool = data.link_poses[sc_.groups.tool_link];
  const Isometry held = s.poses.at(obj);
  const Isometry obj_in_tool = tool.inverse() * held;
  const double half_z = so->shape.half_extents().z();
  std::uniform_real_distribution<double> ur(0.35, 0.95), uang(-M_PI / 2, M_PI / 2), uyaw(-M_PI, M_PI);
  const double heading = s.q[2];
  // First the arm postures of the replaced plan's releases of this object
  // (SolverOptions::placement_hints), here where the robot stands: in the same
  // grasp they hold it at the floor beside the robot, where sampled places
  // with any yaw are mostly out of the arm's reach.
  std::vector<std::pair<Isometry, Eigen::VectorXd>> postures;
  if (auto h = opt_.placement_hints.find(obj); h != opt_.placement_hints.end()) {
    const std::vector<int> arm = robot::arm_q_indices(*sc_.model, sc_.groups);
    const robot::Joint& first = sc_.model->joints()[sc_.groups.arm_joints.front()];
    for (const PlacementHint& ph : h->second) {
      if (ph.robot.size() != s.q.size() || arm.empty()) continue;
      // The same posture swung round the first arm joint (a vertical axis
      // keeps the object upright, the check below says whether it is): spots
      // all round the robot at the same reach.
      for (int k = 0; k < 8; ++k) {
        Eigen::VectorXd q = s.q;
        for (int i : arm) q[i] = ph.robot[i];
        q[arm.front()] = std::remainder(ph.robot[arm.front()] + k * M_PI / 4, 2.0 * M_PI);
        if (q[arm.front()] < first.lower[0] || q[arm.front()] > first.upper[0]) continue;
        robot::forward_kinematics(*sc_.model, q, data);
        const Isometry at = data.link_poses[sc_.groups.tool_link] * obj_in_tool;
        if (at.linear()(2, 2) > 0.999 && std::abs(at.translation().z() - half_z) < 0.02) postures.emplace_back(at, q);
      }
    }
  }
  int tried = 0, no_ik = 0, in_collision = 0, no_motion = 0, found = 0;
  std::string last_motion;
  for (int attempt = 0; attempt < 300 && found < opt_.placements_per_object && tried < 3 * opt_.placements_per_object;
       ++attempt) {
    std::string why;
    if (out_of_budget(why)) break;
    const bool posed = attempt < static_cast<int>(postures.size());
    const double r = ur(rng_), a = heading + uang(rng_);
    Isometry place = Isometry::Identity();
    // Upright (objects stand on their z axis), any yaw; the grasp stays as it is.
    place.linear() = Eigen::AngleAxisd(uyaw(rng_), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    place.translation() << s.q[0] + r * std::cos(a), s.q[1] + r * std::sin(a), half_z;
    // On a surface when the spot is over one (a small object may be out of the
    // arm's reach on the floor but not on a table), else on the floor.
    std::string on = "floor";
    for (const auto& sf : sc_.scene.surfaces) {
      const Eigen::Vector3d c = place.translation();
      const double m = so->shape.half_extents().head<2>().norm();
      if (c.x() - m >= sf.x_min && c.x() + m <= sf.x_max && c.y() - m >= sf.y_min && c.y() + m <= sf.y_max &&
          sf.z + half_z + 1e-3 > place.translation().z()) {
        place.translation().z() = sf.z + half_z + 1e-3;
        on = sf.name;
      }
    }
    if (posed) place = postures[static_cast<std::size_t>(attempt)].first;
    if (!in_workspace(place.translation(), 0.0)) {
      continue;
    }
    const auto ik = posed ? std::optional<Eigen::VectorXd>(postures[static_cast<std::size_t>(attempt)].second)
                          : robot::solve_ik(*sc_.model, sc_.groups, place * obj_in_tool.inverse(), s.q, rng_);
    if (!ik) {
      ++no_ik;
      continue;
    }
    auto rm = motion_for(s);
    if (!rm->valid(*ik, CheckMode::kAll)) {
      ++in_collision;
      continue;
    }
    ++tried;
    Branch b;
    b.cost = 0.0;
    b.end = s;
    if (!place_held(*rm, obj, s.q, *ik, posed ? "floor" : on, b, why)) {
      ++no_motion;
      last_motion = why;
      continue;
    }
    ++found;
    if (b.cost < best.cost) best = std::move(b);
  }
  if (best.cost == kInf) {
    std::string why;
    if (!out_of_budget(why)) best = carry_and_put_down(s, obj_in_tool);
    if (best.cost == kInf) {
      failures_.push_back("no place beside the robot to put " + obj + " down (" + std::to_string(no_ik) +
                          " out of the arm's reach, " + std::to_string(in_collision) + " in collision, " +
                          std::to_string(no_motion) + " with no arm motion there or back" +
                          (last_motion.empty() ? "" : ", last " + last_motion) + ")");
    }
  }
  return best;
}

bool Engine::place_held(motion::RobotMotion& rm, const std::string& obj, const Eigen::VectorXd& q,
                        const Eigen::VectorXd& place_q, const std::string& on, Branch& b, std::string& why) {
  const io::SceneObject* so = sc_.scene.find_object(obj);
  auto to_place = query(rm, motion::Group::kArm, q, rm.extract(motion::Group::kArm, place_q), CheckMode::kAll,
                        so ? so->mass : 0.0);
  if (!to_place.exact()) {
    why = "there: " + motion::to_string(to_place.status);
    return false;
  }
  b.cost += to_place.effort;
  b.actions.push_back({"move-arm", {"current", "extended"}, to_place.trajectory.duration(), to_place.effort, to_place.path,
                       to_place.trajectory, {}, Isometry::Identity()});
  robot::KinematicsData data = sc_.model->make_data();
  robot::forward_kinematics(*sc_.model, to_place.path.back(), data);
  rm.world().detach(obj, data.link_poses);
  SolvedAction rel;
  rel.name = "place";
  rel.args = {obj, on, "current"};
  rel.object = obj;
  rel.object_pose = rm.world().pose(obj);
  rel.duration = sc_.scene.durations.release;
  rel.effort = effort_->action(motion::DiscreteAction::kRelease);
  b.cost += rel.effort;
  b.actions.push_back(rel);
  // The retreat starts with the fingers around the object: it may touch it.
  motion::RobotMotion without(sc_.model, sc_.groups, rm.world(), limits_);
  without.world().remove_object(obj);
  Eigen::VectorXd goal_q = tucked_;
  goal_q.head<3>() = q.head<3>();
  auto back = query(without, motion::Group::kArm, to_place.path.back(), without.extract(motion::Group::kArm, goal_q),
                    CheckMode::kAll);
  if (!back.exact()) {
    why = "back: " + motion::to_string(back.status);
    return false;
  }
  b.cost += back.effort;
  b.actions.push_back({"move-arm", {"extended", "tucked"}, back.trajectory.duration(), back.effort, back.path, back.trajectory,
                       {}, Isometry::Identity()});
  b.end.held.clear();
  b.end.q = back.path.back();
  b.end.poses[obj] = rel.object_pose;
  b.moved.push_back(obj);
  return true;
}

// put_down's fallback, where nothing beside the robot is in the arm's reach
// (it holds the object mid-drive, away from the surfaces): places on the
// scene's surfaces and on the floor round the robot, each with a stance that
// holds it in the same grasp; the robot drives there carrying it, places it
// and tucks. The nearest stances are refined; the cheapest plan wins.
Branch Engine::carry_and_put_down(const State& s, const Isometry& obj_in_tool) {
  Branch best;
  const std::string obj = s.held;
  const io::SceneObject* so = sc_.scene.find_object(obj);
  const double half_z = so->shape.half_extents().z();
  const double margin = so->shape.half_extents().head<2>().norm();
  const Isometry grasp = obj_in_tool.inverse();  // the tool in the object's frame
  std::uniform_real_distribution<double> u01(0.0, 1.0), ur(0.6, 2.5), uang(-M_PI, M_PI);
  auto carrying = motion_for(s);
  struct Stance {
    Isometry place;
    robot::BaseSample base;
    std::string on;  // the surface's name, or "floor"
  };
  std::vector<Stance> stances;
  int sampled = 0, no_stance = 0;
  for (int attempt = 0; attempt < 120 && stances.size() < 6; ++attempt) {
    std::string why;
    if (out_of_budget(why)) break;
    Isometry place = Isometry::Identity();
    place.linear() = Eigen::AngleAxisd(uang(rng_), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    std::string on = "floor";
    // Every other try on a surface (the object stood on one before), else the floor.
    const std::size_t n_surfaces = sc_.scene.surfaces.size();
    if (n_surfaces > 0 && attempt % 2 == 0) {
      const auto& sf = sc_.scene.surfaces[static_cast<std::size_t>(attempt / 2) % n_surfaces];
      on = sf.name;
      if (sf.x_max - sf.x_min <= 2 * margin || sf.y_max - sf.y_min <= 2 * margin) continue;
      place.translation() << sf.x_min + margin + u01(rng_) * (sf.x_max - sf.x_min - 2 * margin),
          sf.y_min + margin + u01(rng_) * (sf.y_max - sf.y_min - 2 * margin), sf.z + half_z + 1e-3;
    } else {
      const double r = ur(rng_), a = uang(rng_);
      place.translation() << s.q[0] + r * std::cos(a), s.q[1] + r * std::sin(a), half_z;
    }
    if (!in_workspace(place.translation(), 0.3)) {
      continue;
    }
    State s2 = s;
    s2.held.clear();
    s2.poses[obj] = place;
    auto m2 = motion_for(s2);
    if (!m2->world().objects_touching(obj).empty()) continue;
    ++sampled;
    auto found = robot::sample_base_poses(*sc_.model, sc_.groups, m2->world(), obj, place, {grasp}, s.q, rng_, 1, 40, 0.45,
                                          kPickRadius, &deadline_);
    if (found.empty()) {
      ++no_stance;
      continue;
    }
    // The robot arrives carrying the object with the arm as it is now.
    Eigen::VectorXd there = s.q;
    there.head<3>() = found.front().q.head<3>();
    if (!carrying->valid(there, CheckMode::kAll)) {
      ++no_stance;
      continue;
    }
    stances.push_back({place, found.front(), on});
  }
  std::sort(stances.begin(), stances.end(), [&](const Stance& a, const Stance& b) {
    return base_bound(s.q, a.base.q) < base_bound(s.q, b.base.q);
  });
  int refined = 0;
  std::string last;
  for (const Stance& st : stances) {
    if (refined >= 3 || (best.cost < kInf && effort_bound(s.q, st.base.q) >= best.cost)) break;
    std::string why;
    if (out_of_budget(why)) break;
    ++refined;
    auto rm = motion_for(s);
    auto drive = query(*rm, motion::Group::kBase, s.q, st.base.q.head<3>(), CheckMode::kAll, so->mass);
    if (!drive.exact()) {
      last = "no drive there carrying it (" + motion::to_string(drive.status) + ")";
      continue;
    }
    Branch b;
    b.cost = drive.effort;
    b.end = s;
    b.actions.push_back({"move-base", {"current", "bp-place"}, drive.trajectory.duration(), drive.effort, drive.path,
                         drive.trajectory, {}, Isometry::Identity()});
    if (!place_held(*rm, obj, drive.path.back(), st.base.q, st.on, b, why)) {
      last = "no arm motion " + why;
      continue;
    }
    trace("carrying %s to (%.2f, %.2f, %.2f) to put it down: cost %.2f", obj.c_str(), st.place.translation().x(),
          st.place.translation().y(), st.place.translation().z(), b.cost);
    if (b.cost < best.cost) best = std::move(b);
  }
  if (best.cost == kInf) {
    failures_.push_back("no place to carry " + obj + " to and put it down (" + std::to_string(sampled) + " free places, " +
                        std::to_string(no_stance) + " with no stance that holds them in the grasp" +
                        (last.empty() ? "" : ", last: " + last) + ")");
  }
  return best;
}

Solution Engine::run() {
  const auto t0 = Clock::now();
  Branch prefix;
  prefix.cost = 0.0;
  prefix.end = start_;
  if (!start_.held.empty()) {
    if (sc_.scene.task.goal.find("(holding " + start_.held + ")") != std::string::npos) {
      sol_.status = Status::kSolved;
      sol_.total_effort = 0.0;
      sol_.message = "the goal object is already in the gripper";
      add_node("start", 0.0, -1, "");
      sol_.stats.ktree_nodes = 1;
      return sol_;
    }
    prefix = put_down(start_);
  } else {
    const Eigen::VectorXd arm = start_.q - tucked_;
    bool out = false;
    for (int j : sc_.groups.arm_joints) out = out || std::fabs(arm[sc_.model->joints()[j].q_index]) > 1e-6;
    if (out) prefix = tuck(start_);
  }
  if (prefix.cost == kInf) {
    std::string why;
    sol_.status = out_of_budget(why) ? Status::kLimitReached : Status::kUnsolvable;
    sol_.message = "the robot cannot get ready from its start configuration. Tried: ";
    for (std::size_t i = 0; i < failures_.size(); ++i) sol_.message += (i ? "; " : "") + failures_[i];
    return sol_;
  }
  start_ = prefix.end;
  Solution s = run_goal(t0);
  if (!prefix.actions.empty()) {
    s.actions.insert(s.actions.begin(), prefix.actions.begin(), prefix.actions.end());
    s.moved_objects.insert(s.moved_objects.begin(), prefix.moved.begin(), prefix.moved.end());
    if (s.status == Status::kSolved) s.total_effort += prefix.cost;
  }
  return s;
}

}  // namespace

std::string to_string(Status s) {
  switch (s) {
    case Status::kSolved: return "solved";
    case Status::kUnsolvable: return "unsolvable";
    case Status::kLimitReached: return "limit reached";
  }
  return "?";
}

Solution solve(const io::LoadedScene& scene, const SolverOptions& options) {
  motion::seed_motion_planning(options.seed);
  Engine e(scene, options);
  return e.run();
}

}  // namespace ctamp::tamp
