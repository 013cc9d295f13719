#include "ctamp/task/search.hpp"

#include "goal_agenda.hpp"
#include "landmarks.hpp"
#include "relaxed.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <queue>
#include <stdexcept>

namespace ctamp::task {

namespace {

using detail::compute_goal_agenda;
using detail::goal_literals;
using detail::Landmarks;

// ------------------------------------------------------------ state storage

// Packed states in one contiguous buffer with an open-addressing hash table:
// no allocation per node.
class StateRegistry {
 public:
  explicit StateRegistry(int num_facts) : words_(std::max(1, (num_facts + 63) / 64)) { table_.assign(1024, -1); }

  int size() const { return count_; }
  const std::uint64_t* get(int id) const { return data_.data() + static_cast<std::size_t>(id) * words_; }
  std::size_t bytes() const { return data_.capacity() * 8 + table_.capacity() * 4; }

  // Returns the id of `s`, inserting it if new.
  int insert(const std::uint64_t* s, bool& is_new) {
    if (static_cast<std::size_t>(count_) * 2 >= table_.size()) grow();
    const std::size_t mask = table_.size() - 1;
    std::size_t i = hash(s) & mask;
    while (table_[i] >= 0) {
      if (std::memcmp(get(table_[i]), s, static_cast<std::size_t>(words_) * 8) == 0) {
        is_new = false;
        return table_[i];
      }
      i = (i + 1) & mask;
    }
    data_.insert(data_.end(), s, s + words_);
    table_[i] = count_;
    is_new = true;
    return count_++;
  }
  // The id of `s`, or -1 when it is not stored.
  int find(const std::uint64_t* s) const {
    const std::size_t mask = table_.size() - 1;
    for (std::size_t i = hash(s) & mask; table_[i] >= 0; i = (i + 1) & mask) {
      if (std::memcmp(get(table_[i]), s, static_cast<std::size_t>(words_) * 8) == 0) return table_[i];
    }
    return -1;
  }

 private:
  std::size_t hash(const std::uint64_t* s) const {
    std::uint64_t h = 0xcbf29ce484222325ull;
    for (int i = 0; i < words_; ++i) {
      h ^= s[i] + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
      h *= 0xff51afd7ed558ccdull;
    }
    return static_cast<std::size_t>(h ^ (h >> 33));
  }
  void grow() {
    std::vector<int> t(table_.size() * 2, -1);
    const std::size_t mask = t.size() - 1;
    for (int id = 0; id < count_; ++id) {
      std::size_t i = hash(get(id)) & mask;
      while (t[i] >= 0) i = (i + 1) & mask;
      t[i] = id;
    }
    table_.swap(t);
  }

  int words_;
  int count_ = 0;
  std::vector<std::uint64_t> data_;
  std::vector<int> table_;
};


// Finds applicable operators by watching one precondition fact per operator:
// the one required by the fewest operators, which tends to be the most selective.
class SuccessorGenerator {
 public:
  explicit SuccessorGenerator(const GroundTask& t) : task_(t) {
    const int nf = t.num_facts();
    std::vector<int> uses(static_cast<std::size_t>(nf), 0);
    for (const Operator& op : t.operators()) {
      for (FactId f : op.pre_pos) ++uses[f];
    }
    std::vector<int> watch_of(static_cast<std::size_t>(t.num_operators()), -1);
    begin_.assign(static_cast<std::size_t>(nf) + 1, 0);
    for (OpId o = 0; o < t.num_operators(); ++o) {
      const Operator& op = t.op(o);
      int best = -1;
      for (FactId f : op.pre_pos) {
        if (best < 0 || uses[f] < uses[best]) best = f;
      }
      watch_of[o] = best;
      if (best < 0) {
        always_.push_back(o);
      } else {
        ++begin_[best + 1];
      }
    }
    for (int f = 0; f < nf; ++f) begin_[f + 1] += begin_[f];
    list_.resize(static_cast<std::size_t>(begin_[nf]));
    std::vector<int> fill(begin_.begin(), begin_.end() - 1);
    for (OpId o = 0; o < t.num_operators(); ++o) {
      if (watch_of[o] >= 0) list_[fill[watch_of[o]]++] = o;
    }
  }

  void applicable(const std::uint64_t* s, int words, std::vector<OpId>& out) const {
    out.clear();
    for (OpId o : always_) {
      if (task_.applicable(s, o)) out.push_back(o);
    }
    for (int w = 0; w < words; ++w) {
      for (std::uint64_t bits = s[w]; bits; bits &= bits - 1) {
        const int f = w * 64 + __builtin_ctzll(bits);
        for (int i = begin_[f]; i < begin_[f + 1]; ++i) {
          if (task_.applicable(s, list_[i])) out.push_back(list_[i]);
        }
      }
    }
  }

 private:
  const GroundTask& task_;
  std::vector<int> begin_, list_;
  std::vector<OpId> always_;
};

std::size_t peak_rss() {
  struct rusage ru {};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<std::size_t>(ru.ru_maxrss) * 1024;
}

// ------------------------------------------------------------ the engine

struct Node {
  int parent = -1;
  OpId op = -1;
  double g = 0.0;
  double h = -1.0;  // < 0: not evaluated
  bool closed = false;
};

class Searcher {
 public:
  Searcher(const GroundTask& t, const State& init, const Goal& goal, const SearchOptions& o)
      : task_(t), goal_(goal), opt_(o), gen_(t), words_(std::max(1, (t.num_facts() + 63) / 64)) {
    // Like FF and lama-first, the satisficing modes ignore costs by default
    // (unit-cost guidance finds a first plan far faster); the cost-aware modes use them.
    const bool has_costs = t.uses_action_costs() && !t.unit_cost();
    const bool cost_aware_algorithm = o.algorithm == SearchAlgorithm::kWAStar ||
                                      o.algorithm == SearchAlgorithm::kAnytime ||
                                      o.algorithm == SearchAlgorithm::kAStar;
    use_costs_ = o.cost_mode == SearchOptions::CostMode::kCosts ||
                 (o.cost_mode == SearchOptions::CostMode::kAuto && has_costs && cost_aware_algorithm);
    init_ = init;
    init_.words().resize(static_cast<std::size_t>(words_), 0);
    scratch_ = State(t.num_facts());
    scratch_.words().resize(static_cast<std::size_t>(words_), 0);
  }

  SearchResult run();
  NeighbourhoodResult improve_in_neighbourhood(const std::vector<OpId>& plan, std::size_t max_states);

