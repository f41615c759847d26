#pragma once
// romrl: reinforcement learning of reduced-order models for legged robots.
// The umbrella header: everything that does not need Simbody. The Simbody robot and
// simulator have their own umbrella, <romrl/sim.hpp> (target romrl::sim).
#include "romrl/core/field_count.hpp"
#include "romrl/core/timer.hpp"
#include "romrl/core/version.hpp"
#include "romrl/optim.hpp"
#include "romrl/robot/robot_model.hpp"
#include "romrl/rom.hpp"
#include "romrl/planner.hpp"
#include "romrl/control.hpp"
