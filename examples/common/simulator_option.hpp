#pragma once
// --simulator project|simbody|simbody-like|mujoco, shared by walk, walk_lab and evaluate:
// parsed straight into a SimulatorKind, with the names of romrl::toString(SimulatorKind);
// mujoco only in a program built with romrl::mujoco (simulatorAvailable).
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "romrl/sim/simulator_kind.hpp"

namespace romrl::examples {

inline CLI::Option* addSimulatorOption(CLI::App& app, SimulatorKind& kind) {
  std::vector<std::string> names;
  for (SimulatorKind k : {SimulatorKind::Project, SimulatorKind::Simbody, SimulatorKind::SimbodyLike, SimulatorKind::Mujoco})
    if (simulatorAvailable(k)) names.emplace_back(toString(k));
  return app
      .add_option_function<std::string>(
          "--simulator", [&kind](const std::string& s) { parseSimulatorKind(s, kind); },
          "project (romrl::Simulator), simbody (Simbody's integrator and force elements) or simbody-like (Simbody "
          "with the project's physics: rotors for the reflected inertia, its contact law and joint limits; about "
          "2000x slower; docs/sim.md)" +
              std::string(simulatorAvailable(SimulatorKind::Mujoco) ? " or mujoco (MuJoCo, its own physics)" : ""))
      ->check(CLI::IsMember(names))
      ->default_str(toString(kind));
}

}  // namespace romrl::examples
