// The skills of the shipped domain's actions, as the registry binds them: a
// pick is fetch (drive to a stance, clear occluders, grasp), the arm back
// holding an object is stow, a place is place_on (carry to a stance over the
// surface, place, tuck), a drive to a location is drive_to (the detour
// against relocations; an object in its way is relocated by pick or slid by
// push or pull). The drives and arm motions that lead to a pick or a
// place are part of that skill, so the tree's steps are the plan's picks,
// stows, places and drives to locations. This file is where the engine reads
// the shipped actions' names.
#include "../engine.hpp"

namespace ctamp::tamp::detail {

namespace {

// A step's branches as the registry answers them.
SkillResult outcomes_of(Branch best, std::vector<Branch> alternatives) {
  SkillResult r;
  if (best.cost == kInf) return r;
  if (alternatives.empty()) alternatives.push_back(std::move(best));
  for (Branch& b : alternatives) {
    r.outcomes.push_back({b.cost, std::move(b.actions), std::move(b.end), std::move(b.moved), b.node});
  }
  return r;
}

// Branches that are all alternatives of one another.
SkillResult branches(std::vector<Branch> all) {
  SkillResult r;
  for (Branch& b : all) r.outcomes.push_back({b.cost, std::move(b.actions), std::move(b.end), std::move(b.moved), b.node});
  return r;
}

// The best branch and its alternatives of a skill that weighs several.
template <typename Refine>
SkillResult with_alternatives(Refine refine) {
  std::vector<Branch> alternatives;
  Branch best = refine(&alternatives);
  return outcomes_of(std::move(best), std::move(alternatives));
}

class BuiltinSkill : public Skill {
 public:
  explicit BuiltinSkill(Engine& e) : e_(e) {}

 protected:
  StandArea workspace() const {
    const io::Scene& sc = e_.scene().scene;
    return {{sc.x_min, sc.y_min}, {sc.x_max, sc.y_max}, 0.0};
  }
  Engine& e_;
};

class PickSkill : public BuiltinSkill {
 public:
  using BuiltinSkill::BuiltinSkill;
  std::optional<TreeAction> step(const PlanStep& a, PlanReading& r) const override {
    r.holding = true;
    return TreeAction{a.action, {a.scene.at(0)}};
  }
  // An object's position is known only for the plan's next step: an earlier
  // step may move any object (an occluder cleared, a blocker relocated).
  StepBound bound(const SkillContext&, const WorldState& s, const TreeAction& a, bool first) const override {
    const Eigen::Vector2d p = s.poses.at(a.args[0]).translation().head<2>();
    return {e_.grasp_effort(), first ? StandArea{p, p, kPickRadius} : workspace()};
  }
  SkillResult refine(SkillContext&, const WorldState& s, const TreeAction& a, double budget) override {
    return with_alternatives([&](std::vector<Branch>* alts) {
      return e_.fetch(State(s, e_.context_node), a.args[0], e_.context_node, alts, budget);
    });
  }
  // An object in the way is picked up, carried to a free placement and put down.
  SkillResult clear(SkillContext&, const WorldState& s, const Blocker& b, double budget) override {
    return branches(e_.relocate(State(s, e_.context_node), b.object, b.path, e_.context_node, b.target, budget));
  }
};

// push, pull: an object in the way slid over the floor. As a step of a task
// plan (never, while the engine declares no slide lines) it is refused.
class SlideSkill : public BuiltinSkill {
 public:
  SlideSkill(Engine& e, Engine::Slide how) : BuiltinSkill(e), how_(how) {}
  SkillResult refine(SkillContext&, const WorldState&, const TreeAction& a, double) override {
    return {{}, FailureReason::kProven, a.name + " as a step of a task plan is not supported (only out of a motion's way)"};
  }
  SkillResult clear(SkillContext&, const WorldState& s, const Blocker& b, double budget) override {
    return branches(e_.slide_aside(State(s, e_.context_node), b, how_, e_.context_node, budget));
  }

