#pragma once
// The walking environment and loop on Simbody's own integrators (SimbodyNativeSimulator,
// SimulatorKind::SimbodyNative): both headers, and the standard configuration's instances on
// that simulator declared (romrl/core/explicit_instantiation.hpp). Here rather than in the
// environment's header, so that a walk on the project's simulator does not include it.
#include "romrl/core/explicit_instantiation.hpp"
#include "romrl/env/walking_loop.hpp"
#include "romrl/sim/simbody_native.hpp"

namespace romrl {
ROMRL_DECLARE_INSTANCES(ROMRL_INSTANCES_SIMBODY_NATIVE_WALK)
}  // namespace romrl
