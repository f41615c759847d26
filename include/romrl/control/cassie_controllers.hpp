#pragma once
// The controllers over the Cassie models that programs share: in the explicit-instantiation
// mode (romrl/core/explicit_instantiation.hpp) they are compiled once, in romrl_instances.
// Here rather than in the controllers' headers, which are generic over the model; in
// control/, which may include robot/, rather than in sim/, which may not include control/.
#include "romrl/control/osc/osc.hpp"
#include "romrl/control/walking/walking_controller.hpp"
#include "romrl/core/explicit_instantiation.hpp"
#include "romrl/robot/cassie_model.hpp"

namespace romrl {
// The walking loop's controller (fixed-spring model) and the springed model's OSC (stands,
// the OSC tests and benchmarks).
ROMRL_DECLARE_INSTANCES(ROMRL_INSTANCES_CASSIE_CONTROLLERS)
}  // namespace romrl
