// Explicit instantiation definitions: the Cassie models and the project's simulator.
// Include from exactly one .cpp compiled with ROMRL_EXPLICIT_INSTANTIATION (see
// romrl/core/explicit_instantiation.hpp); romrl_add_instances() in the CMake package does.
#pragma once
#if !defined(ROMRL_EXPLICIT_INSTANTIATION)
#error "romrl/instances/*.hpp belong to the explicit-instantiation mode: define ROMRL_EXPLICIT_INSTANTIATION"
#endif

#include "romrl/sim.hpp"

namespace romrl {
template class CassieModel<Springed>;
template class CassieModel<FixedSpring>;
template class Simulator<Springed>;
template class Simulator<FixedSpring>;
}  // namespace romrl
