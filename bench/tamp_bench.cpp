// tamp_bench: the TAMP engine (tamp::solve) on generated scene families
// (tamp_bench_scenes.hpp: corridor, rooms, table, transport, rearrange),
// effort mode against the "relocate only when blocked" baseline.
// Per family and size over N seeds: success rates, median and worst planning
// time, median effort of both modes and the median per-seed ratio. On the
// corridor instances also an (approximate) exhaustive optimum, see the header
// printed on stdout. Progress goes to stderr, the table to stdout, rows to --csv,
// a plot to --svg. Scenes where the engine looks wrong are written to --dump.
//   tamp_bench [--seeds 20] [--time-limit 60] [--families corridor,rooms,table,transport,rearrange] [--csv F] [--svg F] [--dump DIR]
#include <CLI/CLI.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "ctamp/io/scene.hpp"
#include "ctamp/io/world_builder.hpp"
#include "ctamp/motion/robot_motion.hpp"
#include "ctamp/tamp/solver.hpp"
#include "tamp_bench_scenes.hpp"

using namespace ctamp;
using bench::Box;
using bench::Instance;
using bench::make_furniture;
using bench::make_corridor;
using bench::make_rearrange;
using bench::make_room;
using bench::make_table;
using bench::make_transport;
using bench::to_yaml;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
double worst(const std::vector<double>& v) { return v.empty() ? std::nan("") : *std::max_element(v.begin(), v.end()); }

std::string num(double v, int prec = 3) {
  if (!std::isfinite(v)) return "";
  std::ostringstream s;
  s.precision(prec);
  s << std::fixed << v;
  return s.str();
}
std::string cell(double v, int prec = 2) {
  const std::string s = num(v, prec);
  return s.empty() ? "-" : s;
}

// ---------------------------------------------------------------- running

struct Run {
  std::string label;  // effort, baseline, exh:maxrel=J, exh:closed
  tamp::Status status = tamp::Status::kLimitReached;
  bool exception = false;
  double seconds = 0, effort = kInf, path_len = 0;
  int n_moved = 0, motion_queries = 0;
  int reswept = 0;  // motions of the plan the swept check found grazing, planned again
  std::string moved, message;
  std::vector<std::string> anomalies;  // what looked wrong in this solve
  bool solved() const { return !exception && status == tamp::Status::kSolved; }
};

struct Options {
  double time_limit = 60, query_time = 5;
  int max_attempts = 200;
  int root_alternatives = tamp::SolverOptions{}.root_alternatives;
  int other_routes = tamp::SolverOptions{}.other_routes;
  bool crossing_routes = tamp::SolverOptions{}.crossing_routes;
  std::string effort = "time";
};

struct Anomaly {
  std::string where, what, file;
};

