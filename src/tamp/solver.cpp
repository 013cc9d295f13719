// Traverse on a KTree (Castaman et al., Alg. 1-3), for navigation among movable
// objects: each move-base edge is refined by a lazy query (its effort is the
// admissible bound, its contacts the candidate obstacles) and a full query
// (the detour); each blocking object spawns relocation branches whose symbolic
// part comes from the task planner (TP(v, s): pick it, carry it, place it) and
// whose remainder is Traverse again from the new state (TP(s, child)).
// The lazy bound prunes; the incumbent c* is the best complete plan found.
#include "ctamp/tamp/solver.hpp"

#include "ctamp/tamp/session.hpp"
#include "engine.hpp"

namespace ctamp::tamp {

std::string to_string(Status s) {
  switch (s) {
    case Status::kSolved: return "solved";
    case Status::kUnsolvable: return "unsolvable";
    case Status::kLimitReached: return "limit reached";
  }
  return "?";
}

std::vector<std::string> unmet_goal(const io::LoadedScene& scene, const Solution& solution, const SkillRegistry* skills) {
  const Goal goal =
      parse_goal(scene.scene, pddl::parse_domain_file(scene.scene.task.domain), skills ? skills->actions() : std::vector<std::string>{});
  const FinalState& f = solution.final_state;
  GoalCheckState st{f.x, f.y, {}, f.held, {f.facts.begin(), f.facts.end()}};
  for (const auto& [name, p] : f.objects) {
    geometry::Isometry pose = geometry::Isometry::Identity();
    pose.translation() << p[0], p[1], p[2];
    pose.linear() = Eigen::AngleAxisd(p[3], Eigen::Vector3d::UnitZ()).toRotationMatrix();
    st.poses[name] = pose;
  }
  return unmet(goal, scene.scene, st);
}

Solution solve(const io::LoadedScene& scene, const SolverOptions& options) { return Session().solve(scene, options); }

}  // namespace ctamp::tamp
