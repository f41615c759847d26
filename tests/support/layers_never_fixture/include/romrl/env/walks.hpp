#pragma once
// A fixture for the check_layers_finds_never_rules test: env/ may include sim/.
#include "romrl/sim/simulator.hpp"
