// Traverse instantiated once for the engine's state, so that the files of
// the engine do not each compile its body.
#include "ctamp/tamp/traverse-inl.hpp"

#include "engine.hpp"

namespace ctamp::tamp {

template TraverseResult traverse<detail::State>(KTree<detail::State>&, int, Refiner<detail::State>&,
                                                const TraverseOptions&, double);

}  // namespace ctamp::tamp
