#pragma once
// A fixture for the check_layers_finds_an_umbrella test: "romrl.hpp" is above every layer, so
// no header under include/romrl/ may include it; tools/check_layers.sh must report this file.
#include "romrl.hpp"
