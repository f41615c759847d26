// Explicit instantiation definitions: the Cassie models and the project's simulator.
// Include from exactly one .cpp compiled with ROMRL_EXPLICIT_INSTANTIATION (see
// romrl/core/explicit_instantiation.hpp, which lists them); romrl_add_instances() in the
// CMake package does.
#pragma once
#if !defined(ROMRL_EXPLICIT_INSTANTIATION)
#error "romrl/instances/*.hpp belong to the explicit-instantiation mode: define ROMRL_EXPLICIT_INSTANTIATION"
#endif

#include "romrl/sim.hpp"

namespace romrl {
ROMRL_DEFINE_INSTANCES(ROMRL_INSTANCES_CASSIE_MODEL)
ROMRL_DEFINE_INSTANCES(ROMRL_INSTANCES_SIMULATOR)
}  // namespace romrl
