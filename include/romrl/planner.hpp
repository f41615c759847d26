#pragma once
// The ROM planner (the policy): the hybrid ROM trajectory optimisation solved with
// NLopt's SLSQP (dense or condensed onto the footsteps), its inputs/outputs and the
// Planner concept.
#include "romrl/planner/condensed_rom_nlp.hpp"
#include "romrl/planner/hybrid_rom_nlp.hpp"
#include "romrl/planner/rom_planner.hpp"
#include "romrl/planner/types.hpp"
