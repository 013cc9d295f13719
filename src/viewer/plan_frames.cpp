// The plan replayed in time for the viewer: the robot's links and the moved
// objects sampled along every action. A picked object keeps its pose in the
// tool frame until it is placed, a slid one its pose in the base link's frame.
#include <algorithm>
#include <cmath>

#include "ctamp/robot/robot_model.hpp"
#include "ctamp/viewer/plan_html.hpp"

namespace ctamp::viewer {

std::array<double, 7> pose7(const geometry::Isometry& p) {
  const Eigen::Quaterniond q(p.linear());
  const Eigen::Vector3d t = p.translation();
  return {t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()};
}

namespace {

// Full configuration at time t (s from the action's start) of a motion: linear
// in time between the path's waypoints (the yaw the short way round), at the
// waypoints' times where the trajectory gives them, else spread evenly.
Eigen::VectorXd config_at(const tamp::SolvedAction& a, double t, int yaw) {
  const auto& path = a.path;
  if (path.size() == 1) return path.front();
  std::vector<double> times = a.trajectory.times();
  if (times.size() != path.size()) {
    times.clear();
    for (std::size_t i = 0; i < path.size(); ++i) times.push_back(a.duration * static_cast<double>(i) / (path.size() - 1));
  }
  std::size_t i = 0;
  while (i + 2 < times.size() && times[i + 1] <= t) ++i;
  const double span = times[i + 1] - times[i];
  const double s = span > 0 ? std::clamp((t - times[i]) / span, 0.0, 1.0) : 1.0;
  Eigen::VectorXd d = path[i + 1] - path[i];
  if (yaw >= 0) d[yaw] = std::remainder(d[yaw], 2.0 * M_PI);
  return path[i] + s * d;
}

class Replay {
 public:
  Replay(const io::LoadedScene& scene, const tamp::Solution& sol, PlanFrames& out)
      : sc_(scene), out_(out), data_(scene.model->make_data()), q_(scene.q_start) {
    for (int l = 0; l < scene.model->num_links(); ++l)
      if (!scene.model->links()[static_cast<std::size_t>(l)].collisions.empty()) out.links.push_back(l);
    out.objects = sol.moved_objects;
    for (const auto& name : out.objects) {
      const auto it = std::find_if(scene.scene.objects.begin(), scene.scene.objects.end(),
                                   [&](const io::SceneObject& o) { return o.name == name; });
      poses_.push_back(it != scene.scene.objects.end() ? it->pose : geometry::Isometry::Identity());
    }
    const auto& base = scene.model->joints()[static_cast<std::size_t>(scene.groups.base_joint)];
    base_link_ = base.child_link;
    yaw_ = base.q_index + 2;
  }

  void action(const tamp::SolvedAction& a, double period) {
    out_.action_starts.push_back(t_);
    if (a.name == "pick") held_ = index_of(a.object), in_tool_ = tool().inverse() * poses_at(held_);
    const bool motion = !a.path.empty();
    if (a.slide) slid_ = index_of(a.object), in_base_ = link(base_link_).inverse() * poses_at(slid_);
    if (motion) {
      const double length = std::max(a.trajectory.duration(), 0.0);
      const int steps = std::max(1, static_cast<int>(std::ceil(length / period)));
      for (int k = 0; k <= steps; ++k) {
        const double t = length * k / steps;
        q_ = config_at(a, t, yaw_);
        record(t_ + t);
      }
    } else {
      record(t_);
    }
    if (a.name == "place" && held_ >= 0) poses_[static_cast<std::size_t>(held_)] = a.object_pose, held_ = -1;
    if (a.slide && slid_ >= 0) poses_[static_cast<std::size_t>(slid_)] = a.object_pose, slid_ = -1;
    t_ += a.duration;
    record(t_);
  }

 private:
  int index_of(const std::string& name) const {
    const auto it = std::find(out_.objects.begin(), out_.objects.end(), name);
    return it == out_.objects.end() ? -1 : static_cast<int>(it - out_.objects.begin());
  }
  const geometry::Isometry& poses_at(int i) const {
    static const geometry::Isometry none = geometry::Isometry::Identity();
    return i < 0 ? none : poses_[static_cast<std::size_t>(i)];
  }
  geometry::Isometry link(int l) {
    robot::forward_kinematics(*sc_.model, q_, data_);
    return data_.link_poses[static_cast<std::size_t>(l)];
  }
  geometry::Isometry tool() { return link(sc_.groups.tool_link); }

  // One sample at time t: the robot at q_, the carried and slid objects with it.
  void record(double t) {
    robot::forward_kinematics(*sc_.model, q_, data_);
    if (held_ >= 0) poses_[static_cast<std::size_t>(held_)] = data_.link_poses[sc_.groups.tool_link] * in_tool_;
    if (slid_ >= 0) poses_[static_cast<std::size_t>(slid_)] = data_.link_poses[base_link_] * in_base_;
    if (!out_.times.empty() && t < out_.times.back() + 1e-9) {  // same instant: the later state wins
      out_.times.pop_back(), out_.link_poses.pop_back(), out_.object_poses.pop_back();
    }
    out_.times.push_back(t);
    std::vector<std::array<double, 7>> links, objects;
    for (int l : out_.links) links.push_back(pose7(data_.link_poses[static_cast<std::size_t>(l)]));
    for (const auto& p : poses_) objects.push_back(pose7(p));
    out_.link_poses.push_back(std::move(links));
    out_.object_poses.push_back(std::move(objects));
  }

  const io::LoadedScene& sc_;
  PlanFrames& out_;
  robot::KinematicsData data_;
  Eigen::VectorXd q_;
  std::vector<geometry::Isometry> poses_;  // of out_.objects
  int held_ = -1, slid_ = -1, base_link_ = 0, yaw_ = -1;
  geometry::Isometry in_tool_ = geometry::Isometry::Identity(), in_base_ = geometry::Isometry::Identity();
  double t_ = 0.0;
};

}  // namespace

PlanFrames sample_plan(const io::LoadedScene& scene, const tamp::Solution& solution, double sample_period) {
  if (!(sample_period > 0)) throw std::invalid_argument("sample_plan: the sample period must be > 0 s");
  PlanFrames out;
  Replay replay(scene, solution, out);
  for (const auto& a : solution.actions) replay.action(a, sample_period);
  if (solution.actions.empty()) {  // the start alone: one still frame
    replay.action(tamp::SolvedAction{}, sample_period);
    out.action_starts.clear();
  }
  return out;
}

}  // namespace ctamp::viewer
