// SRDF reading and its errors, tool frames added to a model, on the test robot
// tests/data/robots/side_grip (built unlike the shipped one).
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "ctamp/robot/robot_model.hpp"
#include "ctamp/robot/srdf.hpp"

using namespace ctamp;
using namespace ctamp::robot;

namespace {

const std::string kRobot = std::string(CTAMP_TEST_DATA_DIR) + "/robots/side_grip";

std::shared_ptr<const RobotModel> side_grip() {
  static auto m = RobotModel::load_urdf(kRobot + "/side_grip.urdf");
  return m;
}

std::string srdf_error(const std::string& xml, bool check = true) {
  try {
    const Srdf s = read_srdf_string(xml, "test.srdf");
    if (check) check_srdf(s, *side_grip());
    srdf_arm(s, *side_grip());
  } catch (const SrdfError& e) {
    return e.what();
  }
  return "no error";
}

const std::string kArm =
    "<group name=\"arm\"><chain base_link=\"shoulder_mount\" tip_link=\"hand\"/></group>\n"
    "<group name=\"hand\"><joint name=\"finger_a_joint\"/></group>\n";

}  // namespace

TEST(Srdf, ReadsGroupsEndEffectorStatesAndPairs) {
  const Srdf s = read_srdf(kRobot + "/side_grip.srdf");
  EXPECT_EQ(s.robot_name, "side_grip");
  ASSERT_EQ(s.groups.size(), 2u);
  EXPECT_EQ(s.groups[0].chains.front(), std::make_pair(std::string("shoulder_mount"), std::string("hand")));
  EXPECT_EQ(s.groups[1].links.size(), 3u);
  ASSERT_EQ(s.end_effectors.size(), 1u);
  EXPECT_EQ(s.end_effectors[0].parent_group, "arm");
  ASSERT_NE(s.group_state("transport"), nullptr);
  EXPECT_DOUBLE_EQ(s.group_state("transport")->values.at("a4_joint"), 1.0);
  EXPECT_EQ(s.group_state("nothing"), nullptr);
  EXPECT_EQ(s.disabled_pairs.size(), 4u);
  EXPECT_NO_THROW(check_srdf(s, *side_grip()));
  // The arm the planner takes: the chain, the end effector's link, the
  // fingers' active joint (finger_b_joint mimics it and is left out).
  const SrdfArm arm = srdf_arm(s, *side_grip());
  EXPECT_EQ(arm.arm_root, "shoulder_mount");
  EXPECT_EQ(arm.tool, "hand");
  EXPECT_EQ(arm.gripper_joints, std::vector<std::string>{"finger_a_joint"});
}

TEST(Srdf, ErrorsNameFileLineAndWhat) {
  EXPECT_NE(srdf_error("<robot name=\"r\">\n<group name=\"arm\">\n</robot>").find("test.srdf:3"), std::string::npos)
      << srdf_error("<robot name=\"r\">\n<group name=\"arm\">\n</robot>");
  EXPECT_NE(srdf_error("<robot>\n<group>\n</group></robot>").find("test.srdf:2:1: <group> needs the attribute 'name'"),
            std::string::npos);
  const std::string bad_link = "<robot>\n" + kArm + "<disable_collisions link1=\"hand\" link2=\"elbow\"/>\n</robot>";
  EXPECT_NE(srdf_error(bad_link).find("test.srdf:4: disable_collisions names link 'elbow', not a link of the URDF"),
            std::string::npos)
      << srdf_error(bad_link);
  const std::string out_of_range = "<robot>\n" + kArm +
                                   "<group_state name=\"up\" group=\"arm\"><joint name=\"a2_joint\" value=\"3\"/>"
                                   "</group_state>\n</robot>";
  EXPECT_NE(srdf_error(out_of_range).find("joint 'a2_joint' = 3 is outside its limits [-2, 2]"), std::string::npos)
      << srdf_error(out_of_range);
  const std::string not_a_number = "<robot>\n<group_state name=\"up\" group=\"arm\"><joint name=\"a2_joint\" "
                                   "value=\"0 1\"/></group_state>\n</robot>";
  EXPECT_NE(srdf_error(not_a_number, false).find("not one finite number"), std::string::npos);
}

