#pragma once
// romrl control: the dense QP solver used by the operational space controller.
#include "romrl/control/qp/qp_solver.hpp"
