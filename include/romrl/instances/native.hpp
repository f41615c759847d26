// Explicit instantiation definitions: the standard walking environment and loop on Simbody's
// own integrators (SimulatorKind::SimbodyNative), which every program with a --simulator
// choice compiles otherwise. Include from exactly one .cpp compiled with ROMRL_EXPLICIT_INSTANTIATION.
#pragma once
#if !defined(ROMRL_EXPLICIT_INSTANTIATION)
#error "romrl/instances/*.hpp belong to the explicit-instantiation mode: define ROMRL_EXPLICIT_INSTANTIATION"
#endif

#include "romrl/env.hpp"
#include "romrl/rom.hpp"

namespace romrl {
ROMRL_DEFINE_INSTANCES(ROMRL_INSTANCES_SIMBODY_NATIVE_WALK)
}  // namespace romrl
