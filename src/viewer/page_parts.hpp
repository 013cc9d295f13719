#pragma once
// Internal to src/viewer: the parts of a viewer page that a plan and an
// execution share: three.js from disk, shapes and meshes, the robot, the
// scene's objects and locations, sampled frames, and the template filled.
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "ctamp/viewer/plan_html.hpp"

namespace ctamp::viewer::detail {

using nlohmann::json;

/// three.min.js and OrbitControls.js (the non-module builds, which set THREE.*).
std::pair<std::string, std::string> three_sources(const PlanHtmlOptions& o);

/// [x, y, z, qx, qy, qz, qw].
std::vector<double> pose_json(const geometry::Isometry& p);

/// Shapes as the page builds them; meshes once each, by index.
class Shapes {
 public:
  json operator()(const geometry::Shape& s);
  const json& meshes() const { return meshes_; }

 private:
  std::map<const geometry::Mesh*, int> index_;
  json meshes_ = json::array();
};

json robot_json(const io::LoadedScene& sc, const std::vector<int>& links, Shapes& shapes);
/// Objects at their given poses; those of `surfaces` marked as surfaces.
json objects_json(const std::vector<io::SceneObject>& objects, const io::Scene& sc, Shapes& shapes);
/// The frames, rounded; an object pose with a NaN is null (the object is not there then).
json frames_json(const PlanFrames& f);
/// What every page has: title, workspace, locations, robot, meshes (after the objects).
void scene_json(json& j, const io::LoadedScene& sc, const PlanFrames& f, Shapes& shapes, const PlanHtmlOptions& o);
/// The page: the template with the data, the styles, the scripts.
std::string page(const json& data, const PlanHtmlOptions& o);

}  // namespace ctamp::viewer::detail
