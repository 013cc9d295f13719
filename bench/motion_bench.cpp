// motion_bench: the shipped mobile manipulator drives across a room with rising
// clutter (random boxes); each geometric planner runs N times per scene through
// OMPL's tools::Benchmark (logs for plannerarena), and the table gives the
// success rate (exact paths only), median planning time, median effort
// (execution time of the timed, shortcut path) and its ratio to the physical
// lower bound (the straight line at top speed).
//   motion_bench [--runs 50] [--time 2] [--out DIR] [--seed S]
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <random>

#include "ctamp/motion/robot_motion.hpp"

using namespace ctamp;

namespace {
double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"motion_bench: OMPL planners on the mobile manipulator in cluttered rooms"};
  int runs = 50;
  double seconds = 2.0;
  std::string out = ".";
  std::uint64_t seed = 1;
  app.add_option("--runs", runs, "runs per planner and scene")->capture_default_str();
  app.add_option("--time", seconds, "time limit per run (s)")->capture_default_str();
  app.add_option("--out", out, "folder for the OMPL benchmark logs")->capture_default_str();
  app.add_option("--seed", seed, "seed of OMPL and of the scene generator")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  motion::seed_motion_planning(seed);

  auto model = robot::RobotModel::load_urdf(std::string(CTAMP_EXAMPLES_DIR) +
                                            "/robots/mobile_manipulator/mobile_manipulator.urdf");
  const auto groups = robot::make_groups(*model, "arm_base_link", "tool_link", {"left_finger_joint"});
  const std::vector<std::string> planners{"kpiece", "lbkpiece", "rrtconnect", "prm"};
  std::printf("# %d runs per planner, %.1f s limit, seed %llu; effort = execution time (s)\n", runs, seconds,
              static_cast<unsigned long long>(seed));
  std::printf("%8s %-11s %8s %10s %10s %10s\n", "objects", "planner", "success", "median_s", "effort_s", "x_bound");
  for (int k : {2, 10, 25, 50}) {
    std::mt19937_64 rng(seed * 1000 + static_cast<std::uint64_t>(k));
    std::uniform_real_distribution<double> ux(-3.2, 3.2), uy(-2.6, 2.6), uyaw(-3.14, 3.14);
    geometry::CollisionWorld w;
    int placed = 0;
    while (placed < k) {
      const double x = ux(rng), y = uy(rng);
      if (std::hypot(x + 4, y) < 1.0 || std::hypot(x - 4, y) < 1.0) continue;  // keep start and goal free
      geometry::Isometry p = geometry::Isometry::Identity();
      p.translation() << x, y, 0.2;
      p.linear() = Eigen::AngleAxisd(uyaw(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix();
      w.add_object("box" + std::to_string(placed), geometry::Shape::box(0.4, 0.4, 0.4), p, placed % 2 == 0);
      ++placed;
    }
    motion::RobotMotion rm(model, groups, w);
    rm.set_base_bounds(-5, 5, -3, 3);
    Eigen::VectorXd q0 = model->neutral();
    q0[0] = -4;
    Eigen::VectorXd qg = q0;
    qg[0] = 4;
    motion::MotionQuery q;
    q.start = rm.extract(motion::Group::kBase, q0);
    q.goal = rm.extract(motion::Group::kBase, qg);
    const auto timing = rm.timing(motion::Group::kBase);
    const double bound = rm.base_lower_bound(q0, qg);
    auto valid = [&](const Eigen::VectorXd& s) {
      return rm.valid(rm.insert(motion::Group::kBase, s, q0), geometry::CheckMode::kAll);
    };
    auto effort = [&](const std::vector<Eigen::VectorXd>& path) { return motion::time_parameterize(path, timing).duration(); };
    std::fprintf(stderr, "motion_bench: %d objects...\n", k);
    const auto rows = motion::benchmark_motion(rm.space(motion::Group::kBase), valid, q, planners, runs, seconds,
                                               out + "/motion_bench_" + std::to_string(k) + ".log",
                                               "clutter_" + std::to_string(k), effort);
    for (const auto& r : rows) {
      const double e = median(r.efforts);
      std::printf("%8d %-11s %7.0f%% %10.3f %10.2f %10.2f\n", k, r.planner.c_str(),
                  r.runs ? 100.0 * r.exact / r.runs : 0.0, median(r.times), e, r.exact ? e / bound : 0.0);
    }
    std::fflush(stdout);
  }
  return 0;
}
