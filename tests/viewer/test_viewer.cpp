// The plan viewer's data: the plan replayed in time (objects where the scene
// has them at the start, where the plan leaves them at the end, a carried one
// with the tool) and the page around it.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "../common/time_scale.hpp"
#include "ctamp/execution/executor.hpp"
#include "ctamp/execution/simulated_world.hpp"
#include "ctamp/io/events.hpp"
#include "ctamp/robot/robot_model.hpp"
#include "ctamp/viewer/plan_html.hpp"
#include "ctamp/viewer/plan_svg.hpp"

using namespace ctamp;

namespace {

struct Planned {
  io::LoadedScene ls;
  tamp::Solution sol;
};

const Planned& transport() {
  static const Planned p = [] {
    Planned r{io::build_scene(io::load_scene(std::string(CTAMP_EXAMPLES_DIR) + "/transport/transport.yaml")), {}};
    tamp::SolverOptions opt;
    r.sol = tamp::solve(r.ls, test_support::scaled(opt));
    return r;
  }();
  return p;
}

Eigen::Vector3d xyz(const std::array<double, 7>& p) { return {p[0], p[1], p[2]}; }

}  // namespace

TEST(PlanFrames, ObjectsStartWhereTheSceneHasThemAndEndWhereThePlanLeavesThem) {
  const Planned& p = transport();
  ASSERT_EQ(p.sol.status, tamp::Status::kSolved) << p.sol.message;
  const viewer::PlanFrames f = viewer::sample_plan(p.ls, p.sol, 0.1);
  ASSERT_EQ(f.action_starts.size(), p.sol.actions.size());
  ASSERT_EQ(f.objects, p.sol.moved_objects);
  ASSERT_GE(f.objects.size(), 2u);
  for (std::size_t i = 1; i < f.times.size(); ++i) ASSERT_GT(f.times[i], f.times[i - 1]);
  EXPECT_NEAR(f.times.back(), p.sol.total_effort, 1e-6);  // the time model: effort is duration
  for (std::size_t k = 0; k < f.objects.size(); ++k) {
    for (const auto& o : p.ls.scene.objects) {
      if (o.name == f.objects[k]) {
        EXPECT_LT((xyz(f.object_poses.front()[k]) - o.pose.translation()).norm(), 1e-9) << o.name;
      }
    }
    const auto& end = p.sol.final_state.objects.at(f.objects[k]);
    EXPECT_LT((xyz(f.object_poses.back()[k]) - Eigen::Vector3d(end[0], end[1], end[2])).norm(), 1e-3) << f.objects[k];
  }
}

TEST(PlanFrames, ACarriedObjectKeepsItsPlaceInTheHand) {
  const Planned& p = transport();
  ASSERT_EQ(p.sol.status, tamp::Status::kSolved);
  const viewer::PlanFrames f = viewer::sample_plan(p.ls, p.sol, 0.1);
  // The can from its pick to its place: its distance to the tool link stays put.
  std::size_t pick = 0, place = 0;
  for (std::size_t i = 0; i < p.sol.actions.size(); ++i) {
    if (p.sol.actions[i].object != "can") continue;
    if (p.sol.actions[i].name == "pick") pick = i;
    if (p.sol.actions[i].name == "place") place = i;
  }
  ASSERT_LT(pick, place);
  const std::size_t can = static_cast<std::size_t>(std::find(f.objects.begin(), f.objects.end(), "can") - f.objects.begin());
  robot::KinematicsData d = p.ls.model->make_data();
  std::vector<double> gaps;
  const double from = f.action_starts[pick + 1], to = f.action_starts[place];
  Eigen::Vector3d first_can = Eigen::Vector3d::Zero(), last_can = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < f.times.size(); ++i) {
    if (f.times[i] < from || f.times[i] > to) continue;
    // The tool's pose from the sampled links: the configuration is not kept, so
    // compare against the link the tool hangs under (the gripper palm).
    const auto& links = f.link_poses[i];
    const int palm = p.ls.model->link_index("gripper_palm");
    const std::size_t at = static_cast<std::size_t>(std::find(f.links.begin(), f.links.end(), palm) - f.links.begin());
    ASSERT_LT(at, links.size());
    gaps.push_back((xyz(links[at]) - xyz(f.object_poses[i][can])).norm());
    if (gaps.size() == 1) first_can = xyz(f.object_poses[i][can]);
    last_can = xyz(f.object_poses[i][can]);
  }
  ASSERT_GT(gaps.size(), 10u);
  for (double g : gaps) EXPECT_NEAR(g, gaps.front(), 1e-6);
  EXPECT_GT((last_can - first_can).norm(), 0.5);  // and it really travelled
}

TEST(PlanHtml, IsOnePageWithTheDataAndThreeJsOrSaysWhatIsMissing) {
  const Planned& p = transport();
  const std::string page = viewer::plan_html(p.ls, p.sol);
  EXPECT_EQ(page.find("@DATA@"), std::string::npos);
  EXPECT_NE(page.find("OrbitControls"), std::string::npos);
  const std::string open = "<script type=\"application/json\" id=\"ctamp-data\">";
  const auto a = page.find(open) + open.size(), b = page.find("</script>", a);
  const auto data = nlohmann::json::parse(page.substr(a, b - a));
  EXPECT_EQ(data["actions"].size(), p.sol.actions.size());
  EXPECT_EQ(data["frames"]["t"].size(), data["frames"]["links"].size());
  EXPECT_EQ(data["robot"]["links"].size(), data["frames"]["links"][0].size());
  EXPECT_GE(data["meshes"].size(), 1u);  // the shipped robot's base shell is a mesh
  viewer::PlanHtmlOptions o;
  o.three_dir = "/nonexistent/three";
  try {
    viewer::plan_html(p.ls, p.sol, o);
    FAIL() << "no error without three.js";
  } catch (const viewer::ViewerError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/three"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("libjs-three"), std::string::npos) << e.what();
  }
}

