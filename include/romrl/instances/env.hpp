// Explicit instantiation definitions: the standard walking environment and loop.
// Include from exactly one .cpp compiled with ROMRL_EXPLICIT_INSTANTIATION.
#pragma once
#if !defined(ROMRL_EXPLICIT_INSTANTIATION)
#error "romrl/instances/*.hpp belong to the explicit-instantiation mode: define ROMRL_EXPLICIT_INSTANTIATION"
#endif

#include "romrl/env.hpp"
#include "romrl/rom.hpp"

namespace romrl {
ROMRL_DEFINE_INSTANCES(ROMRL_INSTANCES_WALKING_ENV)
ROMRL_DEFINE_INSTANCES(ROMRL_INSTANCES_WALKING_LOOP)
}  // namespace romrl
