#pragma once
// romrl env: the closed loop of a walking rollout (simulator ↔ walking controller at
// 1 kHz, the ROM planner at 20 Hz). Needs Simbody (target romrl::sim).
#include "romrl/sim.hpp"
#include "romrl/planner.hpp"
#include "romrl/env/walking_loop.hpp"
