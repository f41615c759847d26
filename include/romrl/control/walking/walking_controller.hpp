#pragma once
// The walking controller of the paper's Fig. 1: a time-based state machine, the
// trajectory generators (the ROM plan, the swing foot, the regularization
// trajectories) and the operational space controller, run every control tick.
//
//   state machine ─► stance, contacts, phase ─► gain ramps
//   plan (20 Hz)  ─► ROM target ÿ_d, y_d, ẏ_d   (RomTracking, mirrored stance)
//                 ─► footstep ─► swing spline, relative to the planned CoM
//   task          ─► pelvis level, pelvis yaw rate, swing hip yaw, swing toe flat
//   OSC QP        ─► joint torques u
//
// The planner (the policy) is not called from here: the closed loop (romrl/env/) asks
// plannerState() for the planner's input, runs the planner at its own rate and hands the
// plan back with setPlan(). One planner mode is a single support followed by the double
// support after it; the state machine's double support keeps the mode's stance foot.
//
// Templated on romrl::DynamicModel; the legs are described by names (Cassie's by
// default) resolved once in the constructor. update() does not allocate after the first
// call and never throws.
#include <Eigen/Core>

#include <string>
#include <vector>

#include "romrl/control/fsm.hpp"
#include "romrl/control/osc/osc.hpp"
#include "romrl/control/osc/tracking.hpp"
#include "romrl/control/trajectories/regularization.hpp"
#include "romrl/control/trajectories/swing_foot.hpp"
#include "romrl/planner/types.hpp"

