#pragma once
// A fixture for the check_layers_finds_never_rules test: the header that may bring MuJoCo.
#include "romrl/sim/mujoco.hpp"
