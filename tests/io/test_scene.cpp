// Scene files: one valid scene read back value by value, then malformed scenes,
// each checking the exact place (line, column, key path) and the wording of the
// SceneError, so a regression in either shows up here.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "ctamp/io/events.hpp"
#include "ctamp/io/scene.hpp"

using namespace ctamp::io;
namespace fs = std::filesystem;

namespace {

const char* const kSource = "scene.yaml";

// The two sections every scene needs, used by the error cases whose subject is elsewhere.
// They take lines 1 and 2, so the cases' own lines start at 3.
const std::string kHead =
    "robot: {urdf: robot.urdf}\n"
    "task: {domain: domain.pddl, goal: \"(done)\"}\n";

struct Want {
  int line;
  int column;
  std::string key_path;
  std::string message;  ///< a substring of message()
};

void write_file(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

// A tetrahedron with unit legs along x, y and z.
const char* const kTetraStl = R"(solid tetra
facet normal 0 0 -1
 outer loop
  vertex 0 0 0
  vertex 0 1 0
  vertex 1 0 0
 endloop
endfacet
facet normal 0 -1 0
 outer loop
  vertex 0 0 0
  vertex 1 0 0
  vertex 0 0 1
 endloop
endfacet
facet normal -1 0 0
 outer loop
  vertex 0 0 0
  vertex 0 0 1
  vertex 0 1 0
 endloop
endfacet
facet normal 0.577 0.577 0.577
 outer loop
  vertex 1 0 0
  vertex 0 1 0
  vertex 0 0 1
 endloop
endfacet
endsolid tetra
)";

class SceneTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // One directory per test and process: ctest may run tests of this binary in parallel.
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("ctamp_test_scene_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "meshes");
    // io does not parse the URDF (the robot module does): any file will do.
    write_file(dir_ / "robot.urdf", "<robot name=\"r\"><link name=\"base_link\"/></robot>\n");
    write_file(dir_ / "domain.pddl", "(define (domain d) (:predicates (done)))\n");
    write_file(dir_ / "meshes" / "tetra.stl", kTetraStl);
    write_file(dir_ / "meshes" / "empty.stl", "");
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  Scene load(const std::string& text) { return load_scene_string(text, dir_.string(), kSource); }

  void expect_error(const std::string& text, const Want& w) {
    try {
      load(text);
    } catch (const SceneError& e) {
      EXPECT_EQ(e.file(), kSource);
      EXPECT_EQ(e.line(), w.line) << e.what();
      EXPECT_EQ(e.column(), w.column) << e.what();
      EXPECT_EQ(e.key_path(), w.key_path) << e.what();
      EXPECT_NE(e.message().find(w.message), std::string::npos) << "message: " << e.message();
      // what() drops the line and column when they are unknown (0).
      std::string where = kSource;
      if (e.line() > 0) where += ":" + std::to_string(e.line()) + ":" + std::to_string(e.column());
      where += ": ";
      if (!e.key_path().empty()) where += e.key_path() + ": ";
      EXPECT_EQ(std::string(e.what()), where + e.message());
      return;
    }
    ADD_FAILURE() << "no SceneError was thrown";
  }

  fs::path dir_;
};

const char* const kValidScene = R"yaml(robot:
  urdf: robot.urdf
  package_paths: [meshes]
  base: [0.5, -0.25, 1.57]
  arm: {joint_1: 0.3, joint_2: -0.5}
  arm_root: arm_base_link
  tool: tool_link
  gripper: [finger_left_joint, finger_right_joint]
  disabled_collisions: [[base_link, arm_base_link]]
  velocity_limits: {joint_1: 1.5}
  base_velocity: {linear: 0.8, angular: 1.2}
  base_acceleration: {linear: 0.4}
workspace: {x: [-3, 4], y: [-2, 2.5]}
objects:
  - {name: table, shape: box, size: [1.0, 0.6, 0.7], pose: [2, 0, 0.35, 0]}
  - name: can
    shape: cylinder
    radius: 0.03
    length: 0.12
    pose: {xyz: [2, 0.1, 0.76], rpy: [0, 0, 0.5]}
    movable: true
    mass: 0.3
  - {name: ball, shape: sphere, radius: 0.05, pose: [0, 1, 0.05, 0], movable: true, graspable: false}
  - {name: rock, shape: mesh, file: meshes/tetra.stl, scale: 2, pose: [-1, -1, 0, 1.5708]}
surfaces:
  - {name: table_top, object: table}
  - {name: shelf, region: {x: [3, 3.5], y: [1, 1.4], z: 1.1}}
locations:
  - {name: kitchen, base: [2, 1, 1.57]}
  - {name: hall, region: {x: [-2, -1], y: [0, 1]}}
task: {domain: domain.pddl, goal: "(holding can)"}
durations: {grasp: 1.0, release: 0.5}
)yaml";

using ctamp::geometry::Shape;

