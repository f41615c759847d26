#pragma once
// romrl's Simbody part: the Cassie full-order model and its simulator (target
// romrl::sim). Kept out of <romrl.hpp> because Simbody's headers are heavy.
#include "romrl/robot/cassie_model.hpp"
#include "romrl/robot/cassie_model_impl.hpp"
