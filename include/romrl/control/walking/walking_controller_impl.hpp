#pragma once
// Definitions of WalkingController (included by walking_controller.hpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string_view>

namespace romrl::control {

namespace detail {

template <class Model>
int requireBody(const Model& m, const std::string& name) {
  const int b = m.bodyIndex(name);
  if (b < 0) throw std::invalid_argument("WalkingController: the model has no body '" + name + "'");
  return b;
}

template <class Model>
void requireJoint(const Model& m, const std::string& name, int& qi, int& vi) {
  qi = m.positionIndex(name);
  vi = m.velocityIndex(name);
  if (qi < 0 || vi < 0) throw std::invalid_argument("WalkingController: the model has no joint '" + name + "'");
}

template <class Model>
LegJoints legJoints(const Model& m, const BipedDescription& legs) {
  LegJoints j{};
  for (int s = 0; s < 2; ++s) {
    requireJoint(m, legs.hipYawJoint[s], j.hipYawQ[s], j.hipYawV[s]);
    requireJoint(m, legs.toeJoint[s], j.toeQ[s], j.toeV[s]);
  }
  return j;
}

// Left front, left rear, right front, right rear.
inline std::vector<ContactPoint> footContacts(const BipedDescription& legs, const int foot[2]) {
  return {{foot[0], legs.contactFront}, {foot[0], legs.contactRear}, {foot[1], legs.contactFront}, {foot[1], legs.contactRear}};
}

inline OscSettings withNormal(OscSettings s, const Eigen::Vector3d& n) {
  s.groundNormal = n;
  return s;
}

inline Eigen::Vector3d inclineNormal(double incline) { return {std::sin(incline), 0.0, std::cos(incline)}; }

}  // namespace detail

template <WalkingModel Model>
WalkingController<Model>::WalkingController(const Model& model, WalkingSettings settings, double incline)
    : model_(model),
      settings_(std::move(settings)),
      normal_(detail::inclineNormal(incline)),
      incline_(incline),
      pelvis_(detail::requireBody(model, settings_.legs.pelvis)),
      foot_{detail::requireBody(model, settings_.legs.foot[0]), detail::requireBody(model, settings_.legs.foot[1])},
      joints_(detail::legJoints(model, settings_.legs)),
      weight_(9.81 * model.totalMass()),
      fsm_(settings_.timing, 0.0, settings_.initialState),
      osc_(model, detail::footContacts(settings_.legs, foot_), detail::withNormal(settings_.osc, normal_)),
      swingTraj_(settings_.swing) {
  if (!PlannerTask::inclineInRange(incline))
    throw std::invalid_argument("WalkingController: incline must be finite and within ±PlannerTask::kMaxIncline");
  const WalkingGains& g = settings_.gains;
  EmbeddingConfig romConfig = settings_.embedding;
  if (settings_.romFrozenYaw) romConfig.yawFrame = YawFrame::Frozen;
  rom_ = &osc_.template add<RomTracking<Model>>(model, g.rom, romConfig);
  if (rom_->embedding().status() != EmbeddingStatus::Ok)
    throw std::invalid_argument("WalkingController: the ROM embedding names a body the model does not have");
  ed_ = rom_->embedding().makeData();
  swing_ = &osc_.template add<PointTracking<Model>>(model, "swing_foot", foot_[1], settings_.legs.contactMid(), g.swingFoot,
                                                    settings_.swingRelativeToCom ? TrackingFrame::PelvisYaw : TrackingFrame::World,
                                                    settings_.swingRelativeToCom);
  balance_ = &osc_.template add<OrientationTracking<Model>>(model, "pelvis_balance", pelvis_, g.balance, TrackingFrame::PelvisYaw);
  heading_ = &osc_.template add<OrientationTracking<Model>>(model, "pelvis_heading", pelvis_, g.heading, TrackingFrame::PelvisYaw);
  hipYaw_ = &osc_.template add<JointTracking<Model>>(model, "swing_hip_yaw", joints_.hipYawQ[1], joints_.hipYawV[1], g.swingHipYaw);
  toe_ = &osc_.template add<JointTracking<Model>>(model, "swing_toe", joints_.toeQ[1], joints_.toeV[1], g.swingToe);
  plan_.modes.reserve(8);
  reset(0.0);
}

template <WalkingModel Model>
void WalkingController<Model>::reset(double t0) {
  fsm_ = GaitFsm(settings_.timing, t0, settings_.initialState);
  t0_ = t0;
  headingSet_ = false;
  swingStep_ = -1;
  planChanged_ = false;
  plan_.nModes = 0;
  plan_.status = PlanStatus::InvalidInput;
  tick_ = WalkingTick{};
}

template <WalkingModel Model>
void WalkingController<Model>::modeAt(double t, Side& stance, double& phase, GaitPhase& g) const noexcept {
  g = fsm_.at(t);
  const double Tss = settings_.timing.singleSupport;
  double elapsed = g.timeInState;
  switch (g.state) {
    case GaitState::LeftSupport: stance = Side::Left; break;
    case GaitState::DoubleSupportLeftToRight: stance = Side::Left, elapsed += Tss; break;
    case GaitState::RightSupport: stance = Side::Right; break;
    case GaitState::DoubleSupportRightToLeft: stance = Side::Right, elapsed += Tss; break;
  }
  phase = std::clamp(elapsed / modeDuration(), 0.0, 0.999);
}

template <WalkingModel Model>
PlannerState WalkingController<Model>::plannerState(double t, typename Model::Data& data) {
  Side stance;
  double phase;
  GaitPhase g;
  modeAt(t, stance, phase, g);
  PlannerState s = pivotPlannerState(rom_->embedding(), data, ed_, t, stance, phase, g.doubleSupport);
  if (const double off = pelvisYawOffset(t); off != 0.0) {
    // Into the walking-direction frame, yawed by −off from the pelvis: v_w = R_z(off)·v_p
    // (y and ẏ are mirrored for right stance: unmirror, rotate, mirror).
    const double sg = lateralSign(stance);
    const Eigen::Matrix3d R = yawRotation(off);
    for (Eigen::Vector3d* v : {&s.y, &s.ydot}) {
      v->y() *= sg;
      *v = R * *v;
      v->y() *= sg;
    }
    s.pelvisYaw -= off;
  }
  return s;
}

template <WalkingModel Model>
double WalkingController<Model>::pelvisYawOffset(double t) const noexcept {
  const double off = task_.pelvisYawOffset;
  if (off == 0.0 || !std::isfinite(off)) return 0.0;
  const double ramp = settings_.pelvisYawOffsetRamp;
  if (!(ramp > 0.0)) return off;
  const double x = std::clamp((t - t0_) / ramp, 0.0, 1.0);
  return off * x * x * (3.0 - 2.0 * x);
}

template <WalkingModel Model>
void WalkingController<Model>::setPlan(const Plan& plan) {
  plan_ = plan;
  planChanged_ = true;
}

template <WalkingModel Model>
bool WalkingController<Model>::planModeFor(double t, Side stance, int& mode) const noexcept {
  if (!plan_.usable()) return false;
  // The mode that contains t with the stance of the state machine (a delayed plan may
  // still start in the previous mode).
  for (int i = 0; i < plan_.nModes; ++i) {
    const PlanMode& m = plan_.modes[static_cast<std::size_t>(i)];
    if (m.stance == stance && t >= m.t0 - 1e-9 && (t <= m.tEnd() + 1e-9 || i == plan_.nModes - 1)) {
      mode = i;
      return true;
    }
  }
  return false;
}

template <WalkingModel Model>
void WalkingController<Model>::configureContacts(const GaitPhase& g) noexcept {
  const bool left = g.inContact(Side::Left);
  const bool right = g.inContact(Side::Right);
  osc_.setContactActive(0, left);
  osc_.setContactActive(1, left);
  osc_.setContactActive(2, right);
  osc_.setContactActive(3, right);
  // Double support moves the weight from one foot to the other (WalkingSettings); the
  // last newton on the unloading foot keeps its bounds apart for the QP solver.
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double limitNew = kInf, limitOld = kInf;
  int newFoot = -1;
  if (g.doubleSupport) {
    newFoot = sideIndex(g.nextStance);
    const double perPoint = 0.5 * settings_.loadFactor * weight_;
    if (settings_.loadRampTime > 0.0) limitNew = perPoint * std::min(1.0, g.timeInState / settings_.loadRampTime);
    if (settings_.unloadOverDoubleSupport) limitOld = perPoint * std::max(0.0, 1.0 - g.phase) + 1.0;
  }
  for (int foot = 0; foot < 2; ++foot) {
    const double l = newFoot < 0 ? kInf : foot == newFoot ? limitNew : limitOld;
    osc_.setNormalForceLimit(2 * foot, l);
    osc_.setNormalForceLimit(2 * foot + 1, l);
  }
}

template <WalkingModel Model>
void WalkingController<Model>::fitSwing(double t, typename Model::Data& /*data*/) noexcept {
  const double Tss = settings_.timing.singleSupport;
  int mode = 0;
  const Side stance = tick_.modeStance;
  if (planModeFor(t, stance, mode)) {
    const Eigen::Vector3d& p = plan_.footstepsWorld[static_cast<std::size_t>(mode)];
    touchdown_ = Eigen::Vector3d(p.x(), p.y(), groundHeight(p.x(), p.y()) - settings_.touchdownDepth);
  } else if (swingStep_ < 0 || !std::isfinite(touchdown_.x())) {
    touchdown_ = liftOff_;
  }
  const double speed = task_.strideLength / std::max(modeDuration(), 1e-3);
  swingTraj_.fit(swingT0_, Tss, liftOff_, touchdown_, task_.groundIncline, speed);
  planChanged_ = false;
}

template <WalkingModel Model>
double WalkingController<Model>::flatToeAngle(typename Model::Data& data, int side) noexcept {
  // One Newton step on n·(front − rear) = 0 in the toe angle: the foot parallel to the
  // ground (on an incline too).
  // The toe joint turns the foot about its axis, so d(front − rear)/dq = axis × (front − rear).
  const int b = foot_[side];
  const Eigen::Matrix3d R = model_.bodyRotation(data, b);
  const Eigen::Vector3d d = R * (settings_.legs.contactFront - settings_.legs.contactRear);
  const double e = normal_.dot(d);
  const double de = normal_.dot((R * settings_.legs.toeAxis).cross(d));
  const double q = model_.q(data)[joints_.toeQ[side]];
  if (!(std::abs(de) > 1e-6)) return q;
  return q - std::clamp(e / de, -0.5, 0.5);
}

template <WalkingModel Model>
QpStatus WalkingController<Model>::update(double t, typename Model::Data& data) noexcept {
  GaitPhase g;
  Side stance;
  double modePhase;
  modeAt(t, stance, modePhase, g);
  tick_.gait = g;
  tick_.modeStance = stance;
  tick_.modePhase = modePhase;
  configureContacts(g);
  trackRom(t, stance, g, data);
  const double yaw = trackPelvis(t, g, data);
  trackSwing(t, stance, g, yaw, data);
  tick_.qp = osc_.solve(data);
  return tick_.qp;
}

// ROM: the plan's CoM trajectory in the mode's coordinates. With a turned pelvis the
// plan is in the walking-direction frame, and so is the tracking: the OSC's lateral
// freedom (W_y = 0) is then lateral to the walk, as with the pelvis straight.
template <WalkingModel Model>
void WalkingController<Model>::trackRom(double t, Side stance, const GaitPhase& g,
                                        typename Model::Data& data) noexcept {
  const WalkingGains& gains = settings_.gains;
  rom_->setStance(stance);
  rom_->setFrameYawOffset(pelvisYawOffset(t));
  int mode = 0;
  tick_.planUsed = planModeFor(t, stance, mode);
  if (tick_.planUsed) {
    const RomSample r = plan_.rom(t);
    if (r.stance == stance) rom_->setDesired(r.y, r.ydot, r.yddot);
  } else if (!plan_.usable()) {
    rom_->setDesired(rom_->inTrackingFrame(rom_->embedding().position(data, stance)));
  }
  rom_->setRatio(!g.doubleSupport ? phaseRamp(g.phase, gains.romRampFrom, 1.0, gains.rampFraction) : 1.0);
}

// Pelvis: level, yaw following the turning rate (plus the task's yaw offset and the
// turned-pelvis offset from the walking direction).
template <WalkingModel Model>
double WalkingController<Model>::trackPelvis(double t, const GaitPhase& g, typename Model::Data& data) noexcept {
  const WalkingGains& gains = settings_.gains;
  const Eigen::Matrix3d Rp = model_.bodyRotation(data, pelvis_);
  const double yaw = yawOf(Rp);
  if (!headingSet_) {
    headingYaw0_ = yaw;
    headingSet_ = true;
  }
  double yawDes = headingYaw0_ + task_.turningRate * (t - t0_) + task_.yawOffset;
  if (const double off = pelvisYawOffset(t); off != 0.0) yawDes += off;  // untouched when 0 (bit for bit)
  const Eigen::Matrix3d Rd = yawRotation(yawDes);
  balance_->setDesiredRotation(Rd);
  heading_->setDesiredRotation(Rd);
  heading_->setDesired(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.0, 0.0, task_.turningRate));
  balance_->setRatio(!g.doubleSupport ? phaseRamp(g.phase, gains.balanceRampFrom, 1.0, gains.rampFraction) : 1.0);
  return yaw;
}

