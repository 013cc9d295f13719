#pragma once
// The symbolic problems the engine gives the task planner, built as PDDL
// ASTs against the domain (no text to write and parse back): objects by name
// and type, initial facts, static costs and a conjunctive goal. A name the
// domain does not declare (a predicate, a function, a type) is an
// std::invalid_argument naming the domain file, so that a domain of one's own
// without the engine's predicates is told what it lacks.
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "ctamp/pddl/ast.hpp"

namespace ctamp::tamp::detail {

class ProblemBuilder {
 public:
  ProblemBuilder(const pddl::Domain& domain, std::string name) : d_(domain) {
    p_.name = std::move(name);
    p_.domain_name = domain.name;
    p_.file = "<" + p_.name + ">";
    p_.objects = domain.constants;
    for (std::size_t i = 0; i < p_.objects.size(); ++i) ids_[p_.objects[i].name] = static_cast<int>(i);
    p_.goal.kind = pddl::Formula::Kind::kAnd;
    p_.minimize_total_cost = domain.total_cost_function >= 0;
  }

  // Declares an object (again, of the same type: no-op) of `type`; returns its id.
  int object(const std::string& name, const std::string& type) {
    const int t = d_.find_type(type);
    if (t < 0) throw missing("type", type);
    if (const auto it = ids_.find(name); it != ids_.end()) {
      if (p_.objects[static_cast<std::size_t>(it->second)].types != std::vector<int>{t}) {
        throw std::invalid_argument("the symbolic problem names '" + name + "' twice, with two types");
      }
      return it->second;
    }
    p_.objects.push_back({name, {t}, {}});
    return ids_[name] = static_cast<int>(p_.objects.size()) - 1;
  }

  void fact(const std::string& predicate, const std::vector<std::string>& args) {
    p_.init.push_back({predicate_index(predicate, args.size()), ids(args)});
  }

  void cost(const std::string& function, const std::vector<std::string>& args, double value) {
    p_.init_functions.push_back({index(d_.find_function(function), "function", function), ids(args), value});
  }

  void goal(const std::string& predicate, const std::vector<std::string>& args) {
    pddl::Formula f;
    f.kind = pddl::Formula::Kind::kAtom;
    f.atom.predicate = predicate_index(predicate, args.size());
    for (int o : ids(args)) f.atom.args.push_back(pddl::Term::object(o));
    p_.goal.children.push_back(std::move(f));
  }

  const pddl::Problem& problem() const { return p_; }

 private:
  std::invalid_argument missing(const char* what, const std::string& name) const {
    return std::invalid_argument(d_.file + ": the domain declares no " + what + " '" + name +
                                 "', which the engine's symbolic problems use");
  }
  int predicate_index(const std::string& name, std::size_t arity) const {
    const int i = index(d_.find_predicate(name), "predicate", name);
    if (d_.predicates[static_cast<std::size_t>(i)].params.size() != arity) {
      throw std::invalid_argument(d_.file + ": the domain's predicate '" + name + "' does not take " +
                                  std::to_string(arity) + " argument(s) as the engine's symbolic problems do");
    }
    return i;
  }
  int index(int i, const char* what, const std::string& name) const {
    if (i < 0) throw missing(what, name);
    return i;
  }
  std::vector<int> ids(const std::vector<std::string>& names) const {
    std::vector<int> out;
    for (const std::string& n : names) {
      const auto it = ids_.find(n);
      if (it == ids_.end()) throw std::logic_error("ProblemBuilder: object '" + n + "' used before it was declared");
      out.push_back(it->second);
    }
    return out;
  }

  const pddl::Domain& d_;
  pddl::Problem p_;
  std::unordered_map<std::string, int> ids_;
};

}  // namespace ctamp::tamp::detail
