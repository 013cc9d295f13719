#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "ctamp/motion/planner.hpp"

using namespace ctamp;
using namespace ctamp::motion;

namespace {

// A point base in a 10 x 10 m room with a wall at x = 0 that has a gap at y in [3, 4].
// Planners see the wall padded by `margin`; the independent re-check uses the real
// wall at a finer step, so corners clipped between two edge checks cannot hide.
bool wall_free(const Eigen::VectorXd& q, double margin) {
  const double x = q[0], y = q[1];
  return !(std::fabs(x) < 0.25 + margin && !(y > 3.0 + margin && y < 4.0 - margin));
}
bool room_valid(const Eigen::VectorXd& q) { return wall_free(q, 0.0); }
bool room_padded(const Eigen::VectorXd& q) { return wall_free(q, 0.01); }

MotionSpace room() {
  MotionSpace m;
  m.has_base = true;
  return m;
}

Eigen::VectorXd q3(double x, double y, double yaw) { return (Eigen::VectorXd(3) << x, y, yaw).finished(); }

// Re-checks a path independently at a fine resolution.
bool path_valid(const std::vector<Eigen::VectorXd>& path, const ValidityFn& valid, double step = 0.005) {
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    Eigen::VectorXd d = path[i + 1] - path[i];
    const int n = std::max(1, static_cast<int>(std::ceil(d.head(2).norm() / step)));
    for (int k = 0; k <= n; ++k) {
      if (!valid(path[i] + d * (static_cast<double>(k) / n))) return false;
    }
  }
  return true;
}

}  // namespace

TEST(MotionPlanner, EveryGeometricPlannerFindsAValidPathThroughTheGap) {
  for (const std::string name : {"kpiece", "lbkpiece", "rrtconnect", "prm"}) {
    SCOPED_TRACE(name);
    MotionQuery q;
    q.start = q3(-3, -3, 0);
    q.goal = q3(3, -3, 0);
    q.planner = name;
    q.termination = Termination::after_seconds(10.0);
    const MotionResult r = plan_motion(room(), room_padded, q);
    ASSERT_EQ(r.status, MotionStatus::kExact) << to_string(r.status);
    EXPECT_TRUE(r.path.front().isApprox(q.start));
    EXPECT_TRUE(r.path.back().isApprox(q.goal));
    EXPECT_TRUE(path_valid(r.path, room_valid));
    // It must pass through the gap: some waypoint segment crosses x = 0 with y in (3, 4).
    bool through_gap = false;
    for (std::size_t i = 0; i + 1 < r.path.size(); ++i) {
      const Eigen::VectorXd& a = r.path[i];
      const Eigen::VectorXd& b = r.path[i + 1];
      if ((a[0] < 0) != (b[0] < 0)) {
        const double y = a[1] + (b[1] - a[1]) * (-a[0]) / (b[0] - a[0]);
        through_gap = through_gap || (y > 3.0 && y < 4.0);
      }
    }
    EXPECT_TRUE(through_gap);
    EXPECT_GT(r.validity_checks, 0u);
  }
}

TEST(MotionPlanner, LowDimensionalArmSpacesWorkWithKpiece) {
  // Two joints; the region q0 in (0.5, 1) is forbidden unless q1 > 1.
  MotionSpace m;
  m.joint_lower = {-2, -2};
  m.joint_upper = {2, 2};
  auto forbidden = [](const Eigen::VectorXd& q, double pad) {
    return q[0] > 0.5 - pad && q[0] < 1.0 + pad && q[1] < 1.0 + pad;
  };
  auto valid = [&](const Eigen::VectorXd& q) { return !forbidden(q, 0.0); };
  auto padded = [&](const Eigen::VectorXd& q) { return !forbidden(q, 0.01); };
  MotionQuery q;
  q.start = Eigen::Vector2d(0, 0);
  q.goal = Eigen::Vector2d(1.5, 0);
  q.termination = Termination::after_seconds(10.0);
  for (const std::string name : {"kpiece", "lbkpiece"}) {
    q.planner = name;
    const MotionResult r = plan_motion(m, padded, q);
    ASSERT_EQ(r.status, MotionStatus::kExact) << name;
    EXPECT_TRUE(path_valid(r.path, valid, 0.002));
  }
  m.joint_lower = {-2};
  m.joint_upper = {2};
  q.start = Eigen::VectorXd::Constant(1, -1.0);
  q.goal = Eigen::VectorXd::Constant(1, 1.0);
  q.planner = "kpiece";
  EXPECT_EQ(plan_motion(m, [](const Eigen::VectorXd&) { return true; }, q).status, MotionStatus::kExact);
}

