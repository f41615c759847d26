#pragma once
// Periodic-gait detection and viability of one closed-loop rollout (the paper's Table II):
// the search and the criteria are the environment layer's (env/periodic_gait.hpp, where a
// training rollout is judged too); eval names them and judges a WalkResult.
#include "romrl/env/periodic_gait.hpp"
#include "romrl/env/walking_loop.hpp"

namespace romrl::eval {

using ::romrl::CellVerdict;
using ::romrl::findPeriodicGait;
using ::romrl::GaitCheck;
using ::romrl::judgeGait;
using ::romrl::parseGaitCheck;
using ::romrl::PeriodicCriteria;
using ::romrl::PeriodicGait;
using ::romrl::ViabilityCriteria;
using ::romrl::WindowVariation;

inline CellVerdict judgeRollout(const WalkResult& r, const WalkingTask& task, const ViabilityCriteria& c = {}) {
  return judgeGait(r.steps, r.outcome, task, c);
}

}  // namespace romrl::eval
