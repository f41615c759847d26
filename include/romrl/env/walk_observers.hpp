#pragma once
// The walk's instrumentation, as observers of the episode driver (env/episode.hpp) over the
// Cassie walking environment (CassieWalkingEnv): the environment runs the dynamics and the
// reward; these record what a walk reports. WalkingLoop attaches all four; training none.
//
//   StepRecorder   one StepRecord per touchdown (stride, side step, pelvis height, yaw
//                  against the task, torque cost), and ∫ uᵀu dt over the episode
//   WalkCounts     planner calls by status, QP failures
//   StageTimer     wall time per stage (simulation, model + QP setup, QP solve, planner),
//                  in the manner of MuJoCo MPC's testspeed; every QP solve time on request
//   GaitJudge      a StepRecorder that judges the walk as it ends: periodic and on task
//                  (env/periodic_gait.hpp), the verdict eval gives a grid cell; training
//                  attaches it for the viable-ranks fitness (learn/fitness.hpp)
//   SimulatorLog   the simulator's 100 Hz rows (RolloutLog), when the simulator keeps them
//   TickCallback   a callable f(t, simData, controller) after every control tick
//
// Each allocates only in onReset (reserving for the episode's length), never per tick.
#include <Eigen/Core>

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <vector>

#include "romrl/control/walking/walking_controller.hpp"
#include "romrl/core/side.hpp"
#include "romrl/core/timer.hpp"
#include "romrl/env/environment.hpp"
#include "romrl/env/episode.hpp"
#include "romrl/env/periodic_gait.hpp"
#include "romrl/env/walk_options.hpp"
#include "romrl/planner/types.hpp"
#include "romrl/sim/rollout_log.hpp"

namespace romrl {

// Touchdown records and the torque cost.
class StepRecorder {
 public:
  template <class Env>
  void onReset(const Env& env) {
    const auto& o = env.options();
    steps_.clear();
    steps_.reserve(static_cast<std::size_t>(o.duration / o.controller.timing.singleSupport) + 4);
    haveYaw0_ = false;
    yaw0_ = yawPrev_ = yawUnwrapped_ = 0.0;
    stepCost_ = pendingCost_ = stepStart_ = torqueCost_ = 0.0;
  }

  template <class Env, class Tick>
  void onControlTick(const Env& env, const Tick& k) {
    // The previous tick's cost belongs to the step it ran in: a touchdown at this tick
    // closes the step before this tick's torques count.
    stepCost_ += pendingCost_;
    // The pelvis yaw, continuous over turns (the floating base is the same coordinates in
    // the simulated and the controller's model).
    const double yawNow = control::yawOf(k.controlModel.bodyRotation(k.controlData, k.controlModel.pelvisBody()));
    if (!haveYaw0_) {
      yaw0_ = yawPrev_ = yawUnwrapped_ = yawNow;
      haveYaw0_ = true;
    }
    yawUnwrapped_ += std::remainder(yawNow - yawPrev_, 2.0 * std::numbers::pi);
    yawPrev_ = yawNow;
    const double uu = k.u.squaredNorm() * env.options().sim.controlPeriod;
    pendingCost_ = uu;
    torqueCost_ += uu;
  }

  template <class Env, class Touchdown>
  void onTouchdown(const Env& env, const Touchdown& d) {
    const auto& simModel = env.simModel();
    const auto& task = env.task();
    auto& sd = d.simData;
    const Eigen::Vector3d ps = env.embedding().footPosition(sd, d.stance);
    const Eigen::Vector3d pn = env.embedding().footPosition(sd, opposite(d.stance));
    const double yaw = control::yawOf(simModel.bodyRotation(sd, simModel.pelvisBody()));
    const Eigen::Vector3d dp = control::yawRotation(yaw).transpose() * (pn - ps);
    StepRecord r;
    r.index = static_cast<int>(steps_.size());
    r.time = d.t;
    r.stance = d.stance;
    r.stride = dp.x();
    r.sideStep = std::abs(dp.y());
    r.strideDesired = task.strideLength;
    const Plan& pl = d.controller.plan();
    int mode = 0;
    for (int i = 0; i < pl.nModes; ++i)
      if (pl.modes[static_cast<std::size_t>(i)].stance == d.stance) {
        mode = i;
        break;
      }
    if (pl.usable()) r.stridePlanned = pl.footstepsLocal[static_cast<std::size_t>(mode)].x();
    const Eigen::Vector3d pelvis = simModel.pointPosition(sd, simModel.pelvisBody(), Eigen::Vector3d::Zero());
    const double incline = task.groundIncline;
    const Eigen::Vector3d n(std::sin(incline), 0.0, std::cos(incline));
    r.pelvisHeight = pelvis.z() + (n.x() * pelvis.x()) / n.z();
    r.yaw = yawUnwrapped_;
    r.yawDesired = yaw0_ + task.turningRate * d.t;
    r.torqueCost = stepCost_;
    r.meanTorqueSq = d.t > stepStart_ ? stepCost_ / (d.t - stepStart_) : 0.0;
    steps_.push_back(r);
    stepCost_ = 0.0;
    stepStart_ = d.t;
  }

  const std::vector<StepRecord>& steps() const noexcept { return steps_; }
  std::vector<StepRecord> takeSteps() noexcept { return std::move(steps_); }
  double torqueCost() const noexcept { return torqueCost_; }  // ∫ uᵀu dt, N²m²s

