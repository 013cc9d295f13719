#include <gtest/gtest.h>

#include "ctamp/io/world_builder.hpp"

using namespace ctamp;

namespace {

const std::string kExamples = CTAMP_EXAMPLES_DIR;

// A scene around the shipped robot; `extra` is appended to the robot section,
// `objects` is the objects list.
io::Scene scene(const std::string& robot_extra, const std::string& objects, const std::string& base = "[0, 0, 0]") {
  const std::string text = "robot:\n  urdf: robots/mobile_manipulator/mobile_manipulator.urdf\n  base: " + base +
                           "\n  arm_root: arm_base_link\n  tool: tool_link\n  gripper: [left_finger_joint]\n" +
                           robot_extra + "objects:\n" + objects +
                           "task:\n  domain: ../pddl/mobile_manipulator/domain.pddl\n  goal: \"(hand-empty)\"\n";
  return io::load_scene_string(text, kExamples, "scene.yaml");
}

const std::string kTwoBoxes =
    "  - {name: crate, shape: box, size: [0.4, 0.4, 0.4], pose: [2, 0, 0.2, 0], movable: true, mass: 3}\n"
    "  - {name: lid, shape: box, size: [0.4, 0.4, 0.05], pose: [2, 0, 0.425, 0], movable: true}\n";

std::string error_of(const io::Scene& s) {
  try {
    io::build_scene(s);
  } catch (const io::SceneError& e) {
    return e.key_path() + " | " + e.message();
  }
  return "no error";
}

}  // namespace

TEST(WorldBuilder, BuildsTheRobotStartAndWorld) {
  const io::LoadedScene ls = io::build_scene(scene("  arm: {arm_joint_2: 0.5}\n", kTwoBoxes, "[-1, 0.5, 1.57]"));
  ASSERT_TRUE(ls.model);
  EXPECT_EQ(ls.q_start.size(), ls.model->nq());
  EXPECT_DOUBLE_EQ(ls.q_start[0], -1.0);
  EXPECT_DOUBLE_EQ(ls.q_start[1], 0.5);
  EXPECT_DOUBLE_EQ(ls.q_start[2], 1.57);
  const int j2 = ls.model->joint_index("arm_joint_2");
  EXPECT_DOUBLE_EQ(ls.q_start[ls.model->joints()[j2].q_index], 0.5);
  EXPECT_TRUE(ls.world.has_object("crate"));
  EXPECT_TRUE(ls.world.is_movable("lid"));
  EXPECT_EQ(ls.groups.arm_joints.size(), 6u);
  // The lid rests on the crate: a warning, not an error.
  ASSERT_EQ(ls.warnings.size(), 1u);
  EXPECT_NE(ls.warnings[0].find("'crate' and 'lid'"), std::string::npos);
}

TEST(WorldBuilder, RefusesARobotStartingInCollision) {
  const std::string msg = error_of(scene("", kTwoBoxes, "[2, 0, 0]"));
  EXPECT_EQ(msg.substr(0, 13), "robot.base | ");
  EXPECT_NE(msg.find("starts in collision with crate, lid"), std::string::npos) << msg;
}

// The workspace (default x, y in [-5, 5]) bounds the whole robot, not only its
// base's centre: its edges are walls of the world.
TEST(WorldBuilder, TheWorkspaceEdgesAreWalls) {
  const std::string msg = error_of(scene("", kTwoBoxes, "[-4.95, 0, 0]"));
  EXPECT_NE(msg.find("starts in collision with workspace edge x_min"), std::string::npos) << msg;
  const io::LoadedScene ls = io::build_scene(scene("", kTwoBoxes));
  for (const char* side : {"x_min", "x_max", "y_min", "y_max"}) {
    const std::string name = std::string("workspace edge ") + side;
    ASSERT_TRUE(ls.world.has_object(name));
    EXPECT_FALSE(ls.world.is_movable(name));
  }
  // Just outside: an object at the edge touches it, one 2 cm inside does not.
  geometry::CollisionWorld w = ls.world;
  w.set_pose("crate", geometry::Isometry(Eigen::Translation3d(4.78, 0, 0.2)));
  EXPECT_TRUE(w.objects_touching("crate").empty());
  w.set_pose("crate", geometry::Isometry(Eigen::Translation3d(4.85, 0, 0.2)));
  EXPECT_EQ(w.objects_touching("crate"), std::vector<std::string>{"workspace edge x_max"});
}

