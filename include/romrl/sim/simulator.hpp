#pragma once
// Cassie rollouts: a fixed-step, linearly implicit integrator over the CassieModel's
// Simbody kinematics and dynamics, with compliant point contact on a tilted half-space,
// the achilles rods as holonomic constraints, and a zero-order-hold control loop.
//
// Why not one of Simbody's integrators: every Simbody explicit scheme is limited by the
// stiffest force (leaf springs, friction regularization, joint damping, contact), needs
// a reinitialization after each control update, and cannot model reflected motor inertia
// exactly (Simbody has no armature). Here the stiff, velocity- or position-linear forces
// (springs, dampers, contact normal and friction, joint limits) are taken implicitly:
//   (M + h·C + h²·K) Δv = h·(f(q, v) − h·K·v),   G v⁺ = −φ/h   (rod rows, KKT)
//   q⁺ = q ⊕ h·v⁺, then Newton projection of q⁺ onto the rod manifold,
// so a 1 ms step stays stable at the friction slopes that force explicit schemes to
// 0.25–0.5 ms. M is the model's mass matrix with the exact reflected inertia. See
// docs/sim.md for the measured choice. A fourth-order explicit Runge-Kutta mode (no
// implicit terms) serves accuracy checks.
#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <string>

#include "romrl/core/explicit_instantiation.hpp"
#include "romrl/robot/cassie_model.hpp"
#include "romrl/sim/rollout_log.hpp"

namespace romrl {

enum class Outcome { Running, Fallen, Diverged };
inline const char* toString(Outcome o) {
  switch (o) {
    case Outcome::Running: return "running";
    case Outcome::Fallen: return "fallen";
    case Outcome::Diverged: return "diverged";
  }
  return "?";
}

enum class ContactLaw {
  KelvinVoigt,  // f_n = k·δ + b·δ̇ (clipped at 0)
  HuntCrossley  // f_n = k·δ^1.5·(1 + d·δ̇) (clipped at 0)
};
enum class Integrator { LinearlyImplicitEuler, RungeKutta4 };

struct ContactParams {
  ContactLaw law = ContactLaw::KelvinVoigt;
  double stiffness = 1.0e5;   // N/m (Kelvin-Voigt) or N/m^1.5 (Hunt-Crossley)
  double damping = 2.0e3;     // N·s/m (Kelvin-Voigt) or s/m (Hunt-Crossley)
  double transitionVelocity = 1.0e-3;  // m/s: friction is viscous below it
  double friction = -1.0;     // μ; < 0 picks the reference values (0.8 flat, 1.5 inclined)
};

struct SimulatorOptions {
  double incline = 0.0;        // rad; positive = walking +x goes downhill
  double timeStep = 1.0e-3;    // s
  double controlPeriod = 1.0e-3;  // s (1 kHz zero-order hold)
  Integrator integrator = Integrator::LinearlyImplicitEuler;
  ContactParams contact{};
  bool contactEnabled = true;
  bool jointLimits = true;
  bool jointDamping = true;
  bool gravity = true;
  bool saturate = true;        // clamp u to the joint-side motor limits
  // θ ∈ [0, 1] of the leaf springs' stiffness in the linearly implicit step (docs/sim.md,
  // "The two simulators, like for like"). 0 (the default) takes them explicit: symplectic
  // Euler, no numerical damping, stable while ω·h < 2 (the fastest spring mode has
  // ω = 241 rad/s, ω·h = 0.24 at h = 1 ms; test_sim checks it). 1 takes them implicit like
  // the contact, which adds a numerical damping k·h to each spring (1.5 N·m·s/rad at the
  // knee at 1 ms, 15× its URDF damping) and shortened the 0.1 m strides by 2 cm against
  // the converged physics; results before 2026-12-17 used 1.
  double springImplicitness = 0.0;
  double limitStiffness = 5.0e3;  // N·m/rad
  double limitDamping = 50.0;     // N·m·s/rad
  double rodTolerance = 1.0e-3;   // m: rod error beyond this after projection = diverged
  double rodProjectionThreshold = 1.0e-8;  // m: Newton-project q only above this error
  bool stopOnFall = true;         // false: keep simulating a fallen robot (tests)
  double fallHeight = 0.2;        // m: pelvis z − toe z below this = fallen
  double maxSpeed = 1.0e3;        // |v|∞ beyond this = diverged

  // Why the options cannot be simulated, or empty (setState reports it as Diverged).
  std::string validate() const {
    auto finitePositive = [](double x) { return std::isfinite(x) && x > 0.0; };
    if (!finitePositive(timeStep)) return "time step must be finite and > 0";
    if (!finitePositive(controlPeriod) || controlPeriod < timeStep) return "control period must be finite and ≥ the time step";
    const double n = controlPeriod / timeStep;
    if (std::abs(n - std::round(n)) > 1e-9 * n) return "the time step must divide the control period";
    if (!(springImplicitness >= 0.0 && springImplicitness <= 1.0)) return "spring implicitness must be in [0, 1]";
    if (!std::isfinite(incline)) return "incline must be finite";
    if (!(contact.stiffness >= 0.0 && std::isfinite(contact.stiffness)) ||
        !(contact.damping >= 0.0 && std::isfinite(contact.damping)))
      return "contact stiffness and damping must be finite and ≥ 0";
    if (!finitePositive(contact.transitionVelocity)) return "friction transition velocity must be finite and > 0";
    if (!(limitStiffness >= 0.0 && std::isfinite(limitStiffness)) || !(limitDamping >= 0.0 && std::isfinite(limitDamping)))
      return "joint-limit stiffness and damping must be finite and ≥ 0";
    return {};
  }
};

template <class Variant = Springed>
class Simulator {
 public:
  using Model = CassieModel<Variant>;
  using Options = SimulatorOptions;
  static constexpr int kNq = Model::kNq, kNv = Model::kNv, kNu = Model::kNu;
  static constexpr int kNc = 4;  // contact points: left front, left rear, right front, right rear
  using ContactForces = Eigen::Matrix<double, 3, kNc>;  // world frame, N

