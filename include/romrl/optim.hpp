#pragma once
// romrl optimizers of a parameter vector: CMA-ES with an ask/tell interface, a parallel
// driver with detected callbacks, box bounds, checkpoints and IPOP/BIPOP restarts.
#include "romrl/core/rng.hpp"
#include "romrl/core/worker_pool.hpp"
#include "romrl/optim/bounds.hpp"
#include "romrl/optim/checkpoint.hpp"
#include "romrl/optim/cmaes.hpp"
#include "romrl/optim/driver.hpp"
#include "romrl/optim/optimizer.hpp"
#include "romrl/optim/restarts.hpp"
#include "romrl/optim/termination.hpp"
