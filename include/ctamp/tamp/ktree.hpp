#pragma once
/// The KTree of the paper (Castaman et al., Algorithm 2): a tree of plans
/// whose nodes are states and whose edges are actions. Plans that reach the
/// same state meet in one node (a node may have several parents), so the
/// search below it is shared. Generic over the state: the engine's states
/// hold facts, base pose, arm configuration, object poses and the held object;
/// a test's may hold a number. Header-only: it is small and every user's
/// state type instantiates it.

#include <limits>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace ctamp::tamp {

/// What became of an edge.
enum class EdgeStatus {
  kRefined,  ///< planned geometrically; `cost` is its effort
  kFailed,   ///< no refinement (see `why`)
  kPruned,   ///< not worth refining: cost so far plus its bound reached c*
};

/// Why a refinement or a search failed.
enum class FailureReason {
  kProven,    ///< no refinement exists (a proof: e.g. no path at all)
  kSampling,  ///< none was found among the samples tried
  kBudget,    ///< the work budget (attempts, time) ran out
};

/// One action of a plan as the tree holds it: the action schema's name and
/// its arguments (scene names).
struct TreeAction {
  std::string name;
  std::vector<std::string> args;
  std::string text() const {
    std::string s = "(" + name;
    for (const auto& a : args) s += " " + a;
    return s + ")";
  }
};

template <class State>
class KTree {
 public:
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  struct Edge {
    int from = -1, to = -1;  ///< `to` is -1 for a failed or pruned edge
    TreeAction action;
    double bound = 0.0;      ///< the admissible effort bound it was weighed with
    double cost = kInf;      ///< effort of the refinement (kRefined)
    EdgeStatus status = EdgeStatus::kFailed;
    std::string why;         ///< failure or prune reason
    int tag = -1;            ///< the refiner's handle on its refinement (Refinement::tag)
    bool replan = false;     ///< the refinement did something else first and ends short of the action: the plan on is asked for anew
    FailureReason reason = FailureReason::kProven;  ///< kFailed: of what kind
  };
  struct Node {
    State state;
    std::string key;             ///< identifies the state: equal keys are one node
    double cost = 0.0;           ///< the cheapest effort from its search's start found so far
    std::vector<int> in_edges;   ///< refined edges into it (several where plans meet)
    std::vector<int> out_edges;  ///< edges out of it, of any status
    int best_in = -1;            ///< the in-edge of `cost` (-1 at a start)
  };

  /// A node to start a search from (the start, or an observed state to
  /// replan from); a state the tree holds already is that node.
  int add_root(State s, std::string key) {
    if (const int known = find(key); known >= 0) return known;
    nodes_.push_back({std::move(s), key, 0.0, {}, {}, -1});
    by_key_[std::move(key)] = static_cast<int>(nodes_.size()) - 1;
    return static_cast<int>(nodes_.size()) - 1;
  }

  /// The child of `from` reached by a refined `action` of effort `cost`. A
  /// state with the key of an existing node joins it (one more parent).
  /// Returns the edge and the node; the node's cost is the caller's to set.
  std::pair<int, int> add_child(int from, State s, std::string key, TreeAction action, double bound, double cost,
                                int tag = -1, bool replan = false) {
    const int e = static_cast<int>(edges_.size());
    edges_.push_back({from, -1, std::move(action), bound, cost, EdgeStatus::kRefined, "", tag, replan, FailureReason::kProven});
    nodes_[static_cast<std::size_t>(from)].out_edges.push_back(e);
    int id = find(key);
    if (id < 0) {
      nodes_.push_back({std::move(s), key, kInf, {}, {}, -1});
      id = static_cast<int>(nodes_.size()) - 1;
      by_key_[std::move(key)] = id;
    }
    edges_[static_cast<std::size_t>(e)].to = id;
    nodes_[static_cast<std::size_t>(id)].in_edges.push_back(e);
    return {e, id};
  }

  /// Records that the cheapest way into `node` known is `edge`, at `cost` from its search's start.
  void set_best(int node, int edge, double cost) {
    nodes_[static_cast<std::size_t>(node)].best_in = edge;
    nodes_[static_cast<std::size_t>(node)].cost = cost;
  }

  /// An edge that was not refined (failed or pruned), kept for the record.
  int add_dead_edge(int from, TreeAction action, double bound, EdgeStatus status, std::string why,
                    FailureReason reason = FailureReason::kProven) {
    edges_.push_back({from, -1, std::move(action), bound, kInf, status, std::move(why), -1, false, reason});
    nodes_[static_cast<std::size_t>(from)].out_edges.push_back(static_cast<int>(edges_.size()) - 1);
    return static_cast<int>(edges_.size()) - 1;
  }

  /// The refined edges from a root to `node` along each node's cheapest way in.
  std::vector<int> path_to(int node) const {
    std::vector<int> out;
    for (int e = nodes_[static_cast<std::size_t>(node)].best_in; e >= 0;
         e = nodes_[static_cast<std::size_t>(edges_[static_cast<std::size_t>(e)].from)].best_in) {
      out.insert(out.begin(), e);
    }
    return out;
  }

  const Node& node(int id) const { return nodes_[static_cast<std::size_t>(id)]; }
  const Edge& edge(int id) const { return edges_[static_cast<std::size_t>(id)]; }
  int num_nodes() const { return static_cast<int>(nodes_.size()); }
  int num_edges() const { return static_cast<int>(edges_.size()); }
  /// The node with this key, or -1.
  int find(const std::string& key) const {
    const auto it = by_key_.find(key);
    return it == by_key_.end() ? -1 : it->second;
  }

 private:
  std::vector<Node> nodes_;
  std::vector<Edge> edges_;
  std::unordered_map<std::string, int> by_key_;
};

}  // namespace ctamp::tamp
