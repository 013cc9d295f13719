#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ctamp/motion/effort.hpp"
#include "ctamp/motion/trajectory.hpp"

using namespace ctamp::motion;

namespace {
Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  int i = 0;
  for (double x : v) out[i++] = x;
  return out;
}

// Max |velocity| and |acceleration| per dimension, sampled finely.
void sampled_extremes(const Trajectory& t, Eigen::VectorXd& vmax, Eigen::VectorXd& amax) {
  const int n = static_cast<int>(t.waypoints().front().size());
  vmax = Eigen::VectorXd::Zero(n);
  amax = Eigen::VectorXd::Zero(n);
  const double dt = t.duration() / 20000.0;
  Eigen::VectorXd prev = t.velocity(0.0);
  for (int k = 1; k <= 20000; ++k) {
    const Eigen::VectorXd v = t.velocity(k * dt);
    vmax = vmax.cwiseMax(v.cwiseAbs());
    amax = amax.cwiseMax(((v - prev) / dt).cwiseAbs());
    prev = v;
  }
}
}  // namespace

TEST(Timing, StraightMotionMatchesTheAnalyticTrapezoid) {
  const auto m = TimingModel::per_dimension(vec({1.0}), vec({0.5}));
  for (double d : {0.1, 1.0, 2.0, 5.0, 12.0}) {
    const Trajectory t = time_parameterize({vec({0.0}), vec({d})}, m);
    // Analytic: triangular below v^2/a = 2 m, trapezoid above.
    const double expected = d <= 2.0 ? 2.0 * std::sqrt(d / 0.5) : d / 1.0 + 1.0 / 0.5;
    EXPECT_NEAR(t.duration(), expected, 0.01 * expected) << d;
    EXPECT_NEAR(trapezoid_duration(d, 1.0, 0.5), expected, 1e-12);
    EXPECT_NEAR(t.position(t.duration() / 2)[0], d / 2, 1e-9);  // symmetric profile
    EXPECT_DOUBLE_EQ(t.position(t.duration())[0], d);
  }
}

TEST(Timing, DurationIsMonotoneInDistance) {
  const auto m = TimingModel::per_dimension(vec({1.5, 0.7}), vec({2.0, 1.0}));
  double last = 0.0;
  for (int i = 1; i <= 200; ++i) {
    const double d = 0.02 * i;
    const double t = time_parameterize({vec({0, 0}), vec({d, 0.3 * d})}, m).duration();
    EXPECT_GT(t, last);
    last = t;
  }
}

TEST(Timing, LimitsAreNeverExceededAndJointsArriveTogether) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-2, 2);
  const Eigen::VectorXd v = vec({1.0, 2.0, 0.5}), a = vec({1.5, 3.0, 0.8});
  const auto m = TimingModel::per_dimension(v, a);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Eigen::VectorXd> path;
    for (int k = 0; k < 5; ++k) path.push_back(vec({u(rng), u(rng), u(rng)}));
    const Trajectory t = time_parameterize(path, m);
    Eigen::VectorXd vmax, amax;
    sampled_extremes(t, vmax, amax);
    for (int i = 0; i < 3; ++i) {
      EXPECT_LE(vmax[i], v[i] * (1 + 1e-6));
      EXPECT_LE(amax[i], a[i] * 1.01);  // finite differences blur the switch points
    }
    for (std::size_t k = 0; k < path.size(); ++k) {
      EXPECT_TRUE(t.position(t.times()[k]).isApprox(path[k], 1e-9)) << k;
      EXPECT_LT(t.velocity(t.times()[k]).norm(), 1e-6);  // rest at every waypoint
    }
  }
}

TEST(Timing, PlanarBaseSharesOneLinearChannelAndWrapsYaw) {
  const auto base = TimingModel::planar_base(0.5, 0.5, 1.0, 1.0);
  // 3-4-5 triangle: 5 m of linear motion, no turn.
  const Trajectory t = time_parameterize({vec({0, 0, 0}), vec({3, 4, 0})}, base);
  EXPECT_NEAR(t.duration(), trapezoid_duration(5.0, 0.5, 0.5), 1e-9);
  // From +3 rad to -3 rad is 0.28 rad the short way.
  const Trajectory turn = time_parameterize({vec({0, 0, 3.0}), vec({0, 0, -3.0})}, base);
  EXPECT_NEAR(turn.duration(), trapezoid_duration(2 * M_PI - 6.0, 1.0, 1.0), 1e-9);
  EXPECT_NEAR(base_motion_lower_bound(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(3, 4, 0), base), t.duration(), 1e-12);
  // A detour is never faster than the straight line.
  const Trajectory detour = time_parameterize({vec({0, 0, 0}), vec({3, 0, 0}), vec({3, 4, 0})}, base);
  EXPECT_GT(detour.duration(), t.duration());
}