// Swing leg (single support only): foot on the spline relative to the planned CoM, hip
// yaw 0, toe flat.
template <WalkingModel Model>
void WalkingController<Model>::trackSwing(double t, Side stance, const GaitPhase& g, double yaw,
                                          typename Model::Data& data) noexcept {
  const bool single = !g.doubleSupport;
  swing_->setActive(single);
  hipYaw_->setActive(single);
  toe_->setActive(single);
  if (!single) return;
  const WalkingGains& gains = settings_.gains;
  const Side swingSide = opposite(stance);
  const int side = sideIndex(swingSide);
  if (g.step != swingStep_) {
    swingStep_ = g.step;
    swingT0_ = g.lastSwitchTime;
    liftOff_ = footPosition(data, swingSide);
    planChanged_ = true;
  }
  if (planChanged_) fitSwing(t, data);
  const SplineSample s = swingTraj_.sample(t);
  Eigen::Vector3d c, cd, cdd;
  if (tick_.planUsed) {
    const WorldSample w = plan_.comWorld(t);
    c = w.position, cd = w.velocity, cdd = w.acceleration;
  } else {
    c = model_.comPosition(data), cd = model_.comVelocity(data), cdd.setZero();
  }
  const Eigen::Matrix3d Ry = yawRotation(yaw);
  swing_->setBody(foot_[side], settings_.legs.contactMid());
  if (settings_.swingRelativeToCom)
    swing_->setDesired(Ry.transpose() * (s.position - c), Ry.transpose() * (s.velocity - cd),
                       Ry.transpose() * (s.acceleration - cdd));
  else
    swing_->setDesired(s.position, s.velocity, s.acceleration);
  TrackingGains sg = gains.swingFoot;
  sg.Kp.z() *= swingTraj_.zGainScale(t);
  swing_->setGains(sg);
  hipYaw_->setJoint(joints_.hipYawQ[side], joints_.hipYawV[side]);
  hipYaw_->setDesired(Eigen::Vector3d::Zero());
  hipYaw_->setRatio(phaseRamp(g.phase, gains.hipYawRampFrom, 1.0, gains.rampFraction));
  toe_->setJoint(joints_.toeQ[side], joints_.toeV[side]);
  toe_->setDesired(Eigen::Vector3d(flatToeAngle(data, side), 0.0, 0.0));
}

}  // namespace romrl::control