TEST_F(SceneTest, ValidSceneValues) {
  const Scene s = load(kValidScene);
  EXPECT_EQ(s.file, kSource);

  const RobotSpec& r = s.robot;
  EXPECT_EQ(fs::path(r.urdf), (dir_ / "robot.urdf").lexically_normal());
  ASSERT_EQ(r.package_paths.size(), 1u);
  EXPECT_EQ(fs::path(r.package_paths[0]), (dir_ / "meshes").lexically_normal());
  EXPECT_DOUBLE_EQ(r.base.x, 0.5);
  EXPECT_DOUBLE_EQ(r.base.y, -0.25);
  EXPECT_DOUBLE_EQ(r.base.yaw, 1.57);
  ASSERT_EQ(r.arm.size(), 2u);
  EXPECT_DOUBLE_EQ(r.arm.at("joint_1"), 0.3);
  EXPECT_DOUBLE_EQ(r.arm.at("joint_2"), -0.5);
  EXPECT_EQ(r.arm_root, "arm_base_link");
  EXPECT_EQ(r.tool, "tool_link");
  EXPECT_EQ(r.gripper, (std::vector<std::string>{"finger_left_joint", "finger_right_joint"}));
  ASSERT_EQ(r.disabled_collisions.size(), 1u);
  EXPECT_EQ(r.disabled_collisions[0].first, "base_link");
  EXPECT_EQ(r.disabled_collisions[0].second, "arm_base_link");
  EXPECT_DOUBLE_EQ(r.velocity_limits.at("joint_1"), 1.5);
  EXPECT_DOUBLE_EQ(r.base_linear_velocity, 0.8);
  EXPECT_DOUBLE_EQ(r.base_angular_velocity, 1.2);
  EXPECT_DOUBLE_EQ(r.base_linear_acceleration, 0.4);
  EXPECT_DOUBLE_EQ(r.base_angular_acceleration, 1.0);  // default kept

  EXPECT_DOUBLE_EQ(s.x_min, -3);
  EXPECT_DOUBLE_EQ(s.x_max, 4);
  EXPECT_DOUBLE_EQ(s.y_min, -2);
  EXPECT_DOUBLE_EQ(s.y_max, 2.5);

  ASSERT_EQ(s.objects.size(), 4u);
  const SceneObject& table = s.objects[0];
  EXPECT_EQ(table.name, "table");
  EXPECT_EQ(table.shape.type, Shape::Type::kBox);
  EXPECT_TRUE(table.shape.box_size.isApprox(Eigen::Vector3d(1.0, 0.6, 0.7)));
  EXPECT_TRUE(table.pose.translation().isApprox(Eigen::Vector3d(2, 0, 0.35)));
  EXPECT_TRUE(table.pose.linear().isApprox(Eigen::Matrix3d::Identity()));
  EXPECT_FALSE(table.movable);
  EXPECT_FALSE(table.graspable);
  EXPECT_DOUBLE_EQ(table.mass, 0.0);

  const SceneObject& can = s.objects[1];
  EXPECT_EQ(can.shape.type, Shape::Type::kCylinder);
  EXPECT_DOUBLE_EQ(can.shape.radius, 0.03);
  EXPECT_DOUBLE_EQ(can.shape.length, 0.12);
  EXPECT_TRUE(can.pose.translation().isApprox(Eigen::Vector3d(2, 0.1, 0.76)));
  const Eigen::Matrix3d yaw = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_TRUE(can.pose.linear().isApprox(yaw));
  EXPECT_TRUE(can.movable);
  EXPECT_TRUE(can.graspable);  // defaults to movable
  EXPECT_DOUBLE_EQ(can.mass, 0.3);

  const SceneObject& ball = s.objects[2];
  EXPECT_EQ(ball.shape.type, Shape::Type::kSphere);
  EXPECT_DOUBLE_EQ(ball.shape.radius, 0.05);
  EXPECT_TRUE(ball.movable);
  EXPECT_FALSE(ball.graspable);

  const SceneObject& rock = s.objects[3];
  EXPECT_EQ(rock.shape.type, Shape::Type::kMesh);
  EXPECT_EQ(fs::path(rock.mesh_file), (dir_ / "meshes" / "tetra.stl").lexically_normal());
  ASSERT_TRUE(rock.shape.mesh);
  EXPECT_EQ(rock.shape.mesh->triangles.size(), 4u);
  double largest = 0;
  for (const auto& v : rock.shape.mesh->vertices) largest = std::max(largest, v.maxCoeff());
  EXPECT_NEAR(largest, 2.0, 1e-9);  // the scale reached load_mesh

  ASSERT_NE(s.find_object("can"), nullptr);
  EXPECT_EQ(s.find_object("can")->name, "can");
  EXPECT_EQ(s.find_object("cup"), nullptr);

  ASSERT_EQ(s.surfaces.size(), 2u);
  EXPECT_EQ(s.surfaces[0].name, "table_top");
  EXPECT_EQ(s.surfaces[0].object, "table");
  EXPECT_NEAR(s.surfaces[0].x_min, 1.5, 1e-12);
  EXPECT_NEAR(s.surfaces[0].x_max, 2.5, 1e-12);
  EXPECT_NEAR(s.surfaces[0].y_min, -0.3, 1e-12);
  EXPECT_NEAR(s.surfaces[0].y_max, 0.3, 1e-12);
  EXPECT_NEAR(s.surfaces[0].z, 0.7, 1e-12);
  EXPECT_EQ(s.surfaces[1].name, "shelf");
  EXPECT_TRUE(s.surfaces[1].object.empty());
  EXPECT_DOUBLE_EQ(s.surfaces[1].x_min, 3);
  EXPECT_DOUBLE_EQ(s.surfaces[1].x_max, 3.5);
  EXPECT_DOUBLE_EQ(s.surfaces[1].y_min, 1);
  EXPECT_DOUBLE_EQ(s.surfaces[1].y_max, 1.4);
  EXPECT_DOUBLE_EQ(s.surfaces[1].z, 1.1);

  ASSERT_EQ(s.locations.size(), 2u);
  EXPECT_EQ(s.locations[0].name, "kitchen");
  ASSERT_TRUE(s.locations[0].base.has_value());
  EXPECT_DOUBLE_EQ(s.locations[0].base->x, 2);
  EXPECT_DOUBLE_EQ(s.locations[0].base->y, 1);
  EXPECT_DOUBLE_EQ(s.locations[0].base->yaw, 1.57);
  EXPECT_EQ(s.locations[1].name, "hall");
  EXPECT_FALSE(s.locations[1].base.has_value());
  EXPECT_DOUBLE_EQ(s.locations[1].x_min, -2);
  EXPECT_DOUBLE_EQ(s.locations[1].x_max, -1);
  EXPECT_DOUBLE_EQ(s.locations[1].y_min, 0);
  EXPECT_DOUBLE_EQ(s.locations[1].y_max, 1);

  EXPECT_EQ(fs::path(s.task.domain), (dir_ / "domain.pddl").lexically_normal());
  EXPECT_EQ(s.task.goal, "(holding can)");
  EXPECT_DOUBLE_EQ(s.durations.grasp, 1.0);
  EXPECT_DOUBLE_EQ(s.durations.release, 0.5);
}

