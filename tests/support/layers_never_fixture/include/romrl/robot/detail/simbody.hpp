#pragma once
// A fixture for the check_layers_finds_never_rules test: the one header that may include
// Simbody's.
#include <Simbody.h>
