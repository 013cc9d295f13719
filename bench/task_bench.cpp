// task_bench: runs ctamp-task over ../shared/benchmarks/ipc with a wall-clock
// limit, as the reference figures were measured (whole process, one at a time),
// validates every plan with the lifted validator, and prints a table with the
// time ratios against FF 2.3 and Fast Downward lama-first.
// --family containers runs the generated family of bench/gen_containers.py
// instead (trucks whose drive moves their content through forall/when; issue 24).
#include <CLI/CLI.hpp>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <regex>

#include "bench_common.hpp"
#include "ctamp/pddl/parser.hpp"
#include "ctamp/pddl/validator.hpp"

namespace {

struct Run {
  int exit_code = -1;
  double seconds = 0;
  long peak_rss = 0;
  std::string out;
};

Run run_process(const std::vector<std::string>& args) {
  Run r;
  int fds[2];
  if (pipe(fds) != 0) return r;
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(fds[1], 1);
    close(fds[0]);
    close(fds[1]);
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  close(fds[1]);
  char buf[65536];
  ssize_t n;
  while ((n = read(fds[0], buf, sizeof buf)) > 0) r.out.append(buf, static_cast<std::size_t>(n));
  close(fds[0]);
  int status = 0;
  struct rusage ru {};
  wait4(pid, &status, 0, &ru);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.peak_rss = ru.ru_maxrss * 1024L;
  return r;
}

double grab(const std::string& text, const std::string& pattern) {
  std::smatch m;
  if (std::regex_search(text, m, std::regex(pattern))) return std::stod(m[1]);
  return -1;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace ctamp;
  CLI::App app{"task_bench: ctamp-task over the IPC benchmark set, against FF and lama-first"};
  std::string ipc = CTAMP_DEFAULT_IPC_DIR, exe = CTAMP_TASK_EXE, filter, search = "ff";
  double time_limit = 60;
  app.add_option("--ipc", ipc, "benchmark folder")->capture_default_str();
  app.add_option("--exe", exe, "ctamp-task executable")->capture_default_str();
  app.add_option("--time-limit", time_limit, "seconds per instance")->capture_default_str();
  app.add_option("--filter", filter, "only instances whose dir/problem contains this");
  app.add_option("--search", search, "ctamp-task --search value")->capture_default_str();
  std::string family = "ipc", family_dir = CTAMP_CONTAINERS_DIR;
  app.add_option("--family", family, "ipc (the folder of --ipc) or containers (generated into --family-dir)")
      ->check(CLI::IsMember({"ipc", "containers"}))
      ->capture_default_str();
  app.add_option("--family-dir", family_dir, "where --family containers writes its instances")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  if (family == "containers") {
    // The generator is deterministic: the same instances on every run.
    const Run g = run_process({"/usr/bin/env", "python3", CTAMP_CONTAINERS_GENERATOR, family_dir});
    if (g.exit_code != 0) {
      std::fprintf(stderr, "task_bench: %s failed (exit %d)\n", CTAMP_CONTAINERS_GENERATOR, g.exit_code);
      return 2;
    }
    ipc = family_dir;
  }

  const auto instances = bench::read_instances(ipc);
  const auto ref = bench::read_reference(ipc);
  std::printf("# ctamp-task --search %s, %.0f s limit, wall-clock of the whole process, one run at a time\n",
              search.c_str(), time_limit);
  std::printf("%-18s %-20s %3s %8s %6s %8s %10s %8s %8s %8s %8s %8s\n", "domain", "problem", "ok", "time_s", "len",
              "cost", "expand", "MiB", "ff_s", "x_ff", "x_lama", "c/lama");
  int solved = 0, ff_solved = 0, lama_solved = 0, both = 0, faster = 0, invalid = 0, cost_domains = 0, cost_le = 0;
  double log_ratio_ff = 0, log_ratio_lama = 0, total_seconds = 0;
  long max_rss = 0;
  int n_lama = 0;
  for (const auto& in : instances) {
    const std::string key = in.dir + "/" + in.problem;
    if (!filter.empty() && key.find(filter) == std::string::npos) continue;
    const std::string dom = ipc + "/" + in.dir + "/" + in.domain, prob = ipc + "/" + in.dir + "/" + in.problem;
    // One plan file per bench process, so that two benches can run side by side.
    const std::string plan_file = "/tmp/ctamp_task_bench_plan_" + std::to_string(getpid()) + ".txt";
    std::remove(plan_file.c_str());
    const Run r = run_process({exe, dom, prob, "--search", search, "--time-limit", std::to_string(time_limit),
                               "--plan-file", plan_file});
    const bool ok = r.exit_code == 0;
    double cost = -1, len = -1;
    if (ok) {
      // Independent check: the lifted validator, not the planner's own word.
      try {
        const auto d = pddl::parse_domain_file(dom);
        const auto p = pddl::parse_problem_file(d, prob);
        const auto plan = pddl::read_plan_file(plan_file);
        const auto v = pddl::validate_plan(d, p, plan);
        if (!v.valid) {
          ++invalid;
          std::fprintf(stderr, "INVALID plan for %s: %s\n", key.c_str(), v.reason.c_str());
        }
        cost = v.cost;
        len = static_cast<double>(plan.size());
      } catch (const std::exception& e) {
        ++invalid;
        std::fprintf(stderr, "cannot validate %s: %s\n", key.c_str(), e.what());
      }
    }
    const double expansions = grab(r.out, "expansions = ([0-9]+)");
    const auto it = ref.find(key);
    const bench::Reference ff = it != ref.end() ? it->second.first : bench::Reference{};
    const bench::Reference lama = it != ref.end() ? it->second.second : bench::Reference{};
    solved += ok;
    total_seconds += r.seconds;
    max_rss = std::max(max_rss, r.peak_rss);
    ff_solved += ff.solved;
    lama_solved += lama.solved;
    char x_ff[16] = "-", x_lama[16] = "-", c_lama[16] = "-";
    if (ok && ff.solved) {
      // Reference times are rounded to 10 ms; so is the floor of the ratio.
      const double ratio = r.seconds / std::max(ff.seconds, 0.01);
      std::snprintf(x_ff, sizeof x_ff, "%.2f", ratio);
      log_ratio_ff += std::log(ratio);
      ++both;
      faster += r.seconds <= std::max(ff.seconds, 0.01) * 1.0001 + 0.005;
    }
    if (ok && lama.solved) {
      const double ratio = r.seconds / std::max(lama.seconds, 0.01);
      std::snprintf(x_lama, sizeof x_lama, "%.2f", ratio);
      log_ratio_lama += std::log(ratio);
      ++n_lama;
    }
    const bool cost_domain = in.dir.find("sat08") != std::string::npos;
    if (cost_domain && ok && lama.solved) {
      std::snprintf(c_lama, sizeof c_lama, "%.2f", cost / lama.cost);
      ++cost_domains;
      cost_le += cost <= lama.cost + 1e-9;
    }
    std::printf("%-18s %-20s %3s %8.2f %6.0f %8.0f %10.0f %8.1f %8.2f %8s %8s %8s\n", in.dir.c_str(),
                in.problem.c_str(), ok ? "yes" : (r.exit_code == 10 ? "uns" : "no"), r.seconds, len, cost, expansions,
                r.peak_rss / 1048576.0, ff.solved ? ff.seconds : -1.0, x_ff, x_lama, c_lama);
    std::fflush(stdout);
  }
  std::printf("# coverage: ctamp %d, FF %d, lama-first %d; invalid plans: %d\n", solved, ff_solved, lama_solved, invalid);
  std::printf("# total time %.2f s (unsolved instances count their time to the limit), largest peak RSS %.1f MiB\n",
              total_seconds, max_rss / 1048576.0);
  if (both) {
    std::printf("# vs FF on %d instances both solve: geometric mean time ratio %.2f, ctamp as fast or faster on %d\n",
                both, std::exp(log_ratio_ff / both), faster);
  }
  if (n_lama) std::printf("# vs lama-first on %d instances: geometric mean time ratio %.2f\n", n_lama, std::exp(log_ratio_lama / n_lama));
  if (cost_domains) {
    std::printf("# action-cost domains: cost <= lama-first's on %d of %d solved instances\n", cost_le, cost_domains);
  }
  return invalid == 0 ? 0 : 1;
}
