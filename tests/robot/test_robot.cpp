// Robot model tests: URDF loading (and its error messages), forward kinematics
// against hand-computed poses, the Jacobian against finite differences, IK round
// trips, grasps and base-pose sampling, on the shipped mobile manipulator and on
// small inline URDFs.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <unistd.h>
#include <algorithm>

#include "ctamp/geometry/collision_world.hpp"
#include "ctamp/robot/kinematics.hpp"
#include "ctamp/robot/reachability.hpp"
#include "ctamp/robot/robot_model.hpp"

namespace fs = std::filesystem;
using namespace ctamp;
using namespace ctamp::robot;

namespace {

constexpr double kPi = 3.14159265358979323846;

// The proof tests prove: no never-colliding pairs read from the cache folder.
class NoProofCache {
 public:
  NoProofCache() {
    if (const char* d = std::getenv("CTAMP_CACHE_DIR")) old_ = d, had_ = true;
    ::setenv("CTAMP_CACHE_DIR", "", 1);
  }
  ~NoProofCache() {
    if (had_) ::setenv("CTAMP_CACHE_DIR", old_.c_str(), 1);
    else ::unsetenv("CTAMP_CACHE_DIR");
  }

 private:
  std::string old_;
  bool had_ = false;
};

std::string robot_dir() { return std::string(CTAMP_EXAMPLES_DIR) + "/robots/mobile_manipulator"; }
std::string robot_urdf() { return robot_dir() + "/mobile_manipulator.urdf"; }

std::shared_ptr<const RobotModel> shipped() {
  static std::shared_ptr<const RobotModel> model = RobotModel::load_urdf(robot_urdf());
  return model;
}

PlanningGroups shipped_groups(const RobotModel& m) {
  return make_groups(m, "arm_base_link", "tool_link", {"left_finger_joint"});
}

Isometry pose(const RobotModel& m, KinematicsData& d, const Eigen::VectorXd& q, const std::string& link) {
  forward_kinematics(m, q, d);
  const int li = m.link_index(link);
  EXPECT_GE(li, 0) << link;
  return d.link_poses.at(li);
}

Eigen::Matrix3d rz(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }
Eigen::Matrix3d ry(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix(); }
Eigen::Matrix3d rx(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix(); }

void expect_pose(const Isometry& got, const Eigen::Vector3d& p, const Eigen::Matrix3d& r, double tol = 1e-9) {
  EXPECT_TRUE(got.translation().isApprox(p, tol) || (got.translation() - p).norm() < tol)
      << "got " << got.translation().transpose() << " want " << p.transpose();
  EXPECT_LT((got.linear() - r).norm(), 1e-9) << "got\n" << got.linear() << "\nwant\n" << r;
}

double rot_error(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a * b.transpose()).angle();
}

// A link with a box, for the inline URDFs.
std::string link(const std::string& name) {
  return "<link name=\"" + name + "\"><collision><geometry><box size=\"0.1 0.1 0.1\"/></geometry></collision></link>\n";
}

std::string wrap(const std::string& body) { return "<?xml version=\"1.0\"?>\n<robot name=\"t\">\n" + body + "</robot>\n"; }

// Asserts that loading `xml` throws RobotModelError whose message names `source`
// and holds every string of `parts`.
void expect_urdf_error(const std::string& xml, const std::vector<std::string>& parts, const UrdfOptions& options = {},
                       const std::string& base_dir = ".") {
  const std::string source = "bad_robot.urdf";
  try {
    RobotModel::load_urdf_string(xml, base_dir, options, source);
    ADD_FAILURE() << "no error; expected one with: " << parts.front();
  } catch (const RobotModelError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(source + ": ", 0), 0u) << msg;
    // CTAMP_PRINT_ERRORS=1 shows every message, to review their wording.
    if (std::getenv("CTAMP_PRINT_ERRORS")) std::printf("  message: %s\n", msg.c_str());
    for (const std::string& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
  }
}

const char* kTinyUrdf = R"(<?xml version="1.0"?>
<robot name="tiny">
  <link name="root"/>
  <link name="cart"/>
  <link name="l1"/>
  <link name="l2"/>
  <link name="l3"/>
  <link name="l4"/>
  <link name="obj"/>
  <joint name="j_planar" type="planar">
    <parent link="root"/><child link="cart"/>
    <origin xyz="1 0 0"/><axis xyz="0 0 1"/>
  </joint>
  <joint name="j_rev" type="revolute">
    <parent link="cart"/><child link="l1"/>
    <origin xyz="0 0 0.5"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" velocity="1.5" effort="10"/>
  </joint>
  <joint name="j_pri" type="prismatic">
    <parent link="l1"/><child link="l2"/>
    <origin xyz="1 0 0"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="1" velocity="0.5" effort="100"/>
  </joint>
  <joint name="j_cont" type="continuous">
    <parent link="l2"/><child link="l3"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="j_mimic" type="revolute">
    <parent link="l2"/><child link="l4"/>
    <origin xyz="0 0 1"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" velocity="1" effort="1"/>
    <mimic joint="j_rev" multiplier="2" offset="0.1"/>
  </joint>
  <joint name="j_float" type="floating">
    <parent link="root"/><child link="obj"/>
  </joint>
</robot>
)";

}  // namespace

// ---------------------------------------------------------------- the shipped robot