 private:
  double op_cost(OpId o) const { return use_costs_ ? task_.op(o).cost : (task_.op(o).artificial ? 0.0 : 1.0); }
  double path_cost(const std::vector<OpId>& plan) const {
    double g = 0.0;
    for (OpId o : plan) g += op_cost(o);
    return g;
  }
  // The registry keeps at least one word per state, also for a task without facts.
  void successor(const std::uint64_t* s, OpId o) {
    task_.apply(s, o, child_);
    child_.words().resize(static_cast<std::size_t>(words_), 0);
  }
  bool out_of_memory() const { return opt_.max_memory_bytes && memory() > opt_.max_memory_bytes; }
  std::size_t memory() const { return reg_->bytes() + nodes_.capacity() * sizeof(Node) + extra_bytes_; }
  double evaluate(Heuristic& h, const std::uint64_t* s) { return evaluate(h, s, goal_); }
  double evaluate(Heuristic& h, const std::uint64_t* s, const Goal& g) {
    ++stats_.evaluations;
    scratch_.words().assign(s, s + words_);
    return h.evaluate(scratch_, g);
  }
  // A fresh search space; the previous one's storage is returned first (the
  // anytime rounds and the goal agenda's steps would otherwise keep the
  // largest space of any round allocated for the rest of the search).
  void reset_space() {
    reg_.reset();
    std::vector<Node>().swap(nodes_);
    std::vector<std::uint64_t>().swap(lm_bits_);
    extra_bytes_ = 0;
    reg_ = std::make_unique<StateRegistry>(task_.num_facts());
  }
  int intern(const State& s, bool& is_new) {
    const int id = reg_->insert(s.words().data(), is_new);
    if (is_new) nodes_.emplace_back();
    return id;
  }
  std::vector<OpId> trace(int id) const {
    std::vector<OpId> plan;
    for (int n = id; nodes_[n].parent >= 0; n = nodes_[n].parent) plan.push_back(nodes_[n].op);
    std::reverse(plan.begin(), plan.end());
    return plan;
  }
  bool limit(const char*& why) {
    if (opt_.termination.stop_requested()) {
      why = "stopped on request";
      return true;
    }
    if (opt_.termination.should_stop(stats_.expansions)) {
      why = opt_.termination.max_expansions() && stats_.expansions >= opt_.termination.max_expansions()
                ? "expansion limit reached"
                : "time limit reached";
      return true;
    }
    if (out_of_memory()) {
      why = "search memory limit reached";
      return true;
    }
    return false;
  }

  // kBudget: the round's own evaluation budget (round_budget_end_) ran out.
  enum class Outcome { kFound, kExhausted, kLimit, kBudget };
  // Best-first search with f = wg * g + wh * h; nodes with g >= bound are pruned.
  // lm: also alternate with landmark-count queues (lazy search only), as lama-first.
  Outcome best_first(Heuristic& h, double wg, double wh, bool preferred, bool lazy, double bound,
                     std::vector<OpId>& plan, bool& pruned, Landmarks* lm = nullptr);
  class BestFirst;  // one best_first call: its open lists and the steps of its loop
  class Anytime;    // the anytime schedule (run with SearchAlgorithm::kAnytime)
  // The result's statistics, and a solved plan without its artificial actions and with its cost.
  SearchResult& finish(SearchResult& r) const;
  // Landmarks for the greedy searches, built on first use (EHC often needs none); null when there are none.
  Landmarks* landmarks() {
    if (!opt_.landmarks) return nullptr;
    if (!landmarks_) landmarks_ = std::make_unique<Landmarks>(task_, init_.words().data(), goal_);
    return landmarks_->size() > 0 ? landmarks_.get() : nullptr;
  }
  // EHC from `start` to `goal`; `end` receives the state reached.
  Outcome ehc(Heuristic& h, const State& start, const Goal& goal, std::vector<OpId>& plan, State& end);
  // The breadth-first search of one EHC step, its storage kept across steps.
  struct Plateau {
    struct Node {
      int id;
      int parent;  // index into nodes
      OpId op;
      double h;
      int helpful_begin, helpful_end;  // its helpful actions, a range of `helpful`
    };
    std::vector<Node> nodes;
    std::vector<OpId> helpful;
    std::vector<std::uint32_t> seen;  // epoch per state id
    std::uint32_t epoch = 0;
    bool seen_now(int id) const { return static_cast<std::size_t>(id) < seen.size() && seen[id] == epoch; }
    void mark_seen(int id) {
      if (seen.size() <= static_cast<std::size_t>(id)) seen.resize(static_cast<std::size_t>(id) * 2 + 16, 0);
      seen[id] = epoch;
    }
    // Of the last node.
    void add_helpful(const std::vector<OpId>& ops) {
      nodes.back().helpful_begin = static_cast<int>(helpful.size());
      helpful.insert(helpful.end(), ops.begin(), ops.end());
      nodes.back().helpful_end = static_cast<int>(helpful.size());
    }
    std::size_t bytes() const { return helpful.capacity() * sizeof(OpId) + nodes.capacity() * sizeof(Node); }
  };
  // One EHC step from state `cur`: kFound with `found` the index in p.nodes of
  // a helpful-action descendant with h < cur_h.
  Outcome escape_plateau(Heuristic& h, const Goal& goal, int cur, double cur_h, Plateau& p, int& found);
  int expand_plateau_node(Heuristic& h, const Goal& goal, int n, double cur_h, Plateau& p, std::vector<int>& next);
  // FF's first phase: EHC over the goal agenda's growing goal sets.
  Outcome ehc_agenda(Heuristic& h, std::vector<OpId>& plan);
  // Greedy action elimination (after Nakhost & Mueller 2010): drops an action,
  // with the later ones that it alone made applicable, wherever the rest still
  // reaches the goal at a lower cost. Greedy plans carry such detours, and a
  // search round under the incumbent's bound rarely undoes them cheaply.
  void eliminate_actions(std::vector<OpId>& plan);
  // Plan neighbourhood graph search (after Nakhost & Mueller 2010): a
  // breadth-first search from every state of `plan` at once, up to `max_nodes`
  // states, then the cheapest plan within that neighbourhood (Dijkstra from
  // the initial state). It finds the cheaper variants a heuristic search under
  // the incumbent's bound misses: another vehicle for one leg, a shortcut
  // between two states of the plan. kFound: `out` costs less than `bound`;
  // kExhausted: the neighbourhood holds no cheaper plan, and `complete` tells
  // whether it was the whole reachable space (then none exists); kLimit: the
  // termination condition.
  Outcome neighbourhood(const std::vector<OpId>& plan, std::size_t max_nodes, double bound,
                        std::vector<OpId>& out, bool& complete);

  const GroundTask& task_;
  Goal goal_;
  SearchOptions opt_;
  SuccessorGenerator gen_;
  int words_;
  bool use_costs_ = false;
  State init_, scratch_, child_;
  std::unique_ptr<StateRegistry> reg_;
  std::vector<Node> nodes_;
  std::vector<std::uint64_t> lm_bits_;  // per node: the landmarks reached on its path
  bool lm_costs_ = false;               // landmark count weighted by cost + 1 (the anytime rounds)
  SearchStats stats_;
  const char* why_ = "";
  std::size_t peak_search_bytes_ = 0;
  std::size_t extra_bytes_ = 0;  // open lists and landmark bits of the running search
  // best_first stops with kBudget once stats_.evaluations reaches this (the anytime rounds).
  std::uint64_t round_budget_end_ = std::numeric_limits<std::uint64_t>::max();
  std::chrono::steady_clock::time_point run_start_;
  std::unique_ptr<Landmarks> landmarks_;
};

class Searcher::BestFirst {
 public:
  BestFirst(Searcher& s, Heuristic& h, double wg, double wh, bool preferred, bool lazy, double bound, Landmarks* lm)
      : s_(s), h_(h), wg_(wg), wh_(wh), preferred_(preferred), lazy_(lazy), bound_(bound), lm_(lm),
        lw_(lm ? lm->words() : 0),
        // Optimal settings test the goal on expansion; the others as early as possible.
        goal_on_expand_(lazy || (wg > 0 && wh <= 1.0)) {
    // Alternation order on equal priorities: preferred queues first (FD's alternation).
    order_ = {0};
    if (preferred) order_.insert(order_.begin(), 1);
    if (lm) {
      order_.push_back(2);
      if (preferred) order_.insert(order_.begin() + 1, 3);
    }
  }

