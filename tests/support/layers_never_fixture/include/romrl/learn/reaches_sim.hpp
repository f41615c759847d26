#pragma once
// A fixture for the check_layers_finds_never_rules test: legal for the layer order (learn/ is
// above env/), but learn/ never reaches sim/, even through env/.
#include "romrl/env/walks.hpp"
