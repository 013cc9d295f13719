// execution.html: the viewer playing what happened in a simulated world (its
// recording of true states), with the executed actions, the events on the
// time line and the replans.
#include <algorithm>
#include <cmath>
#include <limits>

#include "ctamp/robot/robot_model.hpp"
#include "page_parts.hpp"

namespace ctamp::viewer {

using namespace detail;

namespace {

const geometry::Isometry* pose_in(const execution::TruthSample& s, const std::string& name) {
  for (const auto& [n, p] : s.objects)
    if (n == name) return &p;
  return nullptr;
}

// The objects worth a track: those that move, appear or disappear.
std::vector<std::string> tracked(const std::vector<execution::TruthSample>& rec, const std::vector<io::SceneObject>& ever) {
  std::vector<std::string> out;
  for (const auto& o : ever) {
    const geometry::Isometry* first = pose_in(rec.front(), o.name);
    bool changes = first == nullptr;
    for (const auto& s : rec) {
      const geometry::Isometry* p = pose_in(s, o.name);
      changes = changes || !p || !p->isApprox(*first, 1e-9);
      if (changes) break;
    }
    if (changes) out.push_back(o.name);
  }
  return out;
}

PlanFrames recorded_frames(const io::LoadedScene& sc, const execution::SimulatedWorld& world) {
  const auto& rec = world.recording();
  PlanFrames f;
  for (int l = 0; l < sc.model->num_links(); ++l)
    if (!sc.model->links()[static_cast<std::size_t>(l)].collisions.empty()) f.links.push_back(l);
  f.objects = tracked(rec, world.objects_ever());
  robot::KinematicsData data = sc.model->make_data();
  const std::array<double, 7> absent = {std::numeric_limits<double>::quiet_NaN(), 0, 0, 0, 0, 0, 1};
  for (const auto& s : rec) {
    robot::forward_kinematics(*sc.model, s.q, data);
    f.times.push_back(s.time);
    std::vector<std::array<double, 7>> links, objects;
    for (int l : f.links) links.push_back(pose7(data.link_poses[static_cast<std::size_t>(l)]));
    for (const auto& name : f.objects) {
      const geometry::Isometry* p = pose_in(s, name);
      objects.push_back(p ? pose7(*p) : absent);
    }
    f.link_poses.push_back(std::move(links));
    f.object_poses.push_back(std::move(objects));
  }
  return f;
}

json execution_json(const io::LoadedScene& sc, const execution::ExecutionReport& rep, const execution::SimulatedWorld& world,
                    const PlanFrames& f, const PlanHtmlOptions& o) {
  Shapes shapes;
  json j;
  // Every object that ever was, where the recording first has it (or where it ends).
  std::vector<io::SceneObject> objects = world.objects_ever();
  for (auto& obj : objects) {
    for (const auto& s : world.recording()) {
      if (const geometry::Isometry* p = pose_in(s, obj.name)) {
        obj.pose = *p;
        break;
      }
    }
  }
  j["objects"] = objects_json(objects, sc.scene, shapes);
  scene_json(j, sc, f, shapes, o);
  j["status"] = rep.succeeded ? "execution succeeded" : "execution failed";
  j["total_effort"] = rep.executed_effort;
  j["message"] = rep.message + (rep.replans ? " (" + std::to_string(rep.replans) + " replans)" : "");
  std::vector<std::string> moved;
  for (const auto& name : f.objects)
    if (sc.scene.find_object(name)) moved.push_back(name);
  j["moved"] = moved;
  j["actions"] = json::array();
  double cumulative = 0;
  for (const auto& a : rep.executed) {
    cumulative += a.effort;
    j["actions"].push_back({{"name", a.name + (a.completed ? "" : " (cut short)")}, {"args", a.args}, {"start", a.start},
                            {"duration", a.duration}, {"effort", a.effort}, {"cumulative", cumulative}, {"object", ""}});
  }
  j["events"] = json::array();
  for (const auto& e : rep.events) j["events"].push_back({{"time", e.time}, {"kind", e.kind}, {"what", e.what}});
  j["ktree"] = json::array();
  j["failures"] = json::array();
  return j;
}

}  // namespace

std::string execution_html(const io::LoadedScene& scene, const execution::ExecutionReport& report,
                           const execution::SimulatedWorld& world, const PlanHtmlOptions& options) {
  three_sources(options);
  if (world.recording().empty()) {
    throw ViewerError("execution.html needs the simulated world's recording (SimulationOptions::record_period > 0)");
  }
  const PlanFrames frames = recorded_frames(scene, world);
  return page(execution_json(scene, report, world, frames, options), options);
}

}  // namespace ctamp::viewer