  Outcome run(std::vector<OpId>& plan, bool& pruned);

 private:
  // 24 bytes: lazy search pushes every successor into up to four queues, so
  // the open lists can outweigh the states. An entry whose node was expanded
  // since (closed) is skipped; one whose node was reached again more cheaply
  // and reopened expands it with its current g, which is just as good.
  struct Entry {
    double f, h;
    std::uint32_t tie;  // FIFO among equals; wraps only after 2^32 pushes (~100 GB of entries)
    int id;
  };
  struct Cmp {
    bool operator()(const Entry& a, const Entry& b) const {
      if (a.f != b.f) return a.f > b.f;
      if (a.h != b.h) return a.h > b.h;
      return a.tie > b.tie;
    }
  };
  struct Queue : std::priority_queue<Entry, std::vector<Entry>, Cmp> {
    std::size_t bytes() const { return c.capacity() * sizeof(Entry); }
  };

  // The root into the open list; kFound when it is a goal, kExhausted when it is a dead end.
  std::optional<Outcome> start(std::vector<OpId>& plan);
  bool any_open() const {
    for (int q : order_) {
      if (!open_[q].empty()) return true;
    }
    return false;
  }
  // The next entry, from the queue of lowest priority.
  Entry pop() {
    int q = -1;
    for (int c : order_) {
      if (!open_[c].empty() && (q < 0 || priority_[c] < priority_[q])) q = c;
    }
    const Entry e = open_[q].top();
    open_[q].pop();
    ++priority_[q];
    return e;
  }
  bool evaluate_parent(int parent, double& parent_lm);
  bool expand(int parent, double parent_lm, std::vector<OpId>& plan, bool& pruned);
  bool generate(int parent, OpId o, double parent_lm, int& goal_id, bool& pruned);
  std::uint64_t* bits_of(int id) {
    return s_.lm_bits_.data() + static_cast<std::size_t>(id) * static_cast<std::size_t>(lw_);
  }
  void ensure_bits() {
    if (lm_ && s_.lm_bits_.size() < s_.nodes_.size() * static_cast<std::size_t>(lw_)) {
      s_.lm_bits_.resize(s_.nodes_.size() * static_cast<std::size_t>(lw_) * 2, 0);
    }
  }
  std::size_t open_bytes() const { return open_[0].bytes() + open_[1].bytes() + open_[2].bytes() + open_[3].bytes(); }

