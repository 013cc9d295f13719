// The top-down pictures: the plan (plan.svg) and an execution (execution.svg).
#include "ctamp/viewer/plan_svg.hpp"

#include <set>

#include "ctamp/robot/robot_model.hpp"
#include "svg_canvas.hpp"

namespace ctamp::viewer {

namespace {

using detail::SvgCanvas;

const char* const kWall = "#8a8f98";
const char* const kSurface = "#c9a46b";
const char* const kMovable = "#e8833a";
const char* const kMoved = "#d64541";
const char* const kRobot = "#3d7edb";
const char* const kLocation = "#2e9e5b";
const char* const kTarget = "#8e44ad";
const char* const kPaths[] = {"#1f77b4", "#2ca02c", "#9467bd", "#17becf", "#8c564b", "#e377c2", "#bcbd22"};

std::string swatch(const std::string& fill, const std::string& extra = "") {
  return "<rect width='26' height='14' fill='" + fill + "' " + extra + "/>";
}
std::string line_swatch(const std::string& colour, const std::string& extra = "") {
  return "<line x1='0' y1='7' x2='26' y2='7' stroke='" + colour + "' stroke-width='3' " + extra + "/>";
}

// The names the goal text mentions (objects, surfaces, locations).
std::set<std::string> goal_names(const std::string& goal) {
  std::set<std::string> names;
  std::string word;
  for (char c : goal + " ") {
    if (c == '(' || c == ')' || std::isspace(static_cast<unsigned char>(c))) {
      if (!word.empty()) names.insert(word);
      word.clear();
    } else {
      word += c;
    }
  }
  return names;
}

// The base link's bodies as one rectangle in the base frame: centre, half sizes.
std::pair<Eigen::Vector2d, Eigen::Vector2d> base_box(const io::LoadedScene& ls) {
  const auto& m = *ls.model;
  const int link = m.joints()[static_cast<std::size_t>(ls.groups.base_joint)].child_link;
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e9), hi = -lo;
  for (const auto& [shape, origin] : m.links()[static_cast<std::size_t>(link)].collisions) {
    const Eigen::Vector3d h = origin.linear().cwiseAbs() * shape.half_extents();
    lo = lo.cwiseMin((origin.translation() - h).head<2>());
    hi = hi.cwiseMax((origin.translation() + h).head<2>());
  }
  if (lo.x() > hi.x()) lo = Eigen::Vector2d(-0.25, -0.25), hi = -lo;  // no bodies: a nominal half metre
  return {(lo + hi) / 2, (hi - lo) / 2};
}

void robot_at(SvgCanvas& c, const io::LoadedScene& ls, const Eigen::VectorXd& q, const std::string& style) {
  const int k = ls.model->joints()[static_cast<std::size_t>(ls.groups.base_joint)].q_index;
  const double x = q[k], y = q[k + 1], yaw = q[k + 2];
  const auto [centre, half] = base_box(ls);
  const Eigen::Vector2d at = Eigen::Vector2d(x, y) + Eigen::Rotation2Dd(yaw) * centre;
  c.rect(at.x(), at.y(), half.x(), half.y(), yaw, style, "robot");
  const double len = half.x() + 0.1;
  c.out() << "<line x1='" << c.X(x) << "' y1='" << c.Y(y) << "' x2='" << c.X(x + len * std::cos(yaw)) << "' y2='"
          << c.Y(y + len * std::sin(yaw)) << "' stroke='" << kRobot << "' stroke-width='2'/>\n";
}

void scene_objects(SvgCanvas& c, const io::Scene& sc, const std::vector<std::string>& moved, const std::set<std::string>& goal) {
  std::set<std::string> surfaces;
  for (const auto& s : sc.surfaces) surfaces.insert(s.object);
  for (const auto& o : sc.objects) {
    const bool was_moved = std::count(moved.begin(), moved.end(), o.name) > 0;
    const std::string fill = surfaces.count(o.name) ? kSurface : !o.movable ? kWall : kMovable;
    c.footprint(o, o.pose, "fill='" + fill + "'" + (was_moved ? " fill-opacity='0.25' stroke='" + std::string(kMoved) +
                                                                    "' stroke-dasharray='4'" : " stroke='#555' stroke-width='0.5'"));
  }
  for (const auto& o : sc.objects) {
    if (goal.count(o.name)) {
      const double r = o.shape.half_extents().head<2>().maxCoeff() + 0.08;
      c.out() << "<circle cx='" << c.X(o.pose.translation().x()) << "' cy='" << c.Y(o.pose.translation().y()) << "' r='"
              << r * c.scale() << "' fill='none' stroke='" << kTarget << "' stroke-width='2.5'/>\n";
    }
  }
}

void locations(SvgCanvas& c, const io::Scene& sc, const std::set<std::string>& goal) {
  for (const auto& l : sc.locations) {
    if (!l.base) continue;
    const bool target = goal.count(l.name) > 0;
    c.out() << "<circle cx='" << c.X(l.base->x) << "' cy='" << c.Y(l.base->y) << "' r='6' fill='" << kLocation << "'"
            << (target ? " stroke='" + std::string(kTarget) + "' stroke-width='3'" : "") << "/>\n";
  }
}

// Locations, movable objects, surfaces' objects and the goal's names; walls only when large.
void names(SvgCanvas& c, const io::Scene& sc, const std::set<std::string>& goal) {
  for (const auto& l : sc.locations)
    if (l.base) c.label(l.base->x, l.base->y, l.name + (goal.count(l.name) ? " (goal)" : ""), kLocation);
  std::set<std::string> surfaces;
  for (const auto& s : sc.surfaces) surfaces.insert(s.object);
  for (const auto& o : sc.objects) {
    const bool named = o.movable || goal.count(o.name) || surfaces.count(o.name);
    if (!named && o.shape.half_extents().head<2>().minCoeff() < 0.3) continue;
    c.label(o.pose.translation().x(), o.pose.translation().y(), o.name + (goal.count(o.name) ? " (target)" : ""),
            goal.count(o.name) ? kTarget : "#333");
  }
}

std::vector<std::pair<std::string, std::string>> plan_legend() {
  return {{swatch(kWall), "fixed object / wall"},
          {swatch(kSurface), "surface (its object)"},
          {swatch(kMovable), "movable object"},
          {swatch(kMovable, "fill-opacity='0.25' stroke='" + std::string(kMoved) + "' stroke-dasharray='4'"), "moved: where it was"},
          {swatch(kMoved), "moved: where the plan puts it"},
          {swatch("none", "stroke='" + std::string(kTarget) + "' stroke-width='2.5'"), "goal's target"},
          {swatch("none", "stroke='" + std::string(kRobot) + "' stroke-width='2'"), "robot: start, stances, end"},
          {line_swatch(kPaths[0]), "base path of a drive"},
          {line_swatch(kMoved, "stroke-dasharray='6 3'"), "push / pull"},
          {"<circle cx='13' cy='7' r='6' fill='" + std::string(kLocation) + "'/>", "location"}};
}

}  // namespace

