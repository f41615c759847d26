// Explicit instantiation definitions: the LIP ⊕ monomial-2 ROM and its planner.
// Include from exactly one .cpp compiled with ROMRL_EXPLICIT_INSTANTIATION.
#pragma once
#if !defined(ROMRL_EXPLICIT_INSTANTIATION)
#error "romrl/instances/*.hpp belong to the explicit-instantiation mode: define ROMRL_EXPLICIT_INSTANTIATION"
#endif

#include "romrl/planner.hpp"
#include "romrl/rom.hpp"

namespace romrl {
ROMRL_DEFINE_INSTANCES(ROMRL_INSTANCES_ROM)
ROMRL_DEFINE_INSTANCES(ROMRL_INSTANCES_HYBRID_NLP)
ROMRL_DEFINE_INSTANCES(ROMRL_INSTANCES_CONDENSED_NLP)
ROMRL_DEFINE_INSTANCES(ROMRL_INSTANCES_ROM_PLANNER)
}  // namespace romrl
