#include "ctamp/pddl/ast.hpp"

namespace ctamp::pddl {

namespace {
template <class T>
int find_by_name(const std::vector<T>& v, const std::string& n) {
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (v[i].name == n) return static_cast<int>(i);
  }
  return -1;
}
}  // namespace

int Domain::find_type(const std::string& n) const { return find_by_name(types, n); }
int Domain::find_predicate(const std::string& n) const { return find_by_name(predicates, n); }
int Domain::find_function(const std::string& n) const { return find_by_name(functions, n); }
int Domain::find_action(const std::string& n) const { return find_by_name(actions, n); }

bool Domain::is_subtype(int t, int ancestor) const {
  if (t == ancestor || ancestor == 0) return true;
  // Type graphs are tiny; a depth-bounded walk also survives cyclic declarations.
  std::vector<int> stack{t};
  std::vector<char> seen(types.size(), 0);
  while (!stack.empty()) {
    const int x = stack.back();
    stack.pop_back();
    if (x == ancestor) return true;
    if (x < 0 || x >= static_cast<int>(types.size()) || seen[x]) continue;
    seen[x] = 1;
    for (int p : types[x].parents) stack.push_back(p);
  }
  return false;
}

int Problem::find_object(const std::string& n) const { return find_by_name(objects, n); }

bool Problem::object_has_type(const Domain& d, int o, const std::vector<int>& types) const {
  for (int ot : objects[o].types) {
    for (int t : types) {
      if (d.is_subtype(ot, t)) return true;
    }
  }
  return false;
}

std::string to_string(const Domain& d, const Problem& p, const GroundAtom& a) {
  std::string s = "(" + d.predicates[a.predicate].name;
  for (int o : a.args) s += " " + p.objects[o].name;
  return s + ")";
}

}  // namespace ctamp::pddl
