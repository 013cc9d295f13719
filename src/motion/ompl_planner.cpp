// OMPL lives in this file only. Projections are our own: compound spaces have
// none, and KPIECE1 aborts on low-dimensional real vector spaces with the
// default one (deps.md, ompl/ompl#915).
#include <ompl/base/ProjectionEvaluator.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/control/SimpleSetup.h>
#include <ompl/control/planners/kpiece/KPIECE1.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/kpiece/LBKPIECE1.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/tools/benchmark/Benchmark.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>

#include "ctamp/motion/planner.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;
namespace oc = ompl::control;

namespace ctamp::motion {

namespace {

std::once_flag g_quiet;
void quiet_ompl() {
  std::call_once(g_quiet, [] { ompl::msg::setLogLevel(ompl::msg::LOG_WARN); });
}

// Our state space: SE2 (optional) then real-vector joints, always a compound
// so that every planner sees one layout.
ob::StateSpacePtr make_space(const MotionSpace& m) {
  auto compound = std::make_shared<ob::CompoundStateSpace>();
  if (m.has_base) {
    auto se2 = std::make_shared<ob::SE2StateSpace>();
    ob::RealVectorBounds b(2);
    b.setLow(0, m.x_min);
    b.setHigh(0, m.x_max);
    b.setLow(1, m.y_min);
    b.setHigh(1, m.y_max);
    se2->setBounds(b);
    compound->addSubspace(se2, 1.0);
  }
  const unsigned n = static_cast<unsigned>(m.joint_lower.size());
  if (n > 0) {
    auto rv = std::make_shared<ob::RealVectorStateSpace>(n);
    ob::RealVectorBounds b(n);
    for (unsigned i = 0; i < n; ++i) {
      b.setLow(i, m.joint_lower[i]);
      b.setHigh(i, m.joint_upper[i]);
    }
    rv->setBounds(b);
    compound->addSubspace(rv, 1.0);
  }
  compound->lock();
  return compound;
}

void to_state(const MotionSpace& m, const Eigen::VectorXd& q, ob::State* s) {
  auto* c = s->as<ob::CompoundState>();
  int k = 0, sub = 0;
  if (m.has_base) {
    auto* se2 = c->as<ob::SE2StateSpace::StateType>(sub++);
    se2->setXY(q[0], q[1]);
    // OMPL's SO2 holds the yaw in [-pi, pi): pi itself (a heading computed
    // by atan2) or one just past it would fail satisfiesBounds.
    double yaw = std::remainder(q[2], 2.0 * M_PI);
    if (yaw >= M_PI) yaw -= 2.0 * M_PI;
    se2->setYaw(yaw);
    k = 3;
  }
  if (!m.joint_lower.empty()) {
    auto* rv = c->as<ob::RealVectorStateSpace::StateType>(sub);
    for (std::size_t i = 0; i < m.joint_lower.size(); ++i) rv->values[i] = q[k + static_cast<int>(i)];
  }
}

void from_state(const MotionSpace& m, const ob::State* s, Eigen::VectorXd& q) {
  const auto* c = s->as<ob::CompoundState>();
  q.resize(m.dimension());
  int k = 0, sub = 0;
  if (m.has_base) {
    const auto* se2 = c->as<ob::SE2StateSpace::StateType>(sub++);
    q[0] = se2->getX();
    q[1] = se2->getY();
    q[2] = se2->getYaw();
    k = 3;
  }
  if (!m.joint_lower.empty()) {
    const auto* rv = c->as<ob::RealVectorStateSpace::StateType>(sub);
    for (std::size_t i = 0; i < m.joint_lower.size(); ++i) q[k + static_cast<int>(i)] = rv->values[i];
  }
}

// KPIECE's grid: (x, y) of the base, or the first two joints (one for a 1-joint arm).
class Projection : public ob::ProjectionEvaluator {
 public:
  Projection(const ob::StateSpacePtr& space, const MotionSpace& m) : ob::ProjectionEvaluator(space), m_(m) {
    dims_ = m.has_base ? 2u : static_cast<unsigned>(std::min<std::size_t>(2, m.joint_lower.size()));
  }
  unsigned int getDimension() const override { return dims_; }
  void defaultCellSizes() override {
    cellSizes_.resize(dims_);
    for (unsigned i = 0; i < dims_; ++i) {
      const double extent = m_.has_base ? (i == 0 ? m_.x_max - m_.x_min : m_.y_max - m_.y_min)
                                        : m_.joint_upper[i] - m_.joint_lower[i];
      cellSizes_[i] = extent / 20.0;
    }
  }
  void project(const ob::State* state, Eigen::Ref<Eigen::VectorXd> out) const override {
    const auto* c = state->as<ob::CompoundState>();
    if (m_.has_base) {
      const auto* se2 = c->as<ob::SE2StateSpace::StateType>(0);
      out[0] = se2->getX();
      out[1] = se2->getY();
    } else {
      const auto* rv = c->as<ob::RealVectorStateSpace::StateType>(0);
      for (unsigned i = 0; i < dims_; ++i) out[i] = rv->values[i];
    }
  }

