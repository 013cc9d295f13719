// plan.html: the page template (src/viewer/web, compiled in), three.js read
// from disk, and the scene, robot and sampled plan as one JSON object.
#include "ctamp/viewer/plan_html.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "viewer_web.hpp"

namespace ctamp::viewer {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kDebianThree = "/usr/share/javascript/three";

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// three.min.js and OrbitControls.js (the non-module builds, which set THREE.*).
std::pair<std::string, std::string> three_sources(const PlanHtmlOptions& o) {
  std::vector<fs::path> dirs;
  if (!o.three_dir.empty()) dirs.emplace_back(o.three_dir);
  else if (const char* e = std::getenv("CTAMP_THREE_DIR"); e && *e) dirs.emplace_back(e);
  else dirs.emplace_back(kDebianThree);
  std::string searched;
  for (const auto& d : dirs) {
    for (const fs::path& orbit : {d / "examples/js/controls/OrbitControls.js", d / "OrbitControls.js"}) {
      std::error_code ec;
      if (fs::is_regular_file(d / "three.min.js", ec) && fs::is_regular_file(orbit, ec)) {
        return {read_text(d / "three.min.js"), read_text(orbit)};
      }
    }
    searched += (searched.empty() ? "" : ", ") + d.string();
  }
  throw ViewerError("plan.html needs three.js: no three.min.js with OrbitControls.js in " + searched +
                    " (install Debian's libjs-three, or set CTAMP_THREE_DIR to a folder that has them)");
}

std::vector<double> pose_json(const geometry::Isometry& p) {
  const Eigen::Quaterniond q(p.linear());
  const Eigen::Vector3d t = p.translation();
  return {t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()};
}

// Shapes as the page builds them; meshes once each, by index.
class Shapes {
 public:
  json operator()(const geometry::Shape& s) {
    using T = geometry::Shape::Type;
    switch (s.type) {
      case T::kBox: return {{"type", "box"}, {"size", {s.box_size.x(), s.box_size.y(), s.box_size.z()}}};
      case T::kCylinder: return {{"type", "cylinder"}, {"radius", s.radius}, {"length", s.length}};
      case T::kSphere: return {{"type", "sphere"}, {"radius", s.radius}};
      case T::kMesh: break;
    }
    auto [it, fresh] = index_.emplace(s.mesh.get(), static_cast<int>(meshes_.size()));
    if (fresh) {
      std::vector<double> v;
      std::vector<int> f;
      for (const auto& p : s.mesh->vertices) v.insert(v.end(), {p.x(), p.y(), p.z()});
      for (const auto& t : s.mesh->triangles) f.insert(f.end(), {t[0], t[1], t[2]});
      meshes_.push_back({{"vertices", v}, {"triangles", f}});
    }
    return {{"type", "mesh"}, {"mesh", it->second}};
  }
  const json& meshes() const { return meshes_; }

