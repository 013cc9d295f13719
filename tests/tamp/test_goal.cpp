// Reading and checking goals: every kind of atom and conjunction, every kind
// of bad name (with the key and position), and the geometric check of a state.
#include <gtest/gtest.h>

#include "ctamp/pddl/parser.hpp"
#include "ctamp/tamp/goal.hpp"

namespace ctamp {
namespace {

const char* kScene = R"(robot: {urdf: robots/mobile_manipulator/mobile_manipulator.urdf, base: [0, 0, 0]}
objects:
  - {name: table, shape: box, size: [0.6, 1.0, 0.7], pose: [2, 0, 0.35, 0]}
  - {name: wall, shape: box, size: [0.1, 3, 1], pose: [-2, 0, 0.5, 0]}
  - {name: can, shape: cylinder, radius: 0.03, length: 0.12, pose: [2, 0.2, 0.761, 0], movable: true, mass: 0.3}
  - {name: box1, shape: box, size: [0.06, 0.06, 0.1], pose: [0, 2, 0.05, 0], movable: true, mass: 0.3}
  - {name: nail, shape: box, size: [0.01, 0.01, 0.05], pose: [0, 3, 0.025, 0], movable: true, graspable: false, mass: 0.01}
surfaces:
  - {name: table_top, object: table}
locations:
  - {name: start, base: [0, 0, 0]}
  - {name: kitchen, base: [1, 1, 1.57]}
  - {name: dock, region: {x: [3, 4], y: [3, 4]}}
task: {domain: ../pddl/mobile_manipulator/domain.pddl, goal: "GOAL"}
)";

class GoalTest : public ::testing::Test {
 protected:
  io::Scene scene(const std::string& goal) {
    std::string text = kScene;
    text.replace(text.find("GOAL"), 4, goal);
    return io::load_scene_string(text, CTAMP_EXAMPLES_DIR, "scene.yaml");
  }
  tamp::Goal parse(const std::string& goal) { return tamp::parse_goal(scene(goal), domain_); }
  // The message of the SceneError that `goal` must raise; "" when it raised none.
  std::string error(const std::string& goal) {
    try {
      parse(goal);
    } catch (const io::SceneError& e) {
      EXPECT_EQ(e.key_path(), "task.goal") << e.what();
      EXPECT_EQ(e.file(), "scene.yaml");
      EXPECT_EQ(e.line(), 14) << e.what();
      EXPECT_GT(e.column(), 0) << e.what();
      return e.message();
    }
    return "";
  }
  pddl::Domain domain_ = pddl::parse_domain_file(std::string(CTAMP_PDDL_DIR) + "/mobile_manipulator/domain.pddl");
};

TEST_F(GoalTest, EveryAtomKindAndTheirConjunction) {
  const tamp::Goal g = parse("(and (on can table_top) (on box1 table_top) (robot-at start) (hand-empty))");
  ASSERT_EQ(g.atoms.size(), 4u);
  EXPECT_EQ(g.atoms[0].kind, tamp::GoalAtom::Kind::kOn);
  EXPECT_EQ(g.atoms[0].object, "can");
  EXPECT_EQ(g.atoms[0].surface, "table_top");
  EXPECT_EQ(g.atoms[2].kind, tamp::GoalAtom::Kind::kRobotAt);
  EXPECT_EQ(g.atoms[2].location, "start");
  EXPECT_EQ(g.atoms[3].kind, tamp::GoalAtom::Kind::kHandEmpty);
  EXPECT_EQ(g.placed_objects(), (std::vector<std::string>{"can", "box1"}));
  EXPECT_EQ(tamp::to_string(g.atoms[1]), "(on box1 table_top)");
  const tamp::Goal h = parse("(HOLDING can)");  // PDDL names are case-insensitive
  ASSERT_EQ(h.atoms.size(), 1u);
  EXPECT_EQ(h.held_object(), "can");
  EXPECT_EQ(parse("(and (robot-at kitchen) (robot-at kitchen))").atoms.size(), 1u);  // duplicates dropped
}

TEST_F(GoalTest, BadNamesAreBadInputNamingTheName) {
  EXPECT_NE(error("(robot-at kichen)").find("unknown location 'kichen' (locations of the scene: start, kitchen, dock)"),
            std::string::npos);
  EXPECT_NE(error("(holding cann)").find("unknown object 'cann' (movable objects of the scene: can, box1, nail)"),
            std::string::npos);
  EXPECT_NE(error("(holding wall)").find("'wall' is not movable"), std::string::npos);
  EXPECT_NE(error("(on can shelf)").find("unknown surface 'shelf' (surfaces of the scene: table_top)"), std::string::npos);
  EXPECT_NE(error("(at can table_top)").find("has no predicate 'at'"), std::string::npos);
  EXPECT_NE(error("(holding can box1)").find("takes 1 argument(s), got 2"), std::string::npos);
  EXPECT_NE(error("(robot-at dock)").find("is a floor region"), std::string::npos);
  EXPECT_NE(error("(arm-at tucked)").find("no skill that reaches (arm-at"), std::string::npos);
  EXPECT_NE(error("(holding nail)").find("'nail' is not graspable"), std::string::npos);
}

TEST_F(GoalTest, MalformedAndContradictoryGoalsAreRefused) {
  EXPECT_NE(error("(robot-at start").find("never closed"), std::string::npos);
  EXPECT_NE(error("(robot-at start))").find("unexpected text after the goal's closing parenthesis"), std::string::npos);
  EXPECT_NE(error("robot-at").find("expected a parenthesised atom"), std::string::npos);
  EXPECT_NE(error("(and)").find("no atom"), std::string::npos);
  EXPECT_NE(error("(or (robot-at start) (robot-at kitchen))").find("(or ...) goals are not supported"), std::string::npos);
  EXPECT_NE(error("(and (on can table_top) (holding can))").find("both on table_top and on the gripper"),
            std::string::npos);
  EXPECT_NE(error("(and (robot-at start) (robot-at kitchen))").find("both at start and at kitchen"), std::string::npos);
  EXPECT_NE(error("(and (holding can) (hand-empty))").find("in the gripper and the hand empty"), std::string::npos);
}

TEST_F(GoalTest, UnmetNamesEveryAtomAStateMisses) {
  const io::Scene sc = scene("(and (on can table_top) (on box1 table_top) (robot-at kitchen))");
  const tamp::Goal g = tamp::parse_goal(sc, domain_);
  tamp::GoalCheckState st;
  st.x = 1.02, st.y = 0.99;
  for (const auto& o : sc.objects) {
    if (o.movable) st.poses[o.name] = o.pose;
  }
  // The can stands on the table top; box1 on the floor.
  auto missed = tamp::unmet(g, sc, st);
  ASSERT_EQ(missed.size(), 1u);
  EXPECT_NE(missed[0].find("(on box1 table_top): box1 is at (0.00, 2.00, 0.05), not resting on table_top"),
            std::string::npos)
      << missed[0];
  st.poses["box1"].translation() << 2.1, -0.3, 0.7 + 0.05 + 0.001;
  EXPECT_TRUE(tamp::unmet(g, sc, st).empty());
  st.x = 0.0;  // a metre from the kitchen
  st.held = "can";
  missed = tamp::unmet(g, sc, st);
  ASSERT_EQ(missed.size(), 2u);
  EXPECT_NE(missed[0].find("can is in the gripper"), std::string::npos) << missed[0];
  EXPECT_NE(missed[1].find("m from kitchen"), std::string::npos) << missed[1];
}

TEST_F(GoalTest, RestsOnNeedsTheRegionTheHeightAndUpright) {
  io::Surface top;
  top.x_min = 0, top.x_max = 1, top.y_min = 0, top.y_max = 1, top.z = 0.7;
  geometry::Shape can = geometry::Shape::cylinder(0.03, 0.12);
  geometry::Isometry p = geometry::Isometry::Identity();
  p.translation() << 0.5, 0.5, 0.76;
  EXPECT_TRUE(tamp::rests_on(can, p, top));
  p.translation().z() = 0.80;  // 4 cm above: in the air
  EXPECT_FALSE(tamp::rests_on(can, p, top));
  p.translation() << 1.2, 0.5, 0.76;  // beside the region
  EXPECT_FALSE(tamp::rests_on(can, p, top));
  p.translation() << 0.5, 0.5, 0.76;
  p.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();  // lying on its side
  EXPECT_FALSE(tamp::rests_on(can, p, top));
}

}  // namespace
}  // namespace ctamp
