#pragma once
/// A simulated World on the collision world: the true state of the scene
/// (which may differ from what the planner believes), a sensor of limited
/// range, and scripted, seeded faults (io/events.hpp). Contacts of the
/// fingers and palm, and of the hand with the object the tool is at (within
/// 0.1 m), are not simulated: they close on what they grasp. Every other
/// contact stops the robot before it happens. No physics: objects do not slide.

#include <cstdint>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "ctamp/execution/conditional.hpp"
#include "ctamp/execution/world.hpp"
#include "ctamp/io/events.hpp"
#include "ctamp/io/world_builder.hpp"

namespace ctamp::execution {

struct SimulationOptions {
  double sensor_range = std::numeric_limits<double>::infinity();  ///< m, from the base to an object's centre
  std::uint64_t seed = 1;   ///< drives every random choice of the simulation
  double grasp_margin = 0.04;  ///< m: how far the tool may be from the object for a grasp to hold
  /// s between the samples of SimulatedWorld::recording() (a grasp, a release
  /// and a fault are always sampled); 0: nothing is recorded.
  double record_period = 0.0;
};

/// The true state at one time of a simulated execution, for a viewer.
struct TruthSample {
  double time = 0.0;  ///< s of execution
  Eigen::VectorXd q;
  std::vector<std::pair<std::string, geometry::Isometry>> objects;  ///< every object there is then
  std::string held;
};

/// A fault as it happened.
struct InjectedFault {
  io::FaultSpec::Type type;
  double time = 0.0;    ///< s of simulated time
  std::string what;     ///< e.g. "board fell at (1.20, 0.40)"
  bool injected = false;  ///< false: it could not happen (nothing held at the end, no free place)
};

class SimulatedWorld : public World {
 public:
  /// `truth` is the real scene (the planner may be given another one).
  SimulatedWorld(const io::LoadedScene& truth, std::vector<io::FaultSpec> faults, SimulationOptions options = {});

  void on_plan(const std::vector<tamp::SolvedAction>& actions) override;
  void begin_action(const tamp::SolvedAction& action) override;
  StepStatus move_to(const Eigen::VectorXd& q, double dt) override;
  StepStatus slide_to(const Eigen::VectorXd& q, const std::string& object, double dt) override;
  bool can_slide() const override { return true; }
  StepStatus grasp(const std::string& object, double duration) override;
  StepStatus release(double duration) override;
  Observation observe() const override;

  double time() const { return time_; }
  /// The true states over time (SimulationOptions::record_period), from the start.
  const std::vector<TruthSample>& recording() const { return recording_; }
  /// The shapes of every object that ever was, new ones included (by name).
  const std::vector<io::SceneObject>& objects_ever() const { return objects_ever_; }
  /// The true state: robot, every object, the hand.
  const WorldState& truth() const { return state_; }
  /// What happened to every scripted fault (those not yet due are absent).
  const std::vector<InjectedFault>& log() const { return log_; }
  /// Faults that never became due or could not happen by the end.
  std::vector<InjectedFault> pending() const;

 private:
  struct Pending {
    io::FaultSpec spec;
    bool done = false;
  };
  void fire_due(bool arm_motion_starts);
  void drop_held();
  bool place_obstacle(io::SceneObject object, const io::FaultSpec& f, std::string& where);
  std::vector<geometry::Isometry> link_poses(const Eigen::VectorXd& q) const;
  void settle(const std::string& name);
  void record(bool always);
  StepStatus grasp_now(const std::string& object, double duration);

  io::LoadedScene base_;
  geometry::CollisionWorld world_;  // robot bodies without fingers and palm
  WorldState state_;
  std::vector<Pending> faults_;
  std::vector<InjectedFault> log_;
  SimulationOptions options_;
  std::mt19937_64 rng_;
  std::vector<int> touch_;
  double time_ = 0.0;
  double nominal_ = -1.0;  // duration of the first plan (s)
  std::vector<std::vector<Eigen::Vector2d>> plan_paths_;  // base path of each action of the plan being run
  int cursor_ = -1;                                       // the action being run
  geometry::Isometry in_tool_ = geometry::Isometry::Identity();  // held object in the tool frame
  std::map<std::string, int> grasp_failures_;  // scripted failures left, by object ("" = any)
  std::vector<TruthSample> recording_;
  std::vector<io::SceneObject> objects_ever_;
  std::size_t recorded_faults_ = 0;  // log_ entries when last sampled
};

/// Every object accounted for: the belief has every object the truth has that
/// was ever seen, at its true pose (within `tolerance` m), no object the truth
/// lacks, and the same held object. Problems are listed by name.
struct Accounting {
  bool ok = true;
  std::vector<std::string> problems;
};
Accounting account(const WorldState& belief, const WorldState& truth, const std::vector<std::string>& ever_seen,
                   double tolerance = 0.05);

}  // namespace ctamp::execution
