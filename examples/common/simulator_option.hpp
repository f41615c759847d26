#pragma once
// --simulator project|simbody|simbody-like, shared by walk, walk_lab and evaluate: parsed
// straight into a SimulatorKind, with the names of romrl::toString(SimulatorKind).
#include <CLI/CLI.hpp>

#include <string>

#include "romrl/sim/simulator_kind.hpp"

namespace romrl::examples {

inline CLI::Option* addSimulatorOption(CLI::App& app, SimulatorKind& kind) {
  return app
      .add_option_function<std::string>(
          "--simulator", [&kind](const std::string& s) { parseSimulatorKind(s, kind); },
          "project (romrl::Simulator), simbody (Simbody's integrator and force elements) or simbody-like (Simbody "
          "with the project's physics: rotors for the reflected inertia, its contact law and joint limits; about "
          "2000x slower; docs/sim.md)")
      ->check(CLI::IsMember({toString(SimulatorKind::Project), toString(SimulatorKind::Simbody),
                             toString(SimulatorKind::SimbodyLike)}))
      ->default_str(toString(kind));
}

}  // namespace romrl::examples