std::string plan_svg(const io::LoadedScene& ls, const tamp::Solution& sol, const std::string& title) {
  const io::Scene& sc = ls.scene;
  SvgCanvas c(sc);
  const std::set<std::string> goal = goal_names(sc.task.goal);
  scene_objects(c, sc, sol.moved_objects, goal);
  // Where the moved objects end.
  for (const auto& [name, p] : sol.final_state.objects) {
    const io::SceneObject* o = sc.find_object(name);
    if (!o || !std::count(sol.moved_objects.begin(), sol.moved_objects.end(), name)) continue;
    geometry::Isometry at = Eigen::Translation3d(p[0], p[1], p[2]) * Eigen::AngleAxisd(p[3], Eigen::Vector3d::UnitZ());
    c.footprint(*o, at, "fill='" + std::string(kMoved) + "' stroke='#222'");
  }
  locations(c, sc, goal);
  Eigen::VectorXd q = ls.q_start;
  robot_at(c, ls, q, "fill='" + std::string(kRobot) + "' fill-opacity='0.35' stroke='" + kRobot + "' stroke-width='2'");
  int k = 0;
  std::vector<std::pair<Eigen::Vector2d, std::string>> stances;
  for (std::size_t i = 0; i < sol.actions.size(); ++i) {
    const auto& a = sol.actions[i];
    const bool stance = a.name == "pick" || a.name == "place" || a.slide;
    if (stance) {
      robot_at(c, ls, q, "fill='none' stroke='" + std::string(kRobot) + "' stroke-width='1.5'");
      stances.push_back({q.head<2>(), std::to_string(i + 1) + " " + a.name + (a.object.empty() ? "" : " " + a.object)});
    }
    if (!a.path.empty() && (a.name == "move-base" || a.slide)) {
      c.out() << "<polyline fill='none' stroke-width='3' stroke='" << (a.slide ? kMoved : kPaths[k++ % 7]) << "'"
              << (a.slide ? " stroke-dasharray='6 3'" : "") << " points='";
      for (const auto& p : a.path) c.out() << c.X(p[0]) << "," << c.Y(p[1]) << " ";
      c.out() << "'/>\n";
    }
    if (!a.path.empty()) q = a.path.back();
  }
  robot_at(c, ls, q, "fill='" + std::string(kRobot) + "' fill-opacity='0.8' stroke='#123' stroke-width='1'");
  names(c, sc, goal);
  for (const auto& [at, text] : stances) c.label(at.x(), at.y(), text, kRobot);
  const std::string effort = sol.status == tamp::Status::kSolved ? std::to_string(sol.total_effort).substr(0, 6) : "-";
  return c.finish(title + ": " + tamp::to_string(sol.status) + ", total effort " + effort + ", " +
                      std::to_string(sol.actions.size()) + " actions",
                  plan_legend());
}