 private:
  Engine::Slide how_;
};

// move-arm: a step only when it brings the arm back with an object in the
// hand (stow); every other arm motion is part of a pick's or a place's skill.
class ArmSkill : public BuiltinSkill {
 public:
  using BuiltinSkill::BuiltinSkill;
  std::optional<TreeAction> step(const PlanStep& a, PlanReading& r) const override {
    if (!r.holding || a.symbols.size() < 2 || a.symbols[1] != "tucked") return std::nullopt;
    return TreeAction{a.action, {"carry"}};
  }
  bool drives_itself() const override { return false; }
  SkillResult refine(SkillContext&, const WorldState& s, const TreeAction&, double) override {
    return outcomes_of(e_.stow(State(s, e_.context_node), e_.context_node), {});
  }
};

class PlaceSkill : public BuiltinSkill {
 public:
  using BuiltinSkill::BuiltinSkill;
  std::optional<TreeAction> step(const PlanStep& a, PlanReading& r) const override {
    r.holding = false;
    return TreeAction{a.action, {a.scene.at(0), a.scene.at(1)}};  // the place's surface
  }
  StepBound bound(const SkillContext& c, const WorldState&, const TreeAction& a, bool) const override {
    for (const io::Surface& sf : c.scene().scene.surfaces) {
      if (sf.name == a.args[1]) return {e_.release_effort(), StandArea{{sf.x_min, sf.y_min}, {sf.x_max, sf.y_max}, kPickRadius}};
    }
    return {e_.release_effort(), workspace()};
  }
  SkillResult refine(SkillContext& c, const WorldState& s, const TreeAction& a, double budget) override {
    if (std::string why = too_small(c, a.args[0], a.args[1]); !why.empty()) return {{}, FailureReason::kProven, why};
    return with_alternatives([&](std::vector<Branch>* alts) {
      return e_.place_on(State(s, e_.context_node), a.args[1], e_.context_node, alts, budget);
    });
  }

 private:
  // A placement keeps the object's footprint circle (its half diagonal) on
  // the surface: a surface narrower than that circle holds no placement.
  static std::string too_small(const SkillContext& c, const std::string& object, const std::string& surface) {
    const io::SceneObject* o = c.scene().scene.find_object(object);
    if (!o) return "";
    const double across = 2.0 * o->shape.half_extents().head<2>().norm();
    for (const io::Surface& sf : c.scene().scene.surfaces) {
      if (sf.name != surface || (sf.x_max - sf.x_min > across && sf.y_max - sf.y_min > across)) continue;
      char b[256];
      std::snprintf(b, sizeof b, "%s needs a surface over %.2f m across (its footprint's diagonal); %s is %.2f x %.2f m",
                    object.c_str(), across, surface.c_str(), sf.x_max - sf.x_min, sf.y_max - sf.y_min);
      return b;
    }
    return "";
  }
};

// move-base: a step when it ends at a scene location; a drive to any other
// base pose of the plan (a stance) is the next skill's own.
class DriveSkill : public BuiltinSkill {
 public:
  using BuiltinSkill::BuiltinSkill;
  std::optional<TreeAction> step(const PlanStep& a, PlanReading&) const override {
    const std::string& to = a.scene.at(1);
    const auto& locations = e_.scene().scene.locations;
    const bool location = std::any_of(locations.begin(), locations.end(),
                                      [&](const io::Location& l) { return l.name == to && l.base; });
    if (!location) return std::nullopt;
    return TreeAction{a.action, {to}};
  }
  bool waypoint() const override { return true; }
  StepBound bound(const SkillContext&, const WorldState&, const TreeAction& a, bool) const override {
    const Eigen::Vector2d p = e_.location_pose(a.args[0]).head<2>();
    return {0.0, StandArea{p, p, 0.0}};
  }
  // The detour (or the clear path) ends the step; each move aside of what is
  // in the way is an outcome of its own that ends short of the location, and
  // the root search plans on from it.
  SkillResult refine(SkillContext&, const WorldState& s, const TreeAction& a, double budget) override {
    std::vector<Branch> moves;
    Branch drive = e_.drive_to(State(s, e_.context_node), a.args[0], e_.root_relocations, budget, moves);
    const FailureReason failure = drive.failure;
    SkillResult r = outcomes_of(std::move(drive), {});
    for (Branch& m : moves) {
      r.outcomes.push_back({m.cost, std::move(m.actions), std::move(m.end), std::move(m.moved), m.node});
      r.outcomes.back().replan = true;
    }
    if (r.outcomes.empty()) r.reason = failure;
    return r;
  }
};

}  // namespace

void add_builtin_skills(Engine& e, const pddl::Domain& domain, SkillRegistry& r) {
  r.add("pick", std::make_shared<PickSkill>(e));
  r.add("move-arm", std::make_shared<ArmSkill>(e));
  r.add("place", std::make_shared<PlaceSkill>(e));
  r.add("move-base", std::make_shared<DriveSkill>(e));
  if (domain.find_action("push") >= 0) r.add("push", std::make_shared<SlideSkill>(e, Engine::Slide::kPush));
  if (domain.find_action("pull") >= 0) r.add("pull", std::make_shared<SlideSkill>(e, Engine::Slide::kPull));
}

}  // namespace ctamp::tamp::detail