TEST_F(SceneTest, DefaultsOfAMinimalScene) {
  const Scene s = load(kHead);
  EXPECT_DOUBLE_EQ(s.x_min, -5);
  EXPECT_DOUBLE_EQ(s.x_max, 5);
  EXPECT_TRUE(s.objects.empty());
  EXPECT_TRUE(s.surfaces.empty());
  EXPECT_TRUE(s.locations.empty());
  EXPECT_DOUBLE_EQ(s.robot.base_linear_velocity, 0.5);
  EXPECT_DOUBLE_EQ(s.durations.grasp, 2.0);
  EXPECT_DOUBLE_EQ(s.durations.release, 1.5);
}

// Yaws of base poses are normalised to [-pi, pi] (3.141593, written for pi,
// is past the planners' bounds); the direction they give is kept.
TEST_F(SceneTest, BaseYawsAreNormalised) {
  const Scene s = load(kHead + "locations:\n  - {name: a, base: [0, 0, 3.141593]}\n  - {name: b, base: [1, 0, 7.0]}\n"
                               "  - {name: c, base: [2, 0, -4.0]}\n");
  ASSERT_EQ(s.locations.size(), 3u);
  for (const auto& l : s.locations) EXPECT_LE(std::abs(l.base->yaw), M_PI) << l.name;
  EXPECT_NEAR(s.locations[0].base->yaw, 3.141593 - 2 * M_PI, 1e-12);
  EXPECT_NEAR(s.locations[1].base->yaw, 7.0 - 2 * M_PI, 1e-12);
  EXPECT_NEAR(s.locations[2].base->yaw, -4.0 + 2 * M_PI, 1e-12);
}

TEST_F(SceneTest, RotatedObjectSurfaceIsItsWorldBox) {
  // A 1 x 0.5 box turned by 90 degrees: its top face spans 0.5 in x and 1 in y.
  const Scene s = load(kHead + R"yaml(objects:
  - {name: desk, shape: box, size: [1, 0.5, 0.8], pose: [0, 0, 0.4, 1.5707963267948966]}
surfaces:
  - {name: desk_top, object: desk}
)yaml");
  ASSERT_EQ(s.surfaces.size(), 1u);
  EXPECT_NEAR(s.surfaces[0].x_min, -0.25, 1e-9);
  EXPECT_NEAR(s.surfaces[0].x_max, 0.25, 1e-9);
  EXPECT_NEAR(s.surfaces[0].y_min, -0.5, 1e-9);
  EXPECT_NEAR(s.surfaces[0].y_max, 0.5, 1e-9);
  EXPECT_NEAR(s.surfaces[0].z, 0.8, 1e-9);
}

TEST_F(SceneTest, LoadSceneResolvesPathsAgainstTheFile) {
  fs::create_directories(dir_ / "scenes");
  const fs::path file = dir_ / "scenes" / "room.yaml";
  write_file(file, "robot: {urdf: ../robot.urdf}\ntask: {domain: ../domain.pddl, goal: \"(done)\"}\n");
  const Scene s = load_scene(file.string());
  EXPECT_EQ(s.file, file.string());
  EXPECT_EQ(fs::path(s.robot.urdf), (dir_ / "robot.urdf").lexically_normal());
  EXPECT_EQ(fs::path(s.task.domain), (dir_ / "domain.pddl").lexically_normal());
}

TEST_F(SceneTest, MissingSceneFile) {
  const std::string file = (dir_ / "nope.yaml").string();
  try {
    load_scene(file);
    ADD_FAILURE() << "no SceneError was thrown";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.file(), file);
    EXPECT_EQ(e.line(), 0);
    EXPECT_EQ(e.column(), 0);
    EXPECT_EQ(e.key_path(), "");
    EXPECT_EQ(std::string(e.what()), file + ": cannot open scene file");
  }
}