  Searcher& s_;
  Heuristic& h_;
  const double wg_, wh_;
  const bool preferred_, lazy_;
  const double bound_;
  Landmarks* const lm_;
  const int lw_;
  const bool goal_on_expand_;
  // 0: h, 1: h over preferred successors, 2: landmark count, 3: landmark count over preferred successors.
  Queue open_[4];
  int priority_[4] = {0, 0, 0, 0};
  std::vector<int> order_;
  std::uint32_t tie_ = 0;
  int root_ = -1;
  std::vector<OpId> root_helpful_;
  double best_h_ = kInfinity, best_lm_ = kInfinity;
  std::vector<OpId> ops_, helpful_;
  std::vector<char> is_helpful_;
  std::vector<std::uint64_t> parent_bits_;
  // The expanded node's g and h.
  double parent_g_ = 0.0, parent_h_ = 0.0;
};

Searcher::Outcome Searcher::best_first(Heuristic& h, double wg, double wh, bool preferred, bool lazy,
                                       double bound, std::vector<OpId>& plan, bool& pruned, Landmarks* lm) {
  reset_space();
  if (!lazy) lm = nullptr;  // the landmark queues are a lazy-search feature (as in LAMA)
  lm_bits_.clear();
  return BestFirst(*this, h, wg, wh, preferred, lazy, bound, lm).run(plan, pruned);
}

Searcher::Outcome Searcher::BestFirst::run(std::vector<OpId>& plan, bool& pruned) {
  if (const std::optional<Outcome> done = start(plan)) return *done;
  while (any_open()) {
    if (s_.limit(s_.why_)) return Outcome::kLimit;
    if (s_.stats_.evaluations >= s_.round_budget_end_) return Outcome::kBudget;
    const Entry e = pop();
    if (s_.nodes_[e.id].closed) continue;  // stale entry
    const int parent = e.id;
    helpful_.clear();
    double parent_lm = 0.0;
    if (!evaluate_parent(parent, parent_lm)) continue;
    if (goal_on_expand_ && s_.task_.satisfies(s_.reg_->get(parent), s_.goal_)) {
      plan = s_.trace(parent);
      return Outcome::kFound;
    }
    if (expand(parent, parent_lm, plan, pruned)) return Outcome::kFound;
  }
  return Outcome::kExhausted;
}

std::optional<Searcher::Outcome> Searcher::BestFirst::start(std::vector<OpId>& plan) {
  bool is_new = false;
  root_ = s_.intern(s_.init_, is_new);
  Node& root = s_.nodes_[root_];
  root.h = s_.evaluate(h_, s_.reg_->get(root_));
  root_helpful_ = h_.helpful();
  if (root.h == kInfinity) return Outcome::kExhausted;
  if (s_.task_.satisfies(s_.reg_->get(root_), s_.goal_)) {
    plan.clear();
    return Outcome::kFound;
  }
  if (lm_) {
    ensure_bits();
    lm_->initial(s_.reg_->get(root_), bits_of(root_));
    best_lm_ = lm_->value(s_.reg_->get(root_), bits_of(root_), s_.lm_costs_);
  }
  open_[0].push({wh_ * root.h, root.h, tie_++, root_});
  best_h_ = root.h;
  is_helpful_.assign(static_cast<std::size_t>(s_.task_.num_operators()), 0);
  parent_bits_.assign(static_cast<std::size_t>(lw_), 0);
  return std::nullopt;
}

// The helpful actions of `parent` (into helpful_) and its landmark value;
// false when lazy evaluation finds it a dead end (it is closed).
bool Searcher::BestFirst::evaluate_parent(int parent, double& parent_lm) {
  if (parent == root_) {
    helpful_ = root_helpful_;
    if (lm_) parent_lm = best_lm_;
    return true;
  }
  if (!(lazy_ || preferred_)) return true;
  // Lazy search evaluates on expansion; eager search re-evaluates only for
  // the preferred operators (relaxation heuristics are cheap to redo).
  const double hv = s_.evaluate(h_, s_.reg_->get(parent));
  if (lazy_) {
    s_.nodes_[parent].h = hv;
    if (hv == kInfinity) {
      s_.nodes_[parent].closed = true;
      return false;
    }
    bool progress = false;
    if (hv < best_h_) {
      best_h_ = hv;
      progress = true;
    }
    if (lm_) {
      parent_lm = lm_->value(s_.reg_->get(parent), bits_of(parent), s_.lm_costs_);
      if (parent_lm < best_lm_) {
        best_lm_ = parent_lm;
        progress = true;
      }
    }
    if (progress) {
      // progress: favour the preferred queues (FD's boost)
      priority_[1] -= 1000;
      priority_[3] -= 1000;
    }
  }
  helpful_ = h_.helpful();
  return true;
}

// Expands `parent`; true when a successor is a goal (eager search tests on generation): `plan` reaches it.
bool Searcher::BestFirst::expand(int parent, double parent_lm, std::vector<OpId>& plan, bool& pruned) {
  s_.nodes_[parent].closed = true;
  ++s_.stats_.expansions;
  parent_g_ = s_.nodes_[parent].g;
  parent_h_ = s_.nodes_[parent].h;
  if (lm_) std::copy(bits_of(parent), bits_of(parent) + lw_, parent_bits_.begin());
  if (preferred_) {
    for (OpId o : helpful_) is_helpful_[o] = 1;
  }
  s_.gen_.applicable(s_.reg_->get(parent), s_.words_, ops_);
  for (OpId o : ops_) {
    int goal_id = -1;
    if (generate(parent, o, parent_lm, goal_id, pruned)) {
      plan = s_.trace(goal_id);
      return true;
    }
  }
  for (OpId o : helpful_) is_helpful_[o] = 0;
  s_.extra_bytes_ = open_bytes() + s_.lm_bits_.capacity() * 8;
  s_.peak_search_bytes_ = std::max(s_.peak_search_bytes_, s_.memory());
  return false;
}

// The successor of `parent` by `o` into the open lists; true when it is a goal found on generation (`goal_id`).
bool Searcher::BestFirst::generate(int parent, OpId o, double parent_lm, int& goal_id, bool& pruned) {
  s_.successor(s_.reg_->get(parent), o);
  ++s_.stats_.generated;
  const double g = parent_g_ + s_.op_cost(o);
  if (g >= bound_) {
    pruned = true;
    return false;
  }
  bool is_new = false;
  const int id = s_.intern(s_.child_, is_new);
  Node& c = s_.nodes_[id];
  if (!is_new) {
    if (g >= c.g) return false;
    if (c.h == kInfinity) return false;
    if (c.closed && wg_ == 0.0) return false;  // GBFS: no reopening
    c.closed = false;
  }
  c.g = g;
  c.parent = parent;
  c.op = o;
  bool reaches_landmark = false;
  if (lm_) {
    ensure_bits();
    lm_->progress(parent_bits_.data(), s_.child_.words().data(), bits_of(id));
    reaches_landmark = !std::equal(parent_bits_.begin(), parent_bits_.end(), bits_of(id));
  }
  double ch = parent_h_;
  if (!lazy_) {
    if (c.h < 0) {
      c.h = s_.evaluate(h_, s_.reg_->get(id));
      if (c.h == kInfinity) return false;
      if (!goal_on_expand_ && s_.task_.satisfies(s_.reg_->get(id), s_.goal_)) {
        goal_id = id;
        return true;
      }
    }
    ch = c.h;
    if (ch < best_h_) {
      best_h_ = ch;
      priority_[1] -= 1000;
    }
  }
  const double f = wg_ * g + wh_ * ch;
  const bool pref = preferred_ && is_helpful_[o];
  open_[0].push({f, ch, tie_++, id});
  if (pref) open_[1].push({f, ch, tie_++, id});
  if (lm_) {
    const double fl = wg_ * g + wh_ * parent_lm;
    open_[2].push({fl, parent_lm, tie_++, id});
    // Preferred for the landmark queues: reaching a new landmark (LAMA's
    // landmark preferred operators), else the helpful actions.
    if (reaches_landmark || pref) open_[3].push({fl, parent_lm, tie_++, id});
  }
  return false;
}

constexpr std::size_t kMaxPlateauExpansions = 5000;

// Enforced hill-climbing: breadth-first search over helpful successors until a
// state with a strictly better heuristic value appears, then commit to it.
Searcher::Outcome Searcher::ehc(Heuristic& h, const State& start, const Goal& goal, std::vector<OpId>& plan,
                                State& end) {
  reset_space();
  bool is_new = false;
  int cur = intern(start, is_new);
  double cur_h = evaluate(h, reg_->get(cur), goal);
  if (cur_h == kInfinity) return Outcome::kExhausted;
  plan.clear();
  Plateau p;
  while (!task_.satisfies(reg_->get(cur), goal)) {
    int found = -1;
    const Outcome out = escape_plateau(h, goal, cur, cur_h, p, found);
    if (out != Outcome::kFound) return out;
    std::vector<OpId> seg;
    for (int i = found; p.nodes[i].parent >= 0; i = p.nodes[i].parent) seg.push_back(p.nodes[i].op);
    plan.insert(plan.end(), seg.rbegin(), seg.rend());
    cur = p.nodes[found].id;
    cur_h = p.nodes[found].h;
  }
  end.words().assign(reg_->get(cur), reg_->get(cur) + words_);
  return Outcome::kFound;
}

// One step of EHC: breadth-first over helpful successors from `cur`, depth by
// depth. FF expands a depth in the order its states were generated; with
// SearchOptions::ehc_layer_order the states of a depth are expanded lowest h
// first (ties in generation order). The improving state is found at the same
// depth as FF's, which keeps EHC's short steps, but among the children of the
// most promising states first: on plateaus that need several steps (a truck
// that must drive, load and drive back before h falls) the last depth is then
// mostly left unevaluated, and the state chosen is usually a better one.
Searcher::Outcome Searcher::escape_plateau(Heuristic& h, const Goal& goal, int cur, double cur_h, Plateau& p,
                                           int& found) {
  ++p.epoch;
  p.nodes.clear();
  p.helpful.clear();
  p.nodes.push_back({cur, -1, -1, cur_h, 0, 0});
  p.mark_seen(cur);
  evaluate(h, reg_->get(cur), goal);
  p.add_helpful(h.helpful());
  std::vector<int> layer = {0}, next;
  std::size_t expanded = 0;
  while (!layer.empty()) {
    if (opt_.ehc_layer_order) {
      std::stable_sort(layer.begin(), layer.end(), [&](int a, int b) { return p.nodes[a].h < p.nodes[b].h; });
    }
    next.clear();
    for (int n : layer) {
      if (limit(why_)) return Outcome::kLimit;
      // A huge plateau is where EHC wastes its time: hand over to the complete search.
      if (expanded++ >= kMaxPlateauExpansions) return Outcome::kExhausted;
      ++stats_.expansions;
      found = expand_plateau_node(h, goal, n, cur_h, p, next);
      if (found >= 0) {
        peak_search_bytes_ = std::max(peak_search_bytes_, memory() + p.bytes());
        return Outcome::kFound;
      }
      if (out_of_memory()) {
        why_ = "search memory limit reached";
        return Outcome::kLimit;
      }
    }
    layer.swap(next);
    peak_search_bytes_ = std::max(peak_search_bytes_, memory() + p.bytes());
  }
  return Outcome::kExhausted;
}

// Evaluates the unseen helpful successors of plateau node `n`, appending them
// to `next`; returns the first one better than `cur_h`, or -1.
int Searcher::expand_plateau_node(Heuristic& h, const Goal& goal, int n, double cur_h, Plateau& p,
                                  std::vector<int>& next) {
  bool is_new = false;
  const int sid = p.nodes[n].id;
  for (int k = p.nodes[n].helpful_begin; k < p.nodes[n].helpful_end; ++k) {
    const OpId o = p.helpful[static_cast<std::size_t>(k)];
    successor(reg_->get(sid), o);
    ++stats_.generated;
    const int id = intern(child_, is_new);
    if (p.seen_now(id)) continue;
    p.mark_seen(id);
    const double ch = evaluate(h, reg_->get(id), goal);
    if (ch == kInfinity) continue;
    p.nodes.push_back({id, n, o, ch, 0, 0});
    p.add_helpful(h.helpful());
    const int c = static_cast<int>(p.nodes.size()) - 1;
    if (ch < cur_h) return c;
    next.push_back(c);
  }
  return -1;
}

Searcher::Outcome Searcher::ehc_agenda(Heuristic& h, std::vector<OpId>& plan) {
  const std::vector<int> goals = goal_literals(goal_);
  const std::vector<std::vector<int>> agenda =
      opt_.goal_agenda ? compute_goal_agenda(task_, init_.words().data(), goals) : std::vector<std::vector<int>>{goals};
  stats_.agenda_entries = static_cast<int>(agenda.size());
  plan.clear();
  State cur = init_;
  Goal partial;
  std::vector<OpId> seg;
  for (std::size_t k = 0; k < agenda.size(); ++k) {
    for (int lit : agenda[k]) (lit >= 0 ? partial.pos : partial.neg).push_back(lit >= 0 ? lit : ~lit);
    // The last entry is the whole goal (its negative part too).
    const Goal& g = k + 1 == agenda.size() ? goal_ : partial;
    const Outcome out = ehc(h, cur, g, seg, cur);
    if (out != Outcome::kFound) return out;
    plan.insert(plan.end(), seg.begin(), seg.end());
  }
  return Outcome::kFound;
}

void Searcher::eliminate_actions(std::vector<OpId>& plan) {
  eliminate_redundant_actions(task_, init_, goal_, plan, use_costs_, &opt_.termination);
}

Searcher::Outcome Searcher::neighbourhood(const std::vector<OpId>& plan, std::size_t max_nodes, double bound,
                                          std::vector<OpId>& out, bool& complete) {
  reset_space();
  complete = false;
  bool is_new = false;
  intern(init_, is_new);
  State cur = init_;
  for (OpId o : plan) {
    successor(cur.words().data(), o);
    intern(child_, is_new);
    std::swap(cur, child_);
  }
  // Breadth-first: states get their ids in the order they are reached, so the
  // registry itself is the queue.
  std::vector<OpId> ops;
  int head = 0;
  for (; head < reg_->size() && static_cast<std::size_t>(reg_->size()) < max_nodes; ++head) {
    if (limit(why_)) return Outcome::kLimit;
    ++stats_.expansions;
    gen_.applicable(reg_->get(head), words_, ops);
    for (OpId o : ops) {
      successor(reg_->get(head), o);
      ++stats_.generated;
      intern(child_, is_new);
    }
    peak_search_bytes_ = std::max(peak_search_bytes_, memory());
  }
  complete = head == reg_->size();
  // Dijkstra over the edges between the states reached.
  for (Node& n : nodes_) n.g = kInfinity;
  using Entry = std::pair<double, int>;
  struct Queue : std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> {
    std::size_t bytes() const { return c.capacity() * sizeof(Entry); }
  } open;
  nodes_[0].g = 0.0;
  open.push({0.0, 0});
  while (!open.empty()) {
    const auto [g, id] = open.top();
    open.pop();
    if (nodes_[id].closed || g > nodes_[id].g) continue;
    extra_bytes_ = open.bytes();
    peak_search_bytes_ = std::max(peak_search_bytes_, memory());
    if (limit(why_)) {
      complete = false;
      return Outcome::kLimit;
    }
    // g < bound: only a strictly cheaper plan counts (the start itself, with a bound of 0, does not).
    if (g < bound && task_.satisfies(reg_->get(id), goal_)) {
      out = trace(id);
      return Outcome::kFound;
    }
    nodes_[id].closed = true;
    ++stats_.expansions;
    gen_.applicable(reg_->get(id), words_, ops);
    for (OpId o : ops) {
      successor(reg_->get(id), o);
      ++stats_.generated;
      const double cg = g + op_cost(o);
      if (cg >= bound) continue;
      const int c = reg_->find(child_.words().data());
      if (c < 0 || cg >= nodes_[c].g) continue;
      nodes_[c].g = cg;
      nodes_[c].parent = id;
      nodes_[c].op = o;
      open.push({cg, c});
    }
  }
  return Outcome::kExhausted;
}

NeighbourhoodResult Searcher::improve_in_neighbourhood(const std::vector<OpId>& plan, std::size_t max_states) {
  const auto t0 = std::chrono::steady_clock::now();
  NeighbourhoodResult r;
  State cur = init_;
  for (std::size_t k = 0; k < plan.size(); ++k) {
    if (plan[k] < 0 || plan[k] >= task_.num_operators() || !task_.applicable(cur.words().data(), plan[k])) {
      throw std::invalid_argument("plan_neighbourhood_search: action " + std::to_string(k + 1) +
                                  " is not an applicable operator");
    }
    successor(cur.words().data(), plan[k]);
    std::swap(cur, child_);
  }
  r.cost = path_cost(plan);
  if (!task_.satisfies(cur.words().data(), goal_)) {
    throw std::invalid_argument("plan_neighbourhood_search: the plan does not reach the goal");
  }
  r.plan = plan;
  std::vector<OpId> found;
  const Outcome o = neighbourhood(plan, max_states, r.cost, found, r.complete);
  r.stopped = o == Outcome::kLimit;
  r.states = static_cast<std::size_t>(reg_->size());
  if (o == Outcome::kFound) {
    r.improved = true;
    r.plan.swap(found);
    r.cost = path_cost(r.plan);
  }
  r.stats = stats_;
  r.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.stats.search_memory_bytes = peak_search_bytes_;
  r.stats.peak_rss_bytes = peak_rss();
  return r;
}

double plan_cost(const GroundTask& t, const std::vector<OpId>& plan) {
  double c = 0.0;
  for (OpId o : plan) c += t.op(o).artificial ? 0.0 : t.op(o).cost;
  return c;
}

SearchResult& Searcher::finish(SearchResult& r) const {
  r.stats = stats_;
  r.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - run_start_).count();
  r.stats.search_memory_bytes = std::max(peak_search_bytes_, reg_ ? memory() : 0);
  r.stats.peak_rss_bytes = peak_rss();
  if (r.status == SearchStatus::kSolved) {
    std::vector<OpId> clean;
    for (OpId o : r.plan) {
      if (!task_.op(o).artificial) clean.push_back(o);
    }
    r.plan.swap(clean);
    r.cost = plan_cost(task_, r.plan);
  }
  return r;
}

// LAMA's schedule (seq-sat-lama-2011), each iteration a fresh search:
//  1. a first plan from FF's mode with unit costs (as lama-first);
//  2. lazy greedy best-first search with unit costs, with and without the
//     landmark queues (the first is lama-first's search, whose plans are
//     often cheaper than EHC's); then the same guided by cost-aware h (cost + 1, so
//     that zero-cost actions are not free to the heuristic) and the
//     cost-weighted landmark count, with preferred operators;
//  3. lazy weighted A* with the same guidance, w = 5, 3, 2, 1 and then 1
//     again for as long as plans keep improving;
//  4. not LAMA's: on tasks with costs, eager weighted A* guided by h_add
//     with the costs, w = 5, 3, 2, 1 (below);
// 2, 3 and 4 take turns under evaluation budgets (below); 2 ends when its rounds are over.
// g counts the search's costs; states with g >= the incumbent's cost are
// pruned, so every plan found is strictly cheaper, and an exhausted
// weighted-A* round (which reopens) proves the incumbent optimal.
class Searcher::Anytime {
 public:
  Anytime(Searcher& s, Heuristic& h, HeuristicKind hk)
      : s_(s),
        h_unit_(make_heuristic(s.task_, hk, false, s.opt_.helpful_actions)),
        h_plus_one_(s.use_costs_ ? make_heuristic_cost_offset(s.task_, hk, 1.0, s.opt_.helpful_actions) : nullptr),
        h_round_(h_plus_one_ ? *h_plus_one_ : h) {}

