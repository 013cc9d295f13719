// The symbolic bridge of the goal, TP(s, goal)'s problem: the goal's objects
// at their places, a slot on each goal surface, a stance per place, drive
// costs from straight-line bounds. Also the helpers that move a state.
#include "engine.hpp"
#include "problem_builder.hpp"

namespace ctamp::tamp::detail {

namespace {

// A base pose of the symbolic problem: a point, and how far from it the
// robot may stand (0 for a location, the reach for a stance).
struct BridgePose {
  std::string name;
  Eigen::Vector2d at;
  double slack = 0.0;
  std::string place;  // the place it reaches (its grasp and release costs); "" for none
};

struct Atom {
  std::string predicate;
  std::vector<std::string> args;
};

// The symbolic problem's parts, in the order the problem declares them:
// objects (name, type), initial facts, goal atoms and the base poses that
// get drive costs. Scene names become symbols ("obj3", "srf4", "loc1");
// `names` maps symbols and places back to scene names (a place to the
// surface it lies on, "floor" for none).
class Bridge {
 public:
  Bridge(const io::Scene& scene, std::map<std::string, std::string>& names, const State& s)
      : scene_(scene), names_(names), s_(s) {
    poses.push_back({"bp-now", s.q.head<2>(), 0.0, ""});
    objects.emplace_back("bp-now", "base-pose");
    init = {{"robot-at", {"bp-now"}}, {"arm-at", {"tucked"}}};
    if (s.held.empty()) init.push_back({"hand-empty", {}});
  }

  std::string symbol(const std::string& scene_name, const char* prefix) {
    auto [it, fresh] = id_.emplace(std::string(prefix) + ":" + scene_name, "");
    if (fresh) {
      it->second = prefix + std::to_string(id_.size());
      names_[it->second] = scene_name;
    }
    return it->second;
  }

  // The symbol of a scene object, surface or location, by what the scene
  // calls it; a location is a base pose with drive costs.
  std::string scene_symbol(const std::string& name) {
    if (scene_.find_object(name)) return symbol(name, "obj");
    for (const io::Surface& sf : scene_.surfaces) {
      if (sf.name == name) return symbol(name, "srf");
    }
    for (const io::Location& l : scene_.locations) {
      if (l.name != name || !l.base) continue;
      const std::string sym = symbol(name, "loc");
      if (declared_.insert(sym).second) {
        poses.push_back({sym, {l.base->x, l.base->y}, 0.0, ""});
        objects.emplace_back(sym, "base-pose");
      }
      return sym;
    }
    throw std::invalid_argument("the symbolic problem: '" + name + "' is no object, surface or location of the scene");
  }

  std::vector<std::string> scene_symbols(const std::vector<std::string>& names) {
    std::vector<std::string> out;
    for (const std::string& n : names) out.push_back(scene_symbol(n));
    return out;
  }

  void add_goal_atom(const GoalAtom& a) {
    if (a.kind == GoalAtom::Kind::kRobotAt) {
      goal.push_back({"robot-at", {scene_symbol(a.location)}});
    } else if (a.kind == GoalAtom::Kind::kHandEmpty) {
      goal.push_back({"hand-empty", {}});
    } else if (a.kind == GoalAtom::Kind::kHolding) {
      goal.push_back({"holding", {symbol(a.object, "obj")}});
    } else if (a.kind == GoalAtom::Kind::kOn) {
      const std::string o = symbol(a.object, "obj");
      goal.push_back({"on", {o, symbol(a.surface, "srf")}});
    } else {
      goal.push_back({a.fact[0], scene_symbols({a.fact.begin() + 1, a.fact.end()})});
    }
  }

  // The atoms user skills made true in the state.
  void add_facts(const std::set<Fact>& facts) {
    for (const Fact& f : facts) init.push_back({f[0], scene_symbols({f.begin() + 1, f.end()})});
  }

  // Every object the goal names: where it is now (unless in the hand), and a
  // slot on each surface it should rest on; then the surfaces.
  void add_objects(const Goal& g) {
    const std::map<std::string, std::string> ids = id_;  // the objects' symbols, as the goal named them
    for (const auto& [key, sym] : ids) {
      if (key.rfind("obj:", 0) == 0) add_object(sym, g);
    }
    for (const auto& [key, sym] : id_) {
      if (key.rfind("srf:", 0) == 0) objects.emplace_back(sym, "surface");
    }
  }

  std::vector<BridgePose> poses;
  std::vector<std::pair<std::string, std::string>> objects;
  std::vector<Atom> init, goal;
  struct Cost {
    std::string function;
    std::vector<std::string> args;
    double value;
  };
  std::vector<Cost> costs;  // what user skills add

