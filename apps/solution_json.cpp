// solution.json: the plan with its trajectories (times and full
// configurations, named once by joint_names), the place poses, the final
// state and the statistics; docs/solution-format.md describes the layout.
#include "solution_json.hpp"

#include <cmath>

namespace ctamp::apps {

namespace {

std::vector<double> as_vector(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

// x, y, z (m), yaw (rad) of an upright pose.
std::vector<double> pose_xyz_yaw(const geometry::Isometry& p) {
  const Eigen::Vector3d t = p.translation();
  return {t.x(), t.y(), t.z(), std::atan2(p.linear()(1, 0), p.linear()(0, 0))};
}

nlohmann::json action_json(const tamp::SolvedAction& a) {
  nlohmann::json ja{{"name", a.name}, {"args", a.args}, {"duration", a.duration}, {"effort", a.effort}};
  if (!a.object.empty()) ja["object"] = a.object;
  const bool moves_object = a.name == "place" || a.slide;
  if (moves_object && !a.object.empty()) ja["object_pose"] = pose_xyz_yaw(a.object_pose);
  if (a.slide) ja["slide"] = true;
  nlohmann::json path = nlohmann::json::array();
  for (const auto& q : a.path) path.push_back(as_vector(q));
  ja["path"] = path;
  // The time of each configuration of the path, where the motion was timed along it.
  if (!a.path.empty() && a.trajectory.times().size() == a.path.size()) {
    ja["trajectory"] = {{"time", a.trajectory.times()}, {"positions", path}};
  }
  return ja;
}

}  // namespace

std::vector<std::string> joint_names(const robot::RobotModel& model) {
  std::vector<std::string> names(static_cast<std::size_t>(model.nq()));
  for (const robot::Joint& j : model.joints()) {
    if (j.nq <= 0 || j.q_index < 0) continue;
    static const char* planar[] = {"x", "y", "theta"};
    static const char* floating[] = {"x", "y", "z", "roll", "pitch", "yaw"};
    for (int k = 0; k < j.nq; ++k) {
      std::string n = j.name;
      if (j.type == robot::Joint::Type::kPlanar && k < 3) n += std::string("/") + planar[k];
      if (j.type == robot::Joint::Type::kFloating && k < 6) n += std::string("/") + floating[k];
      names[static_cast<std::size_t>(j.q_index + k)] = n;
    }
  }
  return names;
}

nlohmann::json solution_json(const io::LoadedScene& scene, const tamp::Solution& sol, const std::string& mode,
                             const std::string& effort) {
  nlohmann::json j;
  j["status"] = tamp::to_string(sol.status);
  j["total_effort"] = sol.status == tamp::Status::kSolved ? nlohmann::json(sol.total_effort) : nlohmann::json(nullptr);
  j["effort_model"] = effort;
  j["mode"] = mode;
  j["message"] = sol.message;
  j["joint_names"] = joint_names(*scene.model);
  j["moved_objects"] = sol.moved_objects;
  j["actions"] = nlohmann::json::array();
  for (const auto& a : sol.actions) j["actions"].push_back(action_json(a));
  if (sol.status == tamp::Status::kSolved) {
    const tamp::FinalState& f = sol.final_state;
    nlohmann::json objects = nlohmann::json::object();
    for (const auto& [name, p] : f.objects) objects[name] = std::vector<double>(p.begin(), p.end());
    j["final_state"] = {{"base", {f.x, f.y, f.yaw}},
                        {"objects", objects},
                        {"held", f.held.empty() ? nlohmann::json(nullptr) : nlohmann::json(f.held)},
                        {"facts", f.facts},
                        {"q", as_vector(f.q)}};
  }
  j["failures"] = nlohmann::json::array();
  for (const tamp::StepFailure& f : sol.failures) j["failures"].push_back({{"step", f.step}, {"why", f.why}, {"kind", f.kind}});
  const tamp::SolverStats& s = sol.stats;
  j["stats"] = {{"task_planner_calls", s.task_planner_calls}, {"motion_queries", s.motion_queries},
                {"lazy_queries", s.lazy_queries},         {"collision_checks", s.collision_checks},
                {"ktree_nodes", s.ktree_nodes},           {"branches_pruned", s.branches_pruned},
                {"reused_edges", s.reused_edges},         {"cached_queries", s.cached_queries},
                {"task_groundings", s.task_groundings},   {"refinements", s.refinements},
                {"reswept_motions", s.reswept_motions},
                {"task_seconds", s.task_seconds},         {"motion_seconds", s.motion_seconds},
                {"total_seconds", s.total_seconds}};
  return j;
}

}  // namespace ctamp::apps
