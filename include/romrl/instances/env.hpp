// Explicit instantiation definitions: the standard walking environment and loop.
// Include from exactly one .cpp compiled with ROMRL_EXPLICIT_INSTANTIATION.
#pragma once
#if !defined(ROMRL_EXPLICIT_INSTANTIATION)
#error "romrl/instances/*.hpp belong to the explicit-instantiation mode: define ROMRL_EXPLICIT_INSTANTIATION"
#endif

#include "romrl/env.hpp"
#include "romrl/rom.hpp"

namespace romrl {
using StandardEnv = CassieWalkingEnv<Simulator<Springed>, FixedSpring>;
using StandardLoop = WalkingLoop<RomPlanner<LipMonomial2>>;
template class CassieWalkingEnv<Simulator<Springed>, FixedSpring>;
template StepResult StandardEnv::step(const Plan&, ObserverSet<>&);
template class WalkingLoop<RomPlanner<LipMonomial2>>;
template WalkResult StandardLoop::run(const PlannerTask&, const Eigen::Ref<const Eigen::VectorXd>&, RolloutLog*,
                                      StandardLoop::NoObserver&&);
}  // namespace romrl