Run run_solver(const io::LoadedScene& ls, tamp::Mode mode, int max_rel, std::uint64_t seed, const Options& o,
               const std::string& label, tamp::Solution* keep = nullptr) {
  Run r;
  r.label = label;
  tamp::SolverOptions opt;
  opt.mode = mode;
  opt.effort = o.effort;
  opt.seed = seed;
  opt.time_limit = o.time_limit;
  opt.max_attempts = o.max_attempts;
  opt.root_alternatives = o.root_alternatives;
  opt.other_routes = o.other_routes;
  opt.crossing_routes = o.crossing_routes;
  opt.query_time = o.query_time;
  opt.max_relocations = max_rel;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    tamp::Solution s = tamp::solve(ls, opt);
    r.status = s.status;
    r.effort = s.status == tamp::Status::kSolved ? s.total_effort : kInf;
    r.n_moved = static_cast<int>(s.moved_objects.size());
    for (const auto& m : s.moved_objects) r.moved += (r.moved.empty() ? "" : " ") + m;
    r.motion_queries = s.stats.motion_queries;
    r.reswept = s.stats.reswept_motions;
    r.message = s.message;
    for (const auto& a : s.actions) {
      if (a.name != "move-base") continue;
      for (std::size_t i = 1; i < a.path.size(); ++i) r.path_len += (a.path[i].head<2>() - a.path[i - 1].head<2>()).norm();
    }
    if (keep) *keep = std::move(s);
  } catch (const std::exception& e) {
    r.exception = true;
    r.message = std::string("exception: ") + e.what();
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

motion::MotionLimits limits_of(const io::LoadedScene& ls) {
  motion::MotionLimits l;
  l.base_linear_velocity = ls.scene.robot.base_linear_velocity;
  l.base_angular_velocity = ls.scene.robot.base_angular_velocity;
  l.base_linear_acceleration = ls.scene.robot.base_linear_acceleration;
  l.base_angular_acceleration = ls.scene.robot.base_angular_acceleration;
  return l;
}

double straight_bound(const io::LoadedScene& ls, const Instance& in) {
  return motion::base_motion_lower_bound(
      Eigen::Vector3d(in.sx, in.sy, 0), Eigen::Vector3d(in.gx, in.gy, 0),
      motion::TimingModel::planar_base(ls.scene.robot.base_linear_velocity, ls.scene.robot.base_linear_acceleration,
                                       ls.scene.robot.base_angular_velocity, ls.scene.robot.base_angular_acceleration));
}

// Checks a solution for things no correct engine does; returns descriptions.
// A push or pull replayed on its own: the object moves exactly as the base
// does, on a straight line without turning, and neither it nor the robot
// (against everything but the object) touches anything on the way; `rm`
// then has the object where the slide leaves it.
std::vector<std::string> check_slide(const io::LoadedScene& ls, motion::RobotMotion& rm, const tamp::SolvedAction& a,
                                     std::size_t i) {
  std::vector<std::string> out;
  const std::string at = "action " + std::to_string(i) + " (" + a.name + " " + a.object + ")";
  if (a.path.size() != 2 || !rm.world().has_object(a.object)) return {at + ": not a straight slide of an object of the scene"};
  const geometry::Isometry before = rm.world().pose(a.object);
  const Eigen::Vector2d moved = a.object_pose.translation().head<2>() - before.translation().head<2>();
  const Eigen::Vector2d drove = a.path.back().head<2>() - a.path.front().head<2>();
  if ((moved - drove).norm() > 1e-6 || !a.object_pose.linear().isApprox(before.linear(), 1e-9) ||
      std::abs(std::remainder(a.path.back()[2] - a.path.front()[2], 2 * M_PI)) > 1e-9) {
    out.push_back(at + ": the object does not move rigidly with the base");
  }
  motion::RobotMotion without(ls.model, ls.groups, rm.world(), limits_of(ls));
  without.world().remove_object(a.object);
  constexpr int kSamples = 50;
  for (int k = 0; k <= kSamples && out.empty(); ++k) {
    const double t = static_cast<double>(k) / kSamples;
    geometry::Isometry p = before;
    p.translation().head<2>() += t * moved;
    rm.world().set_pose(a.object, p);
    if (const auto hit = rm.world().objects_touching(a.object); !hit.empty()) {
      out.push_back(at + ": the object hits " + hit.front() + " at " + num(t) + " of the way");
    } else if (!without.valid(a.path.front() + t * (a.path.back() - a.path.front()), geometry::CheckMode::kAll)) {
      out.push_back(at + ": the robot collides at " + num(t) + " of the way");
    }
  }
  rm.world().set_pose(a.object, a.object_pose);
  return out;
}

std::vector<std::string> check_solution(const io::LoadedScene& ls, const Instance& in, const tamp::Solution& s,
                                        const Options& o, tamp::Mode mode) {
  std::vector<std::string> out;
  if (s.status != tamp::Status::kSolved) return out;
  double sum = 0;
  for (const auto& a : s.actions) sum += a.effort;
  if (std::abs(sum - s.total_effort) > 1e-6 * std::max(1.0, s.total_effort)) {
    out.push_back("total_effort " + num(s.total_effort) + " differs from the sum of the actions' efforts " + num(sum));
  }
  if (!in.goal.empty()) {
    for (const auto& m : tamp::unmet_goal(ls, s)) out.push_back("the final state misses " + m);
    return out;
  }
  if (in.family == "table") {
    if (s.actions.empty() || s.actions.back().name != "pick" || s.actions.back().object != in.target) {
      out.push_back("the solution does not end by picking " + in.target);
    }
    return out;
  }
  if (o.effort == "time") {
    const double bound = straight_bound(ls, in) +
                         static_cast<double>(s.moved_objects.size()) * (ls.scene.durations.grasp + ls.scene.durations.release);
    if (s.total_effort < bound - 1e-6) {
      out.push_back("effort " + num(s.total_effort) + " s is below the physical lower bound " + num(bound) +
                    " s (straight line at top speed + grasp/release per moved object)");
    }
  }
  // The robot ends at the goal.
  const tamp::SolvedAction* last = nullptr;
  for (const auto& a : s.actions) {
    if (a.name == "move-base" && !a.path.empty()) last = &a;
  }
  if (!last) {
    out.push_back("no move-base action in the solution");
  } else {
    const Eigen::VectorXd q = last->path.back();
    const double dyaw = std::remainder(q[2] - 0.0, 2 * M_PI);
    if (std::hypot(q[0] - in.gx, q[1] - in.gy) > 1e-2 || std::abs(dyaw) > 1e-2) {
      out.push_back("the last move-base ends at (" + num(q[0]) + ", " + num(q[1]) + ", " + num(q[2]) + "), not at the goal");
    }
  }
  // Replay: every waypoint of a move-base with the hand empty is collision free
  // with the objects where the plan left them.
  motion::RobotMotion rm(ls.model, ls.groups, ls.world, limits_of(ls));
  rm.set_base_bounds(ls.scene.x_min, ls.scene.x_max, ls.scene.y_min, ls.scene.y_max);
  bool carrying = false;
  for (std::size_t i = 0; i < s.actions.size(); ++i) {
    const auto& a = s.actions[i];
    if (a.name == "pick") carrying = true;
    if (a.name == "place") {
      carrying = false;
      if (rm.world().has_object(a.object)) rm.world().set_pose(a.object, a.object_pose);
    }
    if (a.slide) {
      for (const auto& b : check_slide(ls, rm, a, i)) out.push_back(b);
      continue;
    }
    if (a.name != "move-base" || carrying) continue;
    for (std::size_t w = 0; w < a.path.size(); ++w) {
      if (!rm.valid(a.path[w], geometry::CheckMode::kAll)) {
        out.push_back("action " + std::to_string(i) + " (move-base) waypoint " + std::to_string(w) + " at (" +
                      num(a.path[w][0]) + ", " + num(a.path[w][1]) + ") is in collision");
        break;
      }
    }
  }
  if (mode == tamp::Mode::kBlockedOnly && !s.moved_objects.empty() && in.detour_exists) {
    out.push_back("the baseline moved objects although the scene has a detour by construction");
  }
  return out;
}

// A free detour (movables as obstacles) by an independent, longer query.
bool detour_found(const io::LoadedScene& ls, const Instance& in, double seconds) {
  motion::RobotMotion rm(ls.model, ls.groups, ls.world, limits_of(ls));
  rm.set_base_bounds(ls.scene.x_min, ls.scene.x_max, ls.scene.y_min, ls.scene.y_max);
  motion::MotionQuery q;
  q.planner = "rrtconnect";
  q.termination = Termination::after_seconds(seconds);
  const int channels = 3 + static_cast<int>(ls.groups.arm_joints.size());
  auto eff = motion::make_effort_model("time", channels);
  Eigen::VectorXd goal(3);
  goal << in.gx, in.gy, 0.0;
  return rm.plan(motion::Group::kBase, ls.q_start, goal, geometry::CheckMode::kAll, q, *eff).exact();
}

// Escapes a field for the line protocol between the child and the parent.
std::string esc(const std::string& v) {
  std::string o;
  for (char c : v) {
    if (c == '\n') {
      o += "\\n";
    } else if (c == '\t') {
      o += "\\t";
    } else if (c == '\\') {
      o += "\\\\";
    } else {
      o += c;
    }
  }
  return o;
}
std::string unesc(const std::string& v) {
  std::string o;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (v[i] == '\\' && i + 1 < v.size()) {
      const char n = v[++i];
      o += n == 'n' ? '\n' : n == 't' ? '\t' : n;
    } else {
      o += v[i];
    }
  }
  return o;
}

