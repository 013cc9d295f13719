// The parts of a viewer page shared by plans and executions (page_parts.hpp).
#include "page_parts.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "viewer_web.hpp"

namespace ctamp::viewer::detail {

namespace fs = std::filesystem;

namespace {

constexpr const char* kDebianThree = "/usr/share/javascript/three";

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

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
  const auto a = pose7(p);
  return {a.begin(), a.end()};
}

json Shapes::operator()(const geometry::Shape& s) {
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

json robot_json(const io::LoadedScene& sc, const std::vector<int>& link_ids, Shapes& shapes) {
  json links = json::array();
  for (int l : link_ids) {
    const auto& link = sc.model->links()[static_cast<std::size_t>(l)];
    json bodies = json::array();
    for (const auto& [shape, origin] : link.collisions) bodies.push_back({{"shape", shapes(shape)}, {"origin", pose_json(origin)}});
    links.push_back({{"name", link.name}, {"bodies", bodies}});
  }
  return {{"name", sc.model->name()}, {"links", links}};
}

json objects_json(const std::vector<io::SceneObject>& objects, const io::Scene& sc, Shapes& shapes) {
  json out = json::array();
  for (const auto& o : objects) {
    bool surface = false;
    for (const auto& s : sc.surfaces) surface = surface || s.object == o.name;
    out.push_back({{"name", o.name}, {"shape", shapes(o.shape)}, {"pose", pose_json(o.pose)}, {"movable", o.movable},
                   {"surface", surface}, {"top", o.shape.half_extents().z()}});
  }
  return out;
}

// To 0.1 mm and 1e-5 of a quaternion: what a screen shows, a third of the digits.
namespace {
double rounded(double v) { return std::round(v * 1e5) / 1e5; }
json pose_rounded(const std::array<double, 7>& p) {
  if (std::isnan(p[0])) return nullptr;
  json a = json::array();
  for (double v : p) a.push_back(rounded(v));
  return a;
}
}  // namespace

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

// The template with every @NAME@ replaced in one pass, so that nothing
// inserted (three.js, the data) is searched for placeholders.
namespace {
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

void scene_json(json& j, const io::LoadedScene& sc, const PlanFrames& f, Shapes& shapes, const PlanHtmlOptions& o) {
  j["title"] = o.title.empty() ? fs::path(sc.scene.file).stem().string() : o.title;
  j["mode"] = o.mode;
  j["effort_model"] = o.effort_model;
  j["workspace"] = {sc.scene.x_min, sc.scene.x_max, sc.scene.y_min, sc.scene.y_max};
  j["locations"] = json::array();
  for (const auto& l : sc.scene.locations) {
    if (l.base) j["locations"].push_back({{"name", l.name}, {"base", {l.base->x, l.base->y, l.base->yaw}}});
  }
  j["robot"] = robot_json(sc, f.links, shapes);
  j["meshes"] = shapes.meshes();
  j["frames"] = frames_json(f);
}

std::string page(const json& data, const PlanHtmlOptions& options) {
  const auto [three, orbit] = three_sources(options);
  // "</" would end the <script> element that holds the data.
  std::string text = data.dump(-1, ' ', false, json::error_handler_t::replace);
  for (std::size_t at = 0; (at = text.find("</", at)) != std::string::npos; at += 3) text.replace(at, 2, "<\\/");
  return fill(web::kViewerHtml, {{"TITLE", html_escape(data["title"].get<std::string>() + " - ctamp")},
                                  {"CSS", web::kViewerCss},
                                  {"DATA", text},
                                  {"THREE", three},
                                  {"ORBIT", orbit},
                                  {"VIEWER", web::kViewerJs}});
}


}  // namespace ctamp::viewer::detail
