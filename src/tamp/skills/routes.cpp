// The routes a drive tries past what is in its way (Castaman et al.'s
// findPossibleActions on a drive): the lazy query's, the cheapest route
// through the movable objects on the floor grid (motion/crossing_route.hpp),
// and routes past objects no skill can move, each taken as a wall.
#include <set>

#include "../engine.hpp"

namespace ctamp::tamp::detail {

// The branches that move what is in the way: the first object along the
// lazy route that can be moved aside, each way found a branch refined on to
// the target; and the same along the cheapest crossing route, when it passes
// other movables than the lazy route (every other one a wall), the route of
// the lower bound first, the other where the first's moves did not pay (or,
// in a root drive, where it had none).
// Where nothing could be moved, because some object in the way
// can be moved by no way at all (too heavy to slide, too wide to grasp),
// another route: the lazy query again with those objects as walls, up to
// kRoutes in all. SolverOptions::other_routes more where moves were found but
// none paid, with every object tried as a wall. A route past no other movable
// is the detour, planned by the caller. With `steps` (a drive that is a step
// of the root plan) the moves are not refined on here but handed back, each
// a KTree edge of its own; whether they pay is then Traverse's to find, so
// the other routes are tried whenever asked for.
void Engine::refine_routes(const State& s, const motion::RobotMotionResult& lazy, const Eigen::VectorXd& target,
                           int parent, double cost_so_far, int depth, const std::string& target_name, Branch& best,
                           std::vector<Branch>* steps) {
  const double least_move = this->least_move();
  RouteWalls walls;
  motion::RobotMotionResult route = lazy;
  int others = depth == 0 ? opt_.other_routes : 0;
  // The two opening routes, the lazy query's and the crossing route, the one
  // with the lower bound first: in a drive of the root plan both hand their
  // moves to Traverse, but the first takes the drive's query budget first.
  std::optional<CrossingDetour> crossing;
  if (opt_.crossing_routes) crossing = crossing_detour(s, target, lazy, cost_so_far, depth);
  bool on_crossing = crossing && crossing->first && take_crossing(s, target, *crossing, route, walls, depth);
  bool opened = !crossing || (crossing->first && !on_crossing);
  // Routes walled past what is stuck or tried, and how many objects were
  // stuck when the last was taken.
  int walled = 0;
  std::size_t stuck_mark = 0;
  for (;;) {
    const std::size_t tried_before = walls.tried.size(), steps_before = steps ? steps->size() : 0;
    const double before = best.cost;
    std::vector<Branch> moves = blocker_moves(s, route, target, parent, cost_so_far, depth, walls);
    const bool none = moves.empty(), looked = walls.tried.size() > tried_before;
    if (steps) {
      // Each move a step of its own: the root search refines the drive on from where it ends.
      for (Branch& m : moves)
        if (worth_going_on(m, target, depth, cost_so_far)) steps->push_back(std::move(m));
    } else {
      refine_after_moves(std::move(moves), target, depth, cost_so_far, target_name, best);
    }
    if (best.cost < before) return;
    if (on_crossing) {
      // What the crossing route took as walls is looked at on the routes after it.
      for (const std::string& w : crossing->walls) {
        const auto it = std::find(walls.tried.begin(), walls.tried.end(), w);
        if (it != walls.tried.end()) walls.tried.erase(it);
      }
      on_crossing = false;
    }
    // A root drive's opening route that handed moves on is enough: the drive's
    // query budget is shared by its edges, and those of the route with the
    // lower bound are the ones worth refining (furniture n=20, 20 seeds: E/B
    // 1.000 -> 0.960 at the median, planning 1.29 -> 0.99 s).
    if (!opened && steps && steps->size() > steps_before) opened = true;
    if (!opened) {
      opened = true;
      if (crossing->first) {
        route = lazy;
        continue;
      }
      if (take_crossing(s, target, *crossing, route, walls, depth)) {
        on_crossing = true;
        continue;
      }
    }
    const bool past_stuck = none && walls.stuck.size() > stuck_mark && walled + 1 < kRoutes;
    const bool past_tried = others > 0 && looked;
    if (!past_stuck && !past_tried) return;
    ++walled;
    stuck_mark = walls.stuck.size();
    if (past_stuck) {
      walls.tried = walls.stuck;  // what can be moved is looked at again on the new route
    } else {
      --others;
    }
    route = walled_route(s, target, past_stuck ? walls.stuck : walls.tried);
    if (!route.exact() || route.blocking.empty()) return;
    // Another route past what can be moved: one whose lazy path cannot beat c*
    // with the least move is not worth sampling moves on.
    if (!past_stuck && cost_so_far + route.effort + least_move >= incumbent_) {
      trace("depth %d: prune another route (%.2f + lazy %.2f + %.2f >= c* %.2f)", depth, cost_so_far, route.effort,
            least_move, incumbent_);
      ++sol_.stats.branches_pruned;
      return;
    }
    trace("depth %d: another route, past %s (%zu objects in the way taken as walls)", depth,
          route.blocking.front().object.c_str(), (past_stuck ? walls.stuck : walls.tried).size());
  }
}

std::optional<Engine::CrossingDetour> Engine::crossing_detour(const State& s, const Eigen::VectorXd& target,
                                                              const motion::RobotMotionResult& lazy, double cost_so_far,
                                                              int depth) {
  const motion::CrossingRoute c = crossing_route(s, target);
  if (!c.found() || c.objects.empty()) return std::nullopt;
  // The lazy route priced the same way, its objects measured as the grid's are.
  const motion::CrossingRoute priced = crossing_route(s, target, &lazy.path);
  if (std::set<std::string>(c.objects.begin(), c.objects.end()) ==
      std::set<std::string>(priced.objects.begin(), priced.objects.end())) {
    return std::nullopt;
  }
  if (cost_so_far + c.cost >= incumbent_) {
    trace("depth %d: prune the crossing route past %s (%.2f + bound %.2f >= c* %.2f)", depth, c.objects.front().c_str(),
          cost_so_far, c.cost, incumbent_);
    ++sol_.stats.branches_pruned;
    return std::nullopt;
  }
  CrossingDetour d;
  for (const auto& entry : s.poses) {
    const std::string& name = entry.first;
    if (name == s.held || !sc_.world.is_movable(name)) continue;
    if (std::find(c.objects.begin(), c.objects.end(), name) == c.objects.end()) d.walls.push_back(name);
  }
  d.bound = c.cost;
  d.lazy_bound = priced.cost;
  d.first = d.bound < d.lazy_bound;
  return d;
}

bool Engine::take_crossing(const State& s, const Eigen::VectorXd& target, const CrossingDetour& c,
                           motion::RobotMotionResult& route, RouteWalls& walls, int depth) {
  motion::RobotMotionResult lazy = walled_route(s, target, c.walls);
  if (!lazy.exact() || lazy.blocking.empty()) return false;
  trace("depth %d: the crossing route, past %s (bound %.2f, the lazy route's %.2f)", depth,
        lazy.blocking.front().object.c_str(), c.bound, c.lazy_bound);
  route = std::move(lazy);
  for (const std::string& w : c.walls)
    if (std::find(walls.tried.begin(), walls.tried.end(), w) == walls.tried.end()) walls.tried.push_back(w);
  return true;
}

motion::CrossingRoute Engine::crossing_route(const State& s, const Eigen::VectorXd& target,
                                             const std::vector<Eigen::VectorXd>* path) const {
  // A slide as far as the route runs into the object takes at least the time of that slide.
  const double least_move = this->least_move();
  std::map<std::string, std::optional<motion::TimingModel>> movable;  // a slide's timing when it can only slide
  for (const auto& entry : s.poses) {
    const std::string& name = entry.first;
    if (name == s.held || !movable_at_all(s, name)) continue;
    if (std::find(placed_for_goal_.begin(), placed_for_goal_.end(), name) != placed_for_goal_.end()) continue;
    const io::SceneObject* o = sc_.scene.find_object(name);
    movable[name] = picked_up_at_all(*o) ? std::nullopt : std::optional<motion::TimingModel>(slide_timing(*o));
  }
  const motion::CrossingCost price = [&](const std::string& name, double depth) {
    const auto it = movable.find(name);
    if (it == movable.end()) return kInf;
    if (!it->second) return least_move;
    return least_move + effort_->dwell(motion::base_motion_lower_bound(Eigen::Vector3d::Zero(),
                                                                        Eigen::Vector3d(depth, 0.0, 0.0), *it->second));
  };
  const double per_metre = effort_->dwell(1.0 / limits_.base_linear_velocity);
  const auto m = motion_for(s);
  return path ? m->price_route(*path, per_metre, price) : m->crossing_route(s.q, target.head<2>(), per_metre, price);
}

motion::RobotMotionResult Engine::walled_route(const State& s, const Eigen::VectorXd& target,
                                               const std::vector<std::string>& walls) {
  auto m = motion_for(s);
  for (const std::string& w : walls) {
    const geometry::Shape shape = m->world().shape(w);
    const Isometry at = m->world().pose(w);
    m->world().remove_object(w);
    m->world().add_object(w, shape, at, false);
  }
  return query(*m, motion::Group::kBase, s.q, target, CheckMode::kStaticOnly, carried_mass(s));
}

std::vector<Branch> Engine::blocker_moves(const State& s, const motion::RobotMotionResult& lazy, const Eigen::VectorXd& target,
                                          int parent, double cost_so_far, int depth, RouteWalls& walls) {
  for (const auto& contact : lazy.blocking) {
    if (std::find(walls.tried.begin(), walls.tried.end(), contact.object) != walls.tried.end()) continue;
    walls.tried.push_back(contact.object);
    // Before sampling anything: moving it aside costs at least a grasp and a
    // release (or making and breaking contact), and a drive that passes
    // within reach of it (1.1 m) on the way; a slid object may be wider than
    // that reach, so for one only the straight line counts.
    const io::SceneObject* so = sc_.scene.find_object(contact.object);
    const bool slid = so && (may_slide(*so, Slide::kPush) || may_slide(*so, Slide::kPull));
    const Eigen::Vector2d a = s.q.head<2>(), o = s.poses.at(contact.object).translation().head<2>(), t = target.head<2>();
    double bound = least_move();
    const double via = slid ? 0.0 : (o - a).norm() + (t - o).norm() - 2.0 * kPickRadius;
    bound += effort_->dwell(std::max(base_bound(s.q, target), via / limits_.base_linear_velocity));
    if (cost_so_far + bound >= incumbent_) {
      trace("depth %d: prune relocating %s before sampling (%.2f + bound %.2f >= c* %.2f)", depth, contact.object.c_str(),
            cost_so_far, bound, incumbent_);
      ++sol_.stats.branches_pruned;
      continue;
    }
    std::vector<Branch> moves = move_aside(s, {contact.object, lazy.path, target}, parent, incumbent_ - cost_so_far);
    if (!moves.empty()) return moves;
    if (!movable_at_all(s, contact.object)) walls.stuck.push_back(contact.object);
  }
  return {};
}

}  // namespace ctamp::tamp::detail