// One solve in a child process: a crash of the engine is recorded instead of
// ending the bench, and each solve's peak memory is its own. The child also checks the solution.
Run solve_isolated(const io::LoadedScene& ls, const Instance& in, tamp::Mode mode, int max_rel, const Options& o,
                   const std::string& label) {
  int fd[2];
  if (pipe(fd) != 0) throw std::runtime_error("pipe failed");
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    close(fd[0]);
    alarm(static_cast<unsigned>(2 * o.time_limit + 60));  // watchdog: the engine must honour its time limit
    tamp::Solution sol;
    Run r = run_solver(ls, mode, max_rel, in.seed, o, label, &sol);
    if (r.exception) r.anomalies.push_back(r.message);
    try {
      for (auto& b : check_solution(ls, in, sol, o, mode)) r.anomalies.push_back(b);
      if (mode == tamp::Mode::kBlockedOnly && r.solved() && r.n_moved > 0 && !in.detour_exists && (in.family == "corridor" || in.family == "rooms" || in.family == "furniture") && detour_found(ls, in, 10.0)) {
        r.anomalies.push_back("the baseline moved [" + r.moved +
                              "] although an independent 10 s RRTConnect query finds a detour");
      }
    } catch (const std::exception& e) {
      r.anomalies.push_back(std::string("checking the solution threw: ") + e.what());
    }
    std::ostringstream out;
    out.precision(17);
    out << "status\t" << static_cast<int>(r.status) << "\nexception\t" << r.exception << "\nseconds\t" << r.seconds
        << "\neffort\t" << (std::isfinite(r.effort) ? r.effort : -1.0) << "\npath_len\t" << r.path_len << "\nn_moved\t"
        << r.n_moved << "\nqueries\t" << r.motion_queries << "\nreswept\t" << r.reswept << "\nmoved\t" << esc(r.moved) << "\nmessage\t" << esc(r.message)
        << "\n";
    for (const auto& a : r.anomalies) out << "anomaly\t" << esc(a) << "\n";
    const std::string text = out.str();
    std::size_t done = 0;
    while (done < text.size()) {
      const ssize_t w = write(fd[1], text.data() + done, text.size() - done);
      if (w <= 0) break;
      done += static_cast<std::size_t>(w);
    }
    close(fd[1]);
    _exit(0);
  }
  close(fd[1]);
  std::string text;
  char buf[4096];
  for (ssize_t n; (n = read(fd[0], buf, sizeof buf)) > 0;) text.append(buf, static_cast<std::size_t>(n));
  close(fd[0]);
  int wstatus = 0;
  waitpid(pid, &wstatus, 0);
  Run r;
  r.label = label;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    const auto tab = line.find('\t');
    if (tab == std::string::npos) continue;
    const std::string k = line.substr(0, tab), v = line.substr(tab + 1);
    if (k == "status") r.status = static_cast<tamp::Status>(std::stoi(v));
    if (k == "exception") r.exception = v == "1";
    if (k == "seconds") r.seconds = std::stod(v);
    if (k == "effort") r.effort = std::stod(v) < 0 ? kInf : std::stod(v);
    if (k == "path_len") r.path_len = std::stod(v);
    if (k == "n_moved") r.n_moved = std::stoi(v);
    if (k == "queries") r.motion_queries = std::stoi(v);
    if (k == "reswept") r.reswept = std::stoi(v);
    if (k == "moved") r.moved = unesc(v);
    if (k == "message") r.message = unesc(v);
    if (k == "anomaly") r.anomalies.push_back(unesc(v));
  }
  if (!WIFEXITED(wstatus) || WEXITSTATUS(wstatus) != 0) {
    r.exception = true;
    r.status = tamp::Status::kLimitReached;
    r.effort = kInf;
    r.message = WIFSIGNALED(wstatus) ? "the solve crashed: signal " + std::to_string(WTERMSIG(wstatus)) +
                                           (WTERMSIG(wstatus) == SIGALRM ? " (watchdog: time limit not honoured)" : "")
                                     : "the solve exited with status " + std::to_string(WEXITSTATUS(wstatus));
    r.anomalies.push_back(r.message);
  }
  return r;
}