TEST_F(SceneTest, ErrorInAFileNamesTheFile) {
  const fs::path file = dir_ / "bad.yaml";
  write_file(file, kHead + "colour: red\n");
  try {
    load_scene(file.string());
    ADD_FAILURE() << "no SceneError was thrown";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.file(), file.string());
    EXPECT_EQ(std::string(e.what()).rfind(file.string() + ":3:1: colour: unknown key 'colour'", 0), 0u) << e.what();
  }
}

// ---- errors: top level and robot ----

TEST_F(SceneTest, UnknownTopLevelKey) {
  expect_error(kHead + "colour: red\n",
               {3, 1, "colour",
                "unknown key 'colour' (allowed: robot, workspace, objects, surfaces, locations, task, durations, contingencies)"});
}

TEST_F(SceneTest, MissingTask) {
  expect_error("robot: {urdf: robot.urdf}\n", {1, 1, "task", "missing required key 'task'"});
}

TEST_F(SceneTest, TopLevelNotAMap) {
  expect_error("- robot\n- task\n", {1, 1, "", "expected a map, got a list"});
}

TEST_F(SceneTest, EmptyScene) { expect_error("", {0, 0, "", "the scene is empty"}); }

TEST_F(SceneTest, TwoDocuments) {
  expect_error(kHead + "---\n" + kHead, {4, 1, "", "one YAML document, found 2"});
}

TEST_F(SceneTest, DuplicateKey) {
  expect_error(kHead + "robot: {urdf: robot.urdf}\n", {3, 1, "robot", "duplicate key 'robot' (first at line 1)"});
}

TEST_F(SceneTest, YamlSyntaxError) {
  expect_error(kHead + "objects: [{name: a, shape: box\n", {4, 1, "", "YAML syntax error"});
}

TEST_F(SceneTest, MissingUrdf) {
  expect_error("robot: {base: [0, 0, 0]}\ntask: {domain: domain.pddl, goal: \"(done)\"}\n",
               {1, 8, "robot.urdf", "missing required key 'urdf'"});
}

TEST_F(SceneTest, UrdfFileNotFound) {
  expect_error("robot: {urdf: robots/none.urdf}\ntask: {domain: domain.pddl, goal: \"(done)\"}\n",
               {1, 15, "robot.urdf", "file not found: " + (dir_ / "robots/none.urdf").string()});
}

TEST_F(SceneTest, UnknownRobotKey) {
  expect_error("task: {domain: domain.pddl, goal: \"(done)\"}\nrobot:\n  urdf: robot.urdf\n  bse: [0, 0, 0]\n",
               {4, 3, "robot.bse", "unknown key 'bse' (allowed: urdf, srdf, package_paths, base,"});
}

TEST_F(SceneTest, RobotBaseWrongLength) {
  expect_error("robot: {urdf: robot.urdf, base: [0, 0]}\ntask: {domain: domain.pddl, goal: \"(done)\"}\n",
               {1, 33, "robot.base", "expected 3 numbers [x, y, yaw], got 2"});
}

TEST_F(SceneTest, ArmValueNotANumber) {
  expect_error("robot:\n  urdf: robot.urdf\n  arm: {joint_1: [0.3]}\ntask: {domain: domain.pddl, goal: \"(done)\"}\n",
               {3, 18, "robot.arm.joint_1", "expected a number, got a list"});
}

TEST_F(SceneTest, VelocityLimitNotPositive) {
  expect_error("robot:\n  urdf: robot.urdf\n  velocity_limits: {joint_1: 1.0, joint_2: 0}\n"
               "task: {domain: domain.pddl, goal: \"(done)\"}\n",
               {3, 44, "robot.velocity_limits.joint_2", "must be > 0, got 0"});
}

TEST_F(SceneTest, NegativeBaseVelocity) {
  expect_error("robot:\n  urdf: robot.urdf\n  base_velocity: {linear: -0.5}\n"
               "task: {domain: domain.pddl, goal: \"(done)\"}\n",
               {3, 27, "robot.base_velocity.linear", "must be > 0, got -0.5"});
}

TEST_F(SceneTest, DisabledCollisionNotAPair) {
  expect_error("robot:\n  urdf: robot.urdf\n  disabled_collisions: [[a, b], [c]]\n"
               "task: {domain: domain.pddl, goal: \"(done)\"}\n",
               {3, 33, "robot.disabled_collisions[1]", "expected 2 link names, got 1"});
}

TEST_F(SceneTest, PackagePathMissing) {
  expect_error("robot: {urdf: robot.urdf, package_paths: [meshes, nowhere]}\n"
               "task: {domain: domain.pddl, goal: \"(done)\"}\n",
               {1, 51, "robot.package_paths[1]", "directory not found"});
}

// ---- errors: workspace ----

TEST_F(SceneTest, WorkspaceMinNotBelowMax) {
  expect_error(kHead + "workspace: {x: [2, 1], y: [-1, 1]}\n",
               {3, 16, "workspace.x", "min (2) must be less than max (1)"});
}

TEST_F(SceneTest, WorkspaceEqualBounds) {
  expect_error(kHead + "workspace:\n  x: [-1, 1]\n  y: [3, 3]\n",
               {5, 6, "workspace.y", "min (3) must be less than max (3)"});
}

