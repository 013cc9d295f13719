#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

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

namespace {
const std::string kTestData = CTAMP_TEST_DATA_DIR;

// A scene around the test robot side_grip (its hand approaches along x and
// closes along z); `robot_extra` goes into the robot section.
io::Scene side_grip(const std::string& robot_extra) {
  const std::string text = "robot:\n  urdf: robots/side_grip/side_grip.urdf\n  base: [0, 0, 0]\n" + robot_extra +
                           "task:\n  domain: " + kExamples + "/../pddl/mobile_manipulator/domain.pddl\n"
                           "  goal: \"(hand-empty)\"\n";
  return io::load_scene_string(text, kTestData, "scene.yaml");
}

std::string scene_error(const std::string& robot_extra) {
  try {
    return error_of(side_grip(robot_extra));
  } catch (const io::SceneError& e) {
    return e.what();
  }
}
}  // namespace

TEST(WorldBuilder, AToolGivenAsAMapIsAFrameWithTheSceneAxes) {
  const io::LoadedScene ls = io::build_scene(side_grip(
      "  srdf: robots/side_grip/side_grip.srdf\n  tool: {link: hand, approach: x, closing: z, xyz: [0.04, 0, 0]}\n"));
  const int tool = ls.model->link_index(io::kToolFrame);
  ASSERT_GE(tool, 0);
  EXPECT_EQ(ls.groups.tool_link, tool);
  robot::KinematicsData d = ls.model->make_data();
  robot::forward_kinematics(*ls.model, ls.q_start, d);
  const auto& hand = d.link_poses[static_cast<std::size_t>(ls.model->link_index("hand"))];
  const auto& frame = d.link_poses[static_cast<std::size_t>(tool)];
  // The tool frame's z is the hand's x, its y the hand's z, 4 cm out along x.
  EXPECT_TRUE(frame.linear().col(2).isApprox(hand.linear().col(0), 1e-12));
  EXPECT_TRUE(frame.linear().col(1).isApprox(hand.linear().col(2), 1e-12));
  EXPECT_TRUE(frame.translation().isApprox(hand * Eigen::Vector3d(0.04, 0, 0), 1e-12));
}

TEST(WorldBuilder, TheSrdfGivesArmGripperPairsAndNamedPoses) {
  const io::LoadedScene ls = io::build_scene(
      side_grip("  srdf: robots/side_grip/side_grip.srdf\n  tool: {link: hand, approach: x, closing: z}\n"
                "  poses: {tucked: stow, carry: transport}\n"));
  EXPECT_EQ(ls.scene.robot.arm_root, "shoulder_mount");
  EXPECT_EQ(ls.scene.robot.gripper, std::vector<std::string>{"finger_a_joint"});
  EXPECT_EQ(ls.groups.arm_joints.size(), 7u);
  ASSERT_EQ(ls.poses.count("carry"), 1u);
  EXPECT_DOUBLE_EQ(ls.poses.at("carry")[ls.model->joints()[ls.model->joint_index("a4_joint")].q_index], 1.0);
}

// The SRDF's disabled pairs are exempt from self collision: a pose with the
// forearm folded onto the upper arm is refused naming the pair, and accepted
// once an SRDF disables it.
TEST(WorldBuilder, TheSrdfsDisabledPairsAreNotChecked) {
  const std::string folded = "  arm_root: shoulder_mount\n  tool: hand\n  gripper: [finger_a_joint]\n"
                             "  arm: {a2_joint: 0.3, a4_joint: 1.4}\n";
  EXPECT_NE(scene_error(folded).find("the robot starts in self collision: a2 and a4"), std::string::npos)
      << scene_error(folded);
  const auto dir = std::filesystem::temp_directory_path() / ("ctamp_srdf_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "fold.srdf") << "<robot name=\"side_grip\">\n"
                                      "  <disable_collisions link1=\"a4\" link2=\"a2\" reason=\"User\"/>\n</robot>\n";
  EXPECT_EQ(scene_error(folded + "  srdf: " + (dir / "fold.srdf").string() + "\n"), "no error");
  std::filesystem::remove_all(dir);
}

TEST(WorldBuilder, ToolAndSrdfMistakesNameTheKey) {
  EXPECT_NE(scene_error("  tool: {link: hand, approach: x, closing: -x}\n")
                .find("robot.tool.closing: the closing axis must be perpendicular to the approach axis"),
            std::string::npos);
  EXPECT_NE(scene_error("  tool: {link: hand, approach: w}\n").find("unknown axis 'w' (allowed: x, y, z, -x, -y, -z)"),
            std::string::npos);
  EXPECT_NE(scene_error("  arm_root: shoulder_mount\n  tool: {link: palm}\n").find("robot.tool.link | no link 'palm'"),
            std::string::npos);
  EXPECT_NE(scene_error("  tool: hand\n  poses: {tucked: stow}\n")
                .find("robot.poses.tucked: names a group state, but robot.srdf is not given"),
            std::string::npos);
  EXPECT_NE(scene_error("  srdf: robots/side_grip/side_grip.srdf\n  poses: {tucked: folded}\n")
                .find("robot.poses.tucked | no group state 'folded'"),
            std::string::npos);
  // Without an SRDF the arm must be named.
  EXPECT_NE(scene_error("").find("arm_root and tool are needed"), std::string::npos);
}
