#pragma once
// The engine's internals, shared by the files of src/tamp/: the Engine that
// holds one solve's model and data (the state a branch reaches and a branch:
// state.hpp). Not installed: the public face is ctamp/tamp/solver.hpp.
#include <algorithm>
#include <functional>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <unordered_map>

#include "ctamp/motion/effort.hpp"
#include "ctamp/motion/robot_motion.hpp"
#include "ctamp/pddl/parser.hpp"
#include "ctamp/robot/kinematics.hpp"
#include "ctamp/tamp/goal.hpp"
#include "ctamp/tamp/skill.hpp"
#include "ctamp/tamp/solver.hpp"
#include "ctamp/tamp/traverse.hpp"
#include "ctamp/task/search.hpp"
#include "engine_helpers.hpp"
#include "session_memory.hpp"
#include "state.hpp"

namespace ctamp::tamp::detail {

class ProblemBuilder;
using geometry::CheckMode;
using geometry::Isometry;
using Clock = std::chrono::steady_clock;

// One solve. It is the SkillContext of the skills it calls: their drives and
// arm motions are its queries, counted against its budgets.
class Engine : public SkillContext {
 public:
  Engine(const io::LoadedScene& sc, const SolverOptions& opt);

  Solution run();
  // An effort a plan is known to reach (another solve's): the root search
  // prunes what cannot beat it and finds nothing when nothing does.
  void set_incumbent(double effort) { initial_incumbent_ = effort; }
  // The tree of earlier solves to search on (a replan); null: a tree of its own.
  void set_memory(Memory* m) { memory_ = m; }
  // Answers to motion queries shared with other solves; null: none.
  void set_query_cache(QueryCache* c) { queries_cache_ = c; }
  // Whether `b`, refined from `from` in an earlier solve, still runs in this
  // solve's world (tamp::plan_conflict); `why` says what stops it.
  bool still_valid(const State& from, const Branch& b, std::string& why) const;

  // SkillContext.
  const io::LoadedScene& scene() const override { return sc_; }
  const motion::EffortModel& effort_model() const override { return *effort_; }
  const Eigen::VectorXd& tucked() const override { return tucked_; }
  SkillResult drive(const WorldState& s, const Eigen::Vector3d& base, const std::string& label, double budget) override;
  SkillResult move_arm(const WorldState& s, const Eigen::VectorXd& q, const std::string& label) override;
  // Admissible: driving `d` metres in a straight line at the base's limits.
  double drive_bound(double d) const override {
    if (!(d > 0.0)) return 0.0;
    Eigen::VectorXd a = Eigen::VectorXd::Zero(3), b = Eigen::VectorXd::Zero(3);
    b[0] = d;
    return effort_bound(a, b);
  }
  std::mt19937_64& rng() override { return rng_; }
  void trace(const std::string& line) override {
    if (opt_.trace) opt_.trace(line);
  }

  // The shipped domain's skills (skills/builtin.cpp) call these.
  // `alternatives` (if given) receives every branch refined, the best among
  // them; `budget`: none dearer than it is wanted (Traverse's c* less the
  // cost so far), so the drives and stances inside are pruned against it.
  Branch fetch(const State& s, const std::string& target, int parent, std::vector<Branch>* alternatives = nullptr,
               double budget = kInf);
  Branch stow(const State& s, int parent);
  Branch place_on(const State& s, const std::string& surface, int parent, std::vector<Branch>* alternatives = nullptr,
                  double budget = kInf);
  // The root plan's drive to a location: drive_step from `depth` relocations
  // on the branch, none of its parts dearer than `budget` (c* less the cost so far).
  Branch drive_to(const State& s, const std::string& location, int depth, double budget, std::vector<Branch>& moves);
  // The base pose (x, y, yaw) of a scene location with one.
  Eigen::VectorXd location_pose(const std::string& location) const;
  double grasp_effort() const { return effort_->action(motion::DiscreteAction::kGrasp); }
  double release_effort() const { return effort_->action(motion::DiscreteAction::kRelease); }
  // Ways to move a blocker aside (the Skill::clear of pick, push and pull);
  // `budget`: what the branch may still spend (c* less its cost so far).
  std::vector<Branch> relocate(const State& s, const std::string& object, const std::vector<Eigen::VectorXd>& lazy_path,
                               int parent, const Eigen::VectorXd& target, double budget);
  enum class Slide { kPush, kPull };
  std::vector<Branch> slide_aside(const State& s, const Blocker& blocker, Slide how, int parent, double budget);
  // The exported KTree node the skill being refined has reached (its calls to
  // drive and move_arm chain from it).
  int context_node = -1;
  // The objects moved out of the way so far of the root drive being refined
  // (State::relocations; SolverOptions::max_relocations bounds it).
  int root_relocations = 0;