// A location the robot cannot stand at is a mistake of the scene, named.
TEST(WorldBuilder, ALocationInsideAWallIsRefusedNamingTheWall) {
  const std::string wall = "  - {name: wall, shape: box, size: [0.3, 4, 1], pose: [1, 0, 0.5, 0]}\n";
  io::Scene sc = scene("", wall);
  io::Location inside, clear;
  inside.name = "pantry", inside.base = io::BasePose{1.0, 0.5, 0.0};
  clear.name = "hall", clear.base = io::BasePose{-2.0, 0.0, 0.0};
  sc.locations = {clear, inside};
  const std::string msg = error_of(sc);
  EXPECT_EQ(msg, "locations[1].base | the robot standing at 'pantry' collides with wall") << msg;
  sc.locations = {clear};
  EXPECT_EQ(error_of(sc), "no error");
}

TEST(WorldBuilder, ChecksArmValuesAndNames) {
  EXPECT_EQ(error_of(scene("  arm: {elbow: 0.1}\n", kTwoBoxes)),
            "robot.arm.elbow | no 1-dof joint 'elbow' in the URDF");
  const std::string msg = error_of(scene("  arm: {arm_joint_2: 3.5}\n", kTwoBoxes));
  EXPECT_EQ(msg.substr(0, 20), "robot.arm.arm_joint_");
  EXPECT_NE(msg.find("outside the joint limits"), std::string::npos);
  EXPECT_NE(error_of(scene("", kTwoBoxes, "[9, 0, 0]")).find("outside the workspace"), std::string::npos);
  EXPECT_NE(error_of(scene("  disabled_collisions: [[base_link, nowhere]]\n", kTwoBoxes)).find("unknown link"),
            std::string::npos);
  EXPECT_EQ(error_of(scene("  velocity_limits: {wrist: 1.0}\n", kTwoBoxes)),
            "robot.velocity_limits.wrist | no joint 'wrist' in the URDF");
}

// The elbow folded to its limit puts the forearm into the upper arm: the
// message names the links, so a user knows which pair to disable.
TEST(WorldBuilder, SelfCollisionNamesTheLinks) {
  // "...self collision: LINK and LINK (disable ...)", the links of the URDF.
  const auto names_a_pair = [](const std::string& msg) {
    const std::size_t at = msg.find("self collision: ");
    if (at == std::string::npos) return false;
    const std::string pair = msg.substr(at + 16, msg.find(" (", at) - at - 16);
    const std::size_t sep = pair.find(" and ");
    return sep != std::string::npos && pair.substr(0, 4) == "arm_" && pair.substr(sep + 5, 4) == "arm_";
  };
  const std::string start = error_of(scene("  arm: {arm_joint_3: 2.6}\n", kTwoBoxes));
  EXPECT_EQ(start.substr(0, 12), "robot.arm | ") << start;
  EXPECT_TRUE(names_a_pair(start)) << start;
  const std::string pose = error_of(scene("  poses: {carry: {arm_joint_3: 2.6}}\n", kTwoBoxes));
  EXPECT_EQ(pose.substr(0, 20), "robot.poses.carry | ") << pose;
  EXPECT_TRUE(names_a_pair(pose)) << pose;
}

TEST(WorldBuilder, NamedPosesAreFullConfigurationsAndChecked) {
  const io::LoadedScene ls =
      io::build_scene(scene("  arm: {arm_joint_2: 0.5}\n  poses:\n    carry: {arm_joint_1: 0.3, arm_joint_4: -0.2}\n",
                            kTwoBoxes, "[-1, 0.5, 1.57]"));
  ASSERT_EQ(ls.poses.count("carry"), 1u);
  const Eigen::VectorXd& q = ls.poses.at("carry");
  ASSERT_EQ(q.size(), ls.q_start.size());
  auto at = [&](const Eigen::VectorXd& v, const char* joint) { return v[ls.model->joints()[ls.model->joint_index(joint)].q_index]; };
  EXPECT_DOUBLE_EQ(at(q, "arm_joint_1"), 0.3);
  EXPECT_DOUBLE_EQ(at(q, "arm_joint_4"), -0.2);
  EXPECT_DOUBLE_EQ(at(q, "arm_joint_2"), 0.5);  // not named: the start value
  EXPECT_DOUBLE_EQ(q[0], -1.0);
  EXPECT_EQ(error_of(scene("  poses: {tucked: {elbow: 0.1}}\n", kTwoBoxes)),
            "robot.poses.tucked.elbow | no 1-dof joint 'elbow' in the URDF");
  const std::string msg = error_of(scene("  poses: {carry: {arm_joint_2: 3.5}}\n", kTwoBoxes));
  EXPECT_EQ(msg.substr(0, 31), "robot.poses.carry.arm_joint_2 |");
  EXPECT_NE(msg.find("outside the joint limits"), std::string::npos) << msg;
}
