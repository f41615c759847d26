#pragma once
// Definitions of CassieWalkingEnv (included by cassie_walking_env.hpp).
#include <algorithm>
#include <cmath>
#include <exception>
#include <utility>


namespace romrl {

template <RobotSimulator Sim, class CV>
StateMap CassieWalkingEnv<Sim, CV>::makeStateMap(const SimModel& simModel, const ControlModel& controlModel,
                                                 const Options& o) {
  StateMap map(simModel, controlModel);
  if constexpr (!std::is_same_v<SimModel, ControlModel>) {
    if (o.foldKneeSprings)
      for (const char* side : {"left", "right"})
        map.fold(simModel, controlModel, std::string("knee_joint_") + side, std::string("knee_") + side);
  }
  return map;
}

template <RobotSimulator Sim, class CV>
CassieWalkingEnv<Sim, CV>::CassieWalkingEnv(const SimModel& simModel, const ControlModel& controlModel, Options options)
    : simModel_(simModel), controlModel_(controlModel), options_(std::move(options)),
      map_(makeStateMap(simModel, controlModel, options_)), embedding_(simModel, options_.controller.embedding),
      simData_(simModel.makeData()), controlData_(controlModel.makeData()), embeddingData_(embedding_.makeData()),
      qc_(Eigen::VectorXd::Zero(controlModel.nq())), vc_(Eigen::VectorXd::Zero(controlModel.nv())) {
  obs_.u = Eigen::VectorXd::Zero(simModel.nu());
}

template <RobotSimulator Sim, class CV>
double CassieWalkingEnv<Sim, CV>::referenceComHeight() {
  if (!referenceComHeight_) referenceComHeight_ = romrl::referenceComHeight(simModel_);
  return *referenceComHeight_;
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
  tick_ = 0;
  pendingDue_ = -1;
  lastReward_ = RewardTerms{};
  lastState_ = o.controller.initialState;
  task_ = taskIn;
  plannerTask_ = plannerTaskFor(task_, o.controller, task_.comHeight);  // its CoM height is resolved below
  obs_.time = 0.0;
  obs_.plannerTask = plannerTask_;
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
    plannerTask_.comHeight = comHeightOf(task_, [this] { return referenceComHeight(); });
    if (!std::isfinite(plannerTask_.comHeight)) {
      end(Outcome::Diverged, "no standing pose for the reference CoM height");
      return obs_;
    }
    obs_.plannerTask = plannerTask_;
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
          standingPose(simModel_, task_.groundIncline, cassie::kNominalPelvisHeight + plannerTask_.comHeight - h);
      if (p2.converged) pose = p2;
    }
    if (!pose.converged || sim_->setState(pose.q, pose.v, 0.0) != Outcome::Running) {
      end(Outcome::Diverged, "no standing initial state: " + sim_->message());
      return obs_;
    }
    ctrl_.emplace(controlModel_, o.controller, task_.groundIncline);
    ctrl_->setTask(plannerTask_);
  } catch (const std::exception& e) {
    end(Outcome::Diverged, std::string("cannot set up the episode: ") + e.what());
    return obs_;
  }
  plannerEvery_ = std::max(1L, std::lround(o.plannerPeriod / o.sim.controlPeriod));
  delayTicks_ = std::lround(o.plannerDelay / o.sim.controlPeriod);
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

namespace walk_env_detail {
template <class O, class Env> concept ObservesTickStart = requires(O& o, const Env& e) { o.onTickStart(e); };
template <class O, class Env>
concept ObservesControlTick = requires(O& o, const Env& e, const typename Env::ControlTick& k) { o.onControlTick(e, k); };
template <class O, class Env>
concept ObservesTouchdown = requires(O& o, const Env& e, const typename Env::Touchdown& d) { o.onTouchdown(e, d); };
template <class O> concept KeepsLog = requires(O& o) { { o.rolloutLog() } -> std::convertible_to<RolloutLog*>; };
template <class O> concept NamesOnTickStart = requires { &O::onTickStart; };
template <class O> concept NamesOnControlTick = requires { &O::onControlTick; };
template <class O> concept NamesOnTouchdown = requires { &O::onTouchdown; };

template <class O, class Env>
constexpr void checkObserver() {
  static_assert(!NamesOnTickStart<O> || ObservesTickStart<O, Env>,
                "walking observer: onTickStart must be callable as onTickStart(const Env&)");
  static_assert(!NamesOnControlTick<O> || ObservesControlTick<O, Env>,
                "walking observer: onControlTick must be callable as onControlTick(const Env&, const Env::ControlTick&)");
  static_assert(!NamesOnTouchdown<O> || ObservesTouchdown<O, Env>,
                "walking observer: onTouchdown must be callable as onTouchdown(const Env&, const Env::Touchdown&)");
}
}  // namespace walk_env_detail

