// Optional explicit-instantiation mode.
//
// romrl is header-only: every translation unit that walks Cassie instantiates the model,
// the simulator, the OSC, the planner and the closed loop again, which costs minutes of
// compile time per file. With ROMRL_EXPLICIT_INSTANTIATION defined, the headers declare
// romrl's standard configuration (the Cassie models, romrl::Simulator<Springed>, the
// fixed-spring walking controller, the LIP ⊕ monomial-2 ROM and its planner, the walking
// environment and loop over them) `extern template`, and one library compiles them once:
// the romrl/instances/*.hpp parts, each included by one .cpp (romrl_add_instances() in
// the CMake package does that). Any other configuration is still instantiated where it
// is used, as in header-only mode; results do not depend on the mode.
#pragma once

#if defined(ROMRL_EXPLICIT_INSTANTIATION)
#define ROMRL_EXTERN_TEMPLATE(...) extern template __VA_ARGS__;
#else
#define ROMRL_EXTERN_TEMPLATE(...)
#endif
