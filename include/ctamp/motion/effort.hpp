#pragma once
/// Effort models: the number the TAMP engine minimises. Execution time is the
/// default; energy is the documented alternative. The planner only sees numbers.

#include <memory>
#include <string>
#include <vector>

#include "ctamp/motion/trajectory.hpp"

namespace ctamp::motion {

/// Discrete actions with a fixed cost.
enum class DiscreteAction { kGrasp, kRelease, kOther };

/// Context of a motion: what the robot carries (kg), and a force (N) its
/// base works against along its travel (an object pushed or pulled over the
/// floor slides with friction: friction * mass * g).
struct MotionContext {
  double carried_mass = 0.0;
  double drag_force = 0.0;
};

class EffortModel {
 public:
  virtual ~EffortModel() = default;
  /// Effort of executing a trajectory.
  virtual double motion(const Trajectory& trajectory, const MotionContext& context) const = 0;
  /// Effort of a discrete action (grasp, release...).
  virtual double action(DiscreteAction a) const = 0;
  /// Effort of `seconds` (s) of work in place that the model has no motion
  /// for (a skill's wiping, pressing, waiting).
  virtual double dwell(double seconds) const = 0;
  /// "time" or "energy", for reports.
  virtual std::string name() const = 0;
};

/// Fixed durations of discrete actions (s).
struct ActionTimes {
  double grasp = 2.0, release = 1.5, other = 1.0;
};

/// Effort = execution time (s): trajectory durations plus fixed action durations.
class TimeEffort final : public EffortModel {
 public:
  explicit TimeEffort(ActionTimes times = {}) : times_(times) {}
  double motion(const Trajectory& t, const MotionContext&) const override { return t.duration(); }
  double action(DiscreteAction a) const override;
  double dwell(double seconds) const override { return seconds; }
  std::string name() const override { return "time"; }

 private:
  ActionTimes times_;
};

/// Effort = energy (J), a documented approximation:
///   E = sum over segments and channels of w_c * |d_c| * (1 + k * m_carried) + P_idle * T
/// where d_c is the channel's displacement (m or rad), w_c a per-channel work
/// coefficient (J/m or J/rad: roughly effort limit times a utilisation factor),
/// k the extra work per carried kilogram, P_idle the power drawn while moving
/// (W) and T the duration; discrete actions cost P_idle times their duration.
/// A drag force F (MotionContext::drag_force) adds its work F * L over the
/// trajectory's linear travel L (the first channel of each segment: the
/// base's distance for a planar base trajectory).
/// A single coefficient applies to every channel of any trajectory; otherwise
/// there is one per channel and a trajectory with another count is refused.
class EnergyEffort final : public EffortModel {
 public:
  EnergyEffort(std::vector<double> channel_work, double per_kg = 0.1, double idle_power = 20.0, ActionTimes times = {});
  double motion(const Trajectory& t, const MotionContext& context) const override;
  double action(DiscreteAction a) const override;
  double dwell(double seconds) const override { return idle_power_ * seconds; }
  std::string name() const override { return "energy"; }

 private:
  std::vector<double> work_;
  double per_kg_, idle_power_;
  ActionTimes times_;
};

/// Makes "time" or "energy" (energy with unit work on every channel; `channels` is
/// not needed any more and ignored); throws std::invalid_argument otherwise.
std::unique_ptr<EffortModel> make_effort_model(const std::string& name, int channels, ActionTimes times = {});

}  // namespace ctamp::motion
