// Explicit instantiation definitions: the QP solver, the embeddings and the Cassie
// controllers (the fixed-spring walking controller and OSC, the springed OSC).
// Include from exactly one .cpp compiled with ROMRL_EXPLICIT_INSTANTIATION.
#pragma once
#if !defined(ROMRL_EXPLICIT_INSTANTIATION)
#error "romrl/instances/*.hpp belong to the explicit-instantiation mode: define ROMRL_EXPLICIT_INSTANTIATION"
#endif

#include "romrl/env/cassie_walking_env.hpp"

namespace romrl {
ROMRL_DEFINE_INSTANCES(ROMRL_INSTANCES_QP_SOLVER)
ROMRL_DEFINE_INSTANCES(ROMRL_INSTANCES_EMBEDDING)
ROMRL_DEFINE_INSTANCES(ROMRL_INSTANCES_CASSIE_CONTROLLERS)
}  // namespace romrl
