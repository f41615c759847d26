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
using NativeEnv = CassieWalkingEnv<SimbodyNativeSimulator<Springed>, FixedSpring>;
using NativeLoop = WalkingLoop<RomPlanner<LipMonomial2>, Springed, FixedSpring, SimbodyNativeSimulator<Springed>>;
template class SimbodyNativeSimulator<Springed>;
template class CassieWalkingEnv<SimbodyNativeSimulator<Springed>, FixedSpring>;
template StepResult NativeEnv::step(const Plan&, ObserverSet<>&);
template class WalkingLoop<RomPlanner<LipMonomial2>, Springed, FixedSpring, SimbodyNativeSimulator<Springed>>;
template WalkResult NativeLoop::run(const PlannerTask&, const Eigen::Ref<const Eigen::VectorXd>&, RolloutLog*,
                                    NativeLoop::NoObserver&&);
}  // namespace romrl
