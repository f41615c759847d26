#pragma once
// Definitions of WalkingLoop (included by walking_loop.hpp).
#include <string>
#include <type_traits>
#include <utility>

namespace romrl {

namespace walking_loop_detail {
// Whether O is an observer (it has an event of the driver or of the walking environment)
// rather than a callable f(t, simData, controller).
template <class O, class Env>
concept WalkObserver = requires(O& o, const Env& e) { o.onReset(e); } ||
                       requires(O& o, const Env& e, const Plan& p) { o.onPlan(e, p); } ||
                       requires(O& o, const Env& e, const StepResult& r) { o.onStep(e, r); } ||
                       requires(O& o, const Env& e, const EpisodeResult& r) { o.onEnd(e, r); } ||
                       requires(O& o) { o.stopRequested(); } || requires(O& o, const Env& e) { o.onTickStart(e); } ||
                       requires(O& o, const Env& e, const typename Env::ControlTick& k) { o.onControlTick(e, k); } ||
                       requires(O& o, const Env& e, const typename Env::Touchdown& d) { o.onTouchdown(e, d); } ||
                       requires(O& o) { o.rolloutLog(); };
}  // namespace walking_loop_detail

template <class P, class SimVariant, class ControlVariant, RobotSimulator Sim>
template <class Observer>
WalkResult WalkingLoop<P, SimVariant, ControlVariant, Sim>::run(const WalkingTask& task,
                                                                const Eigen::Ref<const Eigen::VectorXd>& theta,
                                                                RolloutLog* log, Observer&& observer) {
  WalkResult res;
  if (theta.size() != planner_.thetaSize()) {
    res.outcome = Outcome::Diverged;
    res.message = "theta has " + std::to_string(theta.size()) + " entries, the planner's ROM needs " +
                  std::to_string(planner_.thetaSize());
    return res;
  }
  PlannerPolicy<P> policy(planner_, theta);
  WalkCounts counts;
  StepRecorder steps;
  SimulatorLog simLog{log};
  StageTimer timer;
  using O = std::remove_reference_t<Observer>;
  const EpisodeResult e = [&] {
    if constexpr (std::is_same_v<std::remove_cv_t<O>, NoObserver>) {
      return runEpisode(env_, policy, task, counts, steps, simLog, timer);
    } else if constexpr (walking_loop_detail::WalkObserver<O, Env>) {
      return runEpisode(env_, policy, task, counts, steps, simLog, observer, timer);
    } else {
      TickCallback<O> callback{observer};
      return runEpisode(env_, policy, task, counts, steps, simLog, callback, timer);
    }
  }();
  res.outcome = env_.outcome();
  res.message = env_.message();
  if (e.steps == 0 && res.outcome != Outcome::Running) return res;  // refused at reset(): nothing ran
  if (res.outcome == Outcome::Running) res.message.clear();
  res.time = env_.time();
  res.ticks = env_.ticks();
  res.qpFailures = counts.qpFailures;
  res.plannerCalls = counts.plannerCalls;
  res.plannerStatus = counts.plannerStatus;
  res.steps = steps.takeSteps();
  res.torqueCost = steps.torqueCost();
  res.times = timer.times();
  if (env_.options().recordQpTimes) res.qpSolveSeconds = timer.takeQpSolveSeconds();
  res.summary = summarizeSteps(res.steps, env_.options().settleTime);
  return res;
}

}  // namespace romrl