// plan.svg: wide enough, a legend and a scale bar, cylinders as circles, the
// target ringed, and no label over another.
TEST(PlanSvg, HasLegendScaleCirclesAndLabelsThatDoNotOverlap) {
  const Planned& p = transport();
  const std::string svg = viewer::plan_svg(p.ls, p.sol, "transport");
  const auto width = std::stod(svg.substr(svg.find("width='") + 7));
  EXPECT_GE(width, 800);
  EXPECT_NE(svg.find(">Legend<"), std::string::npos);
  EXPECT_NE(svg.find(" m</text>"), std::string::npos);  // the scale bar
  EXPECT_NE(svg.find("can (target)"), std::string::npos);
  EXPECT_NE(svg.find("transport: solved, total effort"), std::string::npos);
  int cylinders = 0, circles = 0;
  for (const auto& o : p.ls.scene.objects) cylinders += o.shape.type == geometry::Shape::Type::kCylinder;
  for (std::size_t at = 0; (at = svg.find("<circle", at)) != std::string::npos; ++at) ++circles;
  EXPECT_GE(circles, cylinders);
  struct B { double x0, y0, x1, y1; };
  std::vector<B> boxes;
  auto number = [&](std::size_t from, const std::string& key) { return std::stod(svg.substr(svg.find(key, from) + key.size())); };
  for (std::size_t at = 0; (at = svg.find("<text class='label'", at)) != std::string::npos; ++at) {
    const double x = number(at, "x='"), y = number(at, "y='"), w = number(at, "data-w='"), h = number(at, "data-h='");
    boxes.push_back({x - 2, y + 3 - h, x - 2 + w, y + 3});
  }
  ASSERT_GE(boxes.size(), 8u);
  int overlaps = 0;
  for (std::size_t i = 0; i < boxes.size(); ++i)
    for (std::size_t j = i + 1; j < boxes.size(); ++j)
      overlaps += boxes[i].x0 < boxes[j].x1 - 1e-6 && boxes[j].x0 < boxes[i].x1 - 1e-6 && boxes[i].y0 < boxes[j].y1 - 1e-6 &&
                  boxes[j].y0 < boxes[i].y1 - 1e-6;
  EXPECT_EQ(overlaps, 0);
}

// An execution replayed: the simulated world's recording starts where the
// scene does and ends at the truth; an obstacle that appears during the run is
// absent (null) before it appears; the page lists the executed actions and the events.
TEST(ExecutionHtml, PlaysTheRecordingWithObjectsThatAppear) {
  const io::LoadedScene ls = io::build_scene(io::load_scene(std::string(CTAMP_EXAMPLES_DIR) + "/namo/long_detour.yaml"));
  const io::FaultScript script = io::load_faults(std::string(CTAMP_EXAMPLES_DIR) + "/replanning/dropped_and_blocked.yaml");
  execution::SimulationOptions so;
  so.record_period = 0.1;
  execution::SimulatedWorld world(ls, script.faults, so);
  execution::ExecutionOptions eo;
  eo.solver = test_support::scaled(eo.solver);
  const execution::ExecutionReport rep = execution::execute(ls, world, eo);
  ASSERT_TRUE(rep.succeeded) << rep.message;
  const auto& rec = world.recording();
  ASSERT_GT(rec.size(), 20u);
  for (std::size_t i = 1; i < rec.size(); ++i) ASSERT_GT(rec[i].time, rec[i - 1].time);
  EXPECT_TRUE(rec.front().q.isApprox(ls.q_start));
  EXPECT_TRUE(rec.back().q.isApprox(world.truth().q));
  EXPECT_NEAR(rec.back().time, world.time(), 1e-9);
  EXPECT_GT(world.objects_ever().size(), ls.scene.objects.size());  // the new obstacle
  const std::string page = viewer::execution_html(ls, rep, world);
  const std::string open = "<script type=\"application/json\" id=\"ctamp-data\">";
  const auto a = page.find(open) + open.size(), b = page.find("</script>", a);
  const auto data = nlohmann::json::parse(page.substr(a, b - a));
  EXPECT_EQ(data["actions"].size(), rep.executed.size());
  EXPECT_EQ(data["events"].size(), rep.events.size());
  bool appears = false;
  for (const auto& [name, poses] : data["frames"]["objects"].items()) {
    if (ls.scene.find_object(name)) continue;
    appears = poses.front().is_null() && !poses.back().is_null();
  }
  EXPECT_TRUE(appears) << data["frames"]["objects"].dump().substr(0, 300);
  execution::SimulatedWorld unrecorded(ls, {}, {});
  EXPECT_THROW(viewer::execution_html(ls, rep, unrecorded), viewer::ViewerError);
}