TEST(Timing, BadModelsAreRefused) {
  EXPECT_THROW(time_parameterize({}, TimingModel::per_dimension(vec({1}), vec({1}))), std::invalid_argument);
  EXPECT_THROW(time_parameterize({vec({0, 0})}, TimingModel::per_dimension(vec({1}), vec({1}))), std::invalid_argument);
  EXPECT_THROW(time_parameterize({vec({0}), vec({1})}, TimingModel::per_dimension(vec({0}), vec({1}))),
               std::invalid_argument);
  const Trajectory still = time_parameterize({vec({1}), vec({1})}, TimingModel::per_dimension(vec({1}), vec({1})));
  EXPECT_EQ(still.duration(), 0.0);
}

TEST(Effort, TimeAndEnergyModels) {
  const auto m = TimingModel::per_dimension(vec({1.0, 1.0}), vec({1.0, 1.0}));
  const Trajectory t = time_parameterize({vec({0, 0}), vec({2, 1})}, m);
  TimeEffort time({3.0, 2.0, 1.0});
  EXPECT_DOUBLE_EQ(time.motion(t, {}), t.duration());
  EXPECT_DOUBLE_EQ(time.action(DiscreteAction::kGrasp), 3.0);
  EnergyEffort energy({10.0, 5.0}, 0.5, 2.0);
  const double free = energy.motion(t, {});
  EXPECT_NEAR(free, 10.0 * 2 + 5.0 * 1 + 2.0 * t.duration(), 1e-9);
  EXPECT_NEAR(energy.motion(t, {4.0}), (10.0 * 2 + 5.0 * 1) * 3.0 + 2.0 * t.duration(), 1e-9);
  EXPECT_THROW(make_effort_model("money", 2), std::invalid_argument);
  EXPECT_EQ(make_effort_model("energy", 2)->name(), "energy");
}

// The engine costs base (2 channels), arm (one per joint) and whole-body
// trajectories with one energy model: a single coefficient serves them all,
// and a per-channel model refuses a trajectory with another channel count.
TEST(Effort, EnergyWithOneCoefficientCostsAnyGroup) {
  const auto base = TimingModel::planar_base(0.5, 0.5, 1.0, 1.0);
  const Trajectory drive = time_parameterize({vec({0, 0, 0}), vec({3, 4, 0.5})}, base);
  const auto arm = TimingModel::per_dimension(vec({1, 1, 1, 1, 1, 1}), vec({1, 1, 1, 1, 1, 1}));
  const Trajectory reach = time_parameterize({vec({0, 0, 0, 0, 0, 0}), vec({0.5, -0.2, 0.1, 0, 0, 0.3})}, arm);
  const auto model = make_effort_model("energy", 9);
  EXPECT_NEAR(model->motion(drive, {}), (5.0 + 0.5) * (1 + 0.1 * 0) + 20.0 * drive.duration(), 1e-9);
  EXPECT_NEAR(model->motion(reach, {2.0}), (0.5 + 0.2 + 0.1 + 0.3) * (1 + 0.1 * 2) + 20.0 * reach.duration(), 1e-9);
  EnergyEffort per_channel({1.0, 2.0, 3.0});
  EXPECT_THROW(per_channel.motion(drive, {}), std::invalid_argument);
}

// Pushing an object: its sliding friction is work along the base's travel
// (5 m here); time does not see it.
TEST(Effort, DragForceIsWorkAlongTheLinearTravel) {
  const auto base = TimingModel::planar_base(0.2, 0.5, 1.0, 1.0);
  const Trajectory push = time_parameterize({vec({0, 0, 0}), vec({3, 4, 0})}, base);
  const auto energy = make_effort_model("energy", 3);
  EXPECT_NEAR(energy->motion(push, {0.0, 100.0}) - energy->motion(push, {}), 100.0 * 5.0, 1e-9);
  TimeEffort time;
  EXPECT_DOUBLE_EQ(time.motion(push, {0.0, 100.0}), push.duration());
}