TEST(RobotModel, ShippedRobotStructure) {
  auto m = shipped();
  EXPECT_EQ(m->name(), "mobile_manipulator");
  EXPECT_EQ(m->nq(), 10);  // virtual base 3 + arm 6 + one finger
  const int vb = m->joint_index("virtual_base");
  ASSERT_GE(vb, 0);
  EXPECT_EQ(m->joints()[vb].type, Joint::Type::kPlanar);
  EXPECT_EQ(m->joints()[vb].q_index, 0);
  EXPECT_EQ(m->links()[m->joints()[vb].parent_link].name, "world");
  EXPECT_EQ(m->links()[m->joints()[vb].child_link].name, "base_link");
  for (int i = 1; i <= 6; ++i) {
    const int ji = m->joint_index("arm_joint_" + std::to_string(i));
    ASSERT_GE(ji, 0);
    EXPECT_EQ(m->joints()[ji].type, Joint::Type::kRevolute);
    EXPECT_EQ(m->joints()[ji].q_index, 2 + i);
    EXPECT_GE(m->joints()[ji].max_velocity[0], 1.0);
    EXPECT_LE(m->joints()[ji].max_velocity[0], 2.0);
  }
  const int right = m->joint_index("right_finger_joint");
  ASSERT_GE(right, 0);
  EXPECT_EQ(m->joints()[right].mimic_of, m->joint_index("left_finger_joint"));
  EXPECT_EQ(m->joints()[right].nq, 0);
  EXPECT_EQ(m->joints()[m->joint_index("left_finger_joint")].q_index, 9);

  // Parents first.
  std::vector<bool> posed(m->num_links(), false);
  posed[0] = true;
  for (int ji : m->joint_order()) {
    EXPECT_TRUE(posed[m->joints()[ji].parent_link]) << m->joints()[ji].name;
    posed[m->joints()[ji].child_link] = true;
  }

  // The base shell is a mesh; the wheels are cylinders.
  const Link& base = m->links()[m->link_index("base_link")];
  ASSERT_EQ(base.collisions.size(), 1u);
  EXPECT_EQ(base.collisions[0].first.type, geometry::Shape::Type::kMesh);
  EXPECT_GE(base.collisions[0].first.mesh->triangles.size(), 12u);
  EXPECT_NEAR(base.collisions[0].second.translation().z(), 0.23, 1e-12);
  EXPECT_EQ(m->links()[m->link_index("wheel_front_left")].collisions[0].first.type, geometry::Shape::Type::kCylinder);
  EXPECT_EQ(m->link_index("nope"), -1);
  EXPECT_EQ(m->joint_index("nope"), -1);

  // Limits: planar translations unbounded, yaw +-pi, arm as in the URDF.
  const Eigen::VectorXd lo = m->lower_limits(), hi = m->upper_limits();
  EXPECT_TRUE(std::isinf(lo[0]) && lo[0] < 0);
  EXPECT_TRUE(std::isinf(hi[1]) && hi[1] > 0);
  EXPECT_DOUBLE_EQ(lo[2], -kPi);
  EXPECT_DOUBLE_EQ(hi[2], kPi);
  EXPECT_DOUBLE_EQ(lo[4], -2.0);
  EXPECT_DOUBLE_EQ(hi[9], 0.05);
  EXPECT_DOUBLE_EQ(m->velocity_limits()[3], 1.5);
  EXPECT_TRUE(std::isinf(m->velocity_limits()[0]));
  EXPECT_TRUE(m->within_limits(m->neutral()));
  Eigen::VectorXd q = m->neutral();
  q[5] = 2.7;  // elbow beyond 2.6
  EXPECT_FALSE(m->within_limits(q));
  EXPECT_TRUE(m->within_limits(m->neutral(), 0.0));
  EXPECT_THROW(m->within_limits(Eigen::VectorXd::Zero(3)), std::invalid_argument);

  const auto bodies = m->collision_bodies();
  EXPECT_EQ(bodies.size(), 16u);  // base, 4 wheels, torso, arm base, 6 arm links, palm, 2 fingers
  const auto adj = m->adjacent_links();
  auto has = [&](const std::string& a, const std::string& b) {
    const int i = m->link_index(a), j = m->link_index(b);
    return std::find(adj.begin(), adj.end(), std::make_pair(std::min(i, j), std::max(i, j))) != adj.end() ||
           std::find(adj.begin(), adj.end(), std::make_pair(std::max(i, j), std::min(i, j))) != adj.end();
  };
  // Every joint's parent and child, and links welded by fixed joints (the wheels
  // and the torso never move against each other), but not two arm links apart.
  EXPECT_GE(adj.size(), static_cast<std::size_t>(m->num_joints()));
  EXPECT_TRUE(has("arm_link_1", "arm_link_2"));
  EXPECT_TRUE(has("wheel_front_left", "torso_link"));
  EXPECT_TRUE(has("wheel_front_left", "wheel_rear_right"));
  EXPECT_FALSE(has("arm_link_1", "arm_link_3"));
  EXPECT_FALSE(has("base_link", "arm_link_2"));
  const KinematicsData d = m->make_data();
  EXPECT_EQ(d.link_poses.size(), static_cast<std::size_t>(m->num_links()));
  EXPECT_EQ(d.joint_values.size(), static_cast<std::size_t>(m->num_joints()));
}

TEST(RobotModel, ShippedMeshResolvesThroughPackagePathAndRelativeToUrdf) {
  // No search path: package://mobile_manipulator/... is found relative to the URDF folder.
  auto a = RobotModel::load_urdf(robot_urdf());
  UrdfOptions opts;
  opts.package_paths = {std::string(CTAMP_EXAMPLES_DIR) + "/robots"};
  auto b = RobotModel::load_urdf(robot_urdf(), opts);
  const auto& ma = a->links()[a->link_index("base_link")].collisions[0].first.mesh;
  const auto& mb = b->links()[b->link_index("base_link")].collisions[0].first.mesh;
  ASSERT_TRUE(ma && mb);
  EXPECT_EQ(ma->triangles.size(), mb->triangles.size());
  EXPECT_NE(mb->source.find("base_shell.stl"), std::string::npos);

  // A plain relative path, and a scale, from an inline URDF whose base_dir is the robot folder.
  const std::string xml = wrap(
      "<link name=\"shell\"><collision><geometry><mesh filename=\"meshes/base_shell.stl\" scale=\"2 1 1\"/>"
      "</geometry></collision></link>\n");
  auto c = RobotModel::load_urdf_string(xml, robot_dir());
  const auto& shell = c->links()[c->link_index("shell")];
  ASSERT_EQ(shell.collisions.size(), 1u);
  const auto& mc = shell.collisions[0].first.mesh;
  double max_x = 0;
  for (const auto& v : mc->vertices) max_x = std::max(max_x, v.x());
  EXPECT_NEAR(max_x, 0.6, 1e-6);  // the shell's half length 0.3, scaled by 2

  // The URDF copied elsewhere without its meshes: not found, and the message lists what was tried.
  const fs::path tmp = fs::temp_directory_path() / ("ctamp_robot_test_" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  fs::copy_file(robot_urdf(), tmp / "mobile_manipulator.urdf", fs::copy_options::overwrite_existing);
  try {
    RobotModel::load_urdf((tmp / "mobile_manipulator.urdf").string());
    ADD_FAILURE() << "expected a missing-mesh error";
  } catch (const RobotModelError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("mobile_manipulator.urdf: link 'base_link' collision mesh "
                       "'package://mobile_manipulator/meshes/base_shell.stl' not found (searched: "),
              std::string::npos)
        << msg;
  }
  // ... and found again through the search path.
  EXPECT_NO_THROW(RobotModel::load_urdf((tmp / "mobile_manipulator.urdf").string(), opts));
  fs::remove_all(tmp);
}

TEST(RobotModel, NoVirtualBaseWhenDisabled) {
  UrdfOptions opts;
  opts.add_virtual_base = false;
  auto m = RobotModel::load_urdf(robot_urdf(), opts);
  EXPECT_EQ(m->nq(), 7);
  EXPECT_EQ(m->joint_index("virtual_base"), -1);
  EXPECT_EQ(m->links()[0].name, "base_link");
  const PlanningGroups g = shipped_groups(*m);
  EXPECT_EQ(g.base_joint, -1);
  EXPECT_EQ(arm_q_indices(*m, g), (std::vector<int>{0, 1, 2, 3, 4, 5}));
}

TEST(RobotModel, ShippedGroups) {
  auto m = shipped();
  const PlanningGroups g = shipped_groups(*m);
  EXPECT_EQ(g.base_joint, m->joint_index("virtual_base"));
  ASSERT_EQ(g.arm_joints.size(), 6u);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(m->joints()[g.arm_joints[i]].name, "arm_joint_" + std::to_string(i + 1));
  EXPECT_EQ(arm_q_indices(*m, g), (std::vector<int>{3, 4, 5, 6, 7, 8}));
  EXPECT_EQ(g.tool_link, m->link_index("tool_link"));
  ASSERT_EQ(g.gripper_joints.size(), 1u);
  EXPECT_DOUBLE_EQ(g.gripper_open[0], 0.05);
  EXPECT_DOUBLE_EQ(g.gripper_closed[0], 0.0);
}

std::vector<std::string> link_names(const RobotModel& m, const std::vector<int>& links) {
  std::vector<std::string> out;
  for (int l : links) out.push_back(m.links()[static_cast<std::size_t>(l)].name);
  std::sort(out.begin(), out.end());
  return out;
}

// The hand's links come from the tree, whatever they are called: on the test
// robot side_grip the palm is "hand" (the tool), the fingers "finger_a" and
// "finger_b" (one mimics the other); the wrist (a7, welded to the palm) is
// not among them. On the shipped robot the tool frame hangs under the palm.
TEST(RobotModel, TouchLinksAreTheHandsByTheTree) {
  auto side = RobotModel::load_urdf(std::string(CTAMP_TEST_DATA_DIR) + "/robots/side_grip/side_grip.urdf");
  const PlanningGroups sg = make_groups(*side, "shoulder_mount", "hand", {"finger_a_joint"});
  EXPECT_EQ(link_names(*side, touch_links(*side, sg)), (std::vector<std::string>{"finger_a", "finger_b", "hand"}));
  auto m = shipped();
  EXPECT_EQ(link_names(*m, touch_links(*m, shipped_groups(*m))),
            (std::vector<std::string>{"gripper_palm", "left_finger", "right_finger", "tool_link"}));
}

