// FF's goal agenda: orderings between the goals and their grouping into the
// agenda's entries (goal_agenda.hpp).
#include "goal_agenda.hpp"

#include <algorithm>

namespace ctamp::task::detail {

std::vector<int> goal_literals(const Goal& g) {
  std::vector<int> lits(g.pos.begin(), g.pos.end());
  for (FactId f : g.neg) lits.push_back(~f);
  return lits;
}

namespace {

// Goals are literals: f for a positive goal, ~f (negative) for (not f), whose
// achievers are f's deleters and whose destroyers are f's adders (as FF's
// agenda sees the NOT- facts it compiles negative goals into).
// The ground task's effects, each conditional effect one of them, with the
// facts they add, delete and need (CSR), and which of them are unusable after
// the goal under test.
class GoalOrderings {
 public:
  GoalOrderings(const GroundTask& t, const std::uint64_t* init) : t_(t), init_(init) {
    for (OpId o = 0; o < t.num_operators(); ++o) {
      effs_.push_back({o, -1});
      for (int c = 0; c < static_cast<int>(t.op(o).cond.size()); ++c) effs_.push_back({o, c});
    }
    index_facts();
    unusable_.assign(effs_.size(), 0);
    del_count_.assign(static_cast<std::size_t>(t.num_facts()), 0);
    last_.assign(static_cast<std::size_t>(t.num_facts()), 0);
  }

  // before[j] bit i (rows of `words` words): goal j is ordered before goal i.
  std::vector<std::uint64_t> orderings(const std::vector<int>& goals, int words) {
    const int n = static_cast<int>(goals.size());
    std::vector<std::uint64_t> before(static_cast<std::size_t>(n) * words, 0);
    for (int i = 0; i < n; ++i) {
      mark_unusable_after(goals[i]);
      for (int j = 0; j < n; ++j) {
        if (j != i && !possibly_achievable(goals[j])) {
          before[static_cast<std::size_t>(j) * words + (i >> 6)] |= std::uint64_t{1} << (i & 63);
        }
      }
      for (int k : touched_) unusable_[static_cast<std::size_t>(k)] = 0;
    }
    return before;
  }

 private:
  struct Eff {
    OpId op;
    int cond;  // -1: the unconditional effect
  };
  template <class F>
  void pre_of_eff(const Eff& e, F&& f) const {
    for (FactId p : t_.op(e.op).pre_pos) f(p);
    if (e.cond >= 0) {
      for (FactId p : t_.op(e.op).cond[static_cast<std::size_t>(e.cond)].pre_pos) f(p);
    }
  }
  template <class F>
  void del_of_eff(const Eff& e, F&& f) const {
    for (FactId d : t_.op(e.op).del) f(d);
    if (e.cond >= 0) {
      for (FactId d : t_.op(e.op).cond[static_cast<std::size_t>(e.cond)].del) f(d);
    }
  }
  const std::vector<FactId>& add_of_eff(const Eff& e) const {
    return e.cond < 0 ? t_.op(e.op).add : t_.op(e.op).cond[static_cast<std::size_t>(e.cond)].add;
  }

  // fact -> effects adding it, deleting it, needing it (CSR).
  void index_facts() {
    const int nf = t_.num_facts();
    const int ne = static_cast<int>(effs_.size());
    ach_b_.assign(static_cast<std::size_t>(nf) + 1, 0);
    del_b_ = ach_b_;
    pre_b_ = ach_b_;
    for (const Eff& e : effs_) {
      for (FactId a : add_of_eff(e)) ++ach_b_[a + 1];
      del_of_eff(e, [&](FactId d) { ++del_b_[d + 1]; });
      pre_of_eff(e, [&](FactId p) { ++pre_b_[p + 1]; });
    }
    for (int f = 0; f < nf; ++f) {
      ach_b_[f + 1] += ach_b_[f];
      del_b_[f + 1] += del_b_[f];
      pre_b_[f + 1] += pre_b_[f];
    }
    ach_.resize(static_cast<std::size_t>(ach_b_[nf]));
    dels_.resize(static_cast<std::size_t>(del_b_[nf]));
    pres_.resize(static_cast<std::size_t>(pre_b_[nf]));
    std::vector<int> fa(ach_b_.begin(), ach_b_.end() - 1), fd(del_b_.begin(), del_b_.end() - 1),
        fp(pre_b_.begin(), pre_b_.end() - 1);
    for (int k = 0; k < ne; ++k) {
      for (FactId a : add_of_eff(effs_[k])) ach_[fa[a]++] = k;
      del_of_eff(effs_[k], [&](FactId d) { dels_[fd[d]++] = k; });
      pre_of_eff(effs_[k], [&](FactId p) { pres_[fp[p]++] = k; });
    }
  }

  // The effects achieving literal `lit`, list[b, e).
  const std::vector<int>& achievers(int lit, int& b, int& e) const {
    const FactId f = lit >= 0 ? lit : ~lit;
    b = lit >= 0 ? ach_b_[f] : del_b_[f];
    e = lit >= 0 ? ach_b_[f + 1] : del_b_[f + 1];
    return lit >= 0 ? ach_ : dels_;
  }
  const std::vector<int>& destroyers(int lit, int& b, int& e) const { return achievers(~lit, b, e); }

