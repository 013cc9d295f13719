// Scene and URDF inputs found by the fuzz targets of fuzz/ (issue 8) that hung,
// overflowed the stack or leaked. Each file of
// tests/data/fuzz_regressions/{fuzz_scene,fuzz_urdf}/ goes through the same
// code path as the target (fuzz/robot_paths.hpp) and must end in a clean error.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "ctamp/geometry/shapes.hpp"
#include "robot_paths.hpp"

namespace fs = std::filesystem;

namespace {

std::vector<fs::path> inputs_of(const std::string& target) {
  std::vector<fs::path> out;
  const fs::path dir = fs::path(CTAMP_TEST_DATA_DIR) / "fuzz_regressions" / target;
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file()) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The message of the error `run` throws for `text`, which must be of type E.
template <class E, class Run>
std::string error_of(Run run, const std::string& text) {
  try {
    run(text);
  } catch (const E& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted";
  return {};
}

}  // namespace

TEST(FuzzRegressions, SceneInputsFailCleanly) {
  const auto files = inputs_of("fuzz_scene");
  ASSERT_FALSE(files.empty());
  for (const auto& f : files) {
    SCOPED_TRACE(f.string());
    EXPECT_FALSE(error_of<ctamp::io::SceneError>(ctamp::fuzz::run_scene, slurp(f)).empty());
  }
}

// yaml-cpp 0.7's LoadAll never returns on text after a top-level flow collection.
TEST(FuzzRegressions, SceneTextAfterFlowCollectionIsASyntaxError) {
  const std::string what = error_of<ctamp::io::SceneError>(ctamp::fuzz::run_scene, "[1], 2\n");
  EXPECT_NE(what.find("fuzz-scene.yaml:1:4: YAML syntax error: unexpected ',' after the end of the document"),
            std::string::npos)
      << what;
}

TEST(FuzzRegressions, UrdfInputsFailCleanly) {
  const auto files = inputs_of("fuzz_urdf");
  ASSERT_FALSE(files.empty());
  for (const auto& f : files) {
    SCOPED_TRACE(f.string());
    EXPECT_FALSE(error_of<ctamp::robot::RobotModelError>(ctamp::fuzz::run_urdf, slurp(f)).empty());
  }
}

TEST(FuzzRegressions, UrdfErrorsNameTheProblem) {
  const auto dir = fs::path(CTAMP_TEST_DATA_DIR) / "fuzz_regressions" / "fuzz_urdf";
  const std::pair<const char*, const char*> cases[] = {
      {"stack-overflow-deep-nesting.urdf", "XML elements nested deeper than 256 levels (line 1)"},
      {"leak-self-joint.urdf", "joint 'arm_joint_5' (line 146) has link 'arm_link_5' as both parent and child"},
      {"leak-joint-cycle.urdf", "the joints form a cycle through link"},
      {"two-parents.urdf", "link 'b' is the child of two joints: joint 'j1' (line 4) and joint 'j2' (line 5)"},
  };
  for (const auto& [file, message] : cases) {
    SCOPED_TRACE(file);
    const std::string what = error_of<ctamp::robot::RobotModelError>(ctamp::fuzz::run_urdf, slurp(dir / file));
    EXPECT_NE(what.find(message), std::string::npos) << what;
  }
}

// The fixture the regressions resolve against loads: the checks above fail for
// the reason they name, not for a broken fixture.
TEST(FuzzRegressions, FixtureRobotAndSceneLoad) {
  EXPECT_NO_THROW(ctamp::fuzz::run_urdf(ctamp::fuzz::kTinyUrdf));
  const std::string scene = "robot: {urdf: robot.urdf, arm_root: base_link, tool: tool_link}\n"
                            "task: {domain: domain.pddl, goal: \"(robot-at start)\"}\n"
                            "objects: [{name: crate, shape: mesh, file: meshes/box.obj, pose: [0, 0, 0, 0]}]\n";
  EXPECT_NO_THROW(ctamp::fuzz::run_scene(scene));
}
