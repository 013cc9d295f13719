// pddl_bench: parse and ground time and peak memory per benchmark instance.
// Each instance runs in its own child process so its peak RSS is its own.
//   pddl_bench [IPC_DIR]
#include <chrono>
#include <cstdio>
#include <cstring>

#include "bench_common.hpp"
#include "ctamp/pddl/parser.hpp"
#include "ctamp/task/task.hpp"

int main(int argc, char** argv) {
  using namespace ctamp;
  const std::string ipc = argc > 1 ? argv[1] : CTAMP_DEFAULT_IPC_DIR;
  const auto instances = bench::read_instances(ipc);
  if (instances.empty()) {
    std::fprintf(stderr, "pddl_bench: no instances in %s/instances.tsv\n", ipc.c_str());
    return 2;
  }
  std::printf("%-20s %-22s %9s %9s %8s %9s %9s\n", "domain", "problem", "parse_ms", "ground_ms", "facts", "operators",
              "peak_MiB");
  double total_parse = 0, total_ground = 0;
  for (const auto& in : instances) {
    int fds[2];
    if (pipe(fds) != 0) return 2;
    const pid_t pid = fork();
    if (pid == 0) {
      close(fds[0]);
      double r[4] = {-1, -1, -1, -1};
      try {
        const auto t0 = std::chrono::steady_clock::now();
        const auto d = pddl::parse_domain_file(ipc + "/" + in.dir + "/" + in.domain);
        const auto p = pddl::parse_problem_file(d, ipc + "/" + in.dir + "/" + in.problem);
        const auto t1 = std::chrono::steady_clock::now();
        const auto t = task::GroundTask::ground(d, p);
        const auto t2 = std::chrono::steady_clock::now();
        r[0] = std::chrono::duration<double, std::milli>(t1 - t0).count();
        r[1] = std::chrono::duration<double, std::milli>(t2 - t1).count();
        r[2] = t->num_facts();
        r[3] = t->num_operators();
      } catch (const std::exception& e) {
        std::fprintf(stderr, "%s/%s: %s\n", in.dir.c_str(), in.problem.c_str(), e.what());
      }
      if (write(fds[1], r, sizeof r) != static_cast<ssize_t>(sizeof r)) _exit(3);
      _exit(0);
    }
    close(fds[1]);
    double r[4] = {-1, -1, -1, -1};
    const ssize_t got = read(fds[0], r, sizeof r);
    close(fds[0]);
    int status = 0;
    struct rusage ru {};
    wait4(pid, &status, 0, &ru);
    if (got != static_cast<ssize_t>(sizeof r) || r[0] < 0) {
      std::printf("%-20s %-22s %9s\n", in.dir.c_str(), in.problem.c_str(), "FAILED");
      continue;
    }
    total_parse += r[0];
    total_ground += r[1];
    std::printf("%-20s %-22s %9.2f %9.2f %8.0f %9.0f %9.1f\n", in.dir.c_str(), in.problem.c_str(), r[0], r[1], r[2],
                r[3], bench::children_peak_rss(ru) / 1048576.0);
    std::fflush(stdout);
  }
  std::printf("total: parse %.1f ms, ground %.1f ms over %zu instances\n", total_parse, total_ground, instances.size());
  return 0;
}