  // kFound with the cheapest plan found, else how the first search ended; `message` says why it stopped.
  Outcome run(std::vector<OpId>& plan, bool& pruned, std::string& message) {
    first_plan(pruned);
    if (have_best_) improve();
    if (!have_best_) return last_;
    plan = best_;
    if (last_ == Outcome::kLimit) message = std::string("anytime search stopped: ") + s_.why_;
    return Outcome::kFound;
  }

 private:
  struct GreedyRound {
    bool unit, landmarks;
  };
  static constexpr double kWeights[] = {0.0, 5.0, 3.0, 2.0, 1.0};  // 0: greedy (f = h)
  static constexpr int kNumWeights = 5;

  bool improved(std::vector<OpId>& p);
  void first_plan(bool& pruned);
  void improve();
  void plan_greedy_rounds();
  void next_greedy();
  bool take_turn(int turn);
  bool search_neighbourhood();

  Searcher& s_;
  std::unique_ptr<Heuristic> h_unit_, h_plus_one_, h_eager_;
  Heuristic& h_round_;
  std::vector<OpId> best_;
  bool have_best_ = false;
  double best_g_ = kInfinity;
  Outcome last_ = Outcome::kExhausted;
  std::vector<GreedyRound> greedy_rounds_;
  std::vector<char> greedy_finished_;
  std::size_t greedy_round_ = 0;
  bool greedy_done_ = false;
  int wi_ = 1;  // index into kWeights of the next lazy weighted A* round
  int ei_ = 1;  // the same for the eager rounds
  // Budgets count evaluations, which is where the time goes: an eager
  // expansion evaluates every child, a lazy one only itself.
  std::uint64_t budget_ = 2000;
};

// `p`, with its redundant actions eliminated, as the incumbent if it is cheaper (it is then taken from `p`).
bool Searcher::Anytime::improved(std::vector<OpId>& p) {
  s_.eliminate_actions(p);
  const double g = s_.path_cost(p);
  if (have_best_ && !(g < best_g_)) return false;
  have_best_ = true;
  best_g_ = g;
  best_.swap(p);
  ++s_.stats_.plans_found;
  s_.stats_.improvements.push_back(
      {std::chrono::duration<double>(std::chrono::steady_clock::now() - s_.run_start_).count(),
       plan_cost(s_.task_, best_)});
  return true;
}

// Step 1: FF's mode with unit costs.
void Searcher::Anytime::first_plan(bool& pruned) {
  const bool saved = s_.use_costs_;
  s_.use_costs_ = false;
  std::vector<OpId> p;
  last_ = s_.ehc_agenda(*h_unit_, p);
  if (last_ == Outcome::kExhausted) {
    s_.stats_.ehc_failed = true;
    last_ = s_.best_first(*h_unit_, 0.0, 1.0, s_.opt_.helpful_actions, true, kInfinity, p, pruned, s_.landmarks());
  }
  s_.use_costs_ = saved;
  if (last_ == Outcome::kFound) improved(p);
}

// Sequences of rounds share the time: the greedy round, which
// matters when the first plan is far from cheap (it finds a cheaper
// plan quickly where weighted A* drowns in g), the lazy weighted A*
// rounds, which matter when the first plan is already decent (greedy
// search then wanders under the tight bound), and on tasks with costs
// the eager ones (below). They take turns with evaluation budgets
// doubling each cycle, a round cut off by its budget restarting under
// the current bound in the next cycle. None can starve the others:
// each gets an equal share of the evaluations (checked between
// expansions, so an eager one may overrun by one expansion's
// children), and the restarts cost a sequence at most as much again as
// its last, successful try.
void Searcher::Anytime::improve() {
  plan_greedy_rounds();
  // A third sequence on tasks with costs: eager weighted A* guided by
  // h_add with the costs, w = 5, 3, 2, 1. Eager search ranks each child by
  // its own h, where lazy search ranks it by its parent's; with costs that
  // finds the cheaper machine or vehicle where the lazy rounds follow the
  // unit-cost plan's shape (woodworking: 1290 against 1655 after 60 s).
  if (s_.use_costs_) h_eager_ = make_heuristic(s_.task_, HeuristicKind::kAdd, true, s_.opt_.helpful_actions);
  const int num_turns = h_eager_ ? 3 : 2;
  while (!(best_g_ <= 0.0) && last_ != Outcome::kLimit) {
    bool proven = false;
    for (int turn = 0; turn < num_turns && !proven && last_ != Outcome::kLimit && !(best_g_ <= 0.0); ++turn) {
      if (turn == 0 && greedy_done_) continue;
      proven = take_turn(turn);
    }
    if (!proven) proven = search_neighbourhood();
    if (proven) break;
    budget_ *= 2;
  }
  s_.round_budget_end_ = std::numeric_limits<std::uint64_t>::max();
  s_.lm_costs_ = false;
}

// Greedy rounds, each run once (as LAMA's): unit-cost search with the
// landmark queues (lama-first's search; only after an EHC plan, else it
// found the first plan) and without them (it wins on domains where the
// landmark count misleads, elevators);
// then cost + 1 guidance. A round cut by its budget hands the next cycle
// to the next unfinished round, so that none starves the others.
void Searcher::Anytime::plan_greedy_rounds() {
  if (s_.use_costs_) {
    if (!s_.stats_.ehc_failed) greedy_rounds_.push_back({true, true});
    if (s_.landmarks()) greedy_rounds_.push_back({true, false});
  }
  greedy_rounds_.push_back({false, true});
  greedy_finished_.assign(greedy_rounds_.size(), 0);
}

void Searcher::Anytime::next_greedy() {
  for (std::size_t k = 1; k <= greedy_rounds_.size(); ++k) {
    const std::size_t c = (greedy_round_ + k) % greedy_rounds_.size();
    if (!greedy_finished_[c]) {
      greedy_round_ = c;
      return;
    }
  }
  greedy_done_ = true;
}

// One turn of sequence `turn` (0: greedy, 1: lazy weighted A*, 2: eager
// weighted A*): its rounds until the turn's budget is spent. A round that
// finishes leaves the rest of its turn's budget to the next round of its
// sequence. Every round has a budget, also a lone weighted A* sequence once
// the greedy rounds are over: the neighbourhood search takes its turn after
// each cycle (a restart costs at most as much again). True: the incumbent is
// proven optimal.
bool Searcher::Anytime::take_turn(int turn) {
  const std::uint64_t turn_end = s_.stats_.evaluations + budget_;
  while (!(best_g_ <= 0.0)) {
    s_.round_budget_end_ = turn_end;
    std::vector<OpId> p;
    bool pr = false;
    const GreedyRound gr = turn == 0 ? greedy_rounds_[greedy_round_] : GreedyRound{false, true};
    s_.lm_costs_ = s_.use_costs_ && !gr.unit;
    Heuristic& hr = turn == 2 ? *h_eager_ : gr.unit ? *h_unit_ : h_round_;
    Landmarks* lmr = gr.landmarks ? s_.landmarks() : nullptr;
    int& w = turn == 2 ? ei_ : wi_;
    if (turn == 0) {
      last_ = s_.best_first(hr, 0.0, 1.0, s_.opt_.helpful_actions, true, best_g_, p, pr, lmr);
    } else {
      last_ = s_.best_first(hr, 1.0, kWeights[w], s_.opt_.helpful_actions, turn == 1, best_g_, p, pr, lmr);
    }
    if (last_ == Outcome::kBudget && turn == 0) next_greedy();
    if (last_ == Outcome::kLimit || last_ == Outcome::kBudget) return false;
    if (last_ == Outcome::kFound && !improved(p)) return true;  // cannot happen under the bound; guards against looping
    if (turn == 0) {
      // Greedy rounds do not reopen, so their exhaustion proves nothing.
      greedy_finished_[greedy_round_] = 1;
      next_greedy();
      if (greedy_done_ || s_.stats_.evaluations >= turn_end) return false;
      continue;
    }
    if (last_ == Outcome::kExhausted) return true;  // exhausted with reopening: no cheaper plan exists
    if (w + 1 < kNumWeights) ++w;
    if (s_.stats_.evaluations >= turn_end) return false;
  }
  return false;
}

// Plan neighbourhood graph search around the incumbent, its state
// limit growing with the budget; each plan it finds is searched
// around again under the same limit (Nakhost & Mueller's schedule).
// True: the incumbent is proven optimal.
bool Searcher::Anytime::search_neighbourhood() {
  // A breadth-first state costs a successor computation and a hash
  // lookup, a small fraction of an evaluation of a relaxation heuristic.
  constexpr std::size_t kNeighbourhoodStatesPerEvaluation = 4;
  bool proven = false;
  while (!proven && last_ != Outcome::kLimit && !(best_g_ <= 0.0)) {
    std::vector<OpId> p;
    bool complete = false;
    // A quarter of the memory limit (vectors grow by doubling), so
    // that the neighbourhood's own growth never ends the anytime
    // search, as reaching the limit would.
    std::size_t states = static_cast<std::size_t>(budget_) * kNeighbourhoodStatesPerEvaluation;
    if (s_.opt_.max_memory_bytes) {
      const std::size_t per_state = static_cast<std::size_t>(s_.words_) * 8 + sizeof(Node) + 8;
      states = std::min(states, s_.opt_.max_memory_bytes / 4 / per_state);
    }
    const Outcome o = s_.neighbourhood(best_, states, best_g_, p, complete);
    if (o == Outcome::kLimit) {
      last_ = o;
      break;
    }
    // The whole reachable space searched by Dijkstra: the cheapest plan is known.
    if (complete) proven = true;
    if (o != Outcome::kFound || !improved(p)) break;
  }
  return proven;
}

SearchResult Searcher::run() {
  run_start_ = std::chrono::steady_clock::now();
  SearchResult res;
  if (goal_.impossible) {
    res.status = SearchStatus::kUnsolvable;
    res.message = "the goal needs a fact that is false and static, or that no action can make true";
    return finish(res);
  }
  for (FactId f : goal_.pos) {
    if (f < 0 || f >= task_.num_facts()) throw std::invalid_argument("goal fact id out of range");
  }
  const bool admissible_needed = opt_.algorithm == SearchAlgorithm::kAStar;
  HeuristicKind hk = opt_.heuristic;
  auto h = make_heuristic(task_, hk, use_costs_, opt_.helpful_actions);
  // Relaxed reachability proves unsolvability cheaply, whatever the algorithm.
  {
    auto hmax = make_heuristic(task_, HeuristicKind::kMax, false, false);
    scratch_.words() = init_.words();
    stats_.initial_h = hmax->evaluate(scratch_, goal_);
    if (stats_.initial_h == kInfinity) {
      res.status = SearchStatus::kUnsolvable;
      res.message = "the goal is unreachable even in the delete relaxation";
      return finish(res);
    }
  }
  scratch_.words() = init_.words();
  stats_.initial_h = h->evaluate(scratch_, goal_);
  std::vector<OpId> plan;
  bool pruned = false;
  Outcome out = Outcome::kExhausted;
  switch (opt_.algorithm) {
    case SearchAlgorithm::kFF: {
      out = ehc_agenda(*h, plan);
      if (out == Outcome::kExhausted) {
        stats_.ehc_failed = true;
        out = best_first(*h, 0.0, 1.0, opt_.helpful_actions, true, kInfinity, plan, pruned, landmarks());
      }
      break;
    }
    case SearchAlgorithm::kGBFS:
      out = best_first(*h, 0.0, 1.0, opt_.helpful_actions, true, kInfinity, plan, pruned, landmarks());
      break;
    case SearchAlgorithm::kWAStar:
      out = best_first(*h, 1.0, opt_.weight, opt_.helpful_actions, false, kInfinity, plan, pruned);
      break;
    case SearchAlgorithm::kAStar:
      if (!h->admissible() && admissible_needed) {
        // Keep the user's choice but say so: A* with an inadmissible heuristic is not optimal.
        res.message = "note: heuristic is not admissible, the plan may not be optimal; ";
      }
      out = best_first(*h, 1.0, 1.0, false, false, kInfinity, plan, pruned);
      break;
    case SearchAlgorithm::kAnytime:
      out = Anytime(*this, *h, hk).run(plan, pruned, res.message);
      break;
  }
  switch (out) {
    case Outcome::kFound:
      res.status = SearchStatus::kSolved;
      res.plan = plan;
      break;
    case Outcome::kExhausted:
      res.status = pruned ? SearchStatus::kLimitReached : SearchStatus::kUnsolvable;
      res.message += pruned ? "search space exhausted under the cost bound"
                            : "search space exhausted: no plan exists";
      break;
    case Outcome::kLimit:
    case Outcome::kBudget:  // only the anytime rounds have budgets, and they end with a plan
      res.status = SearchStatus::kLimitReached;
      res.message += why_;
      break;
  }
  return finish(res);
}

// A start state and goal given with a grounded task: as many bits as it has facts, goal facts its own.
void check_view(const GroundTask& task, const State& init, const Goal& goal) {
  if (static_cast<int>(init.words().size()) * 64 < task.num_facts()) {
    throw std::invalid_argument("initial state has fewer bits than the task has facts");
  }
  for (FactId f : goal.pos) {
    if (f < 0 || f >= task.num_facts()) throw std::invalid_argument("goal fact id out of range");
  }
}

}  // namespace