std::string csv_quote(std::string s) {
  for (auto& c : s) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  if (s.size() > 300) s = s.substr(0, 300) + "...";
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

struct Group {
  std::string key, family;
  int size = 0;
  double ratio_target = 0;
  std::vector<double> ratio_geom, meas_ratio;
  int n = 0, solved_e = 0, solved_b = 0;
  std::vector<double> time_e, time_b, eff_e, eff_b, e_over_b, e_over_x, moved_e, moved_b;
};

void write_svg(const std::string& file, const std::vector<Group>& groups) {
  const int gw = 64, left = 70, top = 40, ph = 220, gap = 90;
  const int width = left + gw * static_cast<int>(groups.size()) + 30;
  const int height = top + 2 * ph + gap + 120;
  double rmax = 1.5, tmax = 1.0;
  for (const auto& g : groups) {
    for (double v : {median(g.e_over_b), median(g.e_over_x)}) {
      if (std::isfinite(v)) rmax = std::max(rmax, v * 1.1);
    }
    for (double v : {median(g.time_e), median(g.time_b)}) {
      if (std::isfinite(v)) tmax = std::max(tmax, v * 1.1);
    }
  }
  std::ofstream s(file);
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
    << "\" font-family=\"sans-serif\" font-size=\"11\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  auto panel = [&](int y0, double vmax, const std::string& title, const std::string& c1, const std::string& n1,
                   const std::string& c2, const std::string& n2, const std::function<double(const Group&)>& f1,
                   const std::function<double(const Group&)>& f2, bool unit_line) {
    s << "<text x=\"" << left << "\" y=\"" << y0 - 12 << "\" font-size=\"13\">" << title << "</text>\n";
    s << "<line x1=\"" << left << "\" y1=\"" << y0 + ph << "\" x2=\"" << width - 20 << "\" y2=\"" << y0 + ph
      << "\" stroke=\"black\"/>\n<line x1=\"" << left << "\" y1=\"" << y0 << "\" x2=\"" << left << "\" y2=\"" << y0 + ph
      << "\" stroke=\"black\"/>\n";
    for (int t = 0; t <= 4; ++t) {
      const double v = vmax * t / 4;
      const double y = y0 + ph - ph * t / 4.0;
      s << "<line x1=\"" << left - 4 << "\" y1=\"" << y << "\" x2=\"" << width - 20 << "\" y2=\"" << y
        << "\" stroke=\"#ddd\"/><text x=\"" << left - 8 << "\" y=\"" << y + 4 << "\" text-anchor=\"end\">" << num(v, 2)
        << "</text>\n";
    }
    if (unit_line && vmax > 1) {
      const double y = y0 + ph - ph / vmax;
      s << "<line x1=\"" << left << "\" y1=\"" << y << "\" x2=\"" << width - 20 << "\" y2=\"" << y
        << "\" stroke=\"red\" stroke-dasharray=\"4 3\"/>\n";
    }
    for (std::size_t i = 0; i < groups.size(); ++i) {
      const double x = left + gw * static_cast<double>(i) + 8;
      int j = 0;
      for (const auto& [f, c] : {std::make_pair(f1, c1), std::make_pair(f2, c2)}) {
        const double v = f(groups[i]);
        if (std::isfinite(v)) {
          const double h = ph * std::min(v, vmax) / vmax;
          s << "<rect x=\"" << x + 24 * j << "\" y=\"" << y0 + ph - h << "\" width=\"22\" height=\"" << h << "\" fill=\"" << c
            << "\"><title>" << groups[i].key << ": " << num(v) << "</title></rect>\n";
        }
        ++j;
      }
    }
    s << "<rect x=\"" << width - 260 << "\" y=\"" << y0 - 24 << "\" width=\"10\" height=\"10\" fill=\"" << c1
      << "\"/><text x=\"" << width - 246 << "\" y=\"" << y0 - 15 << "\">" << n1 << "</text>\n<rect x=\"" << width - 140
      << "\" y=\"" << y0 - 24 << "\" width=\"10\" height=\"10\" fill=\"" << c2 << "\"/><text x=\"" << width - 126
      << "\" y=\"" << y0 - 15 << "\">" << n2 << "</text>\n";
  };
  panel(top, rmax, "Median effort ratio per instance (lower is better; dashed: 1)", "#3b6fb6", "effort/baseline",
        "#e08a2c", "effort/exhaustive", [](const Group& g) { return median(g.e_over_b); },
        [](const Group& g) { return median(g.e_over_x); }, true);
  panel(top + ph + gap, tmax, "Median planning time (s)", "#3b6fb6", "effort mode", "#999999", "baseline",
        [](const Group& g) { return median(g.time_e); }, [](const Group& g) { return median(g.time_b); }, false);
  const int ly = top + 2 * ph + gap + 14;
  for (std::size_t i = 0; i < groups.size(); ++i) {
    const double x = left + gw * static_cast<double>(i) + 32;
    std::ostringstream l1, l2;
    if (groups[i].family == "corridor") {
      l1 << "k=" << groups[i].size;
      l2 << "r=" << groups[i].ratio_target;
    } else {
      l1 << groups[i].family;
      l2 << "n=" << groups[i].size;
    }
    s << "<text x=\"" << x << "\" y=\"" << ly << "\" text-anchor=\"middle\">" << l1.str() << "</text><text x=\"" << x
      << "\" y=\"" << ly + 14 << "\" text-anchor=\"middle\">" << l2.str() << "</text>\n";
  }
  s << "</svg>\n";
}

}  // namespace

