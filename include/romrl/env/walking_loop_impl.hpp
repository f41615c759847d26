#pragma once
// Definitions of WalkingLoop (included by walking_loop.hpp).
#include <string>
#include <utility>

#include "romrl/core/timer.hpp"

namespace romrl {

template <class P, class SimVariant, class ControlVariant, RobotSimulator Sim>
template <class Observer>
WalkResult WalkingLoop<P, SimVariant, ControlVariant, Sim>::run(const PlannerTask& task,
                                                                const Eigen::Ref<const Eigen::VectorXd>& theta,
                                                                RolloutLog* log, Observer&& observer) {
  WalkResult res;
  if (theta.size() != planner_.thetaSize()) {
    res.outcome = Outcome::Diverged;
    res.message = "theta has " + std::to_string(theta.size()) + " entries, the planner's ROM needs " +
                  std::to_string(planner_.thetaSize());
    return res;
  }
  const WalkingObservation* obs = &env_.reset(task);
  if (env_.done() && env_.outcome() != Outcome::Running) {
    res.outcome = env_.outcome();
    res.message = env_.message();
    return res;
  }
  planner_.reset();
  PlannerPolicy<P> policy(planner_, theta);
  Stopwatch loop;
  while (!env_.done()) {
    Stopwatch ps;
    const Plan& plan = policy.act(*obs, obs->task);
    ++res.plannerCalls;
    ++res.plannerStatus[static_cast<std::size_t>(plan.status)];
    res.times.planner += ps.seconds();
    env_.step(plan, log, observer);
    obs = &env_.observation();
  }
  res.times.total = loop.seconds();
  res.outcome = env_.outcome();
  res.message = env_.message();
  if (res.outcome == Outcome::Running) res.message.clear();
  res.time = env_.time();
  res.ticks = env_.ticks();
  res.qpFailures = env_.qpFailures();
  res.steps = env_.steps();
  res.torqueCost = env_.torqueCost();
  const StageTimes& et = env_.times();
  res.times.simulation = et.simulation;
  res.times.model = et.model;
  res.times.qp = et.qp;
  if (env_.options().recordQpTimes) res.qpSolveSeconds = env_.qpSolveSeconds();
  res.summary = summarizeSteps(res.steps, env_.options().settleTime);
  return res;
}

}  // namespace romrl