double eliminate_redundant_actions(const GroundTask& task, const State& init, const Goal& goal,
                                   std::vector<OpId>& plan, bool use_costs, const Termination* stop) {
  auto cost = [&](OpId o) { return task.op(o).artificial ? 0.0 : use_costs ? task.op(o).cost : 1.0; };
  const auto words = static_cast<std::size_t>(std::max(1, (task.num_facts() + 63) / 64));
  State start = init;
  start.words().resize(words, 0);
  std::vector<State> before(plan.size() + 1, start);  // before[i]: the state action i applies to
  auto replay_from = [&](std::size_t i) {
    for (std::size_t k = i; k < plan.size(); ++k) {
      if (plan[k] < 0 || plan[k] >= task.num_operators()) {
        throw std::invalid_argument("eliminate_redundant_actions: action " + std::to_string(k + 1) +
                                    " has no operator id " + std::to_string(plan[k]));
      }
      if (!task.applicable(before[k].words().data(), plan[k])) {
        throw std::invalid_argument("eliminate_redundant_actions: action " + std::to_string(k + 1) + " (" +
                                    task.op(plan[k]).name + ") is not applicable");
      }
      task.apply(before[k].words().data(), plan[k], before[k + 1]);
      before[k + 1].words().resize(words, 0);
    }
  };
  replay_from(0);
  if (!task.satisfies(before.back().words().data(), goal)) {
    throw std::invalid_argument("eliminate_redundant_actions: the plan does not reach the goal");
  }
  State cur = start, next = start;
  std::vector<char> keep, best_keep;
  double total = 0.0;
  // The cost saved by dropping action i and the later ones left inapplicable
  // (which `keep` marks), or 0 when the rest no longer reaches the goal.
  auto saving = [&](std::size_t i) {
    keep.assign(plan.size(), 1);
    keep[i] = 0;
    double saved = cost(plan[i]);
    cur = before[i];
    for (std::size_t k = i + 1; k < plan.size(); ++k) {
      if (!task.applicable(cur.words().data(), plan[k])) {
        keep[k] = 0;
        saved += cost(plan[k]);
        continue;
      }
      task.apply(cur.words().data(), plan[k], next);
      next.words().resize(words, 0);
      std::swap(cur, next);
    }
    return task.satisfies(cur.words().data(), goal) ? saved : 0.0;
  };
  // Each round drops the set that saves the most, as Nakhost and Mueller do:
  // the first drop found may be a cheap detour that keeps a dear one.
  for (;;) {
    double best = 0.0;
    std::size_t best_i = 0;
    for (std::size_t i = 0; i < plan.size(); ++i) {
      if (stop && stop->should_stop()) return total;
      const double saved = saving(i);
      if (saved > best) best = saved, best_i = i, best_keep = keep;
    }
    if (!(best > 0.0)) break;
    std::vector<OpId> shorter;
    for (std::size_t k = 0; k < plan.size(); ++k) {
      if (best_keep[k]) shorter.push_back(plan[k]);
    }
    plan.swap(shorter);
    before.resize(plan.size() + 1);
    replay_from(best_i);
    total += best;
  }
  return total;
}