template <RobotSimulator Sim, class CV>
template <class... Os>
StepResult CassieWalkingEnv<Sim, CV>::step(const Action& action, ObserverSet<Os...>& observers) {
  (walk_env_detail::checkObserver<Os, CassieWalkingEnv>(), ...);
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
    controlTick(t, q, v, u, observers);
  };
  RolloutLog* log = nullptr;
  observers.forEach([&](auto& ob) {
    if constexpr (walk_env_detail::KeepsLog<std::decay_t<decltype(ob)>>)
      if (!log) log = ob.rolloutLog();
  });
  Outcome out;
  const double tEnd = sim.time() + static_cast<double>(ticks) * dt;
  if constexpr (requires { sim.stepTo(tEnd, callback, log, false); }) {
    // No row at the end of an intermediate step: the next tick records it, with its control.
    out = sim.stepTo(tEnd, callback, log, last);
  } else {
    out = sim.stepTo(tEnd, callback);
  }
  // The torques the robot received over the last tick: the simulator's (saturated there).
  obs_.u = sim.u();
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
                              plannerTask_.comHeight, o.reward);
  r.reward = lastReward_.total;
  r.scored = obs_.time > o.warmup + 1e-9;
  if (last) {
    done_ = true;
    r.truncated = true;
  }
  return r;
}

template <RobotSimulator Sim, class CV>
typename CassieWalkingEnv<Sim, CV>::SimModel::Data& CassieWalkingEnv<Sim, CV>::simStateAt(const Eigen::VectorXd& q,
                                                                                          const Eigen::VectorXd& v) {
  if (!simSet_) simModel_.setStateLazy(simData_, q, v);  // touchdowns read positions only
  simSet_ = true;
  return simData_;
}

template <RobotSimulator Sim, class CV>
template <class... Os>
void CassieWalkingEnv<Sim, CV>::controlTick(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                            Eigen::Ref<Eigen::VectorXd> u, ObserverSet<Os...>& observers) {
  using namespace walk_env_detail;
  observers.forEach([&](auto& ob) {
    if constexpr (ObservesTickStart<std::decay_t<decltype(ob)>, CassieWalkingEnv>) ob.onTickStart(std::as_const(*this));
  });
  Controller& ctrl = *ctrl_;
  simSet_ = false;
  map_.map(q, v, qc_, vc_);
  controlModel_.setState(controlData_, qc_, vc_);
  if (pendingDue_ == tick_) {
    ctrl.setPlan(pending_);
    pendingDue_ = -1;
  }
  const control::QpStatus st = ctrl.update(t, controlData_);
  u = ctrl.u();
  if constexpr (!ObserverSet<Os...>::empty) {
    const ControlTick k{t, q, v, u, st, ctrl, controlModel_, controlData_, *this};
    observers.forEach([&](auto& ob) {
      if constexpr (ObservesControlTick<std::decay_t<decltype(ob)>, CassieWalkingEnv>) ob.onControlTick(std::as_const(*this), k);
    });
  }
  // A touchdown: the end of a single support.
  const control::GaitState gs = ctrl.lastTick().gait.state;
  if constexpr ((ObservesTouchdown<Os, CassieWalkingEnv> || ...)) {
    const bool wasSingle =
        lastState_ == control::GaitState::LeftSupport || lastState_ == control::GaitState::RightSupport;
    if (gs != lastState_ && wasSingle && tick_ > 0) {
      const Touchdown d{t, lastState_ == control::GaitState::LeftSupport ? Side::Left : Side::Right, simStateAt(q, v), ctrl};
      observers.forEach([&](auto& ob) {
        if constexpr (ObservesTouchdown<std::decay_t<decltype(ob)>, CassieWalkingEnv>) ob.onTouchdown(std::as_const(*this), d);
      });
    }
  }
  lastState_ = gs;
  ++tick_;
}

}  // namespace romrl