  Simulator(const Model& model, const SimulatorOptions& options = {});

  // Sets the state (time 0 unless given), closes the rods by projection and clears the
  // outcome. Returns Diverged (with message()) if the state cannot be assembled.
  Outcome setState(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v,
                   double time = 0.0);
  // Holds u (joint side, saturated if options().saturate) until the next change.
  void setControl(const Eigen::Ref<const Eigen::VectorXd>& u);
  // One integration step with the held control.
  Outcome step();
  // Runs to time `tEnd`: every controlPeriod the controller is called as
  //   controller(t, q, v, u)   (u: Eigen::Ref<Eigen::VectorXd>, preset to the held u)
  // and its output held. Stops early when the outcome is not Running. If `log` is
  // given, it records rows at its own rate; `recordEnd` false leaves the row due at tEnd
  // to the next call (whose first tick records it with its control), so a run split into
  // several calls logs what one call would. Never throws; loops are bounded.
  template <class Controller>
  Outcome stepTo(double tEnd, Controller&& controller, RolloutLog* log = nullptr, bool recordEnd = true);

  double time() const { return t_; }
  const Eigen::VectorXd& q() const { return q_; }
  const Eigen::VectorXd& v() const { return v_; }
  const Eigen::VectorXd& u() const { return u_; }
  const ContactForces& contactForces() const { return fc_; }
  Outcome outcome() const { return outcome_; }
  const std::string& message() const { return message_; }
  double rodError() const { return rodErr_; }             // |φ|∞ now
  double maxRodError() const { return maxRodErr_; }       // since setState
  double maxPenetration() const { return maxPen_; }       // m, since setState
  long steps() const { return steps_; }
  const SimulatorOptions& options() const { return opt_; }
  const Model& model() const { return model_; }
  typename Model::Data& data() { return data_; }          // at the current state
  double friction() const { return mu_; }
  Eigen::Vector3d groundNormal() const { return n_; }
  // Signed height of a world point above the ground plane (through the origin).
  double heightAboveGround(const Eigen::Vector3d& p) const { return n_.dot(p); }
  double totalEnergy();  // kinetic + gravity + springs at the current state

 private:
  Outcome fail(Outcome o, const std::string& why);
  bool project(bool velocity);  // rods: q (then v), at the current state
  Outcome checkOutcome();
  void contactTerms(bool implicit);  // fills fc0_, K_, C_ (adds), f_
  void accelerationRK(const Eigen::VectorXd& q, const Eigen::VectorXd& v, Eigen::VectorXd& a);
  // What both integrators share. smoothForces: f_ = B u − h at the model's state, with the
  // damping (velocity v) and gravity added back where the options switch them off.
  // rodConstrainedSolve: x = A⁻¹ (rhs − Gᵀ λ) with λ such that G x = target, from llt_ = A.
  void smoothForces(const Eigen::VectorXd& v);
  void rodConstrainedSolve(const Eigen::VectorXd& rhs, const Eigen::Vector2d& target, Eigen::VectorXd& x);
  // step()'s two integrators. RungeKutta4: the explicit reference. LinearlyImplicitEuler in
  // three parts: A Δv = rhs assembled (forces, implicit joint springs, limits, contact);
  // solved with the rod rows (false: A is not positive definite); then v, q advanced and the
  // applied contact forces recorded.
  void stepRungeKutta4(double dt);
  void assembleLinearlyImplicitStep(double dt);
  bool solveLinearlyImplicitStep(double dt);
  void advanceLinearlyImplicitStep(double dt);

  const Model& model_;
  SimulatorOptions opt_;
  typename Model::Data data_;
  double mu_;
  Eigen::Vector3d n_;
  double t_ = 0;
  long steps_ = 0;
  Outcome outcome_ = Outcome::Running;
  std::string message_;
  double rodErr_ = 0, maxRodErr_ = 0, maxPen_ = 0;
  int contactBody_[kNc];
  Eigen::Vector3d contactPoint_[kNc];
  std::vector<int> checkBodies_;  // non-foot bodies that must not touch the ground
  // Workspace (sized once).
  Eigen::VectorXd q_, v_, u_, uCmd_, uTick_, qNext_, f_, rhs_, dv_, h_, tau_, tmpV_;
  Eigen::MatrixXd M_, A_, B_, G_, AinvGt_, Jc_[kNc];
  Eigen::Matrix2d S_;
  Eigen::Vector2d gb_, lam_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
  ContactForces fc_, fc0_;
  Eigen::Matrix3d Kc_[kNc], Cc_[kNc];
  // The touching points' Jc, W Jc and forces stacked (step()): one product for Σ Jcᵀ W Jc.
  Eigen::MatrixXd JcStack_, WJcStack_;
  Eigen::VectorXd fcStack_;
  Eigen::VectorXd kJoint_, cJoint_;
  // RK4 stages.
  Eigen::VectorXd k1q_, k2q_, k3q_, k4q_, k1v_, k2v_, k3v_, k4v_, qs_, vs_, vSave_, gdv_;
};

ROMRL_DECLARE_INSTANCES(ROMRL_INSTANCES_SIMULATOR)

}  // namespace romrl

#include "romrl/sim/simulator_impl.hpp"
