// The engine as a user skill's SkillContext: its drives are the move-base
// skill's search (the detour against relocations of what is in the way), its
// arm motions full queries; both counted against the step's budgets and
// chained in the exported KTree from the node the step started at.
#include "engine.hpp"

namespace ctamp::tamp::detail {

SkillResult Engine::drive(const WorldState& s, const Eigen::Vector3d& base, const std::string& label, double budget) {
  SkillResult r;
  incumbent_ = budget;
  const std::size_t failures_before = failures_.size();
  Branch b = refine_move(State(s, context_node), base, 0, 0.0, context_node, label);
  if (b.cost == kInf) {
    for (std::size_t i = failures_before; i < failures_.size(); ++i) r.why += (r.why.empty() ? "" : "; ") + failures_[i];
    std::string why;
    r.reason = out_of_budget(why) ? FailureReason::kBudget : b.failure;
    return r;
  }
  context_node = b.node;
  r.outcomes.push_back({b.cost, std::move(b.actions), std::move(b.end), std::move(b.moved), b.node});
  return r;
}

SkillResult Engine::move_arm(const WorldState& s, const Eigen::VectorXd& q, const std::string& label) {
  SkillResult r;
  if (q.size() != s.q.size()) {
    r.reason = FailureReason::kProven;
    r.why = "move_arm to " + label + ": a configuration of " + std::to_string(q.size()) + " values for a robot of " +
            std::to_string(s.q.size());
    return r;
  }
  const State from(s, context_node);
  auto rm = motion_for(from);
  const auto m = query(*rm, motion::Group::kArm, s.q, rm->extract(motion::Group::kArm, q), CheckMode::kAll, carried_mass(from));
  if (!m.exact()) {
    r.why = "no arm motion to " + label + " (" + motion::to_string(m.status) + (m.collision.empty() ? "" : ": " + m.collision) + ")";
    if (m.status == motion::MotionStatus::kInvalidGoal || m.status == motion::MotionStatus::kInvalidStart) {
      r.reason = FailureReason::kProven;
    }
    return r;
  }
  SkillOutcome o;
  o.effort = m.effort;
  o.actions.push_back({"move-arm", {label}, m.trajectory.duration(), m.effort, m.path, m.trajectory, {}, Isometry::Identity()});
  o.end = moved_to(from, m.path.back());
  o.ktree_node = context_node = add_node("arm at " + label, m.effort, context_node, "move-arm");
  r.outcomes.push_back(std::move(o));
  return r;
}

}  // namespace ctamp::tamp::detail
