#pragma once
// romrl's Simbody part: the Cassie full-order model and its simulator (target
// romrl::sim). Kept out of <romrl.hpp> because Simbody's headers are heavy. The controllers
// over the model are a higher layer: <romrl/control.hpp>.
#include "romrl/robot/cassie_model.hpp"
#include "romrl/robot/cassie_model_impl.hpp"
#include "romrl/sim/rollout_log.hpp"
#include "romrl/sim/simulator.hpp"
#include "romrl/sim/simulator_concept.hpp"
#include "romrl/sim/standing_pose.hpp"

static_assert(romrl::RobotSimulator<romrl::Simulator<romrl::Springed>>, "romrl::Simulator must model romrl::RobotSimulator");