namespace romrl::control {

// Where the legs are: body and joint names plus the two contact points of each foot
// (in the foot body's frame). The defaults are Cassie's.
struct BipedDescription {
  std::string pelvis = "pelvis";
  std::string foot[2] = {"toe_left", "toe_right"};
  std::string hipYawJoint[2] = {"hip_yaw_left", "hip_yaw_right"};
  std::string toeJoint[2] = {"toe_left", "toe_right"};
  Eigen::Vector3d contactFront{-0.0457, 0.112, 0.0};
  Eigen::Vector3d contactRear{0.088, 0.0, 0.0};
  Eigen::Vector3d toeAxis{0.0, 0.0, 1.0};  // the toe joint's axis in the foot body's frame
  // The tracked swing point and the ROM's stance point: the midpoint of the two.
  Eigen::Vector3d contactMid() const { return 0.5 * (contactFront + contactRear); }
};

// Gains of PIPELINE §4 (the reference's simulation gains) except four, measured here
// with the real motor torque limits and the fixed-spring QP: the swing foot is tracked
// 10× harder (W 40, Kp 300, Kd 25 instead of 4 / 150–200 / 1), the ROM height gets
// damping (Kd_z 10 instead of 1) and the ROM's forward coordinate is tracked (W_x 3,
// Kp_x 40, Kd_x 8 instead of 0.01 / 1 / 0.02), and the pelvis yaw is tracked with a
// position gain (W 2, Kp 20 instead of 0.02, 0: the turning rate is then met exactly
// instead of at 91–96 %, and a yaw offset is held). With the reference values the LIP walks
// fall within 2–6 s on the initial curriculum tasks; with these every acceptance task
// walks 20 s (docs/control.md).
struct WalkingGains {
  TrackingGains rom{{3.0, 0.0, 1.0}, {40.0, 0.0, 50.0}, {8.0, 0.0, 10.0}};
  TrackingGains swingFoot{{40.0, 40.0, 40.0}, {300.0, 300.0, 300.0}, {25.0, 25.0, 25.0}};
  TrackingGains balance{{2.0, 4.0, 0.0}, {200.0, 200.0, 0.0}, {10.0, 10.0, 0.0}};  // pelvis roll, pitch
  TrackingGains heading{{0.0, 0.0, 2.0}, {0.0, 0.0, 20.0}, {0.0, 0.0, 10.0}};      // pelvis yaw
  TrackingGains swingHipYaw{{0.5, 0.0, 0.0}, {80.0, 0.0, 0.0}, {0.5, 0.0, 0.0}};
  TrackingGains swingToe{{1.0, 0.0, 0.0}, {1500.0, 0.0, 0.0}, {10.0, 0.0, 0.0}};
  // Feedback ratios ramp over the first `rampFraction` of single support (reference).
  double romRampFrom = 0.0, balanceRampFrom = 0.5, hipYawRampFrom = 0.0, rampFraction = 0.5;
};

// The OSC settings the walking controller starts from: a small contact-force
// regularization spreads the load over both contact points of a foot (measured: with
// w_force 1e-8 a stance foot often stands on one point and rocks; 5e-5 makes the gaits
// periodic, 1e-3 falls).
inline OscSettings walkingOscSettings() {
  OscSettings s;
  s.wForce = 5e-5;
  return s;
}

struct WalkingSettings {
  GaitTiming timing = GaitTiming::springed();
  // The gait starts in the double support that moves the weight onto the left foot, so
  // that a standing robot begins with a left single support.
  GaitState initialState = GaitState::DoubleSupportRightToLeft;
  WalkingGains gains{};
  OscSettings osc = walkingOscSettings();  // its groundNormal is set from the incline
  SwingFootSettings swing{};
  double touchdownDepth = 0.0;  // m below the ground the swing spline ends
  // Track the swing foot relative to the CoM (the reference) or in the world frame.
  bool swingRelativeToCom = true;
  BipedDescription legs{};
  EmbeddingConfig embedding{};  // the ROM's coordinates (must match the planner's)
  // The OSC's ROM objective treats the pelvis-yaw frame as frozen at its current yaw (the
  // reference's "world yaw view frame"): its Jacobian then has no yaw column, so tracking
  // the ROM's x does not resist the pelvis turning (measured: with the differentiated
  // frame the ±0.45 rad/s walks fall within 3–5 s).
  bool romFrozenYaw = true;
  // Weight transfer in double support (measured: without it the QP moves the whole
  // weight onto one foot within 10–20 ms, the other foot is kicked off the ground, and
  // walking in place or backward never settles into a periodic gait). The foot taking the
  // weight may carry at most loadFactor·m·g, ramped up from 0 over loadRampTime after its
  // touchdown (0 = no ramp); the foot giving it up at most loadFactor·m·g·(1 − phase).
  double loadRampTime = 0.05;
  double loadFactor = 2.0;
  bool unloadOverDoubleSupport = true;
  // The turned-pelvis offset (PlannerTask::pelvisYawOffset) eases in over this time
  // (smoothstep) instead of stepping the pelvis target at the start.
  double pelvisYawOffsetRamp = 1.0;  // s
};

// What the controller reports of the last tick.
struct WalkingTick {
  GaitPhase gait{};
  Side modeStance = Side::Left;
  double modePhase = 0.0;  // elapsed fraction of the planner mode (single + double support)
  QpStatus qp = QpStatus::InvalidInput;
  bool planUsed = false;   // the plan covered this tick with the right stance
};

// The planner's input from a ROM embedding of any model, for the state set in `data`:
// the ROM state in the mode's frame, with the stance foot's own velocity removed from ẏ
// (the planner's ROM is a pendulum on a fixed pivot; the exact embedding derivative
// includes the foot's motion, and a foot that rolls onto its toe in double support shows
// up as ẏ spikes of 1–2 m/s that the planner turns into absurd footsteps). In double
// support the next stance foot is down, so the first footstep is fixed to it.
template <KinematicModel M>
PlannerState pivotPlannerState(const RomEmbedding<M>& embedding, typename M::Data& data, EmbeddingData& ed, double t,
                               Side stance, double phase, bool doubleSupport) {
  PlannerState s;
  s.time = t;
  s.stance = stance;
  s.phase = phase;
  embedding.compute(data, stance, ed);
  s.y = ed.y;
  Eigen::Vector3d fl = yawRotation(ed.yaw).transpose() *
                       embedding.robot().pointVelocity(data, embedding.footBody(stance), embedding.contactPoint(stance));
  fl.y() *= lateralSign(stance);
  s.ydot = ed.ydot + fl;
  s.stanceFootWorld = ed.footPosition;
  s.pelvisYaw = ed.yaw;
  if (doubleSupport) {
    s.firstFootstepFixed = true;
    s.firstFootstepWorld = embedding.footPosition(data, opposite(stance));
  }
  return s;
}

namespace detail {
// The joints the swing leg's tasks track, as the model numbers them ([0] left, [1] right).
struct LegJoints {
  int hipYawQ[2], hipYawV[2], toeQ[2], toeV[2];
};
}  // namespace detail

template <WalkingModel Model>
class WalkingController {
 public:
  // `incline` as the simulator's (ground normal (sin γ, 0, cos γ), plane through the
  // origin). Throws std::invalid_argument when a configured body or joint is missing.
  WalkingController(const Model& model, WalkingSettings settings = {}, double incline = 0.0);

  // Restarts the state machine at time t0 (a new rollout).
  void reset(double t0 = 0.0);
  void setTask(const PlannerTask& task) noexcept { task_ = task; }
  const PlannerTask& task() const noexcept { return task_; }

