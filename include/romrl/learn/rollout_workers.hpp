#pragma once
// One environment and one policy per worker thread, and the rollout function the
// evaluators call: f(worker, θ, task) → RolloutResult. Environments and policies are
// built once by the user's factories (they own per-thread workspaces; the robot models
// they point to are shared read-only).
//
// A Judge (optional) is an episode observer with bool viable() const, one per worker, that
// says how the episode went beyond its return: GaitJudge (env/walk_observers.hpp) judges a
// walk periodic and on task, which the viable-ranks fitness ranks by (learn/fitness.hpp).
// A judge with double cost() const also gives RolloutResult::cost (GaitJudge: the periodic
// stretch's torque cost, which viable-cost ranks by). Without one, RolloutResult::viable
// stays −1 (not judged) and cost NaN.
#include <Eigen/Core>

#include <atomic>
#include <concepts>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "romrl/core/timer.hpp"
#include "romrl/env/environment.hpp"
#include "romrl/learn/episode.hpp"
#include "romrl/learn/rollout_evaluator.hpp"

namespace romrl::learn {

// No judge: nothing is attached to the episode but the stop flag.
struct NoJudge {};

template <class J>
concept EpisodeJudge = std::copy_constructible<J> && requires(const J& j) {
  { j.viable() } -> std::convertible_to<bool>;
};

template <class Env, class Pol, class Judge = NoJudge>
  requires Environment<Env> && ParametricPolicy<Pol, Env> && (std::same_as<Judge, NoJudge> || EpisodeJudge<Judge>)
class RolloutWorkers {
 public:
  using Task = typename Env::Task;  // what the evaluators hand each rollout
  using EnvFactory = std::function<std::unique_ptr<Env>()>;
  using PolicyFactory = std::function<std::unique_ptr<Pol>()>;

  // judge: copied to every worker (its criteria).
  RolloutWorkers(int workers, EnvFactory makeEnv, PolicyFactory makePolicy, const Judge& judge = Judge{}) {
    if (workers < 1) throw std::invalid_argument("RolloutWorkers: need at least one worker");
    for (int w = 0; w < workers; ++w) {
      envs_.push_back(makeEnv());
      policies_.push_back(makePolicy());
      judges_.push_back(judge);
      if (!envs_.back() || !policies_.back()) throw std::invalid_argument("RolloutWorkers: a factory returned null");
    }
  }

  int size() const noexcept { return static_cast<int>(envs_.size()); }
  int parameterCount() const { return policies_.front()->parameterCount(); }
  Env& environment(int w) { return *envs_.at(static_cast<std::size_t>(w)); }
  Pol& policy(int w) { return *policies_.at(static_cast<std::size_t>(w)); }
  // Set, the running episodes end at their next decision (outcome Cancelled).
  void setStopFlag(const std::atomic<bool>* stop) noexcept { stop_ = stop; }

  // One episode of θ on `task` with worker w's environment and policy.
  RolloutResult operator()(int w, const Eigen::VectorXd& theta, const typename Env::Task& task) {
    Stopwatch sw;
    Env& env = environment(w);
    Pol& pol = policy(w);
    pol.setParameters(theta);
    StopFlag stop{stop_};
    RolloutResult r;
    EpisodeResult e;
    if constexpr (std::same_as<Judge, NoJudge>) {
      e = runEpisode(env, pol, task, stop);
    } else {
      Judge& judge = judges_[static_cast<std::size_t>(w)];
      e = runEpisode(env, pol, task, stop, judge);
      r.viable = judge.viable() ? 1 : 0;
      if constexpr (requires { { judge.cost() } -> std::convertible_to<double>; }) r.cost = judge.cost();
    }
    r.ret = e.ret;
    r.outcome = e.outcome;
    r.steps = e.scoredSteps;
    r.simulated = e.simulated;
    r.seconds = sw.seconds();
    return r;
  }

 private:
  std::vector<std::unique_ptr<Env>> envs_;
  std::vector<std::unique_ptr<Pol>> policies_;
  std::vector<Judge> judges_;
  const std::atomic<bool>* stop_ = nullptr;
};

}  // namespace romrl::learn
