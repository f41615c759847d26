#pragma once
// A fixture for the check_layers_finds_an_umbrella test: sim/ may not include control/ (a
// higher layer), through its umbrella either, so tools/check_layers.sh must report this file
// and exit 1.
#include "romrl/control.hpp"
