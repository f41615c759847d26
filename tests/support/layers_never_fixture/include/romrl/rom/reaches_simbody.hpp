#pragma once
// A fixture for the check_layers_finds_never_rules test: legal for the layer order (rom/ is
// above robot/), but it brings Simbody into romrl.hpp.
#include "romrl/robot/detail/simbody.hpp"