TEST(MotionPlanner, StatusesForInvalidQueriesAndTimeouts) {
  MotionQuery q;
  q.start = q3(0, 0, 0);  // inside the wall
  q.goal = q3(3, 3, 0);
  EXPECT_EQ(plan_motion(room(), room_valid, q).status, MotionStatus::kInvalidStart);
  q.start = q3(-3, 0, 0);
  q.goal = q3(20, 0, 0);  // out of bounds
  EXPECT_EQ(plan_motion(room(), room_valid, q).status, MotionStatus::kInvalidGoal);
  // A goal enclosed by a ring: no exact path exists; bounded by the termination.
  auto ring = [](const Eigen::VectorXd& v) {
    const double r = std::hypot(v[0] - 3, v[1] - 3);
    return !(r > 0.8 && r < 1.2);
  };
  q.goal = q3(3, 3, 0);
  q.planner = "rrtconnect";
  q.termination = Termination::after_seconds(0.3);
  const MotionResult r = plan_motion(room(), ring, q);
  EXPECT_FALSE(r.exact());
  EXPECT_TRUE(r.path.empty());
  Termination stopped;
  stopped.request_stop();
  q.termination = stopped;
  q.planner = "kpiece";
  EXPECT_FALSE(plan_motion(room(), ring, q).exact());
  q.planner = "astar";
  EXPECT_THROW(plan_motion(room(), ring, q), std::invalid_argument);
  q.planner = "kpiece";
  q.goal = Eigen::Vector2d(1, 1);
  EXPECT_THROW(plan_motion(room(), ring, q), std::invalid_argument);
}

TEST(MotionPlanner, ControlKpieceDrivesTheBaseAsAUnicycle) {
  MotionSpace m = room();
  m.x_min = m.y_min = -2;
  m.x_max = m.y_max = 2;
  MotionQuery q;
  q.start = q3(-1, 0, 0);
  q.goal = q3(1, 0, 0);
  q.planner = "control-kpiece";
  q.goal_tolerance = 0.3;
  q.termination = Termination::after_seconds(10.0);
  const MotionResult r = plan_motion(m, [](const Eigen::VectorXd&) { return true; }, q);
  ASSERT_EQ(r.status, MotionStatus::kExact);
  // At 0.5 m/s at best, 2 m (less the tolerance) takes at least 3.4 s.
  EXPECT_GE(r.control_duration, (2.0 - 0.3) / m.base_linear_velocity - 1e-6);
  EXPECT_LE((r.path.back().head(2) - q.goal.head(2)).norm(), 0.3 + 1e-6);
  MotionSpace arm;
  arm.joint_lower = {-1};
  arm.joint_upper = {1};
  MotionQuery qa;
  qa.start = Eigen::VectorXd::Zero(1);
  qa.goal = Eigen::VectorXd::Constant(1, 0.5);
  qa.planner = "control-kpiece";
  EXPECT_THROW(plan_motion(arm, [](const Eigen::VectorXd&) { return true; }, qa), std::invalid_argument);
}

