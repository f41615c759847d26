#pragma once
// A fixture for the check_layers_finds_a_break test: a header that keeps the rule.
