#pragma once
// One episode of the learning loop (Algorithm 1's inner loop): reset the environment on
// a task, let the policy act at every decision, sum the scored rewards. The return is cut
// off by a fall (no penalty), as in the paper.
#include <atomic>
#include <cstdint>

#include "romrl/env/environment.hpp"
#include "romrl/env/episode_outcome.hpp"

namespace romrl::learn {

// EpisodeOutcome is the environment layer's (env/episode_outcome.hpp); learn:: names it too.
using ::romrl::EpisodeOutcome;

struct EpisodeResult {
  double ret = 0.0;        // Σ of the scored rewards
  int scoredSteps = 0;     // policy steps that counted
  int steps = 0;           // all policy steps, warm-up included
  double simulated = 0.0;  // s
  EpisodeOutcome outcome = EpisodeOutcome::Diverged;
};

// Runs one episode. `failure(env)` maps a terminated episode to Fallen or Diverged
// (environment specific); `stop`, when given and set, cancels between two decisions.
template <class Env, class Pol, class Failure>
  requires Environment<Env> && Policy<Pol, Env>
EpisodeResult runEpisode(Env& env, Pol& policy, const typename Env::Task& task, Failure&& failure,
                         const std::atomic<bool>* stop = nullptr) {
  EpisodeResult res;
  const typename Env::Observation* obs = &env.reset(task);
  policy.reset();
  if (env.done()) {
    res.outcome = failure(env);
    res.simulated = env.time();
    return res;
  }
  while (true) {
    if (stop && stop->load(std::memory_order_relaxed)) {
      res.outcome = EpisodeOutcome::Cancelled;
      break;
    }
    const auto& action = policy.act(*obs, env.task());
    const StepResult r = env.step(action);
    ++res.steps;
    if (r.scored) {
      res.ret += r.reward;
      ++res.scoredSteps;
    }
    obs = &env.observation();
    if (r.terminated) {
      res.outcome = failure(env);
      break;
    }
    if (r.truncated) {
      res.outcome = EpisodeOutcome::Success;
      break;
    }
  }
  res.simulated = env.time();
  return res;
}

}  // namespace romrl::learn