// Same seed, same path: run the query in two fresh processes (OMPL takes one seed per process).
TEST(MotionPlanner, SameSeedGivesTheSamePath) {
  auto run_child = [](std::uint64_t seed) {
    int fds[2];
    EXPECT_EQ(pipe(fds), 0);
    const pid_t pid = fork();
    if (pid == 0) {
      close(fds[0]);
      seed_motion_planning(seed);
      MotionQuery q;
      q.start = q3(-3, -3, 0);
      q.goal = q3(3, -3, 0);
      q.termination = Termination::after_seconds(10.0);
      const MotionResult r = plan_motion(room(), room_valid, q);
      std::string out;
      for (const auto& p : r.path) out += std::to_string(p[0]) + "," + std::to_string(p[1]) + ";";
      if (write(fds[1], out.data(), out.size()) < 0) _exit(2);
      _exit(r.exact() ? 0 : 1);
    }
    close(fds[1]);
    std::string out;
    char buf[4096];
    ssize_t n;
    while ((n = read(fds[0], buf, sizeof buf)) > 0) out.append(buf, static_cast<std::size_t>(n));
    close(fds[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    return out;
  };
  const std::string a = run_child(12345), b = run_child(12345), c = run_child(999);
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

// Within one process: seeding again restarts OMPL's seed stream, so the
// query after it is the query after the first seeding, and another seed
// another path. Queries planned in between do not shift it.
TEST(MotionPlanner, SeedingAgainGivesTheSamePathInOneProcess) {
  auto run = [](std::uint64_t seed, int before) {
    seed_motion_planning(seed);
    MotionQuery q;
    q.start = q3(-3, -3, 0);
    q.goal = q3(3, -3, 0);
    q.termination = Termination::after_seconds(10.0);
    for (int i = 0; i < before; ++i) plan_motion(room(), room_valid, q);
    const MotionResult r = plan_motion(room(), room_valid, q);
    EXPECT_TRUE(r.exact());
    std::string out;
    for (const auto& p : r.path) out += std::to_string(p[0]) + "," + std::to_string(p[1]) + ";";
    return out;
  };
  const std::string a = run(12345, 0), b = run(12345, 0), c = run(999, 0), d = run(12345, 1);
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_NE(a, d);  // the second query of a stream is not the first
  EXPECT_EQ(run(12345, 1), d);
}

// Every state of the polyline once, whatever the stride order; one invalid
// state anywhere (a thin obstacle between coarse strides) is found.
TEST(PolylineValid, ChecksEveryStateOnceAndFindsASingleBadOne) {
  std::vector<Eigen::VectorXd> path(3, Eigen::VectorXd::Zero(2));
  path[1] << 1.0, 0.0;  // 100 steps at 0.01
  path[2] << 1.0, 0.37;  // 37 steps
  std::vector<Eigen::VectorXd> seen;
  const ValidityFn all = [&](const Eigen::VectorXd& x) {
    seen.push_back(x);
    return true;
  };
  std::uint64_t checks = 0;
  EXPECT_TRUE(polyline_valid(path, 0.01, -1, all, checks));
  EXPECT_EQ(checks, 137u);
  ASSERT_EQ(seen.size(), 137u);
  std::sort(seen.begin(), seen.end(), [](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    return a[0] + a[1] < b[0] + b[1];
  });
  for (std::size_t i = 0; i + 1 < seen.size(); ++i) EXPECT_GT((seen[i + 1] - seen[i]).norm(), 0.009) << i;
  EXPECT_NEAR((seen.back() - path[2]).norm(), 0.0, 1e-12);
  for (const int bad : {1, 63, 64, 99, 100, 101, 136, 137}) {
    const ValidityFn one = [&](const Eigen::VectorXd& x) {
      const double s = x[0] + x[1];  // arc length along this path
      return std::abs(s - 0.01 * bad) > 1e-9;
    };
    checks = 0;
    EXPECT_FALSE(polyline_valid(path, 0.01, -1, one, checks)) << bad;
    EXPECT_LE(checks, 137u);
  }
  // The yaw the short way round: from 3 to -3 rad is 0.28 rad, not 6.
  std::vector<Eigen::VectorXd> turn(2, Eigen::VectorXd::Zero(3));
  turn[0][2] = 3.0;
  turn[1][2] = -3.0;
  checks = 0;
  EXPECT_TRUE(polyline_valid(turn, 0.01, 2, all, checks));
  EXPECT_EQ(checks, 29u);
  EXPECT_THROW(polyline_valid(turn, 0.0, 2, all, checks), std::invalid_argument);
  turn[1][0] = std::nan("");
  EXPECT_THROW(polyline_valid(turn, 0.01, 2, all, checks), std::invalid_argument);
}
