// plan.html: the scene, the robot and the plan sampled in time (plan_frames.cpp)
// as one JSON object in the page (page_parts.cpp).
#include "ctamp/viewer/plan_html.hpp"

#include "page_parts.hpp"

namespace ctamp::viewer {

using namespace detail;

namespace {

json plan_json(const io::LoadedScene& sc, const tamp::Solution& sol, const PlanFrames& f, const PlanHtmlOptions& o) {
  Shapes shapes;
  json j;
  j["objects"] = objects_json(sc.scene.objects, sc.scene, shapes);
  scene_json(j, sc, f, shapes, o);
  j["status"] = tamp::to_string(sol.status);
  j["total_effort"] = sol.status == tamp::Status::kSolved ? json(sol.total_effort) : json(nullptr);
  j["message"] = sol.message;
  j["moved"] = sol.moved_objects;
  j["events"] = json::array();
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

}  // namespace

std::string plan_html(const io::LoadedScene& scene, const tamp::Solution& solution, const PlanHtmlOptions& options) {
  three_sources(options);  // before any work: say at once when three.js is missing
  const PlanFrames frames = sample_plan(scene, solution, options.sample_period);
  return page(plan_json(scene, solution, frames, options), options);
}

}  // namespace ctamp::viewer
