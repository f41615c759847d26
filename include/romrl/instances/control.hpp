// Explicit instantiation definitions: the QP solver and the fixed-spring walking controller
// (OSC, embedding).
// Include from exactly one .cpp compiled with ROMRL_EXPLICIT_INSTANTIATION.
#pragma once
#if !defined(ROMRL_EXPLICIT_INSTANTIATION)
#error "romrl/instances/*.hpp belong to the explicit-instantiation mode: define ROMRL_EXPLICIT_INSTANTIATION"
#endif

#include "romrl/env/cassie_walking_env.hpp"

namespace romrl {
template class control::detail::BasicQpSolver<void>;
template class RomEmbedding<CassieModel<Springed>>;
template class RomEmbedding<CassieModel<FixedSpring>>;
template class control::OperationalSpaceController<CassieModel<FixedSpring>>;
template class control::WalkingController<CassieModel<FixedSpring>>;
template class control::OperationalSpaceController<CassieModel<Springed>>;
}  // namespace romrl
