// Optional explicit-instantiation mode, and the one list of what it compiles.
//
// romrl is header-only: every translation unit that walks Cassie instantiates the model,
// the simulator, the OSC, the planner and the closed loop again, which costs minutes of
// compile time per file. With ROMRL_EXPLICIT_INSTANTIATION defined, the headers declare
// romrl's standard configuration `extern template`, and one library compiles it once: the
// romrl/instances/*.hpp parts, each included by one .cpp (romrl_add_instances() in the
// CMake package does that). Any other configuration is still instantiated where it is
// used, as in header-only mode; results do not depend on the mode.
//
// The configuration is listed here, once, in groups. A header ends with
// ROMRL_DECLARE_INSTANCES(group) for the group its templates make (an `extern template`
// for each entry, in the mode; nothing otherwise), and an instances part with
// ROMRL_DEFINE_INSTANCES(group) (the definitions), so the two cannot drift apart. Entries
// are written as seen from namespace romrl, where both macros must be expanded; an entry
// with commas is fine (the entry macro takes them all).
#pragma once

// robot/cassie_model.hpp
#define ROMRL_INSTANCES_CASSIE_MODEL(X) \
  X(class CassieModel<Springed>)        \
  X(class CassieModel<FixedSpring>)
// sim/simulator.hpp (the fixed-spring model's: its stands and tests)
#define ROMRL_INSTANCES_SIMULATOR(X) \
  X(class Simulator<Springed>)       \
  X(class Simulator<FixedSpring>)
// control/qp/qp_solver.hpp
#define ROMRL_INSTANCES_QP_SOLVER(X) X(class control::detail::BasicQpSolver<void>)
// control/cassie_controllers.hpp: the walking loop's controller (fixed-spring model) and
// the springed model's OSC (stands, the OSC tests and benchmarks)
#define ROMRL_INSTANCES_CASSIE_CONTROLLERS(X)                         \
  X(class control::OperationalSpaceController<CassieModel<FixedSpring>>) \
  X(class control::WalkingController<CassieModel<FixedSpring>>)          \
  X(class control::OperationalSpaceController<CassieModel<Springed>>)
// rom/reduced_order_model.hpp
#define ROMRL_INSTANCES_ROM(X) X(class ReducedOrderModel<LipMonomial2>)
// planner/hybrid_rom_nlp.hpp, planner/condensed_rom_nlp.hpp, planner/rom_planner.hpp
#define ROMRL_INSTANCES_HYBRID_NLP(X) X(class HybridRomNlp<LipMonomial2>)
#define ROMRL_INSTANCES_CONDENSED_NLP(X) X(class CondensedRomNlp<LipMonomial2>)
#define ROMRL_INSTANCES_ROM_PLANNER(X) X(class RomPlanner<LipMonomial2>)
// env/cassie_walking_env.hpp: the embeddings and the standard environment (springed
// Cassie simulated, fixed-spring OSC), with its observer-free step
#define ROMRL_INSTANCES_EMBEDDING(X)        \
  X(class RomEmbedding<CassieModel<Springed>>) \
  X(class RomEmbedding<CassieModel<FixedSpring>>)
#define ROMRL_INSTANCES_WALKING_ENV(X)                          \
  X(class CassieWalkingEnv<Simulator<Springed>, FixedSpring>) \
  X(StepResult CassieWalkingEnv<Simulator<Springed>, FixedSpring>::step(const Plan&, ObserverSet<>&))
// env/walking_loop.hpp: the standard loop, with its default-observer run
#define ROMRL_INSTANCES_WALKING_LOOP(X)                                                                  \
  X(class WalkingLoop<RomPlanner<LipMonomial2>>)                                                     \
  X(WalkResult WalkingLoop<RomPlanner<LipMonomial2>>::run(const WalkingTask&, const Eigen::Ref<const Eigen::VectorXd>&, \
                                                          RolloutLog*, WalkingLoop<RomPlanner<LipMonomial2>>::NoObserver&&))
// env/simbody_native_walk.hpp: the same environment and loop on Simbody's own integrators
// (SimulatorKind::SimbodyNative), which every program with a --simulator choice makes
#define ROMRL_INSTANCES_SIMBODY_NATIVE_WALK(X)                                                                  \
  X(class SimbodyNativeSimulator<Springed>)                                                                 \
  X(class CassieWalkingEnv<SimbodyNativeSimulator<Springed>, FixedSpring>)                                  \
  X(StepResult CassieWalkingEnv<SimbodyNativeSimulator<Springed>, FixedSpring>::step(const Plan&, ObserverSet<>&)) \
  X(class WalkingLoop<RomPlanner<LipMonomial2>, Springed, FixedSpring, SimbodyNativeSimulator<Springed>>)    \
  X(WalkResult WalkingLoop<RomPlanner<LipMonomial2>, Springed, FixedSpring, SimbodyNativeSimulator<Springed>>::run( \
      const WalkingTask&, const Eigen::Ref<const Eigen::VectorXd>&, RolloutLog*,                              \
      WalkingLoop<RomPlanner<LipMonomial2>, Springed, FixedSpring, SimbodyNativeSimulator<Springed>>::NoObserver&&))

#define ROMRL_DETAIL_EXTERN_TEMPLATE(...) extern template __VA_ARGS__;
#define ROMRL_DETAIL_TEMPLATE(...) template __VA_ARGS__;
#if defined(ROMRL_EXPLICIT_INSTANTIATION)
#define ROMRL_DECLARE_INSTANCES(group) group(ROMRL_DETAIL_EXTERN_TEMPLATE)
#else
#define ROMRL_DECLARE_INSTANCES(group)
#endif
#define ROMRL_DEFINE_INSTANCES(group) group(ROMRL_DETAIL_TEMPLATE)
