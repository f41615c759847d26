#pragma once
// Definitions of WalkingLoop (included by walking_loop.hpp).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <type_traits>

#include "romrl/core/timer.hpp"

namespace romrl {

inline PlannerOptions walkingPlannerOptions(const control::WalkingSettings& settings) {
  PlannerOptions o = settings.timing.double_support > 0.0 ? PlannerOptions{} : PlannerOptions::fixedSpring();
  o.double_support = settings.timing.double_support;
  o.solver.time_limit = 1.0;
  return o;
}

inline WalkSummary summarizeSteps(const std::vector<StepRecord>& steps, double settleTime) {
  WalkSummary s;
  const StepRecord* first = nullptr;
  const StepRecord* last = nullptr;
  double cost = 0.0;
  for (const StepRecord& r : steps) {
    if (r.time < settleTime) continue;
    if (!first) first = &r;
    last = &r;
    ++s.steps;
    s.stride_mean += r.stride;
    s.side_step_mean += r.side_step;
    s.pelvis_height_mean += r.pelvis_height;
    s.stride_max_error = std::max(s.stride_max_error, std::abs(r.stride - r.stride_desired));
    cost += r.torque_cost;
  }
  if (s.steps == 0) return s;
  s.stride_mean /= s.steps;
  s.side_step_mean /= s.steps;
  s.pelvis_height_mean /= s.steps;
  if (last->time > first->time) {
    s.yaw_rate = (last->yaw - first->yaw) / (last->time - first->time);
    s.torque_cost_per_second = (cost - first->torque_cost) / (last->time - first->time);
  }
  return s;
}

template <class P, class SimVariant, class ControlVariant>
template <class Observer>
WalkResult WalkingLoop<P, SimVariant, ControlVariant>::run(const PlannerTask& taskIn, const Eigen::Ref<const Eigen::VectorXd>& theta,
                                        RolloutLog* log, Observer&& observer) {
  WalkResult res;
  const WalkOptions& o = options_;
  const double ctrlDt = o.sim.controlPeriod;
  if (!(o.duration >= 0.0) || !std::isfinite(o.duration) || !(o.plannerPeriod >= ctrlDt) ||
      !(o.plannerDelay >= 0.0) || !(o.plannerDelay < o.plannerPeriod) || !std::isfinite(taskIn.ground_incline) ||
      std::abs(taskIn.ground_incline) > 0.5) {
    res.outcome = Outcome::Diverged;
    res.message = "invalid walk options or task (duration, planner period/delay, incline)";
    return res;
  }
  if (theta.size() != planner_.thetaSize()) {
    res.outcome = Outcome::Diverged;
    res.message = "theta has " + std::to_string(theta.size()) + " entries, the planner's ROM needs " +
                  std::to_string(planner_.thetaSize());
    return res;
  }
  PlannerTask task = taskIn;
  task.step_duration = o.controller.timing.single_support;

  SimulatorOptions so = o.sim;
  so.incline = task.ground_incline;
  Simulator<SimVariant> sim(simModel_, so);
  StandingPose pose = standingPose(simModel_, task.ground_incline);
  if (o.standAtTaskHeight && pose.converged) {
    // Start at the planner's CoM height: one correction of the pelvis height by the CoM
    // error (the CoM moves with the pelvis nearly one to one when the legs extend).
    simModel_.setState(simData_, pose.q, pose.v);
    const double h = simModel_.comPosition(simData_).z() -
                     simModel_.pointPosition(simData_, simModel_.toeBody(Side::Left), SimModel::toeMid()).z();
    const StandingPose p2 = standingPose(simModel_, task.ground_incline, cassie::kNominalPelvisHeight + task.com_height - h);
    if (p2.converged) pose = p2;
  }
  if (!pose.converged || sim.setState(pose.q, pose.v) != Outcome::Running) {
    res.outcome = Outcome::Diverged;
    res.message = "no standing initial state: " + sim.message();
    return res;
  }
  Controller ctrl(controlModel_, o.controller, task.ground_incline);
  ctrl.setTask(task);
  planner_.reset();

  const long plannerEvery = std::max(1L, std::lround(o.plannerPeriod / ctrlDt));
  const long delayTicks = std::lround(o.plannerDelay / ctrlDt);
  Plan pending;
  long pendingDue = -1;
  long tick = 0;
  const double Tss = o.controller.timing.single_support;
  const double rate = task.turning_rate;
  double yaw0 = 0.0, yawPrev = 0.0, yawUnwrapped = 0.0;  // the pelvis yaw, continuous over turns
  bool haveYaw0 = false;
  control::GaitState lastState = o.controller.initialState;
  double stepCost = 0.0, stepStart = 0.0;
  res.steps.reserve(static_cast<std::size_t>(o.duration / Tss) + 4);
  if (recordQpTimes) res.qp_solve_seconds.reserve(static_cast<std::size_t>(o.duration / ctrlDt) + 4);
  const Eigen::Vector3d n(std::sin(task.ground_incline), 0.0, std::cos(task.ground_incline));
  double controllerSeconds = 0.0;

  auto controller = [&](double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v, Eigen::Ref<Eigen::VectorXd> u) {
    Stopwatch sw;
    bool simSet = false;
    auto simState = [&]() -> typename SimModel::Data& {
      if (!simSet) simModel_.setStateLazy(simData_, q, v);  // touchdowns read positions only
      simSet = true;
      return simData_;
    };
    map_.map(q, v, qc_, vc_);
    controlModel_.setState(controlData_, qc_, vc_);
    {
      // The floating base is the same coordinates in both models.
      const double yawNow = control::yawOf(controlModel_.bodyRotation(controlData_, controlModel_.pelvisBody()));
      if (!haveYaw0) {
        yaw0 = yawPrev = yawUnwrapped = yawNow;
        haveYaw0 = true;
      }
      yawUnwrapped += std::remainder(yawNow - yawPrev, 2.0 * std::numbers::pi);
      yawPrev = yawNow;
    }
    // Policy: plan from this tick's state; the plan is used `delay` later.
    if (tick % plannerEvery == 0) {
      Stopwatch ps;
      // The ROM state in the coordinates the OSC tracks the plan in (the QP model's), or
      // from the simulated robot's kinematics (springs included).
      PlannerState ps_in;
      if (o.plannerStateFromSimulatedModel) {
        Stance stance;
        double phase;
        control::GaitPhase gp;
        ctrl.modeAt(t, stance, phase, gp);
        ps_in = control::pivotPlannerState(embedding_, simState(), embeddingData_, t, stance, phase,
                                           gp.stance == control::StanceFoot::kBoth);
      } else {
        ps_in = ctrl.plannerState(t, controlData_);
      }
      const Plan& plan = planner_.plan(ps_in, task, theta);
      ++res.planner_calls;
      ++res.planner_status[static_cast<std::size_t>(plan.status)];
      if (delayTicks == 0) ctrl.setPlan(plan);
      else {
        pending = plan;
        pendingDue = tick + delayTicks;
      }
      res.times.planner += ps.seconds();
    }
    if (pendingDue == tick) {
      ctrl.setPlan(pending);
      pendingDue = -1;
    }
    const control::QpStatus st = ctrl.update(t, controlData_);
    if (st != control::QpStatus::kOptimal) ++res.qp_failures;
    const double qpSec = ctrl.osc().lastSolveSeconds();
    res.times.qp += qpSec;
    if (recordQpTimes) res.qp_solve_seconds.push_back(qpSec);
    u = ctrl.u();

    // Touchdown bookkeeping: the end of a single support.
    const control::GaitPhase& g = ctrl.lastTick().gait;
    const bool wasSingle = lastState == control::GaitState::kLeftSupport || lastState == control::GaitState::kRightSupport;
    if (g.state != lastState && wasSingle && tick > 0) {
      const Stance stance = lastState == control::GaitState::kLeftSupport ? Stance::Left : Stance::Right;
      typename SimModel::Data& sd = simState();
      const Eigen::Vector3d ps = embedding_.footPosition(sd, stance);
      const Eigen::Vector3d pn = embedding_.footPosition(sd, otherStance(stance));
      const double yaw = control::yawOf(simModel_.bodyRotation(sd, simModel_.pelvisBody()));
      const Eigen::Vector3d d = control::yawRotation(yaw).transpose() * (pn - ps);
      StepRecord r;
      r.index = static_cast<int>(res.steps.size());
      r.time = t;
      r.stance = stance;
      r.stride = d.x();
      r.side_step = std::abs(d.y());
      r.stride_desired = task.stride_length;
      const Plan& pl = ctrl.plan();
      int mode = 0;
      for (int i = 0; i < pl.n_modes; ++i)
        if (pl.modes[static_cast<std::size_t>(i)].stance == stance) {
          mode = i;
          break;
        }
      if (pl.usable()) r.stride_planned = pl.footsteps_local[static_cast<std::size_t>(mode)].x();
      const Eigen::Vector3d pelvis = simModel_.pointPosition(sd, simModel_.pelvisBody(), Eigen::Vector3d::Zero());
      r.pelvis_height = pelvis.z() + (n.x() * pelvis.x()) / n.z();
      r.yaw = yawUnwrapped;
      r.yaw_desired = yaw0 + rate * t;
      r.torque_cost = stepCost;
      r.mean_torque_sq = t > stepStart ? stepCost / (t - stepStart) : 0.0;
      res.steps.push_back(r);
      stepCost = 0.0;
      stepStart = t;
    }
    lastState = g.state;
    if constexpr (!std::is_same_v<std::decay_t<Observer>, NoObserver>) observer(t, simState(), ctrl);
    const double uu = u.squaredNorm() * ctrlDt;
    stepCost += uu;
    res.torque_cost += uu;
    ++tick;
    const double sec = sw.seconds();
    controllerSeconds += sec;
    res.times.model += sec - qpSec;
  };
  // The planner time is inside the controller call; keep the stages disjoint.
  Stopwatch loop;
  const Outcome out = sim.stepTo(o.duration, controller, log);
  res.times.total = loop.seconds();
  res.outcome = out;
  res.message = sim.message();
  res.time = sim.time();
  res.ticks = tick;
  res.times.model -= res.times.planner;
  res.times.simulation = res.times.total - controllerSeconds;
  res.summary = summarizeSteps(res.steps, o.settleTime);
  return res;
}

}  // namespace romrl
