#pragma once
// romrl control: the dense QP solver, the operational space controller with its tracking
// objectives, the walking state machine, the swing-foot spline and the walking
// trajectory generators, the standing controller of the Cassie models, and the controllers
// over the Cassie models that are compiled once (their `extern template` lines). Simbody-free:
// the OSC is templated on romrl::DynamicModel.
#include "romrl/control/cassie_controllers.hpp"
#include "romrl/control/fsm.hpp"
#include "romrl/control/osc/osc.hpp"
#include "romrl/control/osc/tracking.hpp"
#include "romrl/control/qp/qp_solver.hpp"
#include "romrl/control/spline.hpp"
#include "romrl/control/stand_controller.hpp"
#include "romrl/control/trajectories/regularization.hpp"
#include "romrl/control/trajectories/swing_foot.hpp"
#include "romrl/control/walking/walking_controller.hpp"
