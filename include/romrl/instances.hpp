// All of romrl's explicit instantiation definitions in one translation unit (the
// explicit-instantiation mode, romrl/core/explicit_instantiation.hpp). Include from
// exactly one .cpp compiled with ROMRL_EXPLICIT_INSTANTIATION, or compile the parts
// in romrl/instances/ separately (in parallel), as romrl_add_instances() does.
#pragma once
#include "romrl/instances/robot_sim.hpp"
#include "romrl/instances/planner.hpp"
#include "romrl/instances/control.hpp"
#include "romrl/instances/env.hpp"
#include "romrl/instances/native.hpp"
