#pragma once
// The simulated robot a rollout runs on, chosen at run time by name (walk --simulator,
// evaluate --simulator, a landscape's cells.csv):
//   project       romrl::Simulator, the project's 1 ms linearly implicit step (the default)
//   simbody       SimbodyNativeSimulator with Simbody's own force elements (SimbodyNativeOptions{})
//   simbody-like  SimbodyNativeSimulator with the project's physics (SimbodyNativeOptions::likeForLike)
//   mujoco        MujocoSimulator (MujocoOptions{} with the project's incline and control period);
//                 only where romrl::mujoco is linked (ROMRL_HAVE_MUJOCO): elsewhere the name still
//                 parses (a cells.csv row stays readable) but simulatorAvailable() is false and
//                 withSimulator refuses it
// Code that is generic over a RobotSimulator calls withSimulator, which hands it the
// simulator type and its options:
//   withSimulator(kind, simOptions, 1e-3, [&]<class Sim>(std::type_identity<Sim>, const typename Sim::Options& o) {...});
#include <string_view>
#include <type_traits>

#include <stdexcept>

#include "romrl/core/field_count.hpp"
#include "romrl/sim/simbody_native.hpp"
#include "romrl/sim/simulator.hpp"
#ifdef ROMRL_HAVE_MUJOCO
#include "romrl/sim/mujoco.hpp"
#endif

namespace romrl {

enum class SimulatorKind { Project, Simbody, SimbodyLike, Mujoco };

constexpr const char* toString(SimulatorKind k) noexcept {
  switch (k) {
    case SimulatorKind::Project: return "project";
    case SimulatorKind::Simbody: return "simbody";
    case SimulatorKind::SimbodyLike: return "simbody-like";
    case SimulatorKind::Mujoco: return "mujoco";
  }
  return "?";
}

inline bool parseSimulatorKind(std::string_view s, SimulatorKind& k) noexcept {
  for (SimulatorKind c : {SimulatorKind::Project, SimulatorKind::Simbody, SimulatorKind::SimbodyLike, SimulatorKind::Mujoco})
    if (s == toString(c)) {
      k = c;
      return true;
    }
  return false;
}

// Whether this program can run `k` (mujoco: only when built with romrl::mujoco).
constexpr bool simulatorAvailable([[maybe_unused]] SimulatorKind k) noexcept {
#ifdef ROMRL_HAVE_MUJOCO
  return true;
#else
  return k != SimulatorKind::Mujoco;
#endif
}

#ifdef ROMRL_HAVE_MUJOCO
// MuJoCo's options for a walk set up with the project's: the ground and the control
// period (MuJoCo's own physics otherwise, docs/sim.md "MuJoCo").
inline MujocoOptions mujocoOptionsFor(const SimulatorOptions& project) {
  // Every field of SimulatorOptions is copied below or named here with the reason it is not:
  // timeStep, integrator, springImplicitness and rodProjectionThreshold belong to the
  // project's own step (MuJoCo has its own: MujocoOptions::timeStep, integrator); contact's
  // law, stiffness, damping and transitionVelocity are the project's penalty law, which
  // MuJoCo's soft constraints replace (solrefContact is matched to its time constant);
  // limitStiffness and limitDamping likewise (solrefLimit).
  static_assert(fieldCount<SimulatorOptions>() == 18,
                "SimulatorOptions gained or lost a field: copy it in mujocoOptionsFor (and "
                "SimbodyNativeOptions::likeForLike), or say there why it is not");
  static_assert(fieldCount<ContactParams>() == 5,
                "ContactParams gained or lost a field: copy it in mujocoOptionsFor, or say why not");
  MujocoOptions o;
  o.incline = project.incline;
  o.controlPeriod = project.controlPeriod;
  o.friction = project.contact.friction;
  o.contactEnabled = project.contactEnabled;
  o.jointLimits = project.jointLimits;
  o.jointDamping = project.jointDamping;
  o.gravity = project.gravity;
  o.saturate = project.saturate;
  o.rodTolerance = project.rodTolerance;
  o.stopOnFall = project.stopOnFall;
  o.fallHeight = project.fallHeight;
  o.maxSpeed = project.maxSpeed;
  return o;
}
#endif

// Calls f(std::type_identity<Sim>{}, options) with the simulator of `kind`: romrl::Simulator
// with `project`, or SimbodyNativeSimulator with its default options or with the project's
// physics under `project` (likeForLike), at RungeKuttaMerson accuracy `nativeAccuracy`, or
// MujocoSimulator (mujocoOptionsFor). Throws std::invalid_argument for a kind this program
// was built without (check simulatorAvailable first).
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
  if (kind == SimulatorKind::Mujoco) {
#ifdef ROMRL_HAVE_MUJOCO
    return f(std::type_identity<MujocoSimulator<Variant>>{}, mujocoOptionsFor(project));
#else
    throw std::invalid_argument("simulator mujoco: this program was built without MuJoCo (romrl::mujoco)");
#endif
  }
  return f(std::type_identity<Simulator<Variant>>{}, project);
}

}  // namespace romrl