 private:
  std::vector<StepRecord> steps_;
  double yaw0_ = 0.0, yawPrev_ = 0.0, yawUnwrapped_ = 0.0;
  bool haveYaw0_ = false;
  double stepCost_ = 0.0, pendingCost_ = 0.0, stepStart_ = 0.0, torqueCost_ = 0.0;
};

// Judges the episode's gait when it ends, with the criteria of a 6 s grid cell by default
// (windows after 2 s: tools/milestone.sh's 6 s setting, a training episode's length).
class GaitJudge : public StepRecorder {
 public:
  GaitJudge() { criteria_.settleTime = 2.0; }
  explicit GaitJudge(const ViabilityCriteria& c) : criteria_(c) {}

  template <class Env>
  void onEnd(const Env& env, const EpisodeResult& e) {
    const Outcome o = e.outcome == EpisodeOutcome::Success  ? Outcome::Running
                      : e.outcome == EpisodeOutcome::Fallen ? Outcome::Fallen
                                                            : Outcome::Diverged;
    verdict_ = judgeGait(steps(), o, env.task(), criteria_);
  }
  // The last episode's verdict: viable() = walked it all, periodic, on task.
  const CellVerdict& verdict() const noexcept { return verdict_; }
  bool viable() const noexcept { return verdict_.viable(); }
  // The periodic stretch's torque cost H (N²m²/s) of a viable gait, NaN otherwise.
  double cost() const noexcept { return verdict_.viable() ? verdict_.gait.cost : std::numeric_limits<double>::quiet_NaN(); }
  const ViabilityCriteria& criteria() const noexcept { return criteria_; }

 private:
  ViabilityCriteria criteria_{};
  CellVerdict verdict_{};
};

// Planner calls by status, QP failures.
struct WalkCounts {
  int plannerCalls = 0;
  std::array<int, kPlanStatusCount> plannerStatus{};  // counts by PlanStatus
  long qpFailures = 0;

  template <class Env>
  void onReset(const Env&) noexcept {
    plannerCalls = 0;
    plannerStatus.fill(0);
    qpFailures = 0;
  }
  template <class Env>
  void onPlan(const Env&, const Plan& plan) noexcept {
    ++plannerCalls;
    ++plannerStatus[static_cast<std::size_t>(plan.status)];
  }
  template <class Env, class Tick>
  void onControlTick(const Env&, const Tick& k) noexcept {
    if (k.status != control::QpStatus::Optimal) ++qpFailures;
  }
};

// Wall time per stage. The planner's share is the time from the end of a step (or the
// reset) to the next plan; the model's, the control tick but its QP solve (the observers
// attached before this one included); the simulation's, the step but its control ticks.
class StageTimer {
 public:
  template <class Env>
  void onReset(const Env& env) {
    const auto& o = env.options();
    times_ = StageTimes{};
    recordQp_ = o.recordQpTimes;
    qpSeconds_.clear();
    if (recordQp_) qpSeconds_.reserve(static_cast<std::size_t>(o.duration / o.sim.controlPeriod) + 4);
    total_.restart();
    since_.restart();
  }
  template <class Env, class Action>
  void onPlan(const Env&, const Action&) noexcept {
    times_.planner += since_.seconds();
    since_.restart();
    controllerInStep_ = 0.0;
  }
  template <class Env>
  void onTickStart(const Env&) noexcept {
    tick_.restart();
  }
  template <class Env, class Tick>
  void onControlTick(const Env&, const Tick& k) {
    const double sec = tick_.seconds();
    const double qp = k.controller.osc().lastSolveSeconds();
    times_.qp += qp;
    times_.model += sec - qp;
    controllerInStep_ += sec;
    if (recordQp_) qpSeconds_.push_back(qp);
  }
  template <class Env>
  void onStep(const Env&, const StepResult&) noexcept {
    times_.simulation += since_.seconds() - controllerInStep_;
    since_.restart();
  }
  template <class Env>
  void onEnd(const Env&, const EpisodeResult&) noexcept {
    times_.total = total_.seconds();
  }

  const StageTimes& times() const noexcept { return times_; }
  // Every tick's QP solve time, s (with WalkOptionsBase::recordQpTimes).
  const std::vector<double>& qpSolveSeconds() const noexcept { return qpSeconds_; }
  std::vector<double> takeQpSolveSeconds() noexcept { return std::move(qpSeconds_); }

 private:
  StageTimes times_{};
  bool recordQp_ = false;
  std::vector<double> qpSeconds_;
  Stopwatch total_, since_, tick_;
  double controllerInStep_ = 0.0;
};

// The simulator's rows (RolloutLog, 100 Hz by default) into `log`; null records nothing.
// Only a simulator that keeps a log (romrl::Simulator) fills it.
struct SimulatorLog {
  RolloutLog* log = nullptr;
  RolloutLog* rolloutLog() const noexcept { return log; }
};

// A callable f(t, simData, controller) after every control tick (simData: the simulated
// model at the tick's state), for traces and custom metrics; it must not throw.
template <class F>
struct TickCallback {
  F& f;
  template <class Env, class Tick>
  void onControlTick(const Env&, const Tick& k) {
    f(k.t, k.simData(), k.controller);
  }
};

}  // namespace romrl
