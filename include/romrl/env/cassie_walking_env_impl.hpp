#pragma once
// Definitions of CassieWalkingEnv (included by cassie_walking_env.hpp).
#include <algorithm>
#include <cmath>
#include <exception>
#include <numbers>

#include "romrl/core/timer.hpp"

namespace romrl {

template <RobotSimulator Sim, class CV>
CassieWalkingEnv<Sim, CV>::CassieWalkingEnv(const SimModel& simModel, const ControlModel& controlModel, Options options)
    : simModel_(simModel), controlModel_(controlModel), options_(std::move(options)), map_(simModel, controlModel),
      simData_(simModel.makeData()), controlData_(controlModel.makeData()),
      embedding_(simModel, options_.controller.embedding), embeddingData_(embedding_.makeData()),
      qc_(Eigen::VectorXd::Zero(controlModel.nq())), vc_(Eigen::VectorXd::Zero(controlModel.nv())) {
  if constexpr (!std::is_same_v<SimModel, ControlModel>) {
    if (options_.foldKneeSprings)
      for (const char* side : {"left", "right"})
        map_.fold(simModel, controlModel, std::string("knee_joint_") + side, std::string("knee_") + side);
  }
  obs_.u = Eigen::VectorXd::Zero(simModel.nu());
}

template <RobotSimulator Sim, class CV>
void CassieWalkingEnv<Sim, CV>::end(Outcome o, std::string why) {
  outcome_ = o;
  message_ = std::move(why);
  done_ = true;
}

template <RobotSimulator Sim, class CV>
const typename CassieWalkingEnv<Sim, CV>::Observation& CassieWalkingEnv<Sim, CV>::reset(const Task& taskIn) {
  const Options& o = options_;
  done_ = false;
  outcome_ = Outcome::Running;
  message_.clear();
  steps_.clear();
  qpSeconds_.clear();
  times_ = StageTimes{};
  tick_ = 0;
  pendingDue_ = -1;
  qpFailures_ = 0;
  haveYaw0_ = false;
  yaw0_ = yawPrev_ = yawUnwrapped_ = 0.0;
  stepCost_ = stepStart_ = torqueCost_ = controllerSeconds_ = 0.0;
  lastReward_ = RewardTerms{};
  lastState_ = o.controller.initialState;
  task_ = walkTask(taskIn, o.controller);
  obs_.time = 0.0;
  obs_.task = task_;
  obs_.u.setZero();
  sim_.reset();
  ctrl_.reset();
  if (std::string why = o.validate(); !why.empty()) {
    end(Outcome::Diverged, "invalid walk options: " + why);
    return obs_;
  }
  if (std::string why = validateTask(task_); !why.empty()) {
    end(Outcome::Diverged, "invalid task: " + why);
    return obs_;
  }
  try {
    typename Sim::Options so = o.sim;
    so.incline = task_.groundIncline;
    sim_.emplace(simModel_, so);
    StandingPose pose = standingPose(simModel_, task_.groundIncline);
    if (o.standAtTaskHeight && pose.converged) {
      // Start at the planner's CoM height: one correction of the pelvis height by the CoM
      // error (the CoM moves with the pelvis nearly one to one when the legs extend).
      simModel_.setState(simData_, pose.q, pose.v);
      const double h = simModel_.comPosition(simData_).z() -
                       simModel_.pointPosition(simData_, simModel_.toeBody(Side::Left), SimModel::toeMid()).z();
      const StandingPose p2 =
          standingPose(simModel_, task_.groundIncline, cassie::kNominalPelvisHeight + task_.comHeight - h);
      if (p2.converged) pose = p2;
    }
    if (!pose.converged || sim_->setState(pose.q, pose.v, 0.0) != Outcome::Running) {
      end(Outcome::Diverged, "no standing initial state: " + sim_->message());
      return obs_;
    }
    ctrl_.emplace(controlModel_, o.controller, task_.groundIncline);
    ctrl_->setTask(task_);
  } catch (const std::exception& e) {
    end(Outcome::Diverged, std::string("cannot set up the episode: ") + e.what());
    return obs_;
  }
  plannerEvery_ = std::max(1L, std::lround(o.plannerPeriod / o.sim.controlPeriod));
  delayTicks_ = std::lround(o.plannerDelay / o.sim.controlPeriod);
  steps_.reserve(static_cast<std::size_t>(o.duration / o.controller.timing.singleSupport) + 4);
  if (o.recordQpTimes) qpSeconds_.reserve(static_cast<std::size_t>(o.duration / o.sim.controlPeriod) + 4);
  observe();
  if (!(o.duration > 0.0)) {
    done_ = true;  // nothing to simulate: the episode is over before it starts
    message_ = "zero duration";
  }
  return obs_;
}

template <RobotSimulator Sim, class CV>
void CassieWalkingEnv<Sim, CV>::observe() {
  Sim& sim = *sim_;
  Controller& ctrl = *ctrl_;
  const double t = sim.time();
  obs_.time = t;
  obs_.q = sim.q();
  obs_.v = sim.v();
  map_.map(obs_.q, obs_.v, qc_, vc_);
  controlModel_.setState(controlData_, qc_, vc_);
  control::GaitPhase gp;
  ctrl.modeAt(t, obs_.stance, obs_.phase, gp);
  obs_.doubleSupport = gp.doubleSupport;
  // The ROM state in the coordinates the OSC tracks the plan in (the QP model's), or
  // from the simulated robot's kinematics (springs included).
  if (options_.plannerStateFromSimulatedModel) {
    simModel_.setStateLazy(simData_, obs_.q, obs_.v);
    obs_.planner = control::pivotPlannerState(embedding_, simData_, embeddingData_, t, obs_.stance, obs_.phase,
                                              obs_.doubleSupport);
  } else {
    obs_.planner = ctrl.plannerState(t, controlData_);
  }
  const double period = options_.controller.timing.singleSupport + options_.controller.timing.doubleSupport;
  const RewardWeights& w = options_.reward;
  obs_.desiredVelocity = period > 0.0 ? std::clamp(task_.strideLength, -w.maxStride, w.maxStride) / period : 0.0;
}

template <RobotSimulator Sim, class CV>
template <class Observer>
StepResult CassieWalkingEnv<Sim, CV>::step(const Action& action, RolloutLog* log, Observer&& observer) {
  StepResult r;
  if (done_) {
    r.terminated = outcome_ != Outcome::Running;
    r.truncated = !r.terminated;
    r.scored = false;
    return r;
  }
  Sim& sim = *sim_;
  const Options& o = options_;
  const double dt = o.sim.controlPeriod;
  if (delayTicks_ == 0) ctrl_->setPlan(action);
  else {
    pending_ = action;
    pendingDue_ = tick_ + delayTicks_;
  }
  // To the next decision, or to the end of the episode (whichever comes first).
  const long endTick = std::lround(o.duration / dt);
  const long ticks = std::min(plannerEvery_, std::max(0L, endTick - tick_));
  const bool last = tick_ + ticks >= endTick;
  auto callback = [&](double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v, Eigen::Ref<Eigen::VectorXd> u) {
    controlTick(t, q, v, u, observer);
  };
  const double controllerBefore = controllerSeconds_;
  Stopwatch sw;
  Outcome out;
  const double tEnd = sim.time() + static_cast<double>(ticks) * dt;
  if constexpr (requires { sim.stepTo(tEnd, callback, log, false); }) {
    // No row at the end of an intermediate step: the next tick records it, with its control.
    out = sim.stepTo(tEnd, callback, log, last);
  } else {
    out = sim.stepTo(tEnd, callback);
  }
  const double stepSeconds = sw.seconds();
  times_.simulation += stepSeconds - (controllerSeconds_ - controllerBefore);
  times_.total += stepSeconds;
  if (out != Outcome::Running) {
    end(out, sim.message());
    r.terminated = true;
    r.scored = false;
    return r;
  }
  observe();
  // The reward of the state reached: torques, CoM velocity and height in the planner's frame.
  lastReward_ = walkingReward(obs_.u, obs_.planner.ydot.x(), obs_.planner.y.z(), task_.strideLength,
                              o.controller.timing.singleSupport + o.controller.timing.doubleSupport,
                              task_.comHeight, o.reward);
  r.reward = lastReward_.total;
  r.scored = obs_.time > o.warmup + 1e-9;
  if (last) {
    done_ = true;
    r.truncated = true;
  }
  return r;
}

template <RobotSimulator Sim, class CV>
template <class Observer>
void CassieWalkingEnv<Sim, CV>::controlTick(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                            Eigen::Ref<Eigen::VectorXd> u, Observer& observer) {
  Stopwatch sw;
  Controller& ctrl = *ctrl_;
  simSet_ = false;
  auto simState = [&]() -> typename SimModel::Data& {
    if (!simSet_) simModel_.setStateLazy(simData_, q, v);  // touchdowns read positions only
    simSet_ = true;
    return simData_;
  };
  map_.map(q, v, qc_, vc_);
  controlModel_.setState(controlData_, qc_, vc_);
  {
    // The floating base is the same coordinates in both models.
    const double yawNow = control::yawOf(controlModel_.bodyRotation(controlData_, controlModel_.pelvisBody()));
    if (!haveYaw0_) {
      yaw0_ = yawPrev_ = yawUnwrapped_ = yawNow;
      haveYaw0_ = true;
    }
    yawUnwrapped_ += std::remainder(yawNow - yawPrev_, 2.0 * std::numbers::pi);
    yawPrev_ = yawNow;
  }
  if (pendingDue_ == tick_) {
    ctrl.setPlan(pending_);
    pendingDue_ = -1;
  }
  const control::QpStatus st = ctrl.update(t, controlData_);
  if (st != control::QpStatus::Optimal) ++qpFailures_;
  const double qpSec = ctrl.osc().lastSolveSeconds();
  times_.qp += qpSec;
  if (options_.recordQpTimes) qpSeconds_.push_back(qpSec);
  u = ctrl.u();

  // Touchdown bookkeeping: the end of a single support.
  const control::GaitPhase& g = ctrl.lastTick().gait;
  const bool wasSingle =
      lastState_ == control::GaitState::LeftSupport || lastState_ == control::GaitState::RightSupport;
  if (g.state != lastState_ && wasSingle && tick_ > 0)
    recordTouchdown(t, simState(), lastState_ == control::GaitState::LeftSupport ? Side::Left : Side::Right);
  lastState_ = g.state;
  if constexpr (!std::is_same_v<std::decay_t<Observer>, NoObserver>) observer(t, simState(), ctrl);
  // The torques the robot receives over this tick (what the simulator holds).
  const Eigen::VectorXd& lim = simModel_.torqueLimits();
  for (int i = 0; i < obs_.u.size(); ++i) {
    const double ui = std::isfinite(u[i]) ? u[i] : 0.0;
    obs_.u[i] = options_.sim.saturate ? std::clamp(ui, -lim[i], lim[i]) : ui;
  }
  const double uu = u.squaredNorm() * options_.sim.controlPeriod;
  stepCost_ += uu;
  torqueCost_ += uu;
  ++tick_;
  const double sec = sw.seconds();
  controllerSeconds_ += sec;
  times_.model += sec - qpSec;
}

template <RobotSimulator Sim, class CV>
void CassieWalkingEnv<Sim, CV>::recordTouchdown(double t, typename SimModel::Data& sd, Side stance) {
  const Eigen::Vector3d ps = embedding_.footPosition(sd, stance);
  const Eigen::Vector3d pn = embedding_.footPosition(sd, opposite(stance));
  const double yaw = control::yawOf(simModel_.bodyRotation(sd, simModel_.pelvisBody()));
  const Eigen::Vector3d d = control::yawRotation(yaw).transpose() * (pn - ps);
  StepRecord r;
  r.index = static_cast<int>(steps_.size());
  r.time = t;
  r.stance = stance;
  r.stride = d.x();
  r.sideStep = std::abs(d.y());
  r.strideDesired = task_.strideLength;
  const Plan& pl = ctrl_->plan();
  int mode = 0;
  for (int i = 0; i < pl.nModes; ++i)
    if (pl.modes[static_cast<std::size_t>(i)].stance == stance) {
      mode = i;
      break;
    }
  if (pl.usable()) r.stridePlanned = pl.footstepsLocal[static_cast<std::size_t>(mode)].x();
  const Eigen::Vector3d pelvis = simModel_.pointPosition(sd, simModel_.pelvisBody(), Eigen::Vector3d::Zero());
  const double incline = task_.groundIncline;
  const Eigen::Vector3d n(std::sin(incline), 0.0, std::cos(incline));
  r.pelvisHeight = pelvis.z() + (n.x() * pelvis.x()) / n.z();
  r.yaw = yawUnwrapped_;
  r.yawDesired = yaw0_ + task_.turningRate * t;
  r.torqueCost = stepCost_;
  r.meanTorqueSq = t > stepStart_ ? stepCost_ / (t - stepStart_) : 0.0;
  steps_.push_back(r);
  stepCost_ = 0.0;
  stepStart_ = t;
}

}  // namespace romrl