 private:
  void add_object(const std::string& sym, const Goal& g) {
    const std::string name = names_.at(sym);
    const io::SceneObject* so = scene_.find_object(name);
    objects.emplace_back(sym, "item");
    const std::string now = "now-" + sym;
    const bool held = s_.held == name;
    if (held) {
      init.push_back({"holding", {sym}});
    } else {
      const Isometry& pose = s_.poses.at(name);
      objects.emplace_back(now, "place");
      objects.emplace_back("bp-" + now, "base-pose");
      init.push_back({"item-at", {sym, now}});
      init.push_back({"reachable", {now, "bp-" + now}});
      poses.push_back({"bp-" + now, pose.translation().head<2>(), kPickRadius, now});
      names_[now] = "floor";
      for (const io::Surface& sf : scene_.surfaces) {
        if (rests_on(so->shape, pose, sf)) names_[now] = sf.name;
      }
    }
    for (const GoalAtom& a : g.atoms) {
      if (a.kind != GoalAtom::Kind::kOn || a.object != name) continue;
      const io::Surface* sf = nullptr;
      for (const io::Surface& x : scene_.surfaces) sf = x.name == a.surface ? &x : sf;
      const std::string srf = symbol(a.surface, "srf"), slot = srf + "-" + sym;
      names_[slot] = a.surface;
      if (!held && rests_on(so->shape, s_.poses.at(name), *sf)) {
        init.push_back({"in-region", {now, srf}});
        init.push_back({"on", {sym, srf}});
      }
      objects.emplace_back(slot, "place");
      objects.emplace_back("bp-" + slot, "base-pose");
      init.push_back({"place-free", {slot}});
      init.push_back({"in-region", {slot, srf}});
      init.push_back({"reachable", {slot, "bp-" + slot}});
      // The stance stands within reach of the surface's nearest point.
      const Eigen::Vector2d lo(sf->x_min, sf->y_min), hi(sf->x_max, sf->y_max);
      poses.push_back({"bp-" + slot, s_.q.head<2>().cwiseMax(lo).cwiseMin(hi), kPickRadius, slot});
    }
  }

  const io::Scene& scene_;
  std::map<std::string, std::string>& names_;
  const State& s_;
  std::map<std::string, std::string> id_;  // "kind:scene name" -> symbol
  std::set<std::string> declared_;         // locations declared as base poses
};

// The bridge as a user skill adds to it.
class BridgeProblem : public SymbolicProblem {
 public:
  explicit BridgeProblem(Bridge& b) : b_(b) {}
  std::string symbol(const std::string& scene_name) override { return b_.scene_symbol(scene_name); }
  void stance(const std::string& name, const Eigen::Vector2d& at, double slack) override {
    b_.poses.push_back({name, at, slack, ""});
    b_.objects.emplace_back(name, "base-pose");
  }
  void object(const std::string& name, const std::string& type) override { b_.objects.emplace_back(name, type); }
  void fact(const std::string& predicate, const std::vector<std::string>& args) override {
    b_.init.push_back({predicate, args});
  }
  void cost(const std::string& function, const std::vector<std::string>& args, double value) override {
    b_.costs.push_back({function, args, to_micro(value)});
  }

 private:
  Bridge& b_;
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

void Engine::protect_placed(const State& s) {
  placed_for_goal_.clear();
  for (const GoalAtom& a : goal_.atoms) {
    if (a.kind != GoalAtom::Kind::kOn || a.object == s.held) continue;
    for (const io::Surface& sf : sc_.scene.surfaces) {
      if (sf.name == a.surface && rests_on(sc_.scene.find_object(a.object)->shape, s.poses.at(a.object), sf)) {
        placed_for_goal_.push_back(a.object);
      }
    }
  }
}

pddl::Problem Engine::goal_problem(const State& s, std::map<std::string, std::string>& names) const {
  Bridge b(sc_.scene, names, s);
  for (const GoalAtom& a : goal_.atoms) b.add_goal_atom(a);
  b.add_facts(s.facts);
  BridgeProblem user(b);
  for (const std::string& action : user_actions_) skills_.find(action)->contribute(user, s);
  b.add_objects(goal_);
  ProblemBuilder pb(domain_, "goal");
  for (const auto& [name, type] : b.objects) pb.object(name, type);
  for (const Atom& f : b.init) pb.fact(f.predicate, f.args);
  for (const BridgePose& x : b.poses) {
    for (const BridgePose& y : b.poses) {
      const double d = x.name == y.name ? 0.0 : drive_bound(std::max(0.0, (x.at - y.at).norm() - x.slack - y.slack));
      pb.cost("drive-cost", {x.name, y.name}, to_micro(d));
    }
  }
  add_arm_costs(pb);
  // Grasp and release costs for every place (now-* and slots alike).
  for (const BridgePose& x : b.poses) {
    if (!x.place.empty()) add_place_costs(pb, x.place);
  }
  for (const Bridge::Cost& c : b.costs) pb.cost(c.function, c.args, c.value);
  for (const Atom& f : b.goal) pb.goal(f.predicate, f.args);
  return pb.problem();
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

}  // namespace ctamp::tamp::detail