 private:
  MotionSpace m_;
  unsigned dims_ = 2;
};

void check(const MotionSpace& m, const MotionQuery& q) {
  if (m.joint_lower.size() != m.joint_upper.size()) throw std::invalid_argument("motion space: joint bounds differ in size");
  if (m.dimension() == 0) throw std::invalid_argument("motion space: no base and no joints");
  for (std::size_t i = 0; i < m.joint_lower.size(); ++i) {
    if (!(m.joint_lower[i] < m.joint_upper[i])) {
      throw std::invalid_argument("motion space: joint " + std::to_string(i) + " has lower >= upper bound");
    }
  }
  if (m.has_base && !(m.x_min < m.x_max && m.y_min < m.y_max)) throw std::invalid_argument("motion space: empty base bounds");
  if (q.start.size() != m.dimension() || q.goal.size() != m.dimension()) {
    throw std::invalid_argument("motion query: start/goal have " + std::to_string(q.start.size()) + "/" +
                                std::to_string(q.goal.size()) + " entries, the space has " +
                                std::to_string(m.dimension()));
  }
}

bool in_bounds(const MotionSpace& m, const Eigen::VectorXd& q) {
  int k = 0;
  if (m.has_base) {
    if (q[0] < m.x_min || q[0] > m.x_max || q[1] < m.y_min || q[1] > m.y_max) return false;
    k = 3;
  }
  for (std::size_t i = 0; i < m.joint_lower.size(); ++i) {
    const double v = q[k + static_cast<int>(i)];
    if (v < m.joint_lower[i] || v > m.joint_upper[i]) return false;
  }
  return true;
}

ob::PlannerPtr make_geometric_planner(const std::string& name, const ob::SpaceInformationPtr& si,
                                     const ob::StateSpacePtr& space, const MotionSpace& m) {
  if (name == "kpiece") {
    auto p = std::make_shared<og::KPIECE1>(si);
    p->setProjectionEvaluator(std::make_shared<Projection>(space, m));
    return p;
  }
  if (name == "lbkpiece") {
    auto p = std::make_shared<og::LBKPIECE1>(si);
    p->setProjectionEvaluator(std::make_shared<Projection>(space, m));
    return p;
  }
  if (name == "rrtconnect") return std::make_shared<og::RRTConnect>(si);
  if (name == "prm") return std::make_shared<og::PRM>(si);
  throw std::invalid_argument("planner '" + name + "' is not a geometric planner");
}

// The query's wall clock and stop flag, and its work budget: the
// termination's max_expansions counts validity checks, so that a loaded
// machine stops a query after the same work as an idle one.
ob::PlannerTerminationCondition ptc_from(const Termination& t, const std::atomic<std::uint64_t>& checks) {
  return ob::PlannerTerminationCondition([t, &checks] { return t.should_stop(checks.load(std::memory_order_relaxed)); });
}

MotionResult plan_control(const MotionSpace& m, const ValidityFn& valid, const MotionQuery& q,
                          std::atomic<std::uint64_t>& checks) {
  if (!m.has_base || !m.joint_lower.empty()) {
    throw std::invalid_argument("control-kpiece plans the base alone: use a space with a base and no joints");
  }
  auto space = make_space(m);
  auto cspace = std::make_shared<oc::RealVectorControlSpace>(space, 2);
  ob::RealVectorBounds cb(2);
  cb.setLow(0, -m.base_linear_velocity);
  cb.setHigh(0, m.base_linear_velocity);
  cb.setLow(1, -m.base_angular_velocity);
  cb.setHigh(1, m.base_angular_velocity);
  cspace->setBounds(cb);
  oc::SimpleSetup ss(cspace);
  const MotionSpace mm = m;
  ss.setStateValidityChecker([mm, &valid, &checks, si = ss.getSpaceInformation().get()](const ob::State* s) {
    ++checks;
    if (!si->satisfiesBounds(s)) return false;
    Eigen::VectorXd v;
    from_state(mm, s, v);
    return valid(v);
  });
  // A unicycle: forward speed along the heading, yaw rate; yaw kept normalised.
  ss.setStatePropagator([](const ob::State* start, const oc::Control* control, double duration, ob::State* result) {
    const auto* c = start->as<ob::CompoundState>()->as<ob::SE2StateSpace::StateType>(0);
    const double* u = control->as<oc::RealVectorControlSpace::ControlType>()->values;
    auto* r = result->as<ob::CompoundState>()->as<ob::SE2StateSpace::StateType>(0);
    const double yaw = c->getYaw();
    r->setXY(c->getX() + u[0] * duration * std::cos(yaw), c->getY() + u[0] * duration * std::sin(yaw));
    r->setYaw(std::remainder(yaw + u[1] * duration, 2.0 * M_PI));
  });
  auto si = ss.getSpaceInformation();
  si->setPropagationStepSize(m.control_step);
  si->setMinMaxControlDuration(1, 20);
  space->registerDefaultProjection(std::make_shared<Projection>(space, m));
  ob::ScopedState<> start(space), goal(space);
  to_state(m, q.start, start.get());
  to_state(m, q.goal, goal.get());
  ss.setStartAndGoalStates(start, goal, q.goal_tolerance);
  auto planner = std::make_shared<oc::KPIECE1>(si);
  planner->setProjectionEvaluator(std::make_shared<Projection>(space, m));
  ss.setPlanner(planner);
  MotionResult r;
  const ob::PlannerStatus st = ss.solve(ptc_from(q.termination, checks));
  if (st == ob::PlannerStatus::EXACT_SOLUTION) {
    r.status = MotionStatus::kExact;
    oc::PathControl& p = ss.getSolutionPath();
    r.control_duration = p.length();
    p.interpolate();
    for (const ob::State* s : p.getStates()) {
      Eigen::VectorXd v;
      from_state(m, s, v);
      r.path.push_back(v);
    }
  } else {
    r.status = st == ob::PlannerStatus::APPROXIMATE_SOLUTION ? MotionStatus::kApproximate : MotionStatus::kTimeout;
  }
  return r;
}

}  // namespace

std::string to_string(MotionStatus s) {
  switch (s) {
    case MotionStatus::kExact: return "exact";
    case MotionStatus::kApproximate: return "approximate";
    case MotionStatus::kTimeout: return "timeout";
    case MotionStatus::kInvalidStart: return "invalid start";
    case MotionStatus::kInvalidGoal: return "invalid goal";
    case MotionStatus::kFailed: return "failed";
    case MotionStatus::kNoPath: return "no path exists";
    case MotionStatus::kTooLong: return "every path is longer than the bound";
  }
  return "?";
}

std::vector<std::string> planner_names() { return {"kpiece", "lbkpiece", "rrtconnect", "prm", "control-kpiece"}; }

void seed_motion_planning(std::uint64_t seed) {
  quiet_ompl();
  // OMPL's seed is 32 bits and 0 means "from the clock": fold the high half
  // in (seeds below 2^32 are kept as they are) and take 1 for 0, as OMPL does.
  auto s = static_cast<std::uint32_t>(seed ^ (seed >> 32));
  if (s == 0) s = 1;
  // Once some generator exists OMPL logs an error on setSeed, yet reseeds the
  // generator of seeds all the same: every planner and sampler made after
  // this call draws the same seeds again. That restart is what we want.
  const ompl::msg::LogLevel level = ompl::msg::getLogLevel();
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  ompl::RNG::setSeed(s);
  ompl::msg::setLogLevel(level);
}

MotionResult plan_motion(const MotionSpace& m, const ValidityFn& valid, const MotionQuery& q) {
  quiet_ompl();
  check(m, q);
  const auto names = planner_names();
  if (std::find(names.begin(), names.end(), q.planner) == names.end()) {
    throw std::invalid_argument("unknown motion planner '" + q.planner +
                                "' (expected kpiece, lbkpiece, rrtconnect, prm or control-kpiece)");
  }
  const auto t0 = std::chrono::steady_clock::now();
  std::atomic<std::uint64_t> checks{0};
  MotionResult r;
  auto finish = [&](MotionResult& res) -> MotionResult {
    res.validity_checks = checks.load();
    res.planning_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return res;
  };
  ++checks;
  if (!in_bounds(m, q.start) || !valid(q.start)) {
    r.status = MotionStatus::kInvalidStart;
    return finish(r);
  }
  ++checks;
  if (!in_bounds(m, q.goal) || !valid(q.goal)) {
    r.status = MotionStatus::kInvalidGoal;
    return finish(r);
  }
  if (q.planner == "control-kpiece") {
    r = plan_control(m, valid, q, checks);
    return finish(r);
  }
  auto space = make_space(m);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  const MotionSpace mm = m;
  si->setStateValidityChecker([mm, &valid, &checks](const ob::State* s) {
    ++checks;
    Eigen::VectorXd v;
    from_state(mm, s, v);
    return valid(v);
  });
  if (!(q.resolution > 0)) throw std::invalid_argument("motion query: resolution must be positive");
  si->setStateValidityCheckingResolution(std::min(1.0, q.resolution / space->getMaximumExtent()));
  space->registerDefaultProjection(std::make_shared<Projection>(space, m));
  si->setup();
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> start(space), goal(space);
  to_state(m, q.start, start.get());
  to_state(m, q.goal, goal.get());
  pdef->setStartAndGoalStates(start, goal);
  ob::PlannerPtr planner = make_geometric_planner(q.planner, si, space, m);
  planner->setProblemDefinition(pdef);
  planner->setup();
  const ob::PlannerStatus st = planner->solve(ptc_from(q.termination, checks));
  if (st == ob::PlannerStatus::EXACT_SOLUTION && pdef->hasExactSolution()) {
    auto path = pdef->getSolutionPath()->as<og::PathGeometric>();
    if (q.simplify) {
      og::PathSimplifier simplifier(si);
      simplifier.shortcutPath(*path, 0, 0, 0.33, 0.005);
      simplifier.reduceVertices(*path);
    }
    for (const ob::State* s : path->getStates()) {
      Eigen::VectorXd v;
      from_state(m, s, v);
      r.path.push_back(v);
    }
    r.path.front() = q.start;
    r.path.back() = q.goal;
    r.status = MotionStatus::kExact;
  } else if (st == ob::PlannerStatus::APPROXIMATE_SOLUTION) {
    r.status = MotionStatus::kApproximate;
  } else if (st == ob::PlannerStatus::TIMEOUT || q.termination.should_stop(checks.load())) {
    r.status = MotionStatus::kTimeout;
  } else {
    r.status = MotionStatus::kFailed;
  }
  return finish(r);
}

std::vector<BenchmarkRow> benchmark_motion(const MotionSpace& m, const ValidityFn& valid, const MotionQuery& q,
                                           const std::vector<std::string>& planners, int runs, double seconds,
                                           const std::string& log_file, const std::string& experiment,
                                           const std::function<double(const std::vector<Eigen::VectorXd>&)>& effort) {
  quiet_ompl();
  check(m, q);
  auto space = make_space(m);
  og::SimpleSetup ss(space);
  const MotionSpace mm = m;
  ss.setStateValidityChecker([mm, &valid](const ob::State* s) {
    Eigen::VectorXd v;
    from_state(mm, s, v);
    return valid(v);
  });
  ss.getSpaceInformation()->setStateValidityCheckingResolution(std::min(1.0, q.resolution / space->getMaximumExtent()));
  space->registerDefaultProjection(std::make_shared<Projection>(space, m));
  ob::ScopedState<> start(space), goal(space);
  to_state(m, q.start, start.get());
  to_state(m, q.goal, goal.get());
  ss.setStartAndGoalStates(start, goal);
  ss.setup();
  ompl::tools::Benchmark bench(ss, experiment);
  std::vector<std::pair<std::string, std::string>> names;  // ours, OMPL's
  for (const auto& name : planners) {
    auto p = make_geometric_planner(name, ss.getSpaceInformation(), space, m);
    names.emplace_back(name, p->getName());
    bench.addPlanner(p);
  }
  // Our own figures per run: only exact paths count, effort after simplification.
  std::map<std::string, BenchmarkRow> rows;
  bench.setPostRunEvent([&](const ob::PlannerPtr& planner, ompl::tools::Benchmark::RunProperties& run) {
    BenchmarkRow& row = rows[planner->getName()];
    row.planner = planner->getName();
    ++row.runs;
    const auto pdef = planner->getProblemDefinition();
    const bool exact = pdef->hasExactSolution();
    run["exact BOOLEAN"] = exact ? "1" : "0";
    if (!exact) return;
    og::PathGeometric path(*pdef->getSolutionPath()->as<og::PathGeometric>());
    og::PathSimplifier(ss.getSpaceInformation()).shortcutPath(path, 0, 0, 0.33, 0.005);
    std::vector<Eigen::VectorXd> waypoints;
    for (const ob::State* s : path.getStates()) {
      Eigen::VectorXd v;
      from_state(mm, s, v);
      waypoints.push_back(v);
    }
    const double e = effort(waypoints);
    run["effort REAL"] = std::to_string(e);
    ++row.exact;
    row.efforts.push_back(e);
    row.times.push_back(std::stod(run["time REAL"]));
  });
  ompl::tools::Benchmark::Request req(seconds, 4096.0, static_cast<unsigned>(runs), 0.5, false, false, false);
  bench.benchmark(req);
  if (!log_file.empty()) bench.saveResultsToFile(log_file.c_str());
  std::vector<BenchmarkRow> out;
  for (const auto& [ours, theirs] : names) {
    BenchmarkRow row = rows[theirs];
    row.planner = ours;
    out.push_back(row);
  }
  return out;
}

}  // namespace ctamp::motion