 private:
  // Traverse from `s` over the root plan TP(s, goal), each action refined by its skill.
  Solution run_plan(const State& s, Clock::time_point t0);
  // The tree's failed and pruned edges from `first_edge` on into Solution::failures.
  void record_failures(const KTree<State>& tree, int first_edge);
  friend class RootRefiner;
  // The symbolic problem of the goal from `s` (the bridge: objects, places,
  // stances and their cost bounds, what the user skills add); `names` decodes its objects.
  pddl::Problem goal_problem(const State& s, std::map<std::string, std::string>& names) const;
  void add_arm_costs(ProblemBuilder& pb) const;
  void add_place_costs(ProblemBuilder& pb, const std::string& place) const;
  // `s` with the robot at q: a held object moves with the hand.
  State moved_to(const State& s, const Eigen::VectorXd& q) const;
  double carried_mass(const State& s) const;
  Solution finish(Status st, const std::string& msg, Clock::time_point t0);
  // `alternatives` (if given) receives every way found, the best among them.
  Branch put_down(const State& s, std::vector<Branch>* alternatives = nullptr);
  // The ways to get ready to plan from the start: tuck the arm, stow what the
  // goal wants carried, or put down what it does not (several places, which
  // the root search weighs with what follows); {a zero-cost branch} when ready.
  std::vector<Branch> ready_prefixes();
  // The root search from the end of `prefix`, the prefix's actions prepended.
  // `from`: where the prefix starts (its motions are swept from there).
  Solution run_after(const State& from, const Branch& prefix, double incumbent, Clock::time_point t0);
  // `only`: every place on that surface; else on any surface or the floor.
  Branch carry_and_put_down(const State& s, const Isometry& obj_in_tool, const io::Surface* only = nullptr,
                            std::vector<Branch>* alternatives = nullptr, double budget = kInf);
  // put_down's steps (alternatives/put_down.cpp).
  // The replaced plan's release postures swung round the first arm joint: (object pose, configuration) pairs.
  std::vector<std::pair<Isometry, Eigen::VectorXd>> release_postures(const State& s, const Isometry& obj_in_tool,
                                                                     double half_z) const;
  // The surface `place` is over, raised onto it ("floor" if none).
  std::string onto_surface(const io::SceneObject& so, Isometry& place) const;
  struct CarryStance;
  // carry_and_put_down's places (on `only`, else surfaces and floor in turn), each with a stance that holds it.
  std::vector<CarryStance> carry_stances(const State& s, const Isometry& obj_in_tool, const io::Surface* only,
                                         int& sampled, int& no_stance);
  // From q (the object held, attached in rm's world): the arm out to place_q,
  // the release, the arm back to tucked. Appends to b; false (with `why`) if
  // an arm motion fails.
  bool place_held(motion::RobotMotion& rm, const std::string& obj, const Eigen::VectorXd& q, const Eigen::VectorXd& place_q,
                  const std::string& on, Branch& b, std::string& why);
  Branch tuck(const State& s);
  template <typename Arg, typename... Args>
  void trace(const char* format, Arg arg, Args... args) const {
    if (!opt_.trace) return;
    std::string line(static_cast<std::size_t>(std::max(0, std::snprintf(nullptr, 0, format, arg, args...))), '\0');
    std::snprintf(line.data(), line.size() + 1, format, arg, args...);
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

  // A query's planner, clock share (s) and work budget.
  motion::MotionQuery query_options(double share) const;
  // The swept check of the plan's motions (plan_sweep.cpp), in the world as
  // the plan has it at each: one that grazes something between its waypoints
  // is planned again between its ends with the check on (resweep), and its
  // effort's change added to `effort_change`. "" or why the plan cannot be kept.
  std::string sweep_plan(const State& start, std::vector<SolvedAction>& actions, double& effort_change);
  // `key`: the motion's in the session's cache of sweeps (0: none).
  std::string resweep(std::size_t i, const motion::RobotMotion& m, SolvedAction& act, const motion::SweptCheck& c,
                      std::uint64_t key, double& effort_change);
  // `act` takes the clear path `r` in place of its grazing one.
  void mend(SolvedAction& act, const motion::RobotMotionResult& r, double& effort_change);
  // The swept check lets no penetration deeper than this through (m), and
  // takes the samples' word past this many clearance queries per motion.
  static constexpr double kSweptContact = 1e-4;
  static constexpr std::uint64_t kSweptDistances = 20000;
  // A motion query of this solve: counted against its budgets (a query
  // refused at its start or goal is not an attempt), bounded by validity
  // checks and time, answered from the session's cache when asked before.
  motion::RobotMotionResult query(const motion::RobotMotion& m, motion::Group g, const Eigen::VectorXd& from,
                                  const Eigen::VectorXd& goal, CheckMode mode, double carried = 0.0,
                                  double seconds = -1.0, double max_effort = kInf);

  // Moving anything aside costs at least a grasp and a release (or making and breaking contact).
  double least_move() const {
    return effort_->action(motion::DiscreteAction::kGrasp) + effort_->action(motion::DiscreteAction::kRelease);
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

  // Admissible bounds of a motion's effort, for pruning: no motion is faster
  // than the straight line at the limits, and a motion costs at least the
  // effort of its duration spent in place (the time itself; the idle power's
  // energy).
  double effort_bound(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const { return effort_->dwell(base_bound(a, b)); }

  // The arm's straight joint-space motion at its limits (any path between the two is no faster).
  double arm_bound(const motion::RobotMotion& m, const Eigen::VectorXd& a, const Eigen::VectorXd& b) const {
    const Eigen::VectorXd from = m.extract(motion::Group::kArm, a);
    Eigen::VectorXd to = m.extract(motion::Group::kArm, b);
    for (std::size_t k = 0; k < sc_.groups.arm_joints.size() && static_cast<Eigen::Index>(k) < to.size(); ++k) {
      const auto i = static_cast<Eigen::Index>(k);
      if (sc_.model->joints()[sc_.groups.arm_joints[k]].type == robot::Joint::Type::kContinuous) {
        to[i] = from[i] + std::remainder(to[i] - from[i], 2.0 * M_PI);  // the short way round
      }
    }
    return effort_->dwell(motion::time_parameterize({from, to}, m.timing(motion::Group::kArm)).duration());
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

  // A symbolic problem as the task planner searches it: a shared grounding
  // seen from the problem's initial state, with its goal and its costs.
  struct TaskView {
    std::shared_ptr<const task::GroundTask> task;
    task::State init;
    task::Goal goal;
  };
  TaskView task_view(const pddl::Problem& problem);
  // The grounding of `problem`'s object set and static facts, grounded
  // without pruning when first asked; null when it cannot be (a cost value
  // an operator out of this state's reach needs is missing).
  std::shared_ptr<const task::GroundTask> shared_grounding(const pddl::Problem& problem, task::GroundingOptions options);
  // s: the wall clock one TP call's grounding, and each of its searches, may take.
  static constexpr double kTaskCallSeconds = 5.0;
  std::map<std::string, std::shared_ptr<const task::GroundTask>> groundings_;  // without a session's cache
  std::vector<char> static_predicates_;  // of domain_, 1 where no action changes the predicate
  // TP: a plan of the problem; empty when none was found in budget.
  std::vector<std::pair<std::string, std::vector<std::string>>> task_plan(const pddl::Problem& problem, bool optimal = true);
  // A drive inside a skill: the detour or moves aside, each refined on to the
  // target, whichever is cheapest (depth: objects moved so far on the way).
  Branch refine_move(const State& s, const Eigen::VectorXd& target, int depth, double cost_so_far, int parent,
                     const std::string& target_name);
  // A drive that is a step of the root plan: the clear path or the detour
  // (returned), and the moves aside of what is in the way into `moves`, each
  // a KTree edge after which the root search plans on (depth: relocations on
  // the root branch so far).
  Branch drive_step(const State& s, const Eigen::VectorXd& target, int depth, const std::string& target_name,
                    std::vector<Branch>& moves);
  // Both drives' direct part: the clear path or the detour into `best`; the
  // lazy query's answer when moving what is in its way may pay, else nullopt.
  std::optional<motion::RobotMotionResult> direct_drive(const State& s, const Eigen::VectorXd& target, int depth,
                                                        double cost_so_far, int parent, const std::string& target_name,
                                                        Branch& best);
  // `path` as the drive's branch into `best`, a node under `parent`, and c* lowered to it.
  void take_drive(const motion::RobotMotionResult& path, const State& s, double cost_so_far, int parent,
                  const std::string& label, const std::string& target_name, Branch& best);
  // False (traced, counted as pruned) when a move aside and the least drive on
  // from where it ends cannot beat c*.
  bool worth_going_on(const Branch& moved, const Eigen::VectorXd& target, int depth, double cost_so_far);
  // refine_move's branches past the moves aside: each refined on to the target, the cheapest whole into `best`.
  void refine_after_moves(std::vector<Branch> moves, const Eigen::VectorXd& target, int depth, double cost_so_far,
                          const std::string& target_name, Branch& best);
  // refine_move's branches that move an object of `lazy.blocking` aside, each
  // refined on to the target into `best`; other lazy routes where none pays.
  // With `steps`: the moves are handed back there instead (drive_step).
  void refine_routes(const State& s, const motion::RobotMotionResult& lazy, const Eigen::VectorXd& target, int parent,
                     double cost_so_far, int depth, const std::string& target_name, Branch& best,
                     std::vector<Branch>* steps);
  // The objects of a drive's routes: every one looked at, and those no skill can move at all.
  struct RouteWalls {
    std::vector<std::string> tried, stuck;
  };
  // The lazy route to `target` with `walls` fixed.
  motion::RobotMotionResult walled_route(const State& s, const Eigen::VectorXd& target, const std::vector<std::string>& walls);
  // The ways to move the first object of `lazy.blocking` (not tried before)
  // that can be; every object looked at is added to `walls`.
  std::vector<Branch> blocker_moves(const State& s, const motion::RobotMotionResult& lazy, const Eigen::VectorXd& target,
                                    int parent, double cost_so_far, int depth, RouteWalls& walls);
  // The cheapest route through the movables when it passes other ones than
  // the lazy route: the movables it leaves as walls (every other one), its
  // bound, the lazy route's priced the same way, and whether it is lower (`first`).
  struct CrossingDetour {
    std::vector<std::string> walls;
    double bound = kInf, lazy_bound = kInf;
    bool first = false;
  };
  // The crossing route of a drive, when it can beat c*.
  std::optional<CrossingDetour> crossing_detour(const State& s, const Eigen::VectorXd& target,
                                                const motion::RobotMotionResult& lazy, double cost_so_far, int depth);
  // The crossing route's lazy path into `route` (the lazy query with its
  // walls fixed), its walls marked tried; false when it has none past a movable.
  bool take_crossing(const State& s, const Eigen::VectorXd& target, const CrossingDetour& c,
                     motion::RobotMotionResult& route, RouteWalls& walls, int depth);
  // The cheapest route to `target` through the movables of `s`, each priced
  // by a lower bound on moving it out of the way (motion/crossing_route.hpp);
  // with `path`, that path's price.
  motion::CrossingRoute crossing_route(const State& s, const Eigen::VectorXd& target,
                                       const std::vector<Eigen::VectorXd>* path = nullptr) const;
  // True when some skill may pick `o` up: a grasp fits it (or a user's skill is registered).
  bool picked_up_at_all(const io::SceneObject& o) const;
  // False when no shipped skill can move `object` from where `s` has it: not
  // movable, no grasp fits and too heavy or not on the floor to slide (with a
  // user's skills registered: always true).
  bool movable_at_all(const State& s, const std::string& object) const;
  // Why `o` at `pose` cannot be slid (`verb`: "pushed", "pulled", "slid"):
  // not upright on the floor, or too heavy for the robot's force; "" if it can.
  std::string why_not_slid(const io::SceneObject& o, const Isometry& pose, const std::string& verb) const;
  // Lazy routes tried past the movables no skill can move (refine_move).
  static constexpr int kRoutes = 3;
  // Every skill's ways to move `blocker.object` aside (Skill::clear), as branches.
  std::vector<Branch> move_aside(const State& s, const Blocker& blocker, int parent, double budget);
  // True if the scene lets the engine push (pull) `o`: listed in its `movable`,
  // or, with `movable: true`, when no grasp fits the gripper.
  bool may_slide(const io::SceneObject& o, Slide how) const;
  // A slide of `object` along the unit `u`: the robot's base at contact and at
  // the end, the object's end pose, the distance. slide_lines gives the least
  // that takes it off `lazy_path`, else free ones that do not, up to a cap
  // (`why` says where the slide stops).
  struct SlideLine {
    Eigen::VectorXd contact, end;
    Isometry object_end = Isometry::Identity();
    double distance = 0.0;
    bool clears = false;  // the object ends off the lazy path
    std::string why;
  };
  // A motion layer with `object` as the only object of its world.
  std::unique_ptr<motion::RobotMotion> alone_with(const State& s, const std::string& object) const;
  std::optional<Eigen::VectorXd> contact_pose(const State& s, const std::string& object, const Eigen::Vector2d& u, Slide how,
                                              const motion::RobotMotion& alone) const;
  // `hit` (if given) receives the object the slid one would hit.
  std::string slide_step_blocked(motion::RobotMotion& m, const motion::RobotMotion& without, const std::string& object,
                                 const Isometry& moved, const Eigen::VectorXd& q, bool first, std::string* hit) const;
  // Stilman's order: `other` stops the slide of `blocker.object` along `u`;
  // `other` is slid off that sweep first, then the object is slid (branches
  // of both moves).
  std::vector<Branch> clear_sweep(const State& s, const Blocker& blocker, Slide how, const Eigen::Vector2d& u,
                                  const std::string& other, int parent, double budget);
  bool clearing_sweep_ = false;  // inside clear_sweep: no second level
  bool moving_aside_ = false;    // inside a skill's clear (move_aside): no second one
  std::vector<SlideLine> slide_lines(const State& s, const std::string& object, const Eigen::Vector2d& u, Slide how,
                                     const std::function<bool(const Isometry&)>& off, bool partial, std::string& why,
                                     std::string* hit = nullptr);
  motion::TimingModel slide_timing(const io::SceneObject& o) const;
  Branch back_off(const State& s, const std::string& object);
  // One slide refined: the drive to the face (every collision checked), the
  // contact, the slide, the release; cost inf when no drive within `budget`.
  Branch slide(const State& s, const std::string& object, const SlideLine& line, Slide how, int parent, double budget,
               const Eigen::VectorXd& target);
  bool grasp_from(const std::string& target, const robot::BaseSample& cand, Branch& total);
  pddl::Problem relocation_problem(const std::string& object,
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
  // refine_plan's steps, one per kind of action, on the plan being refined.
  struct PlanRefinement;
  // A full query from p.q, or the same one a sibling refinement planned (p.shared).
  motion::RobotMotionResult planned_motion(PlanRefinement& p, motion::Group g, const Eigen::VectorXd& goal,
                                           bool ignore_object);
  // A move-arm to goal_q appended, unless the arm is there.
  bool refine_arm_to(PlanRefinement& p, const Eigen::VectorXd& goal_q, bool ignore_object, const std::string& from,
                     const std::string& to);
  // move-base to the plan's base pose; stops the refinement once it cannot beat the cap.
  bool refine_drive(PlanRefinement& p, const std::vector<std::string>& args);
  // move-arm of plan[k]: to the next pick's or place's configuration, or tucked.
  bool refine_arm_action(PlanRefinement& p, std::size_t k);
  // pick (attach) or place (detach), the arm first brought to its configuration.
  bool refine_hand(PlanRefinement& p, const std::string& name, const std::vector<std::string>& args);
  // relocate's steps (alternatives/relocate.cpp), on the locals they share.
  struct Placement;
  struct Relocation;
  // The pick stances of the object where it is (sampled once per pose and arm, checked again after).
  std::vector<robot::BaseSample> pick_stances(const Relocation& r);
  // The stance driven to at the least effort, arm included; false (failure or prune recorded) if none is worth it.
  bool choose_pick(Relocation& r, std::vector<robot::BaseSample> picks);
  // findEffectStates: placements sampled (an earlier plan's first) into r.candidates.
  void sample_placements(Relocation& r);
  // One placement's checks, cheapest first; true once it is a candidate (`place` may turn as held).
  bool try_placement(Relocation& r, Isometry& place, int attempt, const PlacementHint* hint);
  // A placement dropped: counted by reason, a hint's traced.
  void drop_placement(Relocation& r, const Isometry& place, bool hinted, const char* why) const;
  // The drop stances of `place`: the hint's, the pick's carried along, else sampled.
  std::vector<robot::BaseSample> drop_stances(const Relocation& r, Isometry& place, const motion::RobotMotion& m2,
                                              int attempt, const PlacementHint* hint);
  // Appends `stance` to `places` if it holds the object at `place` in the pick's grasp, free.
  bool reuse_stance(const Relocation& r, const Eigen::VectorXd& stance, const motion::RobotMotion& m2, Isometry& place,
                    std::vector<robot::BaseSample>& places) const;
  // The lazy effort of the way on from `drop` (0 if none found); none if `place` stands in it.
  std::optional<double> clear_of_way_on(const Relocation& r, const Isometry& place, const robot::BaseSample& drop,
                                        const motion::RobotMotion& m2);
  // The candidates refined, most promising first, into `best` (the drive to the pick shared).
  void refine_placements(Relocation& r, int parent, std::vector<Branch>& best);
  // TP and its refinement for one placement, into `b`.
  bool refine_placement(const Relocation& r, const Placement& cand, int parent, std::vector<SharedMotion>& shared,
                        Branch& b);
  // clear_on_surface's steps (alternatives/clear_surface.cpp), on the locals they share.
  struct Clearing;
  // The pick from where the robot stands (IK answers, a short look at each approach); false with the failure recorded.
  bool surface_pick(Clearing& c, const motion::RobotMotion& rm, std::vector<std::string>* approach_blocked_by);
  // The volume to keep clear and the part of the surface within the arm's reach; false if none is.
  bool place_region(Clearing& c);
  // findEffectStates for one place drawn: the arm's configuration there, if it is free, reachable and off the path.
  std::optional<Eigen::VectorXd> free_place(const Clearing& c, const Isometry& place);
  // TP and its refinement for one place, into `b`.
  bool refine_clearing(const Clearing& c, const Eigen::VectorXd& place_q, int parent, std::vector<SharedMotion>& shared,
                       Branch& b);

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
  Eigen::VectorXd carry_;  // the arm while driving with an object in the hand (stow)
  std::vector<int> touch_links_;
  Memory* memory_ = nullptr;  // set_memory
  QueryCache* queries_cache_ = nullptr;  // set_query_cache
  // The query's fingerprint: the motion layer, the query and this solve's
  // options that shape an answer (planner, budgets, effort model).
  std::uint64_t query_key(const motion::RobotMotion& m, motion::Group g, const Eigen::VectorXd& from,
                          const Eigen::VectorXd& goal, CheckMode mode, double carried, double share,
                          double max_effort, bool with_world = true) const;
  // An answer kept for a world of which `m`'s has all the objects and more,
  // that still holds in it (a path they leave clear, a proof), into `out`.
  bool from_smaller_world(const motion::RobotMotion& m, std::uint64_t layer_key, const std::vector<std::uint64_t>& objects,
                          CheckMode mode, double resolution, motion::RobotMotionResult& out);
  int queries_ = 0;
  Solution sol_;
  double incumbent_ = kInf;  // c*: best complete plan of the edge being refined
  double initial_incumbent_ = kInf;  // set_incumbent
  double root_incumbent_ = kInf;     // the same, less the effort of getting ready
  Goal goal_;
  bool task_limited_ = false;  // the last task_plan call stopped at a limit (not a proof)
  // Objects resting where the goal wants them in the state being refined
  // (protect_placed): no alternative moves them again.
  std::vector<std::string> placed_for_goal_;
  void protect_placed(const State& s);
  std::vector<std::string> failures_;
  // Every action of the domain the engine may meet in a plan, with its skill:
  // the shipped ones (add_builtin_skills), then SolverOptions::skills.
  SkillRegistry skills_;
  std::vector<std::string> user_actions_;  // the actions of SolverOptions::skills
};

// Binds the shipped domain's actions (move-base, move-arm, pick, place, push, pull) to the engine's skills;
// push and pull only when `domain` has them (an older copy of the domain may not).
void add_builtin_skills(Engine& e, const pddl::Domain& domain, SkillRegistry& r);

}  // namespace ctamp::tamp::detail

namespace ctamp::tamp {
// Compiled once, in src/tamp/traverse.cpp.
extern template TraverseResult traverse<detail::State>(KTree<detail::State>&, int, Refiner<detail::State>&,
                                                       const TraverseOptions&, double);
}  // namespace ctamp::tamp