std::string execution_svg(const io::LoadedScene& ls, const execution::ExecutionReport& rep,
                          const execution::WorldState& truth, const std::string& title) {
  const io::Scene& sc = ls.scene;
  SvgCanvas c(sc);
  for (const auto& o : truth.objects) {
    const bool fresh = sc.find_object(o.name) == nullptr;
    c.footprint(o, o.pose, "fill='" + std::string(o.movable ? kMovable : kWall) + "'" +
                               (fresh ? " stroke='" + std::string(kMoved) + "' stroke-width='3'" : ""));
  }
  locations(c, sc, goal_names(sc.task.goal));
  int k = 0;
  for (const auto& a : rep.executed) {
    if (a.base_trace.size() < 2) continue;
    c.out() << "<polyline fill='none' stroke-width='3' stroke='" << kPaths[k++ % 7] << "'"
            << (a.completed ? "" : " stroke-dasharray='6'") << " points='";
    for (const auto& p : a.base_trace) c.out() << c.X(p[0]) << "," << c.Y(p[1]) << " ";
    c.out() << "'/>\n";
  }
  int n = 0;
  for (const auto& e : rep.events) {
    if (e.kind == "seen") continue;
    const char* colour = e.kind == "unexpected" ? kMoved : e.kind == "replan" ? kTarget : kLocation;
    c.out() << "<circle cx='" << c.X(e.x) << "' cy='" << c.Y(e.y) << "' r='7' fill='" << colour << "'><title>" << e.kind
            << ": " << SvgCanvas::escape(e.what) << "</title></circle>\n";
    c.label(e.x, e.y, std::to_string(++n) + " " + e.kind, colour);
  }
  const std::string outcome = rep.succeeded ? "succeeded" : "failed";
  return c.finish(title + ": execution " + outcome + ", " + std::to_string(rep.replans) + " replans, executed effort " +
                      std::to_string(rep.executed_effort).substr(0, 6),
                  {{swatch(kWall), "fixed object"},
                   {swatch(kMovable), "movable object (at the end)"},
                   {swatch(kMovable, "stroke='" + std::string(kMoved) + "' stroke-width='3'"), "object the model lacked"},
                   {line_swatch(kPaths[0]), "base path executed"},
                   {line_swatch(kPaths[0], "stroke-dasharray='6'"), "cut short by an event"},
                   {"<circle cx='13' cy='7' r='6' fill='" + std::string(kMoved) + "'/>", "unexpected event"},
                   {"<circle cx='13' cy='7' r='6' fill='" + std::string(kTarget) + "'/>", "replan"},
                   {"<circle cx='13' cy='7' r='6' fill='" + std::string(kLocation) + "'/>", "branch / contemplated"}});
}

}  // namespace ctamp::viewer
