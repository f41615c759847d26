#pragma once
// The two learning concepts beside optim::Optimizer: an Environment (everything but the
// policy: the simulated robot, the controller, the task and the reward) and a Policy
// (what maps an observation to an action; in the paper the ROM planner with θ).
//
//   obs = env.reset(task);
//   while (true) {
//     const auto& a = policy.act(obs, task);      // at the policy rate (20 Hz)
//     const StepResult r = env.step(a);           // runs the 1 kHz loop until the next decision
//     obs = env.observation();
//     if (r.terminated || r.truncated) break;
//   }
//
// A user composes them in one translation unit, e.g.
//   Trainer<optim::CmaEs<90>, CassieWalkingEnv<>, RomPolicy<LipMonomial2>>
// and a type that does not fit fails with the concept's name.
#include <Eigen/Core>

#include <concepts>

namespace romrl {

// What one environment step gives back, in the manner of Gymnasium's step():
// terminated = the episode ended in a failure state (a fall, a diverged simulation);
// truncated  = it reached its time limit (the paper's "success").
struct StepResult {
  double reward = 0.0;
  bool terminated = false;
  bool truncated = false;
  bool scored = true;  // false during the warm-up: the reward is not part of the return
  bool done() const noexcept { return terminated || truncated; }
};

template <class E>
concept Environment = requires(E& env, const E& cenv, const typename E::Task& task, const typename E::Action& action) {
  typename E::Task;
  typename E::Observation;
  typename E::Action;
  { env.reset(task) } -> std::convertible_to<const typename E::Observation&>;
  { env.step(action) } -> std::same_as<StepResult>;
  { cenv.observation() } -> std::convertible_to<const typename E::Observation&>;
  { cenv.task() } -> std::convertible_to<const typename E::Task&>;  // as the episode runs it
  { cenv.done() } -> std::convertible_to<bool>;
  { cenv.time() } -> std::convertible_to<double>;                    // simulated seconds
};

// A policy for environment E: act(observation, task) → an action E accepts; reset()
// forgets whatever the policy carries between decisions (e.g. a warm start).
template <class P, class E>
concept Policy = Environment<E> && requires(P& p, const typename E::Observation& obs, const typename E::Task& task) {
  { p.act(obs, task) } -> std::convertible_to<const typename E::Action&>;
  p.reset();
};

// A policy with a parameter vector θ that an optimizer searches over.
template <class P, class E>
concept ParametricPolicy = Policy<P, E> && requires(P& p, const P& cp, const Eigen::VectorXd& theta) {
  { cp.parameterCount() } -> std::convertible_to<int>;
  p.setParameters(theta);
  { cp.parameters() } -> std::convertible_to<const Eigen::VectorXd&>;
};

}  // namespace romrl