// A carried object may touch the fingers but not the wrist link the palm is
// welded on: rigid to the hand, that pair never changes while carrying, so
// only a check at the grasp would show it, and it is checked always.
TEST(RobotModel, ACarriedObjectIsCheckedAgainstTheWristNotTheFingers) {
  auto m = shipped();
  const PlanningGroups g = shipped_groups(*m);
  geometry::CollisionWorld w;
  w.set_robot(m->collision_bodies(), m->num_links());
  m->exempt_self_collision(w);
  KinematicsData data = m->make_data();
  forward_kinematics(*m, m->neutral(), data);
  const std::vector<int> touch = touch_links(*m, g);
  auto carried_at = [&](const std::string& link, const Eigen::Vector3d& offset) {
    geometry::CollisionWorld c = w;
    geometry::Isometry at = data.link_poses[static_cast<std::size_t>(m->link_index(link))];
    at.translation() += at.linear() * offset;
    c.add_object("rod", geometry::Shape::sphere(0.01), at, true);
    c.attach("rod", g.tool_link, data.link_poses, touch);
    return c.robot_self_collision(data.link_poses);
  };
  ASSERT_FALSE(w.robot_self_collision(data.link_poses));
  EXPECT_TRUE(carried_at("arm_link_6", {0.0, 0.0, 0.015}));   // the wrist's disc
  EXPECT_FALSE(carried_at("left_finger", {0.0, 0.006, 0.025}));  // the finger's pad
}

// ---------------------------------------------------------------- forward kinematics

TEST(ForwardKinematics, ShippedRobotByHand) {
  auto m = shipped();
  KinematicsData d = m->make_data();
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m->nq());
  // All zero: arm straight up; 0.38 base top + 0.5 mast + 0.06 + 0.1 (shoulder at 1.04)
  // + 0.35 + 0.15 + 0.15 + 0.08 + 0.03 palm + 0.04 tool = 1.84.
  expect_pose(pose(*m, d, q, "tool_link"), {0, 0, 1.84}, Eigen::Matrix3d::Identity());
  expect_pose(pose(*m, d, q, "arm_link_2"), {0, 0, 1.04}, Eigen::Matrix3d::Identity());
  expect_pose(pose(*m, d, q, "wheel_front_left"), {0.2, 0.28, 0.1}, Eigen::Matrix3d::Identity());
  expect_pose(pose(*m, d, q, "world"), {0, 0, 0}, Eigen::Matrix3d::Identity());

  // Fingers: the right one mirrors the left through the mimic.
  q[9] = 0.03;
  expect_pose(pose(*m, d, q, "left_finger"), {0, 0.03, 1.84}, Eigen::Matrix3d::Identity());
  expect_pose(pose(*m, d, q, "right_finger"), {0, -0.03, 1.84}, Eigen::Matrix3d::Identity());
  EXPECT_DOUBLE_EQ(d.joint_values[m->joint_index("right_finger_joint")], 0.03);

  // Base at (1, 2, pi/2) and the shoulder at pi/2: the arm points along the base's x,
  // i.e. world +y; the tool is 0.8 m from the shoulder.
  q.setZero();
  q[0] = 1;
  q[1] = 2;
  q[2] = kPi / 2;
  q[4] = kPi / 2;
  expect_pose(pose(*m, d, q, "tool_link"), {1, 2.8, 1.04}, rz(kPi / 2) * ry(kPi / 2));
  expect_pose(pose(*m, d, q, "base_link"), {1, 2, 0}, rz(kPi / 2));

  // Pan pi/2 and elbow -pi/2: the forearm points to -y from the elbow (0, 0, 1.39).
  q.setZero();
  q[3] = kPi / 2;
  q[5] = -kPi / 2;
  expect_pose(pose(*m, d, q, "tool_link"), {0, -0.45, 1.39}, rz(kPi / 2) * ry(-kPi / 2));

  // Wrist roll does not move the tool origin, only turns it.
  q.setZero();
  q[8] = 0.7;
  expect_pose(pose(*m, d, q, "tool_link"), {0, 0, 1.84}, rz(0.7));
}

