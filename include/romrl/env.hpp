#pragma once
// romrl env: the walking environment (simulator ↔ walking controller at 1 kHz, one step
// per policy decision at 20 Hz), its reward and observation, the policies (the ROM
// planner with θ, a heuristic LIP rule), the task grid and the closed-loop driver. Needs Simbody
// (target romrl::sim).
#include "romrl/sim.hpp"
#include "romrl/planner.hpp"
#include "romrl/control.hpp"
#include "romrl/env/environment.hpp"
#include "romrl/env/episode.hpp"
#include "romrl/env/reward.hpp"
#include "romrl/env/observation.hpp"
#include "romrl/env/task_grid.hpp"
#include "romrl/env/walk_options.hpp"
#include "romrl/env/cassie_walking_env.hpp"
#include "romrl/env/policies.hpp"
#include "romrl/env/walk_observers.hpp"
#include "romrl/env/walking_loop.hpp"
#include "romrl/env/simbody_native_walk.hpp"  // the loop on Simbody's own integrators