SearchResult search(const GroundTask& task, const State& init, const Goal& goal, const SearchOptions& options) {
  if (static_cast<int>(init.words().size()) * 64 < task.num_facts()) {
    throw std::invalid_argument("initial state has fewer bits than the task has facts");
  }
  Searcher s(task, init, goal, options);
  return s.run();
}

NeighbourhoodResult plan_neighbourhood_search(const GroundTask& task, const State& init, const Goal& goal,
                                              const std::vector<OpId>& plan, std::size_t max_states,
                                              const SearchOptions& options) {
  check_view(task, init, goal);
  SearchOptions o = options;
  o.algorithm = SearchAlgorithm::kAnytime;
  Searcher s(task, init, goal, o);
  return s.improve_in_neighbourhood(plan, max_states);
}

SearchResult search(const GroundTask& task, const SearchOptions& options) {
  return search(task, task.initial_state(), task.goal(), options);
}

std::vector<std::vector<FactId>> goal_agenda(const GroundTask& task, const State& init, const Goal& goal) {
  std::vector<std::vector<FactId>> out;
  for (const std::vector<int>& entry : agenda_literals(task, init, goal)) {
    out.emplace_back();
    for (int lit : entry) {
      if (lit >= 0) out.back().push_back(lit);
    }
    if (out.back().empty()) out.pop_back();
  }
  return out;
}

