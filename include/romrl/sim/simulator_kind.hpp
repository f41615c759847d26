#pragma once
// The simulated robot a rollout runs on, chosen at run time by name (walk --simulator,
// evaluate --simulator, a landscape's cells.csv):
//   project       romrl::Simulator, the project's 1 ms linearly implicit step (the default)
//   simbody       SimbodyNativeSimulator with Simbody's own force elements (SimbodyNativeOptions{})
//   simbody-like  SimbodyNativeSimulator with the project's physics (SimbodyNativeOptions::likeForLike)
// Code that is generic over a RobotSimulator calls withSimulator, which hands it the
// simulator type and its options:
//   withSimulator(kind, simOptions, 1e-3, [&]<class Sim>(std::type_identity<Sim>, const typename Sim::Options& o) {...});
#include <string_view>
#include <type_traits>

#include "romrl/sim/simbody_native.hpp"
#include "romrl/sim/simulator.hpp"

namespace romrl {

enum class SimulatorKind { Project, Simbody, SimbodyLike };

constexpr const char* toString(SimulatorKind k) noexcept {
  switch (k) {
    case SimulatorKind::Project: return "project";
    case SimulatorKind::Simbody: return "simbody";
    case SimulatorKind::SimbodyLike: return "simbody-like";
  }
  return "?";
}

inline bool parseSimulatorKind(std::string_view s, SimulatorKind& k) noexcept {
  for (SimulatorKind c : {SimulatorKind::Project, SimulatorKind::Simbody, SimulatorKind::SimbodyLike})
    if (s == toString(c)) {
      k = c;
      return true;
    }
  return false;
}

// Calls f(std::type_identity<Sim>{}, options) with the simulator of `kind`: romrl::Simulator
// with `project`, or SimbodyNativeSimulator with its default options or with the project's
// physics under `project` (likeForLike), at RungeKuttaMerson accuracy `nativeAccuracy`.
template <class Variant = Springed, class F>
decltype(auto) withSimulator(SimulatorKind kind, const SimulatorOptions& project, double nativeAccuracy, F&& f) {
  using Native = SimbodyNativeSimulator<Variant>;
  if (kind == SimulatorKind::Simbody) {
    SimbodyNativeOptions o;
    o.incline = project.incline;
    o.controlPeriod = project.controlPeriod;
    o.accuracy = nativeAccuracy;
    return f(std::type_identity<Native>{}, o);
  }
  if (kind == SimulatorKind::SimbodyLike)
    return f(std::type_identity<Native>{}, SimbodyNativeOptions::likeForLike(project, nativeAccuracy));
  return f(std::type_identity<Simulator<Variant>>{}, project);
}

}  // namespace romrl
