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

struct State {
  Eigen::VectorXd q;
  std::map<std::string, Isometry> poses;  // movable objects
};

struct Branch {
  double cost = kInf;
  std::vector<SolvedAction> actions;
  State end;
  std::vector<std::string> moved;
  int node = -1;
};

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
    tucked_ = sc.q_start;
    for (int l = 0; l < sc.model->num_links(); ++l) {
      const std::string& n = sc.model->links()[l].name;
      if (n.find("finger") != std::string::npos || n.find("palm") != std::string::npos) touch_links_.push_back(l);
    }
  }

  Solution run();

 private:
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
    auto m = std::make_unique<motion::RobotMotion>(sc_.model, sc_.groups, std::move(w), limits_);
    m->set_base_bounds(sc_.scene.x_min, sc_.scene.x_max, sc_.scene.y_min, sc_.scene.y_max);
    return m;
  }

  motion::RobotMotionResult query(const motion::RobotMotion& m, motion::Group g, const Eigen::VectorXd& from,
                                  const Eigen::VectorXd& goal, CheckMode mode, double carried = 0.0) {
    ++queries_;
    ++sol_.stats.motion_queries;
    if (mode == CheckMode::kStaticOnly) ++sol_.stats.lazy_queries;
    motion::MotionQuery q;
    q.planner = opt_.planner;
    q.termination = deadline_.sub(opt_.query_time);
    const auto t0 = Clock::now();
    auto r = m.plan(g, from, goal, mode, q, *effort_, {carried});
    sol_.stats.motion_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
    sol_.stats.collision_checks += r.validity_checks;
    return r;
  }

  double base_bound(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const {
    return motion::base_motion_lower_bound(a.head<3>(), b.head<3>(),
                                           motion::TimingModel::planar_base(limits_.base_linear_velocity,
                                                                            limits_.base_linear_acceleration,
                                                                            limits_.base_angular_velocity,
                                                                            limits_.base_angular_acceleration));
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
  Branch relocate(const State& s, const std::string& object, const std::vector<Eigen::VectorXd>& lazy_path,
                  int parent);

  const io::LoadedScene& sc_;
  SolverOptions opt_;
  std::mt19937_64 rng_;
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
  const auto task = task::GroundTask::ground(domain_, p);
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

// TP(v, s) for one blocking object: pick it from a sampled base pose, carry it
// to a sampled placement away from the lazy path, place it, tuck the arm.
Branch Engine::relocate(const State& s, const std::string& object, const std::vector<Eigen::VectorXd>& lazy_path,
                        int parent) {
  Branch best;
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
  auto picks = robot::sample_base_poses(*sc_.model, sc_.groups, m->world(), object, pose, grasps, s.q, rng_, 6, 600, 0.45, 1.1);
  if (picks.empty()) {
    failures_.push_back(object + ": no collision-free base pose reaches a grasp");
    return best;
  }
  std::sort(picks.begin(), picks.end(), [&](const robot::BaseSample& a, const robot::BaseSample& b) {
    return base_bound(s.q, a.q) < base_bound(s.q, b.q);
  });
  // Samples on the far side of a wall are as good geometrically but unreachable:
  // keep those the robot can drive to now (full query), nearest first.
  robot::BaseSample pick;
  bool reachable = false;
  for (const auto& cand : picks) {
    // The sampler ignores the target itself; the base must not stand on it.
    Eigen::VectorXd tucked_here = s.q;
    tucked_here.head<3>() = cand.q.head<3>();
    if (!m->valid(tucked_here, CheckMode::kAll) || !m->valid(cand.q, CheckMode::kStaticOnly)) continue;
    auto r = query(*m, motion::Group::kBase, s.q, cand.q.head<3>(), CheckMode::kAll);
    if (r.exact()) {
      pick = cand;
      reachable = true;
      break;
    }
  }
  if (!reachable) {
    failures_.push_back(object + ": no reachable base pose to grasp it from");
    return best;
  }
  // Placements: free floor away from the swept lazy path, reachable with the same grasp.
  const double keep_out = 0.5 + so->shape.half_extents().head<2>().norm();
  // Near the object first: far placements cost more carrying than they can save.
  std::uniform_real_distribution<double> ur(0.8, 2.5), uang(-M_PI, M_PI), uyaw(-M_PI, M_PI);
  int found = 0;
  for (int attempt = 0; attempt < 80 && found < opt_.placements_per_object; ++attempt) {
    std::string why;
    if (out_of_budget(why)) break;
    Isometry place = Isometry::Identity();
    const double r = ur(rng_), ang = uang(rng_);
    place.translation() << pose.translation().x() + r * std::cos(ang), pose.translation().y() + r * std::sin(ang),
        pose.translation().z();
    if (place.translation().x() < sc_.scene.x_min + 0.3 || place.translation().x() > sc_.scene.x_max - 0.3 ||
        place.translation().y() < sc_.scene.y_min + 0.3 || place.translation().y() > sc_.scene.y_max - 0.3) {
      continue;
    }
    place.linear() = Eigen::AngleAxisd(uyaw(rng_), Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                     Eigen::AngleAxisd(0, Eigen::Vector3d::UnitX()).toRotationMatrix();
    bool near_path = false;
    for (const auto& w : lazy_path) near_path = near_path || (w.head<2>() - place.translation().head<2>()).norm() < keep_out;
    if (near_path) continue;
    State s2 = s;
    s2.poses[object] = place;
    auto m2 = motion_for(s2);
    if (!m2->world().objects_touching(object).empty()) continue;
    auto places = robot::sample_base_poses(*sc_.model, sc_.groups, m2->world(), object, place, {grasps[pick.grasp]},
                                           s.q, rng_, 1, 150, 0.45, 1.1);
    if (places.empty()) continue;
    {
      Eigen::VectorXd tucked_there = s.q;
      tucked_there.head<3>() = places.front().q.head<3>();
      if (!m2->valid(tucked_there, CheckMode::kAll)) continue;
    }
    ++found;
    const robot::BaseSample drop = places.front();
    // The symbolic part: TP(v, s) on the generated problem.
    const double arm_t = 2.0;  // symbolic estimate only; the refinement times the real motion
    std::ostringstream pr;
    pr << "(define (problem relocate) (:domain " << domain_.name << ")\n(:objects bp-cur bp-pick bp-place - base-pose "
       << "p-old p-new - place " << object << " - item)\n(:init (robot-at bp-cur) (arm-at tucked) (hand-empty) (item-at "
       << object << " p-old) (place-free p-new) (reachable p-old bp-pick) (reachable p-new bp-place)\n";
    const std::vector<std::pair<std::string, Eigen::VectorXd>> bps{{"bp-cur", s.q}, {"bp-pick", pick.q}, {"bp-place", drop.q}};
    for (const auto& [na, qa] : bps) {
      for (const auto& [nb, qb] : bps) pr << " (= (drive-cost " << na << " " << nb << ") " << fmt(base_bound(qa, qb)) << ")";
    }
    pr << " (= (arm-cost tucked extended) " << arm_t << ") (= (arm-cost extended tucked) " << arm_t
       << ") (= (arm-cost tucked tucked) 0) (= (arm-cost extended extended) 0)";
    for (const char* p : {"p-old", "p-new"}) {
      pr << " (= (grasp-cost " << p << ") " << fmt(effort_->action(motion::DiscreteAction::kGrasp)) << ") (= (release-cost "
         << p << ") " << fmt(effort_->action(motion::DiscreteAction::kRelease)) << ")";
    }
    pr << ")\n(:goal (and (item-at " << object << " p-new) (arm-at tucked) (hand-empty)))\n(:metric minimize (total-cost)))";
    const auto plan = task_plan(pr.str());
    if (plan.empty()) {
      failures_.push_back(object + ": the task planner found no relocation plan");
      continue;
    }
    // Refine every action of the symbolic plan geometrically.
    auto rm = motion_for(s);
    Branch b;
    b.cost = 0;
    Eigen::VectorXd q = s.q;
    bool ok = true;
    double carried = 0.0;
    for (std::size_t k = 0; k < plan.size() && ok; ++k) {
      const auto& [name, args] = plan[k];
      SolvedAction act;
      act.name = name;
      act.args = args;
      if (name == "move-base") {
        const Eigen::VectorXd target = (args[1] == "bp-pick" ? pick.q : args[1] == "bp-place" ? drop.q : s.q).head<3>();
        auto r = query(*rm, motion::Group::kBase, q, target, CheckMode::kAll, carried);
        if (!r.exact()) {
          failures_.push_back(object + ": no collision-free base motion to " + args[1]);
          ok = false;
          break;
        }
        act.path = r.path;
        act.trajectory = r.trajectory;
        act.duration = r.trajectory.duration();
        act.effort = r.effort;
        q = r.path.back();
      } else if (name == "move-arm") {
        // Extended means the IK answer of the next pick or place; tucked the start arm.
        Eigen::VectorXd goal_q = tucked_;
        if (args[1] == "extended") {
          for (std::size_t j = k + 1; j < plan.size(); ++j) {
            if (plan[j].first == "pick") goal_q = pick.q;
            if (plan[j].first == "place") goal_q = drop.q;
            if (plan[j].first == "pick" || plan[j].first == "place") break;
          }
        }
        // The fingers close on the object: the approach before a pick and the
        // retreat after a place may touch it, so those motions ignore it.
        const bool approach = args[1] == "extended" && k + 1 < plan.size() && plan[k + 1].first == "pick";
        const bool retreat = args[1] == "tucked" && k > 0 && plan[k - 1].first == "place";
        motion::RobotMotionResult r;
        if (approach || retreat) {
          motion::RobotMotion without(sc_.model, sc_.groups, rm->world(), limits_);
          without.world().remove_object(object);
          r = query(without, motion::Group::kArm, q, rm->extract(motion::Group::kArm, goal_q), CheckMode::kAll, carried);
        } else {
          r = query(*rm, motion::Group::kArm, q, rm->extract(motion::Group::kArm, goal_q), CheckMode::kAll, carried);
        }
        if (!r.exact()) {
          failures_.push_back(object + ": no arm motion to " + args[1]);
          ok = false;
          break;
        }
        act.path = r.path;
        act.trajectory = r.trajectory;
        act.duration = r.trajectory.duration();
        act.effort = r.effort;
        q = r.path.back();
      } else if (name == "pick") {
        robot::KinematicsData data = sc_.model->make_data();
        robot::forward_kinematics(*sc_.model, q, data);
        rm->world().attach(object, sc_.groups.tool_link, data.link_poses, touch_links_);
        carried = so->mass;
        act.object = object;
        act.duration = sc_.scene.durations.grasp;
        act.effort = effort_->action(motion::DiscreteAction::kGrasp);
      } else if (name == "place") {
        robot::KinematicsData data = sc_.model->make_data();
        robot::forward_kinematics(*sc_.model, q, data);
        rm->world().detach(object, data.link_poses);
        carried = 0.0;
        act.object = object;
        act.object_pose = rm->world().pose(object);
        act.duration = sc_.scene.durations.release;
        act.effort = effort_->action(motion::DiscreteAction::kRelease);
      }
      b.cost += act.effort;
      b.actions.push_back(std::move(act));
    }
    if (!ok) continue;
    b.end = s;
    b.end.q = q;
    b.end.poses[object] = rm->world().pose(object);
    b.moved.push_back(object);
    b.node = add_node("moved " + object, b.cost, parent, "relocate(" + object + ")");
    if (b.cost < best.cost) best = std::move(b);
  }
  if (found == 0) failures_.push_back(object + ": no free, reachable placement away from the path");
  return best;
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
  // The detour, with full collision checking.
  auto full = query(*m, motion::Group::kBase, s.q, target, CheckMode::kAll);
  if (full.exact()) {
    best.cost = full.effort;
    SolvedAction a{"move-base", {"current", target_name}, full.trajectory.duration(), full.effort, full.path, full.trajectory, {}, Isometry::Identity()};
    best.actions.push_back(std::move(a));
    best.end = s;
    best.end.q = full.path.back();
    best.node = add_node("at " + target_name + " (detour)", cost_so_far + best.cost, parent, "move-base");
    incumbent_ = std::min(incumbent_, cost_so_far + best.cost);
  } else {
    failures_.push_back("no detour to " + target_name + " (" + motion::to_string(full.status) + ")");
  }
  // Manipulation branches: in effort mode always (the paper's point), in the
  // baseline only when the detour failed.
  if (opt_.mode == Mode::kBlockedOnly && full.exact()) return best;
  if (depth >= opt_.max_relocations) return best;
  const std::string object = lazy.blocking.front().object;
  Branch moved = relocate(s, object, lazy.path, parent);
  if (moved.cost == kInf) return best;
  if (cost_so_far + moved.cost + base_bound(moved.end.q, target) >= incumbent_) {
    ++sol_.stats.branches_pruned;
    return best;
  }
  Branch rest = refine_move(moved.end, target, depth + 1, cost_so_far + moved.cost, moved.node, target_name);
  if (rest.cost == kInf) return best;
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
  return best;
}

Solution Engine::run() {
  const auto t0 = Clock::now();
  // The goal: a conjunction of (robot-at LOCATION) for now.
  std::string goal = sc_.scene.task.goal;
  const std::string key = "(robot-at ";
  const auto at = goal.find(key);
  const auto close = at == std::string::npos ? std::string::npos : goal.find(')', at);
  if (at == std::string::npos || close == std::string::npos) {
    sol_.status = Status::kUnsolvable;
    sol_.message = "only goals of the form (robot-at LOCATION) are supported yet; got " + goal;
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
  } catch (const std::exception& e) {
    sol_.status = Status::kUnsolvable;
    sol_.message = std::string("the goal cannot be read: ") + e.what();
    return sol_;
  }
  if (plan.empty()) {
    sol_.status = Status::kUnsolvable;
    sol_.message = "the task planner found no plan for the goal " + goal;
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