// ---- errors: objects ----

TEST_F(SceneTest, ObjectsNotAList) {
  expect_error(kHead + "objects: {name: a}\n", {3, 10, "objects", "expected a list of objects, got a map"});
}

TEST_F(SceneTest, UnknownObjectKey) {
  expect_error(kHead + "objects:\n  - {name: a, shape: sphere, radius: 1, pose: [0, 0, 0, 0], color: red}\n",
               {4, 61, "objects[0].color", "unknown key 'color' (allowed: name, shape, size, radius,"});
}

TEST_F(SceneTest, MissingObjectName) {
  expect_error(kHead + "objects:\n  - {name: a, shape: sphere, radius: 1, pose: [0, 0, 0, 0]}\n"
                       "  - shape: sphere\n    radius: 1\n    pose: [0, 0, 0, 0]\n",
               {5, 5, "objects[1].name", "missing required key 'name'"});
}

TEST_F(SceneTest, EmptyObjectNameIsReportedAtItsKey) {
  expect_error(kHead + "objects:\n  - name:\n    shape: sphere\n    radius: 1\n    pose: [0, 0, 0, 0]\n",
               {4, 5, "objects[0].name", "expected a string, got nothing (null)"});
}

TEST_F(SceneTest, InvalidObjectName) {
  expect_error(kHead + "objects:\n  - {name: my box, shape: sphere, radius: 1, pose: [0, 0, 0, 0]}\n",
               {4, 12, "objects[0].name", "invalid name 'my box'"});
}

TEST_F(SceneTest, SizeEntryNotANumber) {
  expect_error(kHead + "objects:\n  - name: a\n    shape: box\n    size: [0.4, abc, 0.4]\n    pose: [0, 0, 0, 0]\n",
               {6, 17, "objects[0].size[1]", "expected a number, got 'abc'"});
}

TEST_F(SceneTest, QuotedNumberIsAString) {
  expect_error(kHead + "objects:\n  - name: a\n    shape: box\n    size: [0.4, 0.4, \"0.4\"]\n    pose: [0, 0, 0, 0]\n",
               {6, 22, "objects[0].size[2]", "expected a number, got the string \"0.4\""});
}

TEST_F(SceneTest, SizeIsAMap) {
  expect_error(kHead + "objects:\n  - name: a\n    shape: box\n    size: {x: 1}\n    pose: [0, 0, 0, 0]\n",
               {6, 11, "objects[0].size", "expected a list [x, y, z], got a map"});
}

TEST_F(SceneTest, NegativeSize) {
  expect_error(kHead + "objects:\n  - name: a\n    shape: box\n    size: [0.4, -0.2, 0.4]\n    pose: [0, 0, 0, 0]\n",
               {6, 17, "objects[0].size[1]", "must be > 0, got -0.2"});
}

TEST_F(SceneTest, ZeroRadius) {
  expect_error(kHead + "objects:\n  - {name: ball, shape: sphere, radius: 0, pose: [0, 0, 0, 0]}\n",
               {4, 41, "objects[0].radius", "must be > 0, got 0"});
}

TEST_F(SceneTest, CylinderWithoutLength) {
  expect_error(kHead + "objects:\n  - {name: can, shape: cylinder, radius: 0.1, pose: [0, 0, 0, 0]}\n",
               {4, 5, "objects[0].length", "missing required key 'length'"});
}

TEST_F(SceneTest, KeyOfAnotherShape) {
  expect_error(kHead + "objects:\n  - {name: a, shape: box, size: [1, 1, 1], radius: 1, pose: [0, 0, 0, 0]}\n",
               {4, 44, "objects[0].radius", "key 'radius' does not apply to shape box (it takes size)"});
}

TEST_F(SceneTest, UnknownShape) {
  expect_error(kHead + "objects:\n  - {name: a, shape: cone, radius: 1, pose: [0, 0, 0, 0]}\n",
               {4, 22, "objects[0].shape", "unknown shape 'cone' (allowed: box, cylinder, sphere, mesh)"});
}

TEST_F(SceneTest, DuplicateObjectName) {
  expect_error(kHead + "objects:\n  - {name: a, shape: sphere, radius: 1, pose: [0, 0, 0, 0]}\n"
                       "  - {name: a, shape: sphere, radius: 1, pose: [5, 0, 0, 0]}\n",
               {5, 12, "objects[1].name", "duplicate object name 'a' (first defined at line 4)"});
}

TEST_F(SceneTest, BadPoseLength) {
  expect_error(kHead + "objects:\n  - {name: a, shape: sphere, radius: 1, pose: [1, 2, 3]}\n",
               {4, 47, "objects[0].pose", "expected 4 numbers [x, y, z, yaw], got 3"});
}

TEST_F(SceneTest, PoseIsAScalar) {
  expect_error(kHead + "objects:\n  - {name: a, shape: sphere, radius: 1, pose: here}\n",
               {4, 47, "objects[0].pose", "expected a list [x, y, z, yaw] or a map {xyz"});
}

TEST_F(SceneTest, PoseMapBadRpy) {
  expect_error(kHead + "objects:\n  - name: a\n    shape: sphere\n    radius: 1\n"
                       "    pose: {xyz: [0, 0, 0], rpy: [0, 0, yaw]}\n",
               {7, 40, "objects[0].pose.rpy[2]", "expected a number, got 'yaw'"});
}

