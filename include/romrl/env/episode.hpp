#pragma once
// The episode driver: one episode of an Environment under a Policy, with observers. Every
// rollout runs through it: training (learn::RolloutWorkers), walk, evaluate, replay (the
// WalkingLoop), so a replay of a training generation is the episode that trained.
//
//   EpisodeResult e = runEpisode(env, policy, task);                 // no observer: nothing else runs
//   EpisodeResult e = runEpisode(env, policy, task, steps, timer);   // observers, called in this order
//
// The environment is its core; what an episode records is up to its observers. An observer
// is any object with some of these members, found by detection (ensmallen's callbacks); a
// member it does not have costs nothing, and with no observer the loop is the bare one:
//
//   void onReset(const Env&)                        after reset(task) and the policy's reset
//   bool stopRequested()                            before each decision: true ends the episode (Cancelled)
//   void onPlan(const Env&, const Env::Action&)     after each decision, before its step
//   void onStep(const Env&, const StepResult&)      after each step
//   void onEnd(const Env&, const EpisodeResult&)    once, when the episode is over
//
// An environment that runs inner ticks forwards the observers to step(action, observers)
// (an ObserverSet) and calls its own events there: CassieWalkingEnv's onTickStart,
// onControlTick, onTouchdown and rolloutLog() (env/walk_observers.hpp has the standard ones).
// A member with one of these names but the wrong signature is a compile error that says so.
#include <atomic>
#include <concepts>
#include <tuple>
#include <type_traits>
#include <utility>

#include "romrl/env/environment.hpp"
#include "romrl/env/episode_outcome.hpp"

namespace romrl {

struct EpisodeResult {
  double ret = 0.0;        // Σ of the scored rewards
  int scoredSteps = 0;     // policy steps that counted
  int steps = 0;           // all policy steps, warm-up included
  double simulated = 0.0;  // s
  EpisodeOutcome outcome = EpisodeOutcome::Diverged;
};

// How a terminated episode ended: an environment that knows says so through
// episodeOutcome() (the Cassie walking environment); any other counts it as a fall.
template <class Env>
EpisodeOutcome terminationOf(const Env& env) {
  if constexpr (requires { { env.episodeOutcome() } -> std::same_as<EpisodeOutcome>; }) {
    return env.episodeOutcome();
  } else {
    return EpisodeOutcome::Fallen;
  }
}

// The observers of one episode, by reference, in call order. An environment's step(action,
// observers) calls its events with forEach.
template <class... Os>
class ObserverSet {
 public:
  explicit ObserverSet(Os&... os) noexcept : os_(os...) {}
  static constexpr bool empty = sizeof...(Os) == 0;
  template <class F>
  void forEach(F&& f) {
    std::apply([&](Os&... o) { (f(o), ...); }, os_);
  }

 private:
  std::tuple<Os&...> os_;
};

// A stop flag as an observer: set, the episode ends before its next decision (Cancelled).
// A null flag never stops.
struct StopFlag {
  const std::atomic<bool>* flag = nullptr;
  bool stopRequested() const noexcept { return flag && flag->load(std::memory_order_relaxed); }
};

namespace episode_detail {

// Whether O declares a (non-template) member of the name: then it must fit its event.
template <class O> concept NamesOnReset = requires { &O::onReset; };
template <class O> concept NamesOnPlan = requires { &O::onPlan; };
template <class O> concept NamesOnStep = requires { &O::onStep; };
template <class O> concept NamesOnEnd = requires { &O::onEnd; };
template <class O> concept NamesStopRequested = requires { &O::stopRequested; };

template <class O, class Env> concept ObservesReset = requires(O& o, const Env& e) { o.onReset(e); };
template <class O, class Env>
concept ObservesPlan = requires(O& o, const Env& e, const typename Env::Action& a) { o.onPlan(e, a); };
template <class O, class Env> concept ObservesStep = requires(O& o, const Env& e, const StepResult& r) { o.onStep(e, r); };
template <class O, class Env>
concept ObservesEnd = requires(O& o, const Env& e, const EpisodeResult& r) { o.onEnd(e, r); };
template <class O> concept CanStop = requires(O& o) { { o.stopRequested() } -> std::convertible_to<bool>; };

template <class O, class Env>
constexpr void checkObserver() {
  static_assert(!NamesOnReset<O> || ObservesReset<O, Env>,
                "episode observer: onReset must be callable as onReset(const Env&)");
  static_assert(!NamesOnPlan<O> || ObservesPlan<O, Env>,
                "episode observer: onPlan must be callable as onPlan(const Env&, const Env::Action&)");
  static_assert(!NamesOnStep<O> || ObservesStep<O, Env>,
                "episode observer: onStep must be callable as onStep(const Env&, const StepResult&)");
  static_assert(!NamesOnEnd<O> || ObservesEnd<O, Env>,
                "episode observer: onEnd must be callable as onEnd(const Env&, const EpisodeResult&)");
  static_assert(!NamesStopRequested<O> || CanStop<O>, "episode observer: stopRequested() must return bool");
}

}  // namespace episode_detail

// Runs one episode of `policy` in `env` on `task`: reset, then a decision and a step until
// the environment terminates (a failure: terminationOf(env)) or truncates (its time limit:
// Success). The return is the sum of the scored rewards, cut off by a fall (no penalty), as
// in the paper (Algorithm 1's inner loop).
template <class Env, class Pol, class... Observers>
  requires Environment<Env> && Policy<Pol, Env>
EpisodeResult runEpisode(Env& env, Pol& policy, const typename Env::Task& task, Observers&... observers) {
  using namespace episode_detail;
  (checkObserver<Observers, Env>(), ...);
  ObserverSet<Observers...> set(observers...);
  EpisodeResult res;
  const typename Env::Observation* obs = &env.reset(task);
  policy.reset();
  set.forEach([&](auto& o) {
    if constexpr (ObservesReset<std::decay_t<decltype(o)>, Env>) o.onReset(std::as_const(env));
  });
  auto finish = [&] {
    res.simulated = env.time();
    set.forEach([&](auto& o) {
      if constexpr (ObservesEnd<std::decay_t<decltype(o)>, Env>) o.onEnd(std::as_const(env), std::as_const(res));
    });
    return res;
  };
  if (env.done()) {
    res.outcome = terminationOf(env);
    return finish();
  }
  while (true) {
    bool stop = false;
    set.forEach([&](auto& o) {
      if constexpr (CanStop<std::decay_t<decltype(o)>>) stop = stop || o.stopRequested();
    });
    if (stop) {
      res.outcome = EpisodeOutcome::Cancelled;
      break;
    }
    const auto& action = policy.act(*obs, env.task());
    set.forEach([&](auto& o) {
      if constexpr (ObservesPlan<std::decay_t<decltype(o)>, Env>) o.onPlan(std::as_const(env), action);
    });
    StepResult r;
    if constexpr (ObserverSet<Observers...>::empty || !requires { env.step(action, set); })
      r = env.step(action);
    else
      r = env.step(action, set);
    set.forEach([&](auto& o) {
      if constexpr (ObservesStep<std::decay_t<decltype(o)>, Env>) o.onStep(std::as_const(env), std::as_const(r));
    });
    ++res.steps;
    if (r.scored) {
      res.ret += r.reward;
      ++res.scoredSteps;
    }
    obs = &env.observation();
    if (r.terminated) {
      res.outcome = terminationOf(env);
      break;
    }
    if (r.truncated) {
      res.outcome = EpisodeOutcome::Success;
      break;
    }
  }
  return finish();
}

}  // namespace romrl
