#pragma once
// A fixture for the check_layers_finds_an_umbrella test: the umbrella of control/.
#include "romrl/control/controller.hpp"