TEST_F(SceneTest, MeshFileMissing) {
  expect_error(kHead + "objects:\n  - {name: m, shape: mesh, file: meshes/gone.stl, pose: [0, 0, 0, 0]}\n",
               {4, 34, "objects[0].file", "file not found: " + (dir_ / "meshes/gone.stl").string()});
}

TEST_F(SceneTest, MeshFileUnreadable) {
  // load_mesh's GeometryError comes back as a SceneError at the file key.
  expect_error(kHead + "objects:\n  - {name: m, shape: mesh, file: meshes/empty.stl, pose: [0, 0, 0, 0]}\n",
               {4, 34, "objects[0].file", "empty.stl"});
}

TEST_F(SceneTest, NegativeMeshScale) {
  expect_error(kHead + "objects:\n  - {name: m, shape: mesh, file: meshes/tetra.stl, scale: [1, -1, 1], pose: [0, 0, 0, 0]}\n",
               {4, 63, "objects[0].scale[1]", "must be > 0, got -1"});
}

TEST_F(SceneTest, NegativeMass) {
  expect_error(kHead + "objects:\n  - {name: a, shape: sphere, radius: 1, pose: [0, 0, 0, 0], movable: true, mass: -1}\n",
               {4, 82, "objects[0].mass", "must be >= 0, got -1"});
}

TEST_F(SceneTest, MovableNotABoolean) {
  expect_error(kHead + "objects:\n  - {name: a, shape: sphere, radius: 1, pose: [0, 0, 0, 0], movable: perhaps}\n",
               {4, 70, "objects[0].movable", "expected true or false, got 'perhaps'"});
}

TEST_F(SceneTest, GraspableButFixed) {
  expect_error(kHead + "objects:\n  - {name: a, shape: sphere, radius: 1, pose: [0, 0, 0, 0], graspable: true}\n",
               {4, 72, "objects[0].graspable", "a graspable object must be movable"});
}

// How an object may be moved: every way with `movable: true` (the engine
// keeps what its size allows), exactly those listed otherwise.
TEST_F(SceneTest, WaysToMoveAnObject) {
  const Scene sc = load(kHead +
                        "objects:\n"
                        "  - {name: a, shape: box, size: [1, 1, 1], pose: [0, 0, 0.5, 0], movable: true}\n"
                        "  - {name: b, shape: box, size: [1, 1, 1], pose: [2, 0, 0.5, 0], movable: [push, pull], mass: 30, friction: 0.3}\n"
                        "  - {name: c, shape: box, size: [1, 1, 1], pose: [4, 0, 0.5, 0], movable: [grasp]}\n"
                        "  - {name: d, shape: box, size: [1, 1, 1], pose: [6, 0, 0.5, 0]}\n");
  const SceneObject &a = sc.objects[0], &b = sc.objects[1], &c = sc.objects[2], &d = sc.objects[3];
  EXPECT_TRUE(a.graspable && a.pushable && a.pullable && !a.ways_given);
  EXPECT_TRUE(b.movable && !b.graspable && b.pushable && b.pullable && b.ways_given);
  EXPECT_DOUBLE_EQ(b.friction, 0.3);
  EXPECT_DOUBLE_EQ(b.mass, 30.0);
  EXPECT_TRUE(c.movable && c.graspable && !c.pushable && !c.pullable);
  EXPECT_FALSE(d.movable || d.graspable || d.pushable || d.pullable);
  EXPECT_DOUBLE_EQ(a.friction, 0.5);  // the default
  const Scene r = load("robot: {urdf: robot.urdf, push_speed: 0.3, push_force: 150}\ntask: {domain: domain.pddl, goal: \"(done)\"}\n");
  EXPECT_DOUBLE_EQ(r.robot.push_speed, 0.3);
  EXPECT_DOUBLE_EQ(r.robot.push_force, 150.0);
  EXPECT_DOUBLE_EQ(sc.robot.push_force, 200.0);  // the default
}

TEST_F(SceneTest, UnknownWayToMove) {
  expect_error(kHead + "objects:\n  - {name: a, shape: sphere, radius: 1, pose: [0, 0, 0, 0], movable: [push, roll]}\n",
               {4, 77, "objects[0].movable[1]", "unknown way to move an object 'roll' (known: grasp, push, pull)"});
  expect_error(kHead + "objects:\n  - {name: a, shape: sphere, radius: 1, pose: [0, 0, 0, 0], movable: []}\n",
               {4, 70, "objects[0].movable", "list at least one of grasp, push, pull"});
  expect_error(kHead + "objects:\n  - {name: a, shape: sphere, radius: 1, pose: [0, 0, 0, 0], movable: [push], graspable: true}\n",
               {4, 89, "objects[0].graspable", "give 'grasp' in the list of 'movable' instead"});
  expect_error(kHead + "objects:\n  - {name: a, shape: sphere, radius: 1, pose: [0, 0, 0, 0], movable: true, friction: -1}\n",
               {4, 86, "objects[0].friction", "must be >= 0"});
}

// ---- errors: surfaces, locations, task, durations ----