 private:
  std::map<const geometry::Mesh*, int> index_;
  json meshes_ = json::array();
};

json robot_json(const io::LoadedScene& sc, const PlanFrames& f, Shapes& shapes) {
  json links = json::array();
  for (int l : f.links) {
    const auto& link = sc.model->links()[static_cast<std::size_t>(l)];
    json bodies = json::array();
    for (const auto& [shape, origin] : link.collisions) bodies.push_back({{"shape", shapes(shape)}, {"origin", pose_json(origin)}});
    links.push_back({{"name", link.name}, {"bodies", bodies}});
  }
  return {{"name", sc.model->name()}, {"links", links}};
}

json objects_json(const io::LoadedScene& sc, Shapes& shapes) {
  json out = json::array();
  for (const auto& o : sc.scene.objects) {
    bool surface = false;
    for (const auto& s : sc.scene.surfaces) surface = surface || s.object == o.name;
    out.push_back({{"name", o.name}, {"shape", shapes(o.shape)}, {"pose", pose_json(o.pose)}, {"movable", o.movable},
                   {"surface", surface}, {"top", o.shape.half_extents().z()}});
  }
  return out;
}

// To 0.1 mm and 1e-5 of a quaternion: what a screen shows, a third of the digits.
double rounded(double v) { return std::round(v * 1e5) / 1e5; }
json pose_rounded(const std::array<double, 7>& p) {
  json a = json::array();
  for (double v : p) a.push_back(rounded(v));
  return a;
}

json frames_json(const PlanFrames& f) {
  json objects = json::object();
  for (std::size_t k = 0; k < f.objects.size(); ++k) {
    json poses = json::array();
    for (const auto& at : f.object_poses) poses.push_back(pose_rounded(at[k]));
    objects[f.objects[k]] = poses;
  }
  json links = json::array(), times = json::array();
  for (const auto& at : f.link_poses) {
    json one = json::array();
    for (const auto& p : at) one.push_back(pose_rounded(p));
    links.push_back(one);
  }
  for (double t : f.times) times.push_back(rounded(t));
  return {{"t", times}, {"links", links}, {"objects", objects}};
}

json plan_json(const io::LoadedScene& sc, const tamp::Solution& sol, const PlanFrames& f, const PlanHtmlOptions& o) {
  Shapes shapes;
  json j;
  j["title"] = o.title.empty() ? fs::path(sc.scene.file).stem().string() : o.title;
  j["status"] = tamp::to_string(sol.status);
  j["mode"] = o.mode;
  j["effort_model"] = o.effort_model;
  j["total_effort"] = sol.status == tamp::Status::kSolved ? json(sol.total_effort) : json(nullptr);
  j["message"] = sol.message;
  j["workspace"] = {sc.scene.x_min, sc.scene.x_max, sc.scene.y_min, sc.scene.y_max};
  j["objects"] = objects_json(sc, shapes);
  j["moved"] = sol.moved_objects;
  j["locations"] = json::array();
  for (const auto& l : sc.scene.locations) {
    if (l.base) j["locations"].push_back({{"name", l.name}, {"base", {l.base->x, l.base->y, l.base->yaw}}});
  }
  j["robot"] = robot_json(sc, f, shapes);
  j["meshes"] = shapes.meshes();
  j["frames"] = frames_json(f);
  j["actions"] = json::array();
  double cumulative = 0;
  for (std::size_t i = 0; i < sol.actions.size(); ++i) {
    const auto& a = sol.actions[i];
    cumulative += a.effort;
    j["actions"].push_back({{"name", a.name}, {"args", a.args}, {"start", f.action_starts[i]}, {"duration", a.duration},
                            {"effort", a.effort}, {"cumulative", cumulative}, {"object", a.object}});
  }
  j["ktree"] = json::array();
  for (const auto& n : sol.ktree) {
    j["ktree"].push_back({{"id", n.id}, {"label", n.label}, {"cost", n.cost}, {"parents", n.parents}, {"edge", n.edge},
                          {"on_solution", n.on_solution}});
  }
  j["failures"] = json::array();
  for (const auto& fl : sol.failures) j["failures"].push_back({{"step", fl.step}, {"why", fl.why}, {"kind", fl.kind}});
  return j;
}

// The template with every @NAME@ replaced in one pass, so that nothing
// inserted (three.js, the data) is searched for placeholders.
std::string fill(const std::string& page, const std::map<std::string, std::string>& parts) {
  std::string out;
  std::size_t at = 0;
  while (true) {
    const std::size_t open = page.find('@', at);
    const std::size_t close = open == std::string::npos ? open : page.find('@', open + 1);
    if (close == std::string::npos) break;
    const auto it = parts.find(page.substr(open + 1, close - open - 1));
    if (it == parts.end()) {  // a lone '@' of the template: kept
      out += page.substr(at, open + 1 - at);
      at = open + 1;
      continue;
    }
    out += page.substr(at, open - at) + it->second;
    at = close + 1;
  }
  return out + page.substr(at);
}

std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s) o += c == '<' ? "&lt;" : c == '&' ? "&amp;" : std::string(1, c);
  return o;
}

}  // namespace

std::string plan_html(const io::LoadedScene& scene, const tamp::Solution& solution, const PlanHtmlOptions& options) {
  const auto [three, orbit] = three_sources(options);
  const PlanFrames frames = sample_plan(scene, solution, options.sample_period);
  const json data = plan_json(scene, solution, frames, options);
  // "</" would end the <script> element that holds the data.
  std::string text = data.dump(-1, ' ', false, json::error_handler_t::replace);
  for (std::size_t at = 0; (at = text.find("</", at)) != std::string::npos; at += 3) text.replace(at, 2, "<\\/");
  return fill(web::kViewerHtml, {{"TITLE", html_escape(data["title"].get<std::string>() + " - ctamp plan")},
                                  {"CSS", web::kViewerCss},
                                  {"DATA", text},
                                  {"THREE", three},
                                  {"ORBIT", orbit},
                                  {"VIEWER", web::kViewerJs}});
}

}  // namespace ctamp::viewer
