#pragma once
// A fixture for the check_layers_finds_an_umbrella test: the umbrella of every layer.
#include "romrl/control.hpp"