TEST_F(SceneTest, SurfaceOfUnknownObject) {
  expect_error(kHead + "objects:\n  - {name: table, shape: box, size: [1, 1, 1], pose: [0, 0, 0.5, 0]}\n"
                       "surfaces:\n  - {name: top, object: tabel}\n",
               {6, 25, "surfaces[0].object", "unknown object 'tabel' (objects: table)"});
}

TEST_F(SceneTest, SurfaceWithObjectAndRegion) {
  expect_error(kHead + "surfaces:\n  - {name: top, object: t, region: {x: [0, 1], y: [0, 1], z: 1}}\n",
               {4, 5, "surfaces[0]", "give exactly one of 'object' (its top face) or 'region'"});
}

TEST_F(SceneTest, SurfaceRegionWithoutHeight) {
  expect_error(kHead + "surfaces:\n  - {name: top, region: {x: [0, 1], y: [0, 1]}}\n",
               {4, 25, "surfaces[0].region.z", "missing required key 'z'"});
}

TEST_F(SceneTest, DuplicateLocationName) {
  expect_error(kHead + "locations:\n  - {name: kitchen, base: [0, 0, 0]}\n"
                       "  - {name: kitchen, region: {x: [0, 1], y: [0, 1]}}\n",
               {5, 12, "locations[1].name", "duplicate location name 'kitchen'"});
}

TEST_F(SceneTest, LocationRegionTakesNoHeight) {
  expect_error(kHead + "locations:\n  - {name: hall, region: {x: [0, 1], y: [0, 1], z: 0}}\n",
               {4, 49, "locations[0].region.z", "unknown key 'z' (allowed: x, y)"});
}

TEST_F(SceneTest, TaskDomainFileMissing) {
  expect_error("robot: {urdf: robot.urdf}\ntask: {domain: pddl/none.pddl, goal: \"(done)\"}\n",
               {2, 16, "task.domain", "file not found: " + (dir_ / "pddl/none.pddl").string()});
}

TEST_F(SceneTest, TaskGoalMissing) {
  expect_error("robot: {urdf: robot.urdf}\ntask:\n  domain: domain.pddl\n",
               {3, 3, "task.goal", "missing required key 'goal'"});
}

TEST_F(SceneTest, NegativeDuration) {
  expect_error(kHead + "durations: {grasp: 1, release: -0.5}\n",
               {3, 32, "durations.release", "must be >= 0, got -0.5"});
}

// ---- overlapping_objects ----

TEST_F(SceneTest, OverlappingBoxes) {
  const Scene s = load(kHead + R"yaml(objects:
  - {name: a, shape: box, size: [1, 1, 1], pose: [0, 0, 0.5, 0]}
  - {name: b, shape: box, size: [1, 1, 1], pose: [0.5, 0.2, 0.5, 0.3], movable: true}
)yaml");
  const auto pairs = overlapping_objects(s);
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0].first, "a");
  EXPECT_EQ(pairs[0].second, "b");
}

TEST_F(SceneTest, SeparateBoxes) {
  const Scene s = load(kHead + R"yaml(objects:
  - {name: a, shape: box, size: [1, 1, 1], pose: [0, 0, 0.5, 0]}
  - {name: b, shape: box, size: [1, 1, 1], pose: [3, 0, 0.5, 0], movable: true}
)yaml");
  EXPECT_TRUE(overlapping_objects(s).empty());
}

}  // namespace

// ---- contingencies (scene) and faults files ----

TEST_F(SceneTest, ContingenciesAreRead) {
  const Scene s = load(kHead +
                       "objects:\n"
                       "  - {name: can, shape: box, size: [0.05, 0.05, 0.1], pose: [1, 0, 0.05, 0], movable: true}\n"
                       "contingencies:\n"
                       "  - {event: occluded, target: can, probability: 0.25,\n"
                       "     object: {name: cup, shape: cylinder, radius: 0.04, length: 0.1, pose: [0.9, 0, 0.05, 0]}}\n"
                       "  - {event: gripper_not_empty, object: {name: mug, shape: cylinder, radius: 0.04, length: 0.1}}\n");
  ASSERT_EQ(s.contingencies.size(), 2u);
  EXPECT_EQ(s.contingencies[0].type, Contingency::Type::kOccluded);
  EXPECT_EQ(s.contingencies[0].target, "can");
  EXPECT_DOUBLE_EQ(s.contingencies[0].probability, 0.25);
  EXPECT_NEAR(s.contingencies[0].object.pose.translation().x(), 0.9, 1e-12);
  EXPECT_TRUE(s.contingencies[0].object.movable);
  EXPECT_EQ(s.contingencies[1].type, Contingency::Type::kGripperNotEmpty);
  EXPECT_DOUBLE_EQ(s.contingencies[1].probability, 0.5);
}

