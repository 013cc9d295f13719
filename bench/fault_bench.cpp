// fault_bench: the fault campaign of the executor. For each scene and seed, a
// fault-free run gives the reference effort; then one random fault (drop, new
// static or movable obstacle on the path, grasp failing once or twice, object
// displaced) is injected at 25%, 50% and 75% of the first plan's duration.
// Per scene and fault time: success rate, replans, replan latency, effort
// overhead against the fault-free run of the same seed, and whether every
// object was accounted for in every run. Each run is a child process (a crash
// is a recorded failure, not the end of the campaign). Progress on stderr, the table on stdout.
//   fault_bench [--seeds 50] [--scenes namo/long_detour.yaml,cluttered_table/table.yaml]
//               [--max-attempts 5] [--time-limit 60] [--csv FILE]
#include <CLI/CLI.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "ctamp/execution/executor.hpp"
#include "ctamp/execution/simulated_world.hpp"
#include "ctamp/io/events.hpp"

using namespace ctamp;

namespace {

struct Result {
  bool ran = false, succeeded = false, accounted = false, injected = false;
  int replans = 0;
  double effort = 0, latency_max = 0, latency_sum = 0;
  std::string fault;
};

// The fault of a run, drawn from the seed: its YAML.
std::string random_fault(std::mt19937_64& rng, double at, std::string& kind) {
  const int t = std::uniform_int_distribution<int>(0, 4)(rng);
  std::ostringstream f;
  f << "faults:\n  - {at: " << at << ", ";
  switch (t) {
    case 0: kind = "drop"; f << "type: drop}"; break;
    case 1: kind = "new_static"; f << "type: new_static, size: [0.3, 0.3, 0.6]}"; break;
    case 2: kind = "new_movable"; f << "type: new_movable, name: crate, size: [0.3, 0.08, 0.4], mass: 1}"; break;
    case 3: {
      const int k = std::uniform_int_distribution<int>(1, 2)(rng);
      kind = "grasp_fail x" + std::to_string(k);
      f << "type: grasp_fail, count: " << k << "}";
      break;
    }
    default: {
      std::uniform_real_distribution<double> u(-0.15, 0.15);
      kind = "pose_noise";
      f << "type: pose_noise, object: PICKED, offset: [" << u(rng) << ", " << u(rng) << ", " << u(rng) << "]}";
    }
  }
  f << "\n";
  return f.str();
}

bool g_reuse = true;  // ExecutionOptions::reuse_placements and reuse_tree (--no-reuse)

Result run_child(const std::string& scene, const std::string& faults, std::uint64_t seed, int attempts, double limit) {
  int fd[2];
  if (pipe(fd) != 0) return {};
  const pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    Result r;
    try {
      const io::LoadedScene ls = io::build_scene(io::load_scene(scene));
      std::string text = faults;
      // pose noise displaces the first movable object of the scene (the one the plans handle first)
      if (auto p = text.find("PICKED"); p != std::string::npos) {
        std::string name;
        for (const auto& o : ls.scene.objects)
          if (o.movable && name.empty()) name = o.name;
        text.replace(p, 6, name);
      }
      const auto script = io::load_faults_string(text, "campaign");
      execution::SimulationOptions so;
      so.seed = seed;
      execution::SimulatedWorld sim(ls, script.faults, so);
      execution::ExecutionOptions eo;
      eo.solver.seed = seed;
      eo.solver.time_limit = limit;
      eo.max_attempts = attempts;
      eo.reuse_placements = g_reuse;
      eo.reuse_tree = g_reuse;
      const auto rep = execution::execute(ls, sim, eo);
      r.ran = true;
      r.succeeded = rep.succeeded;
      if (!rep.succeeded) std::fprintf(stderr, "  %s\n", rep.message.substr(0, 300).c_str());
      r.replans = rep.replans;
      r.effort = rep.executed_effort;
      for (const auto& x : rep.replan_log) r.latency_max = std::max(r.latency_max, x.seconds), r.latency_sum += x.seconds;
      r.accounted = execution::account(rep.belief, sim.truth(), rep.ever_seen).ok;
      r.injected = std::any_of(sim.log().begin(), sim.log().end(), [](const auto& f) { return f.injected; });
    } catch (const std::exception& e) {
      std::fprintf(stderr, "  error: %s\n", e.what());
    }
    std::ostringstream o;
    o << r.ran << " " << r.succeeded << " " << r.accounted << " " << r.injected << " " << r.replans << " " << r.effort << " "
      << r.latency_max << " " << r.latency_sum << "\n";
    const std::string s = o.str();
    if (write(fd[1], s.data(), s.size()) < 0) _exit(1);
    _exit(0);
  }
  close(fd[1]);
  std::string out;
  char buf[256];
  ssize_t n;
  while ((n = read(fd[0], buf, sizeof buf)) > 0) out.append(buf, static_cast<std::size_t>(n));
  close(fd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  Result r;
  std::istringstream in(out);
  in >> r.ran >> r.succeeded >> r.accounted >> r.injected >> r.replans >> r.effort >> r.latency_max >> r.latency_sum;
  if (WIFSIGNALED(status)) std::fprintf(stderr, "  the run crashed: signal %d\n", WTERMSIG(status));
  return r;
}

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fault_bench: random faults during execution, over seeds"};
  int seeds = 50, attempts = 5;
  unsigned first_seed = 1;
  double limit = 60;
  std::string scenes_arg = "namo/long_detour.yaml,cluttered_table/table.yaml", csv;
  app.add_option("--seeds", seeds)->capture_default_str();
  app.add_option("--first-seed", first_seed, "seeds first-seed .. first-seed + seeds - 1")->capture_default_str();
  app.add_option("--scenes", scenes_arg, "comma-separated, relative to examples/")->capture_default_str();
  app.add_option("--max-attempts", attempts)->capture_default_str();
  app.add_option("--time-limit", limit, "per (re)plan (s)")->capture_default_str();
  app.add_option("--csv", csv, "one row per run");
  bool no_reuse = false;
  app.add_flag("--no-reuse", no_reuse, "replans are fresh solves: no placements of the replaced plan tried first, no KTree edges reused");
  CLI11_PARSE(app, argc, argv);
  g_reuse = !no_reuse;
  std::vector<std::string> scenes;
  for (std::stringstream ss(scenes_arg); ss.good();) {
    std::string s;
    std::getline(ss, s, ',');
    if (!s.empty()) scenes.push_back(s);
  }
  std::ofstream rows;
  if (!csv.empty()) {
    rows.open(csv);
    rows << "scene,seed,at,fault,injected,succeeded,replans,latency_max_s,effort,reference_effort,accounted\n";
  }
  std::printf("%-28s %5s %5s %8s %9s %8s %12s %12s %10s %9s\n", "scene", "at", "runs", "success", "injected", "replans",
              "latency_med", "latency_max", "overhead", "accounted");
  for (const auto& scene : scenes) {
    const std::string path = std::string(CTAMP_EXAMPLES_DIR) + "/" + scene;
    std::vector<double> reference(static_cast<std::size_t>(seeds), std::nan(""));
    for (int s = 0; s < seeds; ++s) {
      const std::uint64_t seed = first_seed + static_cast<std::uint64_t>(s);
      const Result r = run_child(path, "faults: []\n", seed, attempts, limit);
      if (r.ran && r.succeeded) reference[static_cast<std::size_t>(s)] = r.effort;
      std::fprintf(stderr, "%s seed %llu fault-free: %s effort %.2f\n", scene.c_str(), static_cast<unsigned long long>(seed), r.succeeded ? "ok" : "FAILED", r.effort);
    }
    for (double at : {0.25, 0.5, 0.75}) {
      int runs = 0, ok = 0, injected = 0, accounted = 0;
      double replans = 0;
      std::vector<double> latency, overhead;
      double latency_max = 0;
      for (int s = 0; s < seeds; ++s) {
        const std::uint64_t seed = first_seed + static_cast<std::uint64_t>(s);
        std::mt19937_64 rng(seed * 1000 + static_cast<std::uint64_t>(at * 100));
        std::string kind;
        const std::string faults = random_fault(rng, at, kind);
        const Result r = run_child(path, faults, seed, attempts, limit);
        if (!r.succeeded) std::fprintf(stderr, "  the fault: %s", faults.substr(faults.find('\n') + 1).c_str());
        ++runs;
        ok += r.succeeded;
        injected += r.injected;
        accounted += r.accounted;
        replans += r.replans;
        if (r.replans > 0) latency.push_back(r.latency_sum / r.replans);
        latency_max = std::max(latency_max, r.latency_max);
        const double ref = reference[static_cast<std::size_t>(s)];
        if (r.succeeded && std::isfinite(ref) && ref > 0) overhead.push_back(r.effort / ref);
        std::fprintf(stderr, "%s seed %llu at %.2f %s: %s, %d replans, effort %.2f\n", scene.c_str(), static_cast<unsigned long long>(seed), at, kind.c_str(),
                     r.succeeded ? "ok" : "FAILED", r.replans, r.effort);
        if (rows.is_open()) {
          rows << scene << "," << seed << "," << at << "," << kind << "," << r.injected << "," << r.succeeded << "," << r.replans
               << "," << r.latency_max << "," << r.effort << "," << ref << "," << r.accounted << "\n";
        }
      }
      std::printf("%-28s %5.2f %5d %7.0f%% %8.0f%% %8.2f %11.2fs %11.2fs %9.3fx %8.0f%%\n", scene.c_str(), at, runs,
                  100.0 * ok / runs, 100.0 * injected / runs, replans / runs, median(latency), latency_max, median(overhead),
                  100.0 * accounted / runs);
      std::fflush(stdout);
    }
  }
  return 0;
}