  // The planner's input at time t for the state set in `data` (model.setState).
  PlannerState plannerState(double t, typename Model::Data& data);
  // Hands over a new plan (copied; the copy reuses its storage after the first plans).
  void setPlan(const Plan& plan);
  const Plan& plan() const noexcept { return plan_; }
  bool hasPlan() const noexcept { return plan_.usable(); }

  // One control tick: state machine, trajectories, OSC. The state must be set in `data`.
  // Returns the QP status; u() keeps the last good torque when it fails.
  QpStatus update(double t, typename Model::Data& data) noexcept;
  const Eigen::VectorXd& u() const noexcept { return osc_.u(); }
  const WalkingTick& lastTick() const noexcept { return tick_; }

  const GaitFsm& fsm() const noexcept { return fsm_; }
  OperationalSpaceController<Model>& osc() noexcept { return osc_; }
  const OperationalSpaceController<Model>& osc() const noexcept { return osc_; }
  // The tracking objectives, for traces and tuning.
  const RomTracking<Model>& romTracking() const noexcept { return *rom_; }
  const PointTracking<Model>& swingFootTracking() const noexcept { return *swing_; }
  const OrientationTracking<Model>& balanceTracking() const noexcept { return *balance_; }
  const WalkingSettings& settings() const noexcept { return settings_; }
  double incline() const noexcept { return incline_; }
  // The pelvis yaw relative to the walking direction at time t (the task's
  // pelvisYawOffset, eased in over WalkingSettings::pelvisYawOffsetRamp). The planner works
  // in the walking-direction frame (pelvis yaw − this): plannerState() rotates its input
  // into it and update() rotates the plan's ROM targets back into the pelvis-yaw frame.
  double pelvisYawOffset(double t) const noexcept;
  // Mode (planner) stance and phase at time t, from the state machine alone.
  void modeAt(double t, Side& stance, double& phase, GaitPhase& gait) const noexcept;
  double modeDuration() const noexcept { return settings_.timing.singleSupport + settings_.timing.doubleSupport; }
  // World position of a foot's mid contact point for the state in `data`.
  Eigen::Vector3d footPosition(typename Model::Data& data, Side side) const {
    return model_.pointPosition(data, foot_[side == Side::Left ? 0 : 1], settings_.legs.contactMid());
  }
  double groundHeight(double x, double y) const noexcept { return -(normal_.x() * x + normal_.y() * y) / normal_.z(); }

 private:
  void configureContacts(const GaitPhase& g) noexcept;
  bool planModeFor(double t, Side stance, int& mode) const noexcept;
  void fitSwing(double t, typename Model::Data& data) noexcept;
  double flatToeAngle(typename Model::Data& data, int side) noexcept;
  // update()'s three parts: the tasks' targets for this tick.
  void trackRom(double t, Side stance, const GaitPhase& g, typename Model::Data& data) noexcept;
  double trackPelvis(double t, const GaitPhase& g, typename Model::Data& data) noexcept;  // the pelvis's yaw
  void trackSwing(double t, Side stance, const GaitPhase& g, double yaw, typename Model::Data& data) noexcept;

  // Configuration: fixed at construction (the settings, the ground, and what they resolve
  // to on the model: bodies, joint coordinates, the robot's weight).
  const Model& model_;
  const WalkingSettings settings_;
  const Eigen::Vector3d normal_;
  const double incline_;
  const int pelvis_, foot_[2];
  const detail::LegJoints joints_;  // q and v indices of the hip-yaw and toe joints, per side
  const double weight_;             // m·g of the model, N

  // Workspace: what reset(), setTask(), setPlan() and update() change. The OSC owns its
  // tracking tasks; the pointers below are set once, by the constructor.
  GaitFsm fsm_;
  OperationalSpaceController<Model> osc_;
  RomTracking<Model>* rom_ = nullptr;
  PointTracking<Model>* swing_ = nullptr;
  OrientationTracking<Model>* balance_ = nullptr;
  OrientationTracking<Model>* heading_ = nullptr;
  JointTracking<Model>* hipYaw_ = nullptr;
  JointTracking<Model>* toe_ = nullptr;
  PlannerTask task_{};
  Plan plan_;
  bool planChanged_ = false;
  // The current swing: which step it belongs to, its lift-off and spline (world frame).
  long long swingStep_ = -1;
  double swingT0_ = 0.0;
  Eigen::Vector3d liftOff_ = Eigen::Vector3d::Zero(), touchdown_ = Eigen::Vector3d::Zero();
  SwingFootTrajectory swingTraj_;
  double headingYaw0_ = 0.0, t0_ = 0.0;
  bool headingSet_ = false;
  WalkingTick tick_{};
  EmbeddingData ed_;
};

}  // namespace romrl::control

#include "romrl/control/walking/walking_controller_impl.hpp"