TEST(Srdf, TheArmMustBeTold) {
  EXPECT_NE(srdf_error("<robot>" + kArm + "</robot>").find("no <end_effector>"), std::string::npos);
  const std::string two = "<robot>" + kArm +
                          "<end_effector name=\"l\" parent_link=\"hand\" group=\"hand\"/>"
                          "<end_effector name=\"r\" parent_link=\"a7\" group=\"hand\"/></robot>";
  EXPECT_NE(srdf_error(two).find("2 end effectors (l, r); name the arm in the scene"), std::string::npos);
  // No parent group: the group whose chain ends at the parent link is the arm.
  const std::string implied = "<robot>" + kArm + "<end_effector name=\"l\" parent_link=\"hand\" group=\"hand\"/></robot>";
  EXPECT_EQ(srdf_error(implied), "no error");
  const std::string no_chain = "<robot>" + kArm + "<end_effector name=\"l\" parent_link=\"a7\" group=\"hand\"/></robot>";
  EXPECT_NE(srdf_error(no_chain).find("no group's chain ends at its parent link 'a7'"), std::string::npos);
}

TEST(ToolFrame, IsALinkAtTheOffsetOfItsParent) {
  Isometry offset = Isometry::Identity();
  offset.translation() << 0.04, 0, 0;
  offset.linear() << 0, 0, 1, 0, 1, 0, -1, 0, 0;  // z along the parent's x
  const auto m = side_grip()->with_frame("tool", "hand", offset);
  ASSERT_EQ(m->num_links(), side_grip()->num_links() + 1);
  EXPECT_EQ(m->nq(), side_grip()->nq());
  KinematicsData d = m->make_data();
  Eigen::VectorXd q = m->neutral();
  q[3] = 0.4, q[5] = -0.7;  // an arm posture, not the neutral one
  forward_kinematics(*m, q, d);
  const Isometry& hand = d.link_poses[static_cast<std::size_t>(m->link_index("hand"))];
  const Isometry& tool = d.link_poses[static_cast<std::size_t>(m->link_index("tool"))];
  EXPECT_TRUE(tool.isApprox(hand * offset, 1e-12));
  // The model it came from is unchanged, and names are checked.
  EXPECT_EQ(side_grip()->link_index("tool"), -1);
  EXPECT_THROW(side_grip()->with_frame("tool", "palm", offset), RobotModelError);
  EXPECT_THROW(side_grip()->with_frame("hand", "a7", offset), RobotModelError);
  // Groups run down to the new frame.
  const PlanningGroups g = make_groups(*m, "shoulder_mount", "tool", {"finger_a_joint"});
  EXPECT_EQ(g.arm_joints.size(), 7u);
}

// The never-colliding pairs are proven once per model and read back from the
// cache folder by a later load; a damaged file or an edited model is proven again.
TEST(ProofCache, ASecondLoadReadsThePairsBack) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("ctamp_proof_cache_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const char* before = std::getenv("CTAMP_CACHE_DIR");
  const std::string restore = before ? before : "";
  ::setenv("CTAMP_CACHE_DIR", dir.c_str(), 1);
  const std::string urdf = kRobot + "/side_grip.urdf";
  const auto first = RobotModel::load_urdf(urdf);
  const SelfCollisionProof p1 = first->self_collision_proof();
  EXPECT_FALSE(p1.from_cache);
  EXPECT_GT(p1.pairs, 0u);
  ASSERT_TRUE(fs::exists(p1.cache_file)) << p1.cache_file;
  const auto second = RobotModel::load_urdf(urdf);
  const SelfCollisionProof p2 = second->self_collision_proof();
  EXPECT_TRUE(p2.from_cache);
  EXPECT_EQ(p2.cache_file, p1.cache_file);
  EXPECT_EQ(second->never_colliding_links(), first->never_colliding_links());
  // Cut short: not trusted, proven again and rewritten.
  std::ifstream in(p1.cache_file);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(p1.cache_file) << text.substr(0, text.size() / 2);
  const auto third = RobotModel::load_urdf(urdf);
  EXPECT_FALSE(third->self_collision_proof().from_cache);
  EXPECT_EQ(third->never_colliding_links(), first->never_colliding_links());
  EXPECT_TRUE(RobotModel::load_urdf(urdf)->self_collision_proof().from_cache);
  // Another model (a frame added) has a file of its own.
  const auto framed = first->with_frame("tool", "hand", Isometry::Identity());
  EXPECT_NE(framed->self_collision_proof().cache_file, p1.cache_file);
  // Off: an empty CTAMP_CACHE_DIR.
  ::setenv("CTAMP_CACHE_DIR", "", 1);
  const SelfCollisionProof off = RobotModel::load_urdf(urdf)->self_collision_proof();
  EXPECT_FALSE(off.from_cache);
  EXPECT_TRUE(off.cache_file.empty());
  if (before) ::setenv("CTAMP_CACHE_DIR", restore.c_str(), 1);
  else ::unsetenv("CTAMP_CACHE_DIR");
  fs::remove_all(dir);
}
