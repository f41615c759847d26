#pragma once
// A fixture for the check_layers_finds_never_rules test: the umbrella of sim/, which here
// reaches MuJoCo through sim/simulator_kind.hpp.
#include "romrl/sim/simulator_kind.hpp"
