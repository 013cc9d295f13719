#pragma once
// Shared by the bench programs: the instance list and reference figures of
// ../shared/benchmarks/ipc, and running a function in a child process so that
// each instance gets its own peak-memory reading.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace ctamp::bench {

struct Instance {
  std::string dir, domain, problem;
};

inline std::vector<Instance> read_instances(const std::string& ipc_dir) {
  std::vector<Instance> out;
  std::ifstream in(ipc_dir + "/instances.tsv");
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    Instance i;
    ss >> i.dir >> i.domain >> i.problem;
    out.push_back(i);
  }
  return out;
}

struct Reference {
  bool solved = false;
  double seconds = 0, length = 0, cost = 0;
};

// reference.tsv: dir problem ff_solved ff_wall_s ff_length ff_cost lama_solved lama_wall_s lama_length lama_cost
inline std::map<std::string, std::pair<Reference, Reference>> read_reference(const std::string& ipc_dir) {
  std::map<std::string, std::pair<Reference, Reference>> out;
  std::ifstream in(ipc_dir + "/reference.tsv");
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> f;
    std::string cell;
    std::istringstream ss(line);
    while (std::getline(ss, cell, '\t')) f.push_back(cell);
    f.resize(10);
    auto num = [](const std::string& s) { return s.empty() ? 0.0 : std::stod(s); };
    Reference ff{f[2] == "1", num(f[3]), num(f[4]), num(f[5])};
    Reference lama{f[6] == "1", num(f[7]), num(f[8]), num(f[9])};
    out[f[0] + "/" + f[1]] = {ff, lama};
  }
  return out;
}

// Peak resident set size of the children waited for so far, in bytes.
inline long children_peak_rss(const struct rusage& ru) { return ru.ru_maxrss * 1024L; }

}  // namespace ctamp::bench
