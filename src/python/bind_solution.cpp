// ctamp.Solution and what it holds: actions with numpy paths, the final
// state, failures, statistics.
#include "bindings.hpp"

#include "ctamp/tamp/solver.hpp"

namespace ctamp::python {

void bind_solution(py::module_& m) {
  py::class_<tamp::SolvedAction>(m, "Action")
      .def_readonly("name", &tamp::SolvedAction::name)
      .def_readonly("args", &tamp::SolvedAction::args)
      .def_readonly("duration", &tamp::SolvedAction::duration, "s")
      .def_readonly("effort", &tamp::SolvedAction::effort)
      .def_readonly("object", &tamp::SolvedAction::object)
      .def_readonly("slide", &tamp::SolvedAction::slide)
      .def_property_readonly("path", [](const tamp::SolvedAction& a) { return rows(a.path); },
                             "full configurations, one row each (joint_names)")
      .def_property_readonly("times", [](const tamp::SolvedAction& a) { return a.trajectory.times(); },
                             "s from the action's start, one per row of path (empty when untimed)")
      .def_property_readonly("object_pose", [](const tamp::SolvedAction& a) { return pose4(a.object_pose); },
                             "place: x, y, z (m), yaw (rad)")
      .def("__repr__", [](const tamp::SolvedAction& a) {
        std::string s = "Action(" + a.name;
        for (const auto& x : a.args) s += " " + x;
        return s + ", " + std::to_string(a.duration) + " s)";
      });
  py::class_<tamp::FinalState>(m, "FinalState")
      .def_property_readonly("base", [](const tamp::FinalState& f) { return std::vector<double>{f.x, f.y, f.yaw}; })
      .def_readonly("objects", &tamp::FinalState::objects, "name -> [x, y, z, yaw]")
      .def_readonly("held", &tamp::FinalState::held)
      .def_readonly("q", &tamp::FinalState::q)
      .def_readonly("facts", &tamp::FinalState::facts);
  py::class_<tamp::StepFailure>(m, "StepFailure")
      .def_readonly("step", &tamp::StepFailure::step)
      .def_readonly("why", &tamp::StepFailure::why)
      .def_readonly("kind", &tamp::StepFailure::kind)
      .def("__repr__", [](const tamp::StepFailure& f) { return "StepFailure(" + f.step + ", " + f.kind + ": " + f.why + ")"; });
  py::class_<tamp::KTreeNode>(m, "KTreeNode")
      .def_readonly("id", &tamp::KTreeNode::id)
      .def_readonly("label", &tamp::KTreeNode::label, "the state, in words")
      .def_readonly("cost", &tamp::KTreeNode::cost, "effort so far")
      .def_readonly("parents", &tamp::KTreeNode::parents, "ids; several where plans meet")
      .def_readonly("edge", &tamp::KTreeNode::edge, "the action leading here from the first parent")
      .def_readonly("on_solution", &tamp::KTreeNode::on_solution)
      .def("__repr__", [](const tamp::KTreeNode& n) {
        return "KTreeNode(" + std::to_string(n.id) + ", " + n.label + (n.on_solution ? ", on the solution" : "") + ")";
      });
  py::class_<tamp::Solution>(m, "Solution")
      .def_property_readonly("status", [](const tamp::Solution& s) { return tamp::to_string(s.status); })
      .def_property_readonly("solved", [](const tamp::Solution& s) { return s.status == tamp::Status::kSolved; })
      .def_property_readonly("total_effort", [](const tamp::Solution& s) -> py::object {
        return s.status == tamp::Status::kSolved ? py::cast(s.total_effort) : py::none();
      })
      .def_readonly("actions", &tamp::Solution::actions)
      .def_readonly("moved_objects", &tamp::Solution::moved_objects)
      .def_readonly("message", &tamp::Solution::message)
      .def_readonly("final_state", &tamp::Solution::final_state)
      .def_readonly("failures", &tamp::Solution::failures)
      .def_readonly("ktree", &tamp::Solution::ktree, "the KTree's nodes, as exported (ids are indices)")
      .def_property_readonly("stats", [](const tamp::Solution& s) {
        py::dict d;
        d["task_planner_calls"] = s.stats.task_planner_calls;
        d["motion_queries"] = s.stats.motion_queries;
        d["collision_checks"] = s.stats.collision_checks;
        d["ktree_nodes"] = s.stats.ktree_nodes;
        d["branches_pruned"] = s.stats.branches_pruned;
        d["reused_edges"] = s.stats.reused_edges;
        d["cached_queries"] = s.stats.cached_queries;
        d["task_groundings"] = s.stats.task_groundings;
        d["refinements"] = s.stats.refinements;
        d["reswept_motions"] = s.stats.reswept_motions;
        d["total_seconds"] = s.stats.total_seconds;
        return d;
      })
      .def("__repr__", [](const tamp::Solution& s) {
        return "Solution(" + tamp::to_string(s.status) + ", effort " +
               (s.status == tamp::Status::kSolved ? std::to_string(s.total_effort) : std::string("-")) + ", " +
               std::to_string(s.actions.size()) + " actions)";
      });
}


}  // namespace ctamp::python
