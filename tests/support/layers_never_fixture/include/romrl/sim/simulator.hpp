#pragma once
// A fixture for the check_layers_finds_never_rules test: a simulator header.