// Makes the folders the scenes go to, so that a scene is never silently not
// written; false (having said why) when one cannot be made.
bool make_folders(const std::vector<std::string>& dirs) {
  for (const std::string& dir : dirs) {
    std::error_code ec;
    if (!dir.empty() && !std::filesystem::create_directories(dir, ec) && ec) {
      std::fprintf(stderr, "tamp_bench: cannot make the folder %s: %s\n", dir.c_str(), ec.message().c_str());
      return false;
    }
  }
  return true;
}

// The command line: the solver's options, the families and their sizes, the outputs.
struct Args {
  int seeds = 20;
  std::uint64_t first_seed = 1;
  Options o;
  std::string families = "corridor,rooms,table,transport,rearrange,furniture", csv_file, svg_file, dump_dir, scenes_dir;
  bool exhaustive = true;
  std::vector<int> corridor_k{1, 2, 3}, room_n{1, 5, 10, 20, 50}, table_n{1, 5, 10, 20}, furniture_n{1, 5, 10, 20},
      transport_n{0, 10, 20, 40}, rearrange_n{1, 2, 4, 8};
  std::vector<double> ratios{1.0, 1.5, 2.0, 3.0};
  bool has(const char* family) const { return families.find(family) != std::string::npos; }
};

// -1 when the arguments are read, else the exit code (help, or an error said).
int parse_args(int argc, char** argv, Args& a) {
  CLI::App app{"tamp_bench: effort mode vs the blocked-only baseline on generated NAMO scenes"};
  Options& o = a.o;
  app.add_option("--seeds", a.seeds, "seeds per family and size")->capture_default_str();
  app.add_option("--first-seed", a.first_seed, "first seed")->capture_default_str();
  app.add_option("--time-limit", o.time_limit, "wall-clock limit per solve (s)")->capture_default_str();
  app.add_option("--max-attempts", o.max_attempts, "motion queries per root-plan action")->capture_default_str();
  app.add_option("--other-routes", o.other_routes, "routes a drive tries past other movables where moving what is in its way does not pay")
      ->capture_default_str();
  app.add_flag("!--no-crossing-routes", o.crossing_routes, "drives try no route through the movables other than the lazy one");
  app.add_option("--root-alternatives", o.root_alternatives, "refinements kept per pick and place of the root plan")
      ->capture_default_str();
  app.add_option("--query-time", o.query_time, "time per motion query (s)")->capture_default_str();
  app.add_option("--effort", o.effort, "effort model: time or energy")->capture_default_str();
  app.add_option("--families", a.families, "comma-separated: corridor, rooms, table, transport, rearrange, furniture")->capture_default_str();
  app.add_option("--corridor-k", a.corridor_k, "boards in the corridor")->delimiter(',')->capture_default_str();
  app.add_option("--ratios", a.ratios, "target detour/direct length ratios")->delimiter(',')->capture_default_str();
  app.add_option("--room-n", a.room_n, "boards in the random rooms")->delimiter(',')->capture_default_str();
  app.add_option("--furniture-n", a.furniture_n, "pieces of furniture in the divided rooms")->delimiter(',')->capture_default_str();
  app.add_option("--table-n", a.table_n, "cups around the can on the table")->delimiter(',')->capture_default_str();
  app.add_option("--transport-n", a.transport_n, "distractors in the transport scenes")->delimiter(',')->capture_default_str();
  app.add_option("--rearrange-n", a.rearrange_n, "objects to rearrange")->delimiter(',')->capture_default_str();
  app.add_flag("!--no-exhaustive", a.exhaustive, "skip the exhaustive runs on the corridor instances");
  app.add_option("--csv", a.csv_file, "per-solve rows as CSV");
  app.add_option("--svg", a.svg_file, "plot of effort ratios and planning times");
  app.add_option("--scenes", a.scenes_dir, "folder to write every generated scene to (YAML, base_dir = examples)");
  app.add_option("--dump", a.dump_dir, "folder for the YAML scenes where the engine looked wrong");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  return -1;
}

