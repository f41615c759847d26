#pragma once
// Definitions of CassieModel (Simbody). Included by <romrl/sim.hpp>. One header per
// algorithm, as Pinocchio splits its own: what they share, construction, kinematics,
// per-frame queries, dynamics and the loop constraints (romrl/robot/cassie/).
#include "romrl/robot/cassie/system.hpp"
#include "romrl/robot/cassie/model_impl.hpp"
#include "romrl/robot/cassie/kinematics_impl.hpp"
#include "romrl/robot/cassie/frames_impl.hpp"
#include "romrl/robot/cassie/dynamics_impl.hpp"
#include "romrl/robot/cassie/constraints_impl.hpp"

namespace romrl {

static_assert(KinematicModel<CassieModel<Springed>>, "CassieModel must satisfy romrl::KinematicModel");
static_assert(DynamicModel<CassieModel<Springed>>, "CassieModel must satisfy romrl::DynamicModel");
static_assert(DynamicModel<CassieModel<FixedSpring>>, "CassieModel<FixedSpring> must satisfy romrl::DynamicModel");

}  // namespace romrl
