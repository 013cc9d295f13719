#pragma once
// Internal to src/task: FF's goal agenda (goal_agenda.cpp), which the FF
// search's enforced hill-climbing follows entry by entry (search.cpp).
#include <cstdint>
#include <vector>

#include "ctamp/task/task.hpp"

namespace ctamp::task::detail {

// FF's goal agenda (Koehler & Hoffmann, "On reasonable and forced goal
// orderings and their use in an agenda-driven planning algorithm", JAIR 2000):
// goal B is ordered before goal A when, once A holds, B can no longer be
// achieved without destroying A, approximated on the ground operators:
//  - the false set F(A): facts deleted by every achiever of A (false whenever
//    A has just been made true);
//  - the operators unusable after A: those deleting A and those needing a fact
//    of F(A);
//  - B is ordered before A if no achiever of B is usable with every
//    precondition achievable by a usable operator.
// The transitive closure is grouped into entries by degree (goals ordered
// before minus goals ordered after), unordered goals last; EHC then solves the
// growing goal sets entry by entry, each from where the previous one ended.
// Each conditional effect is one effect (its condition joins the operator's
// precondition; the operator's unconditional deletes apply to it too).

// The goal as literals: f for a positive goal, ~f for (not f).
std::vector<int> goal_literals(const Goal& g);

// The agenda's entries for goal literals `goals` from state `init`; a single
// entry for one goal or more than kMaxAgendaGoals (the orderings take n^2 / 64 words).
constexpr int kMaxAgendaGoals = 4000;
std::vector<std::vector<int>> compute_goal_agenda(const GroundTask& t, const std::uint64_t* init,
                                                  const std::vector<int>& goals);

}  // namespace ctamp::task::detail
