// A skill of one's own: wiping a table top, an action the shipped domain does
// not have. domain.pddl adds `wipe ?s ?b` (the robot at base pose ?b wipes
// surface ?s) to a copy of the shipped domain; this program binds it to
// WipeSkill and plans wipe.yaml's goal, (and (wiped table_top) (robot-at start)).
//
// What the skill does for the engine:
//   contribute  a stance per surface and the wipe's cost for TP(s, goal)
//   bound       an admissible effort (the wipe's own) and where it stands
//   refine      drive to a stance beside the surface (the engine's drive:
//               detour or moving what is in the way), then wipe in place
//
//   custom_skill SCENE.yaml        exit 0 solved and the goal checked, 2 bad
//                                  input, 10 not solved
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "ctamp/io/world_builder.hpp"
#include "ctamp/motion/effort.hpp"
#include "ctamp/tamp/skill.hpp"

namespace {

using namespace ctamp;

class WipeSkill : public tamp::Skill {
 public:
  // `seconds_per_m2`: how long a square metre takes; `standoff`: how far (m)
  // the base centre stands from the surface's edge to wipe it.
  WipeSkill(const io::Scene& scene, double seconds_per_m2, double standoff)
      : scene_(scene), rate_(seconds_per_m2), standoff_(standoff) {}

  void contribute(tamp::SymbolicProblem& p, const tamp::WorldState& s) const override {
    for (const io::Surface& sf : scene_.surfaces) {
      const std::string sym = p.symbol(sf.name), stance = "bp-wipe-" + sym;
      // Within the standoff of the surface's point nearest the robot.
      const Eigen::Vector2d lo(sf.x_min, sf.y_min), hi(sf.x_max, sf.y_max);
      p.stance(stance, s.q.head<2>().cwiseMax(lo).cwiseMin(hi), standoff_);
      p.fact("wipes-from", {sym, stance});
      p.cost("wipe-cost", {sym}, seconds(sf));
    }
  }

  tamp::StepBound bound(const tamp::SkillContext& c, const tamp::WorldState&, const tamp::TreeAction& a,
                        bool) const override {
    const io::Surface& sf = surface(a.args.at(0));
    return {c.effort_model().dwell(seconds(sf)), tamp::StandArea{{sf.x_min, sf.y_min}, {sf.x_max, sf.y_max}, standoff_}};
  }

  // A stance at the middle of each side of the surface, facing it; every one
  // the robot reaches is an outcome (Traverse keeps the cheapest).
  tamp::SkillResult refine(tamp::SkillContext& c, const tamp::WorldState& s, const tamp::TreeAction& a,
                           double budget) override {
    const io::Surface& sf = surface(a.args.at(0));
    const double work = seconds(sf), effort = c.effort_model().dwell(work);
    const Eigen::Vector2d centre((sf.x_min + sf.x_max) / 2, (sf.y_min + sf.y_max) / 2);
    const Eigen::Vector2d half((sf.x_max - sf.x_min) / 2 + standoff_, (sf.y_max - sf.y_min) / 2 + standoff_);
    tamp::SkillResult out;
    for (const Eigen::Vector2d side : {Eigen::Vector2d(-1, 0), Eigen::Vector2d(1, 0), Eigen::Vector2d(0, -1), Eigen::Vector2d(0, 1)}) {
      const Eigen::Vector2d at = centre + side.cwiseProduct(half);
      const Eigen::Vector3d base(at.x(), at.y(), std::atan2(-side.y(), -side.x()));
      tamp::SkillResult d = c.drive(s, base, "wipe " + sf.name, budget - effort);
      if (d.outcomes.empty()) {
        out.why += (out.why.empty() ? "" : "; ") + d.why;
        continue;
      }
      tamp::SkillOutcome o = std::move(d.outcomes.front());
      tamp::SolvedAction wipe;
      wipe.name = "wipe";
      wipe.args = {sf.name};
      wipe.duration = work;
      wipe.effort = effort;
      o.actions.push_back(wipe);
      o.effort += effort;
      o.end.facts.insert({"wiped", sf.name});
      o.ktree_node = -1;  // the engine adds the node where the wipe ends
      out.outcomes.push_back(std::move(o));
    }
    return out;
  }

 private:
  const io::Surface& surface(const std::string& name) const {
    for (const io::Surface& sf : scene_.surfaces) {
      if (sf.name == name) return sf;
    }
    throw std::invalid_argument("wipe: no surface '" + name + "'");
  }
  double seconds(const io::Surface& sf) const { return rate_ * (sf.x_max - sf.x_min) * (sf.y_max - sf.y_min); }

  const io::Scene& scene_;
  double rate_, standoff_;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: custom_skill SCENE.yaml\n";
    return 2;
  }
  try {
    const io::LoadedScene scene = io::build_scene(io::load_scene(argv[1]));
    // 20 s a square metre; the base's centre 0.55 m off the edge (the
    // shipped robot's base is 0.6 x 0.5 m).
    constexpr double kSecondsPerM2 = 20.0, kStandoff = 0.55;
    auto skills = std::make_shared<tamp::SkillRegistry>();
    skills->add("wipe", std::make_shared<WipeSkill>(scene.scene, kSecondsPerM2, kStandoff));
    tamp::SolverOptions options;
    options.skills = skills;
    const tamp::Solution sol = tamp::solve(scene, options);
    std::printf("%s", tamp::to_string(sol.status).c_str());
    if (sol.status != tamp::Status::kSolved) {
      std::printf(": %s\n", sol.message.c_str());
      return 10;
    }
    std::printf(": total effort %.2f s\n", sol.total_effort);
    for (const tamp::SolvedAction& a : sol.actions) {
      std::printf("  %-9s", a.name.c_str());
      for (const std::string& x : a.args) std::printf(" %s", x.c_str());
      std::printf("  %.2f s\n", a.duration);
    }
    for (const std::string& m : tamp::unmet_goal(scene, sol, skills.get())) {
      std::printf("goal not met: %s\n", m.c_str());
      return 10;
    }
    std::printf("goal met: %zu fact(s) set by skills\n", sol.final_state.facts.size());
    return 0;
  } catch (const io::SceneError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
}