std::vector<Instance> make_instances(const Args& a) {
  std::vector<Instance> out;
  for (std::uint64_t s = a.first_seed; s < a.first_seed + static_cast<std::uint64_t>(a.seeds); ++s) {
    if (a.has("corridor")) {
      for (int k : a.corridor_k) {
        for (double r : a.ratios) out.push_back(make_corridor(k, r, s));
      }
    }
    if (a.has("rooms")) for (int n : a.room_n) out.push_back(make_room(n, s));
    if (a.has("furniture")) for (int n : a.furniture_n) out.push_back(make_furniture(n, s));
    if (a.has("table")) for (int n : a.table_n) out.push_back(make_table(n, s));
    if (a.has("transport")) for (int n : a.transport_n) out.push_back(make_transport(n, s));
    if (a.has("rearrange")) for (int n : a.rearrange_n) out.push_back(make_rearrange(n, s));
  }
  return out;
}

// One group per family and size, in the generation order of the first seed.
std::vector<Group> make_groups(const std::vector<Instance>& instances, std::map<std::string, std::size_t>& group_of) {
  std::vector<Group> groups;
  for (const auto& in : instances) {
    if (group_of.count(in.key())) continue;
    group_of[in.key()] = groups.size();
    Group g;
    g.key = in.key();
    g.family = in.family;
    g.size = in.size;
    g.ratio_target = in.ratio_target;
    groups.push_back(g);
  }
  return groups;
}

// What the runs of every instance leave besides the groups' figures.
struct Tally {
  std::vector<Anomaly> anomalies;
  std::vector<std::string> notes;
  int reswept = 0, reswept_solves = 0;  // the swept check's grazes, planned again
};

// The scene's file name in `dir` without the extension.
std::string scene_stem(const std::string& dir, const Instance& in) {
  std::ostringstream f;
  f << dir << "/" << in.family << "_" << in.size;
  if (in.family == "corridor") f << "_r" << in.ratio_target;
  f << "_seed" << in.seed;
  return f.str();
}

// The exhaustive (approximate) optimum on a corridor: effort-mode runs with
// fewer relocations allowed and one with the detour walled up, into `runs`.
double exhaustive_optimum(const io::LoadedScene& ls, const Instance& in, const Options& o, std::vector<Run>& runs,
                          Tally& t) {
  for (int j = 0; j < in.size; ++j) {
    runs.push_back(solve_isolated(ls, in, tamp::Mode::kEffort, j, o, "exh:maxrel=" + std::to_string(j)));
  }
  try {
    const io::LoadedScene closed =
        io::build_scene(io::load_scene_string(to_yaml(in, in.closed_boxes), CTAMP_EXAMPLES_DIR, in.key() + " closed"));
    Instance cin = in;
    cin.detour_exists = false;
    runs.push_back(solve_isolated(closed, cin, tamp::Mode::kEffort, in.size, o, "exh:closed"));
  } catch (const std::exception& e) {
    t.notes.push_back(in.key() + " closed variant rejected: " + e.what());
  }
  double best = kInf;
  for (std::size_t r = 2; r < runs.size(); ++r) {
    if (runs[r].solved()) best = std::min(best, runs[r].effort);
  }
  return best;
}

