#pragma once
// A fixture for the check_layers_finds_a_break test: core/ may not include env/ (a higher
// layer), so tools/check_layers.sh must report this file and exit 1.
#include "romrl/env/above.hpp"
