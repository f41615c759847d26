#pragma once
// A fixture for the check_layers_finds_never_rules test: only robot/detail/simbody.hpp may
// include Simbody's headers.
#include <SimTKcommon.h>
