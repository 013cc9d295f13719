// The whole chain with a robot unlike the shipped one (tests/data/robots/side_grip:
// round base, 7-dof arm, a hand that approaches along x and closes along z, an
// SRDF): NAMO and the table task are planned and executed in the simulated
// world, which checks every grasp against the fingers.
#include <gtest/gtest.h>

#include <string>

#include "../common/time_scale.hpp"
#include "ctamp/execution/executor.hpp"
#include "ctamp/execution/simulated_world.hpp"
#include "ctamp/robot/robot_model.hpp"

using namespace ctamp;
using namespace ctamp::execution;

namespace {

const std::string kScenes = std::string(CTAMP_TEST_DATA_DIR) + "/scenes/";

struct Outcome {
  io::LoadedScene ls;
  ExecutionReport report;
  WorldState truth;
};

Outcome execute_scene(const std::string& file) {
  Outcome r{io::build_scene(io::load_scene(kScenes + file)), {}, {}};
  SimulatedWorld sim(r.ls, {}, {});
  ExecutionOptions opt;
  opt.solver.time_limit = 60;
  opt.solver = test_support::scaled(opt.solver);
  r.report = execute(r.ls, sim, opt);
  r.truth = sim.truth();
  return r;
}

}  // namespace

TEST(OtherRobot, MovesTheBoardOutOfTheDoorway) {
  const Outcome r = execute_scene("side_grip_namo.yaml");
  ASSERT_TRUE(r.report.succeeded) << r.report.message;
  EXPECT_EQ(r.report.replans, 0);
  EXPECT_NEAR(r.truth.q[0], 3.0, 0.05);
  // Moved, and the plan cheaper than the 7 m detour round the wall's end.
  EXPECT_GT((r.truth.find("board")->pose.translation() - Eigen::Vector3d(0, 0, 0.251)).norm(), 0.3);
  EXPECT_LT(r.report.executed_effort, 45.0);
}

TEST(OtherRobot, HoldsTheCanBetweenItsFingers) {
  const Outcome r = execute_scene("side_grip_table.yaml");
  ASSERT_TRUE(r.report.succeeded) << r.report.message;
  ASSERT_EQ(r.truth.held, "can");
  // Between the fingers: in the hand's frame (fingers along x from 4 cm out,
  // closing along z) the can's centre is midway along z, past the finger
  // roots along x and within the hand's width along y.
  robot::KinematicsData d = r.ls.model->make_data();
  robot::forward_kinematics(*r.ls.model, r.truth.q, d);
  const auto& hand = d.link_poses[static_cast<std::size_t>(r.ls.model->link_index("hand"))];
  const Eigen::Vector3d p = hand.inverse() * r.truth.find("can")->pose.translation();
  EXPECT_LT(std::abs(p.z()), 0.01) << p.transpose();
  EXPECT_GT(p.x(), 0.04) << p.transpose();
  EXPECT_LT(p.x(), 0.16) << p.transpose();
  EXPECT_LT(std::abs(p.y()), 0.035) << p.transpose();
}
