#include "ctamp/motion/effort.hpp"

#include <stdexcept>

namespace ctamp::motion {

double TimeEffort::action(DiscreteAction a) const {
  switch (a) {
    case DiscreteAction::kGrasp: return times_.grasp;
    case DiscreteAction::kRelease: return times_.release;
    case DiscreteAction::kOther: return times_.other;
  }
  return 0.0;
}

EnergyEffort::EnergyEffort(std::vector<double> channel_work, double per_kg, double idle_power, ActionTimes times)
    : work_(std::move(channel_work)), per_kg_(per_kg), idle_power_(idle_power), times_(times) {
  for (double w : work_) {
    if (!(w >= 0)) throw std::invalid_argument("energy effort: work coefficients must be >= 0");
  }
  if (!(per_kg_ >= 0) || !(idle_power_ >= 0)) throw std::invalid_argument("energy effort: negative coefficient");
}

double EnergyEffort::motion(const Trajectory& t, const MotionContext& context) const {
  double e = idle_power_ * t.duration();
  const double load = 1.0 + per_kg_ * context.carried_mass;
  for (const Eigen::VectorXd& d : t.channel_displacements()) {
    if (d.size() > 0) e += context.drag_force * d[0];
    // One coefficient serves every channel of every group (base: 2, arm: one per joint).
    if (work_.size() == 1) {
      e += work_[0] * d.sum() * load;
      continue;
    }
    if (static_cast<std::size_t>(d.size()) != work_.size()) {
      throw std::invalid_argument("energy effort: " + std::to_string(work_.size()) + " channels configured, trajectory has " +
                                  std::to_string(d.size()));
    }
    for (int c = 0; c < d.size(); ++c) e += work_[c] * d[c] * load;
  }
  return e;
}

double EnergyEffort::action(DiscreteAction a) const {
  switch (a) {
    case DiscreteAction::kGrasp: return idle_power_ * times_.grasp;
    case DiscreteAction::kRelease: return idle_power_ * times_.release;
    case DiscreteAction::kOther: return idle_power_ * times_.other;
  }
  return 0.0;
}

std::unique_ptr<EffortModel> make_effort_model(const std::string& name, int channels, ActionTimes times) {
  if (name == "time") return std::make_unique<TimeEffort>(times);
  // Unit work on every channel: one coefficient, so that base, arm and
  // whole-body trajectories (2, n and 2 + n channels) are all costed.
  (void)channels;
  if (name == "energy") return std::make_unique<EnergyEffort>(std::vector<double>{1.0}, 0.1, 20.0, times);
  throw std::invalid_argument("unknown effort model '" + name + "' (expected time or energy)");
}

}  // namespace ctamp::motion