TEST_F(SceneTest, ContingencyErrorsNameTheKey) {
  const std::string objs =
      "objects:\n  - {name: can, shape: box, size: [0.05, 0.05, 0.1], pose: [1, 0, 0.05, 0], movable: true}\n";
  expect_error(kHead + objs + "contingencies:\n  - {event: lost, object: {name: m, shape: box, size: [1, 1, 1]}}\n",
               {6, 13, "contingencies[0].event", "unknown event 'lost'"});
  expect_error(kHead + objs + "contingencies:\n  - {event: gripper_not_empty, probability: 1.5, object: {name: m, shape: box, size: [1, 1, 1]}}\n",
               {6, 45, "contingencies[0].probability", "a probability must be in [0, 1]"});
  expect_error(kHead + objs + "contingencies:\n  - {event: occluded, target: can, object: {name: can, shape: box, size: [1, 1, 1], pose: [0, 0, 0, 0]}}\n",
               {6, 44, "contingencies[0].object.name", "already an object of the scene"});
  expect_error(kHead + objs + "contingencies:\n  - {event: occluded, target: pot, object: {name: m, shape: box, size: [1, 1, 1], pose: [0, 0, 0, 0]}}\n",
               {6, 31, "contingencies[0].target", "unknown object 'pot'"});
  expect_error(kHead + objs + "contingencies:\n  - {event: occluded, target: can, object: {name: m, shape: box, size: [1, 1, 1]}}\n",
               {6, 44, "contingencies[0].object.pose", "missing required key 'pose'"});
}

TEST(Faults, EveryTypeIsRead) {
  const FaultScript f = load_faults_string(
      "sensor_range: 2.5\n"
      "faults:\n"
      "  - {type: drop, at: 0.4}\n"
      "  - {type: new_static, at: 0.5, size: [0.4, 0.4, 0.8]}\n"
      "  - {type: new_movable, name: crate, size: [0.3, 0.1, 0.4], pose: [1, 2, 0.5], mass: 2}\n"
      "  - {type: grasp_fail, object: board, count: 2}\n"
      "  - {type: pose_noise, object: board, offset: [0.3, 0.0, 0.2]}\n"
      "  - {type: gripper_not_empty, object: {name: mug, shape: cylinder, radius: 0.04, length: 0.1}}\n"
      "  - {type: new_movable, name: cup, shape: cylinder, radius: 0.04, length: 0.1, pose: [1, 0, 0.75, 0]}\n",
      "f.yaml");
  ASSERT_TRUE(f.sensor_range.has_value());
  EXPECT_DOUBLE_EQ(*f.sensor_range, 2.5);
  ASSERT_EQ(f.faults.size(), 7u);
  using T = FaultSpec::Type;
  EXPECT_EQ(f.faults[0].type, T::kDrop);
  EXPECT_DOUBLE_EQ(f.faults[0].at, 0.4);
  EXPECT_EQ(f.faults[1].type, T::kNewStatic);
  EXPECT_FALSE(f.faults[1].has_pose);
  EXPECT_FALSE(f.faults[1].object->movable);
  EXPECT_NEAR(f.faults[1].object->shape.half_extents().z(), 0.4, 1e-12);
  EXPECT_TRUE(f.faults[2].has_pose);
  EXPECT_EQ(f.faults[2].object->name, "crate");
  EXPECT_NEAR(f.faults[2].object->pose.translation().z(), 0.2, 1e-12);  // stands on the floor
  EXPECT_EQ(f.faults[3].count, 2);
  EXPECT_EQ(f.faults[3].target, "board");
  EXPECT_DOUBLE_EQ(f.faults[4].dx, 0.3);
  EXPECT_DOUBLE_EQ(f.faults[4].dyaw, 0.2);
  EXPECT_EQ(f.faults[5].object->name, "mug");
  EXPECT_NEAR(f.faults[6].object->pose.translation().z(), 0.75, 1e-12);  // on a table
  EXPECT_EQ(f.faults[2].line, 5);
}

TEST(Faults, ErrorsNameFileLineAndKey) {
  auto expect = [](const std::string& text, int line, int col, const std::string& key, const std::string& msg) {
    try {
      load_faults_string(text, "f.yaml");
      ADD_FAILURE() << "no error for: " << text;
    } catch (const SceneError& e) {
      EXPECT_EQ(e.file(), "f.yaml");
      EXPECT_EQ(e.line(), line) << e.what();
      EXPECT_EQ(e.column(), col) << e.what();
      EXPECT_EQ(e.key_path(), key) << e.what();
      EXPECT_NE(e.message().find(msg), std::string::npos) << e.what();
    }
  };
  expect("", 0, 0, "", "the faults file is empty");
  expect("faults:\n  - {type: explode}\n", 2, 12, "faults[0].type", "unknown fault 'explode'");
  expect("faults:\n  - {type: drop, at: 2}\n", 2, 22, "faults[0].at", "a fraction of the plan's duration");
  expect("faults:\n  - {type: drop, object: box}\n", 2, 26, "faults[0].object", "names no object");
  expect("faults:\n  - {type: grasp_fail, count: 2.5}\n", 2, 31, "faults[0].count", "whole number");
  expect("faults:\n  - {type: pose_noise, object: b, offset: [1, 2]}\n", 2, 43, "faults[0].offset", "expected 3 numbers");
  expect("faults:\n  - {type: drop, size: [1, 1, 1]}\n", 2, 24, "faults[0].size", "only new_static and new_movable");
  expect("faults:\n  - {type: new_static, size: [1, -1, 1]}\n", 2, 30, "faults[0].size", "sizes must be > 0");
  expect("sensor_range: -1\nfaults: []\n", 1, 15, "sensor_range", "must be > 0");
  expect("faults:\n  - {type: drop, speed: 3}\n", 2, 18, "faults[0].speed", "unknown key 'speed'");
  EXPECT_THROW(load_faults("/nonexistent/faults.yaml"), SceneError);
}
