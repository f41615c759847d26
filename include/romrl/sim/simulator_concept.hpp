#pragma once
// The RobotSimulator concept: what a closed loop needs from a simulated robot. Both
// romrl::Simulator (the project's 1 ms linearly implicit step) and
// SimbodyNativeSimulator (Simbody's own force elements and integrators) model it, so a
// walk, a training rollout or an evaluation can run on either.
//
//   S sim(model, options);              // options.incline: the ground
//   sim.setState(q, v, t0);             // → Outcome
//   sim.stepTo(tEnd, controller);       // controller(t, q, v, u) every control period
//   sim.time(), sim.q(), sim.v(), sim.outcome(), sim.message()
//   sim.u()                             the torques the robot receives: the command saturated
//                                       (the one place a walk saturates them)
#include <Eigen/Core>

#include <concepts>
#include <string>

#include "romrl/sim/simulator.hpp"  // Outcome

namespace romrl {

namespace detail {
// A controller of the shape every simulator calls: controller(t, q, v, u).
struct ControllerArchetype {
  void operator()(double, const Eigen::VectorXd&, const Eigen::VectorXd&, Eigen::Ref<Eigen::VectorXd>) const {}
};
}  // namespace detail

template <class S>
concept RobotSimulator = requires(S& s, const S& cs, const Eigen::VectorXd& x, double t,
                                  detail::ControllerArchetype& c) {
  typename S::Model;
  typename S::Options;
  { s.setState(x, x, t) } -> std::same_as<Outcome>;
  { s.stepTo(t, c) } -> std::same_as<Outcome>;
  { cs.time() } -> std::convertible_to<double>;
  { cs.q() } -> std::convertible_to<const Eigen::VectorXd&>;
  { cs.v() } -> std::convertible_to<const Eigen::VectorXd&>;
  { cs.u() } -> std::convertible_to<const Eigen::VectorXd&>;
  { cs.outcome() } -> std::same_as<Outcome>;
  { cs.message() } -> std::convertible_to<const std::string&>;
  requires std::constructible_from<S, const typename S::Model&, const typename S::Options&>;
};

}  // namespace romrl