// The effort and baseline runs' figures into the instance's group.
void aggregate(const Instance& in, const Run& re, const Run& rb, double best, Group& g) {
  if (re.solved()) {
    ++g.solved_e;
    g.eff_e.push_back(re.effort);
    g.moved_e.push_back(re.n_moved);
  }
  if (rb.solved()) {
    ++g.solved_b;
    g.eff_b.push_back(rb.effort);
    g.moved_b.push_back(rb.n_moved);
    if (rb.n_moved == 0 && in.family == "corridor") g.meas_ratio.push_back(rb.path_len / (in.gx - in.sx));
  }
  g.time_e.push_back(re.seconds);
  g.time_b.push_back(rb.seconds);
  if (re.solved() && rb.solved()) g.e_over_b.push_back(re.effort / rb.effort);
  if (re.solved() && std::isfinite(best)) g.e_over_x.push_back(re.effort / best);
}

void write_rows(std::ofstream& csv, const Instance& in, const std::vector<Run>& runs) {
  if (!csv.is_open()) return;
  for (const auto& r : runs) {
    csv << in.family << "," << in.size << "," << (in.family == "corridor" ? num(in.ratio_target, 2) : "") << ","
        << (in.family == "corridor" ? num(in.ratio_geom, 3) : "") << "," << in.seed << "," << r.label << ","
        << (r.exception ? "exception" : tamp::to_string(r.status)) << "," << num(r.seconds) << "," << num(r.effort)
        << "," << r.n_moved << "," << r.moved << "," << num(r.path_len) << "," << r.motion_queries << ","
        << csv_quote(r.solved() ? "" : r.message) << "\n";
  }
  csv.flush();
}

// What looked wrong in the runs of one instance, with the scene dumped for each.
void note_anomalies(const Args& a, const Instance& in, const std::vector<Run>& runs, Tally& t) {
  auto dump = [&](const std::vector<Box>& boxes, const std::string& tag) {
    if (a.dump_dir.empty()) return std::string();
    const std::string file = scene_stem(a.dump_dir, in) + tag + ".yaml";
    std::ofstream(file) << to_yaml(in, boxes);
    return file;
  };
  const std::string where = in.key() + " seed " + std::to_string(in.seed);
  const Run& re = runs[0];
  const Run& rb = runs[1];
  if (re.solved() && rb.solved() && re.effort > rb.effort * (1 + 1e-6)) {
    // Same seed, same first two queries (lazy, then the detour): the effort
    // mode starts from the baseline's detour as its incumbent and can only improve it.
    t.anomalies.push_back({where + " effort", "effort mode " + num(re.effort) + " (moved [" + re.moved +
                                                  "]) is worse than the baseline " + num(rb.effort) + " (moved [" +
                                                  rb.moved + "]) with the same seed",
                           dump(in.boxes, "")});
  }
  for (const auto& r : runs) {
    t.reswept += r.reswept;
    t.reswept_solves += r.reswept > 0 ? 1 : 0;
    for (const auto& x : r.anomalies) {
      const bool closed = r.label == "exh:closed";
      t.anomalies.push_back({where + " " + r.label, x, dump(closed ? in.closed_boxes : in.boxes, closed ? "_closed" : "")});
    }
  }
}

// Every run of one instance: effort, baseline and, on a corridor, the exhaustive ones.
void bench_instance(const Args& a, const Instance& in, Group& g, std::ofstream& csv, Tally& t) {
  if (!a.scenes_dir.empty()) {
    const std::string stem = scene_stem(a.scenes_dir, in);
    std::ofstream(stem + ".yaml") << to_yaml(in, in.boxes);
    if (in.family == "corridor") std::ofstream(stem + "_closed.yaml") << to_yaml(in, in.closed_boxes);
  }
  io::LoadedScene ls;
  try {
    ls = io::build_scene(io::load_scene_string(to_yaml(in, in.boxes), CTAMP_EXAMPLES_DIR, in.key()));
  } catch (const std::exception& e) {
    std::fprintf(stderr, " scene rejected: %s\n", e.what());
    t.notes.push_back(in.key() + " seed " + std::to_string(in.seed) + ": generated scene rejected: " + e.what());
    return;
  }
  ++g.n;
  if (in.family == "corridor") g.ratio_geom.push_back(in.ratio_geom);
  std::vector<Run> runs;
  const int max_rel = tamp::SolverOptions{}.max_relocations;  // 3, enough for every corridor
  runs.push_back(solve_isolated(ls, in, tamp::Mode::kEffort, max_rel, a.o, "effort"));
  runs.push_back(solve_isolated(ls, in, tamp::Mode::kBlockedOnly, max_rel, a.o, "baseline"));
  const Run re = runs[0];  // copies: runs grows below
  const Run rb = runs[1];
  std::fprintf(stderr, " effort %s %s (%.1f s, moved %d) | baseline %s %s (%.1f s, moved %d)",
               re.exception ? "FAILED" : tamp::to_string(re.status).c_str(), cell(re.effort).c_str(), re.seconds,
               re.n_moved, rb.exception ? "FAILED" : tamp::to_string(rb.status).c_str(), cell(rb.effort).c_str(),
               rb.seconds, rb.n_moved);
  double best = kInf;
  if (in.family == "corridor" && a.exhaustive && in.size <= 3) {
    best = exhaustive_optimum(ls, in, a.o, runs, t);
    std::fprintf(stderr, " | exhaustive %s", cell(best).c_str());
  }
  std::fprintf(stderr, "\n");
  note_anomalies(a, in, runs, t);
  aggregate(in, re, rb, best, g);
  write_rows(csv, in, runs);
}

