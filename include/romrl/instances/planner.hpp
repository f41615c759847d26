// Explicit instantiation definitions: the LIP ⊕ monomial-2 ROM and its planner.
// Include from exactly one .cpp compiled with ROMRL_EXPLICIT_INSTANTIATION.
#pragma once
#if !defined(ROMRL_EXPLICIT_INSTANTIATION)
#error "romrl/instances/*.hpp belong to the explicit-instantiation mode: define ROMRL_EXPLICIT_INSTANTIATION"
#endif

#include "romrl/planner.hpp"
#include "romrl/rom.hpp"

namespace romrl {
template class ReducedOrderModel<LipMonomial2>;
template class HybridRomNlp<LipMonomial2>;
template class CondensedRomNlp<LipMonomial2>;
template class RomPlanner<LipMonomial2>;
}  // namespace romrl
