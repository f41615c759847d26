#pragma once
// A fixture for the check_layers_finds_never_rules test: the umbrella of what does not need
// Simbody, which here reaches robot/detail/simbody.hpp through rom/.
#include "romrl/rom/reaches_simbody.hpp"
