// A refined plan checked against a world: the executor's look-ahead and the
// reuse of KTree edges in a replan (tamp/plan_check.hpp).
#include "ctamp/tamp/plan_check.hpp"

#include <cmath>
#include <memory>

namespace ctamp::tamp {

namespace {

double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }
bool is_motion(const SolvedAction& a) { return a.name == "move-base" || a.name == "move-arm" || a.slide; }

// What a motion may touch: the object of the next pick, the one just placed,
// the one it slides, and whatever the hand touches where it starts (a
// retreat after a drop or a missed grasp), as the planner allowed.
std::vector<std::string> allowed_contacts(const std::vector<SolvedAction>& a, std::size_t i, const motion::RobotMotion& rm,
                                          const std::vector<geometry::Isometry>& start_links) {
  std::vector<std::string> out;
  if (i + 1 < a.size() && a[i + 1].name == "pick") out.push_back(a[i + 1].object);
  if (i > 0 && a[i - 1].name == "place") out.push_back(a[i - 1].object);
  if (a[i].slide) out.push_back(a[i].object);
  for (const auto& t : rm.world().touching_movables(start_links)) out.push_back(t);
  return out;
}

}  // namespace

bool within_grasp(const geometry::Isometry& tool, const geometry::Shape& shape, const geometry::Isometry& pose,
                  double margin) {
  const Eigen::Vector3d p = pose.inverse() * tool.translation();
  const Eigen::Vector3d h = shape.half_extents();
  if (shape.type == geometry::Shape::Type::kCylinder) {
    return p.head<2>().norm() <= h.x() + margin && std::fabs(p.z()) <= h.z() + margin;
  }
  return (p.cwiseAbs() - h).maxCoeff() <= margin;
}

std::vector<Eigen::VectorXd> densify(const Eigen::VectorXd& a, const Eigen::VectorXd& b, double step) {
  Eigen::VectorXd d = b - a;
  d[2] = wrap(d[2]);
  double biggest = d.head<2>().norm();
  for (int i = 2; i < d.size(); ++i) biggest = std::max(biggest, std::fabs(d[i]));
  const int n = std::max(1, static_cast<int>(std::ceil(biggest / step)));
  std::vector<Eigen::VectorXd> out;
  for (int k = 1; k <= n; ++k) {
    Eigen::VectorXd q = a + d * (static_cast<double>(k) / n);
    q[2] = wrap(q[2]);
    out.push_back(q);
  }
  return out;
}

std::string plan_conflict(const io::LoadedScene& ls, motion::RobotMotion& rm, std::string held, Eigen::VectorXd q,
                          const std::vector<SolvedAction>& a, const PlanCheck& check) {
  robot::KinematicsData data = ls.model->make_data();
  return replay_plan(ls, rm, std::move(held), std::move(q), a, check,
                     [&](std::size_t i, const motion::RobotMotion& m, Eigen::VectorXd& at) -> std::string {
                       const SolvedAction& act = a[i];
                       for (std::size_t k = i == check.begin ? check.next_waypoint : 1; k < act.path.size(); ++k) {
                         for (const auto& p : densify(at, act.path[k], check.step)) {
                           if (m.valid(p, geometry::CheckMode::kAll, false)) continue;
                           robot::forward_kinematics(*ls.model, p, data);
                           const auto hit = m.world().touching_movables(data.link_poses);
                           const std::string who = hit.empty() ? "a static obstacle" : hit.front();
                           return "action " + std::to_string(i) + " (" + act.name + ") would collide with " + who;
                         }
                         at = act.path[k];
                       }
                       return "";
                     });
}

std::string replay_plan(const io::LoadedScene& ls, motion::RobotMotion& rm, std::string held, Eigen::VectorXd q,
                        const std::vector<SolvedAction>& a, const PlanCheck& check, const MotionVisit& visit) {
  robot::KinematicsData data = ls.model->make_data();
  auto fk = [&](const Eigen::VectorXd& c) -> const std::vector<geometry::Isometry>& {
    robot::forward_kinematics(*ls.model, c, data);
    return data.link_poses;
  };
  const std::vector<int> touch = robot::touch_links(*ls.model, ls.groups);
  for (std::size_t i = check.begin; i < check.end && i < a.size(); ++i) {
    const SolvedAction& act = a[i];
    if (is_motion(act)) {
      const std::vector<std::string> ignore =
          act.path.empty() ? std::vector<std::string>{} : allowed_contacts(a, i, rm, fk(i == check.begin ? q : act.path.front()));
      std::unique_ptr<motion::RobotMotion> without;
      const motion::RobotMotion* m = &rm;
      for (const auto& name : ignore) {
        if (!rm.world().has_object(name) || name == held) continue;
        // A copy: the scene's limits and bounds stay (the sweep plans and times in it).
        if (!without) without = std::make_unique<motion::RobotMotion>(rm);
        if (without->world().has_object(name)) without->world().remove_object(name);
      }
      if (without) m = without.get();
      if (std::string why = visit(i, *m, q); !why.empty()) return why;
      if (act.slide && rm.world().has_object(act.object)) rm.world().set_pose(act.object, act.object_pose);
    } else if (act.name == "pick") {
      if (!held.empty()) return "the gripper holds " + held + " at the pick of " + act.object;
      const io::SceneObject* o = ls.scene.find_object(act.object);
      if (!o || !rm.world().has_object(act.object)) return act.object + " is not in the world model";
      // Where the check has it: a place earlier in the plan moved it there.
      if (!within_grasp(fk(q)[static_cast<std::size_t>(ls.groups.tool_link)], o->shape, rm.world().pose(act.object)))
        return "action " + std::to_string(i) + " (pick): " + act.object + " is not where its pick expects it";
      rm.world().attach(act.object, ls.groups.tool_link, fk(q), touch);
      held = act.object;
    } else if (act.name == "place") {
      if (held.empty()) return "nothing to place at action " + std::to_string(i);
      rm.world().detach(held, fk(q));
      held.clear();
    }
  }
  return "";
}

}  // namespace ctamp::tamp