  // Marks (in touched_) the effects unusable once goal `a` holds: those
  // destroying it and those needing a fact of its false set.
  void mark_unusable_after(int a) {
    int ab = 0, ae = 0, db = 0, de = 0;
    const std::vector<int>& a_ach = achievers(a, ab, ae);
    const std::vector<int>& a_del = destroyers(a, db, de);
    const int adders = ae - ab;
    // The false set of A.
    counted_.clear();
    for (int k = ab; k < ae; ++k) {
      ++stamp_;
      del_of_eff(effs_[a_ach[k]], [&](FactId d) {
        if (last_[d] == stamp_) return;  // deleted twice by one effect: count it once
        last_[d] = stamp_;
        if (del_count_[d]++ == 0) counted_.push_back(d);
      });
    }
    touched_.clear();
    auto mark = [&](int k) {
      if (!unusable_[static_cast<std::size_t>(k)]) unusable_[static_cast<std::size_t>(k)] = 1, touched_.push_back(k);
    };
    for (int k = db; k < de; ++k) mark(a_del[k]);
    for (FactId d : counted_) {
      if (adders > 0 && del_count_[d] == adders) {
        for (int k = pre_b_[d]; k < pre_b_[d + 1]; ++k) mark(pres_[k]);
      }
      del_count_[d] = 0;
    }
  }

  // A fact is achievable after A if a usable effect adds it, or if it holds
  // initially and nothing deletes it (a fluent only the start state sets).
  bool fact_ok(FactId p) const {
    if (ach_b_[p] == ach_b_[p + 1] && del_b_[p] == del_b_[p + 1]) return (init_[p >> 6] >> (p & 63)) & 1u;
    for (int i = ach_b_[p]; i < ach_b_[p + 1]; ++i) {
      if (!unusable_[static_cast<std::size_t>(ach_[i])]) return true;
    }
    return false;
  }
  // Some usable achiever of `lit` has every precondition achievable.
  bool possibly_achievable(int lit) const {
    int b = 0, e = 0;
    const std::vector<int>& list = achievers(lit, b, e);
    for (int i = b; i < e; ++i) {
      const int k = list[i];
      if (unusable_[static_cast<std::size_t>(k)]) continue;
      bool ok = true;
      pre_of_eff(effs_[k], [&](FactId p) { ok = ok && fact_ok(p); });
      if (ok) return true;
    }
    return false;
  }

  const GroundTask& t_;
  const std::uint64_t* init_;
  std::vector<Eff> effs_;
  std::vector<int> ach_b_, del_b_, pre_b_, ach_, dels_, pres_;
  std::vector<char> unusable_;
  std::vector<int> touched_, del_count_, counted_, last_;
  int stamp_ = 0;
};

// Transitive closure of the orderings (Warshall on bit rows).
void close_transitively(std::vector<std::uint64_t>& before, int n, int words) {
  auto bit = [&](int j, int i) -> bool { return (before[static_cast<std::size_t>(j) * words + (i >> 6)] >> (i & 63)) & 1u; };
  for (int k = 0; k < n; ++k) {
    for (int i = 0; i < n; ++i) {
      if (i != k && bit(i, k)) {
        for (int w = 0; w < words; ++w) before[static_cast<std::size_t>(i) * words + w] |= before[static_cast<std::size_t>(k) * words + w];
      }
    }
  }
}

// The entries: goals grouped by degree (ordered before minus ordered after), unordered goals last.
std::vector<std::vector<int>> group_by_degree(const std::vector<int>& goals, const std::vector<std::uint64_t>& before,
                                              int words) {
  const int n = static_cast<int>(goals.size());
  auto bit = [&](int j, int i) -> bool { return (before[static_cast<std::size_t>(j) * words + (i >> 6)] >> (i & 63)) & 1u; };
  std::vector<int> degree(static_cast<std::size_t>(n), 0), hits(static_cast<std::size_t>(n), 0);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (i != j && bit(i, j)) --degree[i], ++degree[j], ++hits[i], ++hits[j];
    }
  }
  std::vector<int> slot(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) slot[i] = i;
  std::stable_sort(slot.begin(), slot.end(), [&](int a, int b) {
    if ((hits[a] == 0) != (hits[b] == 0)) return hits[a] != 0;
    return hits[a] != 0 && degree[a] < degree[b];
  });
  std::vector<std::vector<int>> agenda;
  for (int k = 0; k < n; ++k) {
    const int i = slot[k];
    const bool same = k > 0 && (hits[slot[k - 1]] == 0) == (hits[i] == 0) &&
                      (hits[i] == 0 || degree[slot[k - 1]] == degree[i]);
    if (!same) agenda.emplace_back();
    agenda.back().push_back(goals[i]);
  }
  return agenda;
}

}  // namespace

std::vector<std::vector<int>> compute_goal_agenda(const GroundTask& t, const std::uint64_t* init,
                                                  const std::vector<int>& goals) {
  const int n = static_cast<int>(goals.size());
  if (n <= 1 || n > kMaxAgendaGoals) return {goals};
  const int words = (n + 63) / 64;
  std::vector<std::uint64_t> before = GoalOrderings(t, init).orderings(goals, words);
  close_transitively(before, n, words);
  return group_by_degree(goals, before, words);
}

}  // namespace ctamp::task::detail