TEST(ForwardKinematics, TinyUrdfAllJointTypesByHand) {
  auto m = RobotModel::load_urdf_string(kTinyUrdf, ".", {}, "tiny.urdf");
  EXPECT_EQ(m->joint_index("virtual_base"), -1);  // it has a planar joint already
  ASSERT_EQ(m->nq(), 12);
  EXPECT_EQ(m->joints()[m->joint_index("j_planar")].q_index, 0);
  EXPECT_EQ(m->joints()[m->joint_index("j_rev")].q_index, 3);
  EXPECT_EQ(m->joints()[m->joint_index("j_pri")].q_index, 4);
  EXPECT_EQ(m->joints()[m->joint_index("j_cont")].q_index, 5);
  EXPECT_EQ(m->joints()[m->joint_index("j_mimic")].q_index, -1);
  EXPECT_EQ(m->joints()[m->joint_index("j_float")].q_index, 6);
  EXPECT_DOUBLE_EQ(m->lower_limits()[5], -kPi);  // continuous
  EXPECT_DOUBLE_EQ(m->upper_limits()[5], kPi);
  EXPECT_DOUBLE_EQ(m->velocity_limits()[4], 0.5);

  KinematicsData d = m->make_data();
  Eigen::VectorXd q(12);
  q << 0.5, 0.2, kPi / 2,  // planar
      kPi / 2,             // revolute
      0.3,                 // prismatic
      kPi / 2,             // continuous
      1, 2, 3, 0.3, 0.2, 0.1;  // floating x y z roll pitch yaw
  // cart: (1, 0, 0) + (0.5, 0.2), yaw pi/2.
  expect_pose(pose(*m, d, q, "cart"), {1.5, 0.2, 0}, rz(kPi / 2));
  // l1: 0.5 up, another pi/2 about z: yaw pi.
  expect_pose(pose(*m, d, q, "l1"), {1.5, 0.2, 0.5}, rz(kPi));
  // l2: 1 along l1's x (world -x), then 0.3 further along it.
  expect_pose(pose(*m, d, q, "l2"), {0.2, 0.2, 0.5}, rz(kPi));
  // l3: turned about y.
  expect_pose(pose(*m, d, q, "l3"), {0.2, 0.2, 0.5}, rz(kPi) * ry(kPi / 2));
  // l4: the mimic is 2 * pi/2 + 0.1 about z, on top of l2's yaw pi.
  expect_pose(pose(*m, d, q, "l4"), {0.2, 0.2, 1.5}, rz(0.1));
  EXPECT_NEAR(d.joint_values[m->joint_index("j_mimic")], kPi + 0.1, 1e-12);
  // obj: floating, URDF rpy order.
  expect_pose(pose(*m, d, q, "obj"), {1, 2, 3}, rz(0.1) * ry(0.2) * rx(0.3));

  EXPECT_THROW(forward_kinematics(*m, Eigen::VectorXd::Zero(11), d), std::invalid_argument);
  try {
    forward_kinematics(*m, Eigen::VectorXd::Zero(3), d);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("size 3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("nq = 12"), std::string::npos) << e.what();
  }
  // A workspace of the wrong size is resized, not overrun.
  KinematicsData empty;
  forward_kinematics(*m, q, empty);
  EXPECT_EQ(empty.link_poses.size(), static_cast<std::size_t>(m->num_links()));
}

TEST(ForwardKinematics, MimicChainsFold) {
  const std::string xml = wrap(link("a") + link("b") + link("c") + link("d") + R"(
  <joint name="j1" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <joint name="j2" type="revolute"><parent link="a"/><child link="c"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/><mimic joint="j1" multiplier="2" offset="0.1"/></joint>
  <joint name="j3" type="revolute"><parent link="a"/><child link="d"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/><mimic joint="j2" multiplier="-1" offset="0.5"/></joint>
)");
  UrdfOptions opts;
  opts.add_virtual_base = false;
  auto m = RobotModel::load_urdf_string(xml, ".", opts);
  ASSERT_EQ(m->nq(), 1);
  KinematicsData d = m->make_data();
  Eigen::VectorXd q(1);
  q << 0.3;
  forward_kinematics(*m, q, d);
  EXPECT_NEAR(d.joint_values[m->joint_index("j2")], 0.7, 1e-12);
  EXPECT_NEAR(d.joint_values[m->joint_index("j3")], -0.2, 1e-12);
  EXPECT_EQ(m->joints()[m->joint_index("j3")].mimic_of, m->joint_index("j1"));
}

// ---------------------------------------------------------------- Jacobian and IK

TEST(Kinematics, JacobianMatchesFiniteDifferences) {
  auto m = shipped();
  const PlanningGroups g = shipped_groups(*m);
  const std::vector<int> qi = arm_q_indices(*m, g);
  std::mt19937_64 rng(7);
  KinematicsData d = m->make_data(), d2 = m->make_data();
  const Eigen::VectorXd lo = m->lower_limits(), hi = m->upper_limits();
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd q = m->neutral();
    q[0] = 0.3 * trial;
    q[2] = 0.1 * trial - 1.0;
    for (int i : qi) q[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
    forward_kinematics(*m, q, d);
    const Eigen::MatrixXd jac = tool_jacobian(*m, g, d);
    ASSERT_EQ(jac.rows(), 6);
    ASSERT_EQ(jac.cols(), 6);
    const Isometry t0 = d.link_poses[g.tool_link];
    const double h = 1e-6;
    for (int c = 0; c < 6; ++c) {
      Eigen::VectorXd qh = q;
      qh[qi[c]] += h;
      forward_kinematics(*m, qh, d2);
      const Isometry t1 = d2.link_poses[g.tool_link];
      const Eigen::Vector3d dv = (t1.translation() - t0.translation()) / h;
      const Eigen::AngleAxisd aa(t1.linear() * t0.linear().transpose());
      const Eigen::Vector3d dw = aa.axis() * aa.angle() / h;
      EXPECT_LT((jac.block<3, 1>(0, c) - dv).norm(), 1e-5) << "trial " << trial << " col " << c;
      EXPECT_LT((jac.block<3, 1>(3, c) - dw).norm(), 1e-5) << "trial " << trial << " col " << c;
    }
  }
}

// The chain update IK relies on: after a full pass at one configuration,
// updating the arm's chain for another gives the full pass's tool pose there.
TEST(ForwardKinematics, ChainUpdateMatchesTheFullPass) {
  auto m = shipped();
  const PlanningGroups g = shipped_groups(*m);
  const std::vector<int> qi = arm_q_indices(*m, g);
  std::vector<int> chain;
  for (int link = g.tool_link; m->links()[link].parent_joint >= 0;) {
    chain.push_back(m->links()[link].parent_joint);
    link = m->joints()[chain.back()].parent_link;
  }
  std::reverse(chain.begin(), chain.end());
  // As solve_ik does: from the first joint the arm drives (the base and the
  // links before the arm keep the poses of the full pass).
  const auto first = std::find_if(chain.begin(), chain.end(), [&](int ji) {
    const int src = m->joints()[ji].mimic_of >= 0 ? m->joints()[ji].mimic_of : ji;
    return std::find(g.arm_joints.begin(), g.arm_joints.end(), src) != g.arm_joints.end();
  });
  ASSERT_NE(first, chain.begin());  // the planar base joint and the mount come before the arm
  chain.erase(chain.begin(), first);
  std::mt19937_64 rng(11);
  const Eigen::VectorXd lo = m->lower_limits(), hi = m->upper_limits();
  KinematicsData partial = m->make_data(), full = m->make_data();
  Eigen::VectorXd q = m->neutral();
  q[0] = 1.5, q[1] = -0.7, q[2] = 2.0;
  forward_kinematics(*m, q, partial);
  for (int trial = 0; trial < 10; ++trial) {
    for (int i : qi) q[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
    forward_kinematics_chain(*m, q, chain, partial);
    forward_kinematics(*m, q, full);
    for (int ji : chain) {
      const int l = m->joints()[ji].child_link;
      EXPECT_TRUE(partial.link_poses[l].isApprox(full.link_poses[l], 1e-12)) << "trial " << trial << " link " << l;
    }
  }
  // Without the update the tool stays where it was: the check above can fail.
  Eigen::VectorXd q2 = q;
  q2[qi[0]] = q[qi[0]] > 0 ? q[qi[0]] - 0.5 : q[qi[0]] + 0.5;
  forward_kinematics(*m, q2, full);
  EXPECT_FALSE(partial.link_poses[g.tool_link].isApprox(full.link_poses[g.tool_link], 1e-6));
}

TEST(Kinematics, IkRoundTripsOnRandomReachableTargets) {
  auto m = shipped();
  const PlanningGroups g = shipped_groups(*m);
  const std::vector<int> qi = arm_q_indices(*m, g);
  const Eigen::VectorXd lo = m->lower_limits(), hi = m->upper_limits();
  std::mt19937_64 rng(42);
  KinematicsData d = m->make_data();
  int ok = 0;
  const int n = 300;
  for (int t = 0; t < n; ++t) {
    Eigen::VectorXd q_true = m->neutral();
    q_true[0] = std::uniform_real_distribution<double>(-2, 2)(rng);
    q_true[1] = std::uniform_real_distribution<double>(-2, 2)(rng);
    q_true[2] = std::uniform_real_distribution<double>(-kPi, kPi)(rng);
    for (int i : qi) q_true[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
    forward_kinematics(*m, q_true, d);
    const Isometry target = d.link_poses[g.tool_link];
    Eigen::VectorXd seed = q_true;
    for (int i : qi) seed[i] = 0.0;  // same base, arm at neutral
    const auto sol = solve_ik(*m, g, target, seed, rng);
    if (!sol) continue;
    // Never a wrong answer: every returned solution is checked.
    ASSERT_TRUE(m->within_limits(*sol));
    forward_kinematics(*m, *sol, d);
    const Isometry got = d.link_poses[g.tool_link];
    EXPECT_LT((got.translation() - target.translation()).norm(), 1e-3);
    EXPECT_LT(rot_error(got.linear(), target.linear()), 0.01);
    for (int i = 0; i < m->nq(); ++i) {
      if (std::find(qi.begin(), qi.end(), i) == qi.end()) {
        EXPECT_EQ((*sol)[i], seed[i]) << "non-arm entry " << i;
      }
    }
    ++ok;
  }
  EXPECT_GE(ok, static_cast<int>(0.95 * n)) << ok << " of " << n;
  std::printf("  IK: %d of %d random reachable targets solved\n", ok, n);
}

TEST(Kinematics, IkFailsCleanlyOnUnreachableTargets) {
  auto m = shipped();
  const PlanningGroups g = shipped_groups(*m);
  std::mt19937_64 rng(3);
  Isometry far = Isometry::Identity();
  far.translation() = Eigen::Vector3d(5, 0, 1);
  EXPECT_FALSE(solve_ik(*m, g, far, m->neutral(), rng).has_value());
  Isometry under = Isometry::Identity();
  under.translation() = Eigen::Vector3d(0.0, 0.0, -1.0);  // below the floor, under the base
  EXPECT_FALSE(solve_ik(*m, g, under, m->neutral(), rng).has_value());
  EXPECT_THROW(solve_ik(*m, g, far, Eigen::VectorXd::Zero(4), rng), std::invalid_argument);
}

// Whole-body IK: a target a little beyond the arm's reach from the seed's base
// is reached by moving the base too, never further than the slack allows.
TEST(Kinematics, WholeBodyIkMovesTheBaseWithinItsSlack) {
  auto m = shipped();
  const PlanningGroups g = shipped_groups(*m);
  const std::vector<int> qi = arm_q_indices(*m, g);
  const Eigen::VectorXd lo = m->lower_limits(), hi = m->upper_limits();
  std::mt19937_64 rng(8);
  KinematicsData d = m->make_data();
  int tried = 0, plain = 0, whole = 0;
  for (int t = 0; t < 100; ++t) {
    Eigen::VectorXd q_true = m->neutral();
    for (int i : qi) q_true[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
    forward_kinematics(*m, q_true, d);
    const Isometry target = d.link_poses[g.tool_link];
    // The seed's base 15 cm and 0.3 rad off the true one, away from the target.
    Eigen::VectorXd seed = m->neutral();
    const Eigen::Vector2d away = -target.translation().head<2>().normalized();
    seed.head<2>() = 0.15 * away;
    seed[2] = 0.3;
    ++tried;
    IkOptions o;
    o.restarts = 4;
    if (solve_ik(*m, g, target, seed, rng, o)) ++plain;
    o.move_base = true;
    const auto sol = solve_ik(*m, g, target, seed, rng, o);
    if (!sol) continue;
    ++whole;
    forward_kinematics(*m, *sol, d);
    EXPECT_LT((d.link_poses[g.tool_link].translation() - target.translation()).norm(), 1e-3);
    EXPECT_LT(rot_error(d.link_poses[g.tool_link].linear(), target.linear()), 0.01);
    EXPECT_LE(std::abs((*sol)[0] - seed[0]), o.base_slack + 1e-9);
    EXPECT_LE(std::abs((*sol)[1] - seed[1]), o.base_slack + 1e-9);
    EXPECT_LE(std::abs(std::remainder((*sol)[2] - seed[2], 2 * kPi)), o.yaw_slack + 1e-9);
    EXPECT_LE(std::abs((*sol)[2]), kPi + 1e-9);  // wrapped
    EXPECT_TRUE(m->within_limits(*sol));
  }
  std::printf("  whole-body IK: %d of %d (arm only: %d)\n", whole, tried, plain);
  EXPECT_GT(whole, plain + 10);
  EXPECT_GE(whole, tried / 2);
  // Negative slacks are refused.
  IkOptions negative;
  negative.move_base = true;
  negative.base_slack = -0.1;
  EXPECT_THROW(solve_ik(*m, g, Isometry::Identity(), m->neutral(), rng, negative), std::invalid_argument);
  // Without a base joint in the groups, moving it is refused.
  PlanningGroups no_base = g;
  no_base.base_joint = -1;
  IkOptions o;
  o.move_base = true;
  EXPECT_THROW(solve_ik(*m, no_base, Isometry::Identity(), m->neutral(), rng, o), std::invalid_argument);
}

// ---------------------------------------------------------------- grasps

namespace {
void expect_proper_frames(const std::vector<Isometry>& grasps) {
  for (const Isometry& gr : grasps) {
    const Eigen::Matrix3d r = gr.linear();
    EXPECT_LT((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
    // The approach (tool z) points towards the object's centre.
    EXPECT_LT(gr.translation().dot(r.col(2)), 0.0);
  }
}
}  // namespace

TEST(Grasps, BoxCountsAndFrames) {
  GraspOptions o;  // max_width 0.10
  auto small = grasps_for(geometry::Shape::box(0.06, 0.08, 0.2), o);
  EXPECT_EQ(small.size(), 12u);  // 4 faces x 2 rolls + top 2 closing directions x 2 rolls
  expect_proper_frames(small);
  // Side grasp on the +x face: tool at the face, approach -x, closing along y.
  EXPECT_TRUE(small[0].translation().isApprox(Eigen::Vector3d(0.03, 0, 0)));
  EXPECT_TRUE(small[0].linear().col(2).isApprox(Eigen::Vector3d(-1, 0, 0)));
  EXPECT_NEAR(std::abs(small[0].linear().col(1).y()), 1.0, 1e-12);

  auto wide = grasps_for(geometry::Shape::box(0.06, 0.3, 0.2), o);
  EXPECT_EQ(wide.size(), 6u);  // only the +-y faces (0.06 across) and the top closing along x
  expect_proper_frames(wide);
  for (const Isometry& gr : wide) EXPECT_NEAR(std::abs(gr.linear().col(1).x()), 1.0, 1e-12);

  EXPECT_TRUE(grasps_for(geometry::Shape::box(0.3, 0.3, 0.2), o).empty());
  o.top = false;
  EXPECT_EQ(grasps_for(geometry::Shape::box(0.06, 0.08, 0.2), o).size(), 8u);
  o.top = true;
  o.side = false;
  o.standoff = 0.01;
  auto top = grasps_for(geometry::Shape::box(0.06, 0.08, 0.2), o);
  ASSERT_EQ(top.size(), 4u);
  for (const Isometry& gr : top) {
    EXPECT_NEAR(gr.translation().z(), 0.11, 1e-12);
    EXPECT_TRUE(gr.linear().col(2).isApprox(Eigen::Vector3d(0, 0, -1)));
  }
}

TEST(Grasps, CylinderCountsAndFrames) {
  GraspOptions o;
  auto g = grasps_for(geometry::Shape::cylinder(0.03, 0.12), o);
  EXPECT_EQ(g.size(), 16u);  // 8 around + 8 yaw angles from the top
  expect_proper_frames(g);
  for (int i = 0; i < 8; ++i) {
    EXPECT_NEAR(g[i].translation().norm(), 0.03, 1e-12);  // mid height, on the surface
    EXPECT_NEAR(g[i].translation().z(), 0.0, 1e-12);
  }
  for (int i = 8; i < 16; ++i) EXPECT_NEAR(g[i].translation().z(), 0.06, 1e-12);
  o.samples_around = 5;
  o.top = false;
  EXPECT_EQ(grasps_for(geometry::Shape::cylinder(0.03, 0.12), o).size(), 5u);
  EXPECT_TRUE(grasps_for(geometry::Shape::cylinder(0.08, 0.12), GraspOptions{}).empty());  // 16 cm > 10 cm
  EXPECT_THROW(grasps_for(geometry::Shape::sphere(0.03)), geometry::GeometryError);
  auto mesh = shipped()->links()[shipped()->link_index("base_link")].collisions[0].first;
  EXPECT_THROW(grasps_for(mesh), geometry::GeometryError);
}

// ---------------------------------------------------------------- base poses

TEST(BasePoses, SamplesReachTheGraspAndAreCollisionFree) {
  auto m = shipped();
  const PlanningGroups g = shipped_groups(*m);
  geometry::CollisionWorld world;
  world.set_robot(m->collision_bodies(), m->num_links());
  for (const auto& [a, b] : m->adjacent_links()) world.disable_self_collision(a, b);
  Isometry table = Isometry::Identity();
  table.translation() = Eigen::Vector3d(2.0, 0.0, 0.35);
  world.add_object("table", geometry::Shape::box(0.6, 0.6, 0.7), table, false);
  Isometry cup = Isometry::Identity();
  cup.translation() = Eigen::Vector3d(2.0, 0.0, 0.76);  // resting on the table (top at 0.7)
  const geometry::Shape cup_shape = geometry::Shape::cylinder(0.03, 0.12);
  world.add_object("cup", cup_shape, cup, true);

  GraspOptions go;
  go.standoff = 0.005;
  const auto grasps = grasps_for(cup_shape, go);
  std::mt19937_64 rng(11);
  Eigen::VectorXd seed = m->neutral();
  seed[9] = g.gripper_open[0];
  // A budget already spent or a cancellation stops the sampling before any IK.
  ctamp::Termination stopped;
  stopped.request_stop();
  std::mt19937_64 rng_stop(11);
  EXPECT_TRUE(sample_base_poses(*m, g, world, "cup", cup, grasps, seed, rng_stop, 3, 400, 0.3, 1.2, &stopped).empty());
  const auto samples = sample_base_poses(*m, g, world, "cup", cup, grasps, seed, rng, 3, 400, 0.3, 1.2);
  ASSERT_FALSE(samples.empty());
  EXPECT_LE(samples.size(), 3u);

  geometry::CollisionWorld without_cup = world;
  without_cup.remove_object("cup");
  KinematicsData d = m->make_data();
  for (const BaseSample& s : samples) {
    const double r = std::hypot(s.x - 2.0, s.y);
    EXPECT_GE(r, 0.3 - 1e-9);
    EXPECT_LE(r, 1.2 + 1e-9);
    EXPECT_DOUBLE_EQ(s.q[0], s.x);
    EXPECT_DOUBLE_EQ(s.q[1], s.y);
    EXPECT_DOUBLE_EQ(s.q[2], s.yaw);
    ASSERT_GE(s.grasp, 0);
    ASSERT_LT(s.grasp, static_cast<int>(grasps.size()));
    forward_kinematics(*m, s.q, d);
    const Isometry target = cup * grasps[s.grasp];
    EXPECT_LT((d.link_poses[g.tool_link].translation() - target.translation()).norm(), 1e-3);
    EXPECT_LT(rot_error(d.link_poses[g.tool_link].linear(), target.linear()), 0.01);
    EXPECT_FALSE(without_cup.robot_in_collision(d.link_poses, geometry::CheckMode::kAll));
    EXPECT_FALSE(without_cup.robot_self_collision(d.link_poses));
    EXPECT_TRUE(m->within_limits(s.q));
  }
  // The caller's world is untouched.
  EXPECT_TRUE(world.has_object("cup"));
  // Asked again (the generator moved on), other bases: a caller that found no
  // use for the first ones gets new ones to try.
  const auto again = sample_base_poses(*m, g, world, "cup", cup, grasps, seed, rng, 3, 400, 0.3, 1.2);
  ASSERT_FALSE(again.empty());
  bool differs = false;
  for (const BaseSample& a : again) {
    bool seen = false;
    for (const BaseSample& s : samples) seen = seen || (std::hypot(a.x - s.x, a.y - s.y) < 1e-6 && std::abs(a.yaw - s.yaw) < 1e-6);
    differs = differs || !seen;
  }
  EXPECT_TRUE(differs);

  // Nothing reachable: the object far above the robot.
  Isometry sky = Isometry::Identity();
  sky.translation() = Eigen::Vector3d(0, 0, 5);
  EXPECT_TRUE(sample_base_poses(*m, g, world, "cup", sky, grasps, seed, rng, 3, 30).empty());
}

// A board standing on the floor: its side grasps lie below the arm's reach and
// its top grasps at the bottom edge of the workspace, where few map samples
// fall within the strict tolerance. The wider tolerance's seeds with
// whole-body IK find bases in a few tries; random bases round the board
// needed about 50 tries per base (296 for 6 in a corridor).
TEST(BasePoses, FloorBoardIsReachedInAFewTries) {
  auto m = shipped();
  const PlanningGroups g = shipped_groups(*m);
  geometry::CollisionWorld world;
  world.set_robot(m->collision_bodies(), m->num_links());
  for (const auto& [a, b] : m->adjacent_links()) world.disable_self_collision(a, b);
  const geometry::Shape board_shape = geometry::Shape::box(0.08, 1.1, 0.5);
  Isometry board = Isometry::Identity();
  board.translation() = Eigen::Vector3d(1.5, 0.3, 0.251);
  world.add_object("board", board_shape, board, true);
  GraspOptions go;
  go.standoff = 0.005;
  const auto grasps = grasps_for(board_shape, go);
  Eigen::VectorXd seed = m->neutral();
  seed[9] = g.gripper_open[0];
  geometry::CollisionWorld without = world;
  without.remove_object("board");
  KinematicsData d = m->make_data();
  int total = 0;
  for (std::uint64_t s = 1; s <= 5; ++s) {
    std::mt19937_64 rng(s);
    const auto samples = sample_base_poses(*m, g, world, "board", board, grasps, seed, rng, 3, 60, 0.45, 1.1);
    total += static_cast<int>(samples.size());
    for (const BaseSample& b : samples) {
      forward_kinematics(*m, b.q, d);
      const Isometry target = board * grasps[b.grasp];
      EXPECT_LT((d.link_poses[g.tool_link].translation() - target.translation()).norm(), 1e-3);
      EXPECT_LT(rot_error(d.link_poses[g.tool_link].linear(), target.linear()), 0.01);
      EXPECT_FALSE(without.robot_in_collision(d.link_poses, geometry::CheckMode::kAll));
      EXPECT_TRUE(m->within_limits(b.q));
      // The robot drives there with the seed's arm: clear of the board too.
      Eigen::VectorXd tucked = seed;
      tucked.head<3>() = b.q.head<3>();
      forward_kinematics(*m, tucked, d);
      EXPECT_FALSE(world.robot_in_collision(d.link_poses, geometry::CheckMode::kAll));
      const double r = std::hypot(b.x - 1.5, b.y - 0.3);
      EXPECT_GE(r, 0.45 - 1e-9);
      EXPECT_LE(r, 1.1 + 1e-9);
    }
  }
  // 60 tries per call: at least 12 of the 15 bases asked for.
  EXPECT_GE(total, 12);
}

TEST(BasePoses, ShippedRobotRestsCollisionFree) {
  // Scene files start the robot at neutral: it must not touch itself there, open or closed.
  auto m = shipped();
  geometry::CollisionWorld world;
  world.set_robot(m->collision_bodies(), m->num_links());
  for (const auto& [a, b] : m->adjacent_links()) world.disable_self_collision(a, b);
  KinematicsData d = m->make_data();
  Eigen::VectorXd q = m->neutral();
  for (double finger : {0.0, 0.05}) {
    q[9] = finger;
    forward_kinematics(*m, q, d);
    EXPECT_FALSE(world.robot_self_collision(d.link_poses)) << "finger " << finger;
  }
  // Folding the elbow back onto the upper arm does collide.
  q[5] = 2.6;
  q[7] = 2.0;
  forward_kinematics(*m, q, d);
  EXPECT_TRUE(world.robot_self_collision(d.link_poses));
}

// ---------------------------------------------------------------- URDF errors

TEST(UrdfErrors, MissingFile) {
  try {
    RobotModel::load_urdf("/nonexistent/dir/robot.urdf");
    ADD_FAILURE();
  } catch (const RobotModelError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/robot.urdf: file not found"), std::string::npos)
        << e.what();
  }
}

TEST(UrdfErrors, DirectoryInsteadOfFile) {
  try {
    RobotModel::load_urdf(robot_dir());
    ADD_FAILURE();
  } catch (const RobotModelError& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos) << e.what();
  }
}

TEST(UrdfErrors, MalformedXml) {
  expect_urdf_error("<robot name=\"t\">\n<link name=\"a\">\n</robot>\n",
                    {"not a valid URDF (urdfdom could not parse it)", "malformed XML at line"});
}

TEST(UrdfErrors, NoRobotElement) { expect_urdf_error("<?xml version=\"1.0\"?>\n<robat/>\n", {"no <robot> element"}); }

TEST(UrdfErrors, NoLinks) { expect_urdf_error(wrap(""), {"not a valid URDF", "No link elements"}); }

TEST(UrdfErrors, RevoluteWithoutLimit) {
  expect_urdf_error(wrap(link("a") + link("b") +
                         "<joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/></joint>\n"),
                    {"joint 'j' (line", "is revolute but has no <limit>"});
}

TEST(UrdfErrors, PrismaticWithoutLimit) {
  expect_urdf_error(wrap(link("a") + link("b") +
                         "<joint name=\"slide\" type=\"prismatic\"><parent link=\"a\"/><child link=\"b\"/></joint>\n"),
                    {"joint 'slide'", "is prismatic but has no <limit>"});
}

TEST(UrdfErrors, UnknownJointType) {
  expect_urdf_error(wrap(link("a") + link("b") +
                         "<joint name=\"hip\" type=\"ball\"><parent link=\"a\"/><child link=\"b\"/></joint>\n"),
                    {"joint 'hip'", "unsupported type 'ball'"});
}

TEST(UrdfErrors, LowerAboveUpper) {
  expect_urdf_error(wrap(link("a") + link("b") +
                         "<joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/>"
                         "<limit lower=\"1\" upper=\"-1\" velocity=\"1\" effort=\"1\"/></joint>\n"),
                    {"joint 'j'", "lower limit 1 above upper limit -1"});
}

TEST(UrdfErrors, JointToUnknownLink) {
  expect_urdf_error(wrap(link("a") +
                         "<joint name=\"j\" type=\"fixed\"><parent link=\"a\"/><child link=\"ghost\"/></joint>\n"),
                    {"not a valid URDF", "ghost"});
}

TEST(UrdfErrors, TwoRoots) {
  expect_urdf_error(wrap(link("a") + link("b")), {"not a valid URDF", "root"});
}

TEST(UrdfErrors, DuplicateLink) {
  expect_urdf_error(wrap(link("a") + link("a")), {"not a valid URDF", "'a' is not unique"});
}

TEST(UrdfErrors, MissingRelativeMesh) {
  expect_urdf_error(wrap("<link name=\"arm_3\"><collision><geometry><mesh filename=\"meshes/missing.stl\"/>"
                         "</geometry></collision></link>\n"),
                    {"link 'arm_3' collision mesh 'meshes/missing.stl' not found (searched: ", "missing.stl)"},
                    {}, robot_dir());
}

TEST(UrdfErrors, PackageNotResolved) {
  UrdfOptions opts;
  opts.package_paths = {"/nonexistent/search"};
  expect_urdf_error(wrap("<link name=\"arm_3\"><collision><geometry><mesh filename=\"package://x/y.stl\"/>"
                         "</geometry></collision></link>\n"),
                    {"link 'arm_3' collision mesh 'package://x/y.stl' not found (searched: ",
                     "/nonexistent/search/x/y.stl"},
                    opts);
}

TEST(UrdfErrors, PackageUriWithoutPath) {
  expect_urdf_error(wrap("<link name=\"l\"><collision><geometry><mesh filename=\"package://onlyname\"/>"
                         "</geometry></collision></link>\n"),
                    {"link 'l' collision mesh 'package://onlyname'", "package://NAME/PATH"});
}

TEST(UrdfErrors, MeshFileUnreadable) {
  const fs::path tmp = fs::temp_directory_path() / ("ctamp_robot_badmesh_" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  std::ofstream(tmp / "broken.stl") << "this is not an STL file\n";
  expect_urdf_error(wrap("<link name=\"palm\"><collision><geometry><mesh filename=\"broken.stl\"/>"
                         "</geometry></collision></link>\n"),
                    {"link 'palm' collision mesh 'broken.stl'", "could not be loaded"}, {}, tmp.string());
  fs::remove_all(tmp);
}

TEST(UrdfErrors, NegativeBox) {
  expect_urdf_error(wrap("<link name=\"slab\"><collision><geometry><box size=\"0.1 -0.2 0.1\"/>"
                         "</geometry></collision></link>\n"),
                    {"link 'slab' collision[0]"});
}

TEST(UrdfErrors, MimicOfUnknownJoint) {
  expect_urdf_error(wrap(link("a") + link("b") +
                         "<joint name=\"finger\" type=\"prismatic\"><parent link=\"a\"/><child link=\"b\"/>"
                         "<limit lower=\"0\" upper=\"0.04\" velocity=\"1\" effort=\"1\"/>"
                         "<mimic joint=\"nobody\"/></joint>\n"),
                    {"joint 'finger'", "mimics unknown joint 'nobody'"});
}

TEST(UrdfErrors, MimicOfFixedJoint) {
  expect_urdf_error(wrap(link("a") + link("b") + link("c") +
                         "<joint name=\"weld\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>"
                         "<joint name=\"m\" type=\"revolute\"><parent link=\"a\"/><child link=\"c\"/>"
                         "<limit lower=\"0\" upper=\"1\" velocity=\"1\" effort=\"1\"/>"
                         "<mimic joint=\"weld\"/></joint>\n"),
                    {"joint 'm'", "mimics 'weld', which is not a 1-dof joint"});
}

TEST(UrdfErrors, MimicCycle) {
  expect_urdf_error(wrap(link("a") + link("b") + link("c") +
                         "<joint name=\"p\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/>"
                         "<limit lower=\"0\" upper=\"1\" velocity=\"1\" effort=\"1\"/><mimic joint=\"q\"/></joint>"
                         "<joint name=\"q\" type=\"revolute\"><parent link=\"a\"/><child link=\"c\"/>"
                         "<limit lower=\"0\" upper=\"1\" velocity=\"1\" effort=\"1\"/><mimic joint=\"p\"/></joint>\n"),
                    {"mimic cycle"});
}

TEST(UrdfErrors, ZeroAxis) {
  expect_urdf_error(wrap(link("a") + link("b") +
                         "<joint name=\"j\" type=\"continuous\"><parent link=\"a\"/><child link=\"b\"/>"
                         "<axis xyz=\"0 0 0\"/></joint>\n"),
                    {"joint 'j'", "zero axis"});
}

TEST(UrdfErrors, TiltedPlanar) {
  expect_urdf_error(wrap(link("a") + link("b") +
                         "<joint name=\"slide\" type=\"planar\"><parent link=\"a\"/><child link=\"b\"/>"
                         "<axis xyz=\"1 0 0\"/></joint>\n"),
                    {"joint 'slide'", "planar with axis other than 0 0 1"});
}

TEST(UrdfErrors, BadNumber) {
  expect_urdf_error(wrap(link("a") + link("b") +
                         "<joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/>"
                         "<limit lower=\"zero\" upper=\"1\" velocity=\"1\" effort=\"1\"/></joint>\n"),
                    {"not a valid URDF (urdfdom could not parse it)"});
}

TEST(GroupErrors, UnknownLinksAndJoints) {
  auto m = shipped();
  auto expect_group_error = [&](const std::string& root, const std::string& tool, const std::vector<std::string>& grip,
                                const std::string& part) {
    try {
      make_groups(*m, root, tool, grip);
      ADD_FAILURE() << "expected: " << part;
    } catch (const RobotModelError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("robot 'mobile_manipulator'"), std::string::npos) << msg;
      EXPECT_NE(msg.find(part), std::string::npos) << msg;
    }
  };
  expect_group_error("arm_root", "tool_link", {}, "arm root link 'arm_root' is not a link");
  expect_group_error("arm_base_link", "tool", {}, "tool link 'tool' is not a link");
  expect_group_error("wheel_front_left", "tool_link", {}, "'wheel_front_left' is not an ancestor of tool link");
  expect_group_error("world", "tool_link", {}, "crosses planar joint 'virtual_base'");
  expect_group_error("arm_link_6", "tool_link", {}, "no active joint");
  expect_group_error("arm_base_link", "tool_link", {"thumb"}, "gripper joint 'thumb' is not a joint");
  expect_group_error("arm_base_link", "tool_link", {"right_finger_joint"}, "mimics 'left_finger_joint'");
  expect_group_error("arm_base_link", "tool_link", {"torso_joint"}, "is fixed, not a 1-dof joint");
}

// A bar on a revolute joint sweeps past a post fixed to the same base, 0.3 m
// from the axis at a quarter turn. Within +-0.5 rad the bar never reaches the
// post (proven, so self collision skips the pair); within +-pi it does at pi/2
// (kept).
TEST(SelfCollision, PairsProvenApartOnlyWhenTheyCannotMeet) {
  const NoProofCache no_cache;
  auto urdf = [](double limit) {
    const std::string lim = std::to_string(limit);
    return wrap(
        "<link name=\"base\"><collision><geometry><box size=\"0.1 0.1 0.1\"/></geometry></collision></link>\n"
        "<link name=\"post\"><collision><geometry><box size=\"0.05 0.05 0.4\"/></geometry></collision></link>\n"
        "<link name=\"bar\"><collision><origin xyz=\"0.25 0 0\"/><geometry><box size=\"0.5 0.04 0.04\"/></geometry>"
        "</collision></link>\n"
        "<joint name=\"fix\" type=\"fixed\"><parent link=\"base\"/><child link=\"post\"/><origin xyz=\"0 0.3 0.3\"/></joint>\n"
        "<joint name=\"swing\" type=\"revolute\"><parent link=\"base\"/><child link=\"bar\"/><origin xyz=\"0 0 0.3\"/>"
        "<axis xyz=\"0 0 1\"/><limit lower=\"-" + lim + "\" upper=\"" + lim + "\" velocity=\"1\" effort=\"1\"/></joint>\n");
  };
  auto proven = [](const RobotModel& m, const std::string& a, const std::string& b) {
    const auto never = m.never_colliding_links();
    const int i = m.link_index(a), j = m.link_index(b);
    return std::find(never.begin(), never.end(), std::make_pair(std::min(i, j), std::max(i, j))) != never.end();
  };
  const auto narrow = RobotModel::load_urdf_string(urdf(0.5), ".");
  EXPECT_TRUE(proven(*narrow, "post", "bar"));
  const auto wide = RobotModel::load_urdf_string(urdf(3.1), ".");
  EXPECT_FALSE(proven(*wide, "post", "bar"));
  // A world set up for the narrow one skips the pair's bodies: the bar laid
  // through the post by hand is not reported (only reachable beyond the limits).
  geometry::CollisionWorld w;
  w.set_robot(narrow->collision_bodies(), narrow->num_links());
  KinematicsData data = narrow->make_data();
  Eigen::VectorXd q = narrow->neutral();
  q[narrow->joints()[narrow->joint_index("swing")].q_index] = M_PI / 2;
  forward_kinematics(*narrow, q, data);
  EXPECT_TRUE(w.robot_self_collision(data.link_poses));
  narrow->exempt_self_collision(w);
  EXPECT_FALSE(w.robot_self_collision(data.link_poses));
}

// On the mobile manipulator: no pair proven apart ever collides over random
// configurations, and the neighbours one joint apart whose boxes always
// overlap (torso and first arm link, the two fingers) are among those proven.
TEST(SelfCollision, ProvenPairsNeverCollideOnTheMobileManipulator) {
  const NoProofCache no_cache;
  const auto m = RobotModel::load_urdf(robot_urdf());
  const auto never = m->never_colliding_links();
  auto has = [&](const std::string& a, const std::string& b) {
    const int i = m->link_index(a), j = m->link_index(b);
    return std::find(never.begin(), never.end(), std::make_pair(std::min(i, j), std::max(i, j))) != never.end();
  };
  EXPECT_TRUE(has("torso_link", "arm_link_1"));
  EXPECT_TRUE(has("left_finger", "right_finger"));
  EXPECT_FALSE(has("arm_link_2", "arm_link_4"));  // they do meet, folded at the elbow
  geometry::CollisionWorld w;
  w.set_robot(m->collision_bodies(), m->num_links());
  std::mt19937_64 rng(7);
  const Eigen::VectorXd lo = m->lower_limits(), hi = m->upper_limits();
  KinematicsData data = m->make_data();
  for (int i = 0; i < 3000; ++i) {
    Eigen::VectorXd q = m->neutral();
    for (Eigen::Index k = 0; k < q.size(); ++k) {
      if (std::isfinite(lo[k]) && std::isfinite(hi[k])) q[k] = std::uniform_real_distribution<double>(lo[k], hi[k])(rng);
    }
    forward_kinematics(*m, q, data);
    for (const auto& [a, b] : never) {
      ASSERT_GT(w.link_distance(data.link_poses, a, b), 0.0) << m->links()[a].name << " - " << m->links()[b].name;
    }
  }
}

// The reachability map's proposals put its samples' tools on the target: a
// sample's own tool pose, moved and turned about the vertical, proposes the
// base that undoes the move, with the sample's arm.
TEST(Reachability, ProposalsPutTheSampledToolOnTheTarget) {
  auto m = shipped();
  const PlanningGroups g = shipped_groups(*m);
  const Eigen::VectorXd seed = m->neutral();
  ReachabilityMap::Options o;
  o.samples = 3000;
  const ReachabilityMap map(*m, g, seed, o);
  ASSERT_EQ(map.size(), 3000);
  const std::vector<int> qi = arm_q_indices(*m, g);
  KinematicsData d = m->make_data();
  std::mt19937_64 rng(5);
  int checked = 0;
  for (int trial = 0; trial < 20; ++trial) {
    // A target from an arm configuration at a known base.
    Eigen::VectorXd q = seed;
    q[0] = std::uniform_real_distribution<double>(-2, 2)(rng);
    q[1] = std::uniform_real_distribution<double>(-2, 2)(rng);
    q[2] = std::uniform_real_distribution<double>(-kPi, kPi)(rng);
    const int e = std::uniform_int_distribution<int>(0, map.size() - 1)(rng);
    const Eigen::VectorXd a = map.arm(e);
    for (std::size_t c = 0; c < qi.size(); ++c) q[qi[c]] = a[static_cast<Eigen::Index>(c)];
    // The shipped robot's planar joint hangs from the world link at the origin.
    const Isometry target = pose(*m, d, q, "tool_link");
    bool found = false;
    for (const auto& p : map.propose(target, 0.01, 0.05)) {
      Eigen::VectorXd qp = seed;
      qp[0] = p.x;
      qp[1] = p.y;
      qp[2] = p.yaw;
      const Eigen::VectorXd ap = map.arm(p.entry);
      for (std::size_t c = 0; c < qi.size(); ++c) qp[qi[c]] = ap[static_cast<Eigen::Index>(c)];
      const Isometry got = pose(*m, d, qp, "tool_link");
      // Within the tolerances asked for, give or take the turn they allow.
      EXPECT_LT(std::abs(got.translation().z() - target.translation().z()), 0.01 + 1e-9);
      EXPECT_LT(rot_error(got.linear(), target.linear()), 0.2);
      if (p.entry == e) {
        found = true;
        EXPECT_LT((got.translation() - target.translation()).norm(), 1e-5);
        EXPECT_LT(rot_error(got.linear(), target.linear()), 1e-5);
        EXPECT_NEAR(std::remainder(p.yaw - q[2], 2 * kPi), 0.0, 1e-5);
      }
      ++checked;
    }
    EXPECT_TRUE(found) << "sample " << e << " did not propose its own base";
  }
  EXPECT_GT(checked, 20);
  // Out of every sample's height: nothing.
  Isometry sky = Isometry::Identity();
  sky.translation() = Eigen::Vector3d(0, 0, 5);
  EXPECT_TRUE(map.propose(sky).empty());
  // The map is kept with the model: the same one twice.
  EXPECT_EQ(reachability_map(*m, g, seed).get(), reachability_map(*m, g, seed).get());
}
