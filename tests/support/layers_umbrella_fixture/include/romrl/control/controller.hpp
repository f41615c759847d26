#pragma once
// A fixture for the check_layers_finds_an_umbrella test: a header of control/.