void print_summary(const Args& a, const std::vector<Group>& groups, double total, const Tally& t) {
  const Options& o = a.o;
  std::printf("# tamp_bench: %d seed(s) from %llu, time limit %.0f s per solve, max_attempts %d, root alternatives %d, query time %.1f s, effort = %s\n",
              a.seeds, static_cast<unsigned long long>(a.first_seed), o.time_limit, o.max_attempts, o.root_alternatives,
              o.query_time, o.effort.c_str());
  std::printf("# succ = solved runs / instances; times are wall clock per solve; effort medians over solved runs;\n"
              "# E/B = median over seeds both modes solved of effort/baseline; r_geom = detour/direct length of the\n"
              "# polyline through the second opening, r_meas = baseline path length / direct when it drove around.\n");
  if (a.has("corridor") && a.exhaustive) {
    std::printf("# E/X: the engine API cannot relocate a chosen subset in a chosen order, so the exhaustive optimum is\n"
                "# APPROXIMATED by min over solve() runs in effort mode with max_relocations = 0..k-1 (0 = detour only)\n"
                "# and one with the detour opening walled up (all k boards must be moved, in the engine's order along\n"
                "# the path; in series gates board i+1 is reached only through gate i, so no other order is useful).\n"
                "# E/X = median of effort-mode effort / that minimum (< 1 means sampling noise between runs).\n");
  }
  std::printf("%-22s %6s %6s %3s %6s %6s %8s %8s %8s %8s %8s %8s %7s %7s %6s %6s\n", "group", "r_geom", "r_meas", "n",
              "succE", "succB", "medT_E", "maxT_E", "medT_B", "maxT_B", "effE", "effB", "E/B", "E/X", "movE", "movB");
  for (const auto& g : groups) {
    auto rate = [&](int s) { return g.n ? cell(100.0 * s / g.n, 0) + "%" : std::string("-"); };
    std::printf("%-22s %6s %6s %3d %6s %6s %8s %8s %8s %8s %8s %8s %7s %7s %6s %6s\n", g.key.c_str(),
                cell(median(g.ratio_geom)).c_str(), cell(median(g.meas_ratio)).c_str(), g.n, rate(g.solved_e).c_str(),
                rate(g.solved_b).c_str(), cell(median(g.time_e)).c_str(), cell(worst(g.time_e)).c_str(),
                cell(median(g.time_b)).c_str(), cell(worst(g.time_b)).c_str(), cell(median(g.eff_e)).c_str(),
                cell(median(g.eff_b)).c_str(), cell(median(g.e_over_b), 3).c_str(), cell(median(g.e_over_x), 3).c_str(),
                cell(median(g.moved_e), 1).c_str(), cell(median(g.moved_b), 1).c_str());
  }
  std::printf("# total %.0f s\n", total);
  std::printf("# motions of plans found grazing something between waypoints (swept check), planned again: %d in %d solves\n",
              t.reswept, t.reswept_solves);
  if (!t.notes.empty()) {
    std::printf("# notes:\n");
    for (const auto& n : t.notes) std::printf("#   %s\n", n.c_str());
  }
  std::printf("# engine anomalies: %zu\n", t.anomalies.size());
  for (const auto& x : t.anomalies) {
    std::printf("#   %s: %s%s\n", x.where.c_str(), x.what.c_str(), x.file.empty() ? "" : (" [" + x.file + "]").c_str());
  }
}

int main(int argc, char** argv) {
  Args a;
  if (const int code = parse_args(argc, argv, a); code >= 0) return code;
  if (!make_folders({a.scenes_dir, a.dump_dir})) return 2;
  const std::vector<Instance> instances = make_instances(a);
  std::map<std::string, std::size_t> group_of;
  std::vector<Group> groups = make_groups(instances, group_of);
  std::ofstream csv;
  if (!a.csv_file.empty()) {
    csv.open(a.csv_file);
    csv << "family,size,ratio_target,ratio_geom,seed,run,status,seconds,effort,n_moved,moved,path_len,motion_queries,"
           "message\n";
  }
  Tally tally;
  const auto t_all = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < instances.size(); ++i) {
    const Instance& in = instances[i];
    std::fprintf(stderr, "[%zu/%zu] %s seed %llu:", i + 1, instances.size(), in.key().c_str(),
                 static_cast<unsigned long long>(in.seed));
    bench_instance(a, in, groups[group_of[in.key()]], csv, tally);
  }
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_all).count();
  print_summary(a, groups, total, tally);
  if (!a.svg_file.empty()) write_svg(a.svg_file, groups);
  return 0;
}
