#pragma once
// romrl control: the dense QP solver of the operational space controller, the walking
// state machine and the swing-foot spline.
#include "romrl/control/fsm.hpp"
#include "romrl/control/qp/qp_solver.hpp"
#include "romrl/control/spline.hpp"