std::vector<std::vector<int>> agenda_literals(const GroundTask& task, const State& init, const Goal& goal) {
  check_view(task, init, goal);
  return compute_goal_agenda(task, init.words().data(), goal_literals(goal));
}

SearchAlgorithm parse_search_algorithm(const std::string& s) {
  if (s == "ff") return SearchAlgorithm::kFF;
  if (s == "gbfs") return SearchAlgorithm::kGBFS;
  if (s == "wastar") return SearchAlgorithm::kWAStar;
  if (s == "anytime") return SearchAlgorithm::kAnytime;
  if (s == "astar") return SearchAlgorithm::kAStar;
  throw std::invalid_argument("unknown search '" + s + "' (expected ff, gbfs, wastar, anytime or astar)");
}

HeuristicKind parse_heuristic(const std::string& s) {
  if (s == "ff") return HeuristicKind::kFF;
  if (s == "add") return HeuristicKind::kAdd;
  if (s == "max") return HeuristicKind::kMax;
  if (s == "lmcut") return HeuristicKind::kLmCut;
  if (s == "blind") return HeuristicKind::kBlind;
  throw std::invalid_argument("unknown heuristic '" + s + "' (expected ff, add, max, lmcut or blind)");
}

std::string to_string(SearchStatus s) {
  switch (s) {
    case SearchStatus::kSolved: return "solved";
    case SearchStatus::kUnsolvable: return "unsolvable";
    case SearchStatus::kLimitReached: return "limit reached";
  }
  return "?";
}

std::string format_plan(const GroundTask& task, const std::vector<OpId>& plan) {
  std::string out;
  for (OpId o : plan) {
    if (task.op(o).artificial) continue;
    out += task.op(o).name;
    out += '\n';
  }
  return out;
}

}  // namespace ctamp::task
