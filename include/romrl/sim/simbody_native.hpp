#pragma once
// The same Cassie simulated entirely by Simbody: the model's URDF tree (the builder
// CassieModel uses, so q and v have the same layout) with Simbody force elements and
// one of Simbody's own integrators. It exists to measure Simbody's integrators on this
// project's model beside romrl::Simulator (docs/sim.md, "Simbody's own integrators,
// measured"); the project's rollouts use romrl::Simulator.
//
//   leaf springs     Force::MobilityLinearSpring (cassie_constants.hpp, rest angle 0)
//   joint damping    Force::MobilityLinearDamper (URDF <dynamics damping>)
//   achilles rods    Constraint::Rod, 0.5012 m (projected by the integrator)
//   foot contact     SmoothSphereHalfSpaceForce, a sphere at each toe-front/rear point
//                    against the (tilted) ground half-space moved down by the radius,
//                    so a sphere's penetration equals its point's depth below the plane
//   motor torques    Force::DiscreteForces, held for each control period (zero-order
//                    hold: set, then Integrator::reinitialize, as Simbody requires)
//   reflected motor  by default none: Simbody has no joint armature, so M is the
//   inertia          rigid-body mass matrix, i.e. CassieModel's M minus
//                    diag(reflectedInertia()) (tested); joint limits are not modelled.
//
// SimbodyNativeOptions::likeForLike(simulatorOptions) gives the physics of
// romrl::Simulator instead, each piece tested against CassieModel (docs/sim.md, "The two
// simulators, like for like"):
//   reflected inertia  one rotor per motor, a Pin on Ground with inertia J·N² about its
//                      axis, tied 1:1 to the motor joint by Constraint::CoordinateCoupler:
//                      its kinetic energy is exactly ½·J·N²·q̇², i.e. diag(reflected
//                      inertia) in M (a rotor riding on the parent link would add its
//                      off-axis inertia, which CassieModel does not have). The rotors'
//                      coordinates follow the model's, so q() and v() keep its layout.
//   contact, limits    romrl::Simulator's Kelvin–Voigt point contact with regularized
//                      Coulomb friction at the same four toe points, and its joint-limit
//                      springs, as one Force::Custom (detail/simbody_project_forces.hpp)
#include <Eigen/Core>
#include <memory>
#include <string>

#include "romrl/robot/cassie_model.hpp"
#include "romrl/sim/simulator.hpp"  // Outcome
#include "romrl/sim/simulator_concept.hpp"

namespace romrl {

enum class SimbodyIntegrator {
  RungeKuttaMerson,        // variable step, error controlled (accuracy)
  SemiExplicitEuler2,      // variable step, error controlled (accuracy)
  SemiExplicitEulerFixed,  // fixed step (fixedStep), no error control
  RungeKutta3,             // variable step, error controlled (accuracy)
  RungeKuttaMersonFixed    // fixed step (fixedStep), 5 stages per step
};
const char* toString(SimbodyIntegrator i);

struct SimbodyContactParams {
  double stiffness = 1.0e7;            // plane-strain modulus E, Pa (Hertz sphere)
  double dissipation = 2.0;            // Hunt-Crossley c, s/m
  double radius = 0.02;                // m, sphere at each contact point
  double transitionVelocity = 0.05;    // m/s: Stribeck regularization
  double friction = -1.0;              // μ (static = dynamic); < 0: 0.8 flat, 1.5 inclined
  double constantContactForce = 1e-8;  // Smooth model's sqrt(x² + cf); its default 1e-5 pushes before contact
  double hertzSmoothing = 2000.0;      // Smooth model's tanh steepness (default 300 is too soft at this E)
};

enum class SimbodyContactModel {
  SmoothSphere,  // SmoothSphereHalfSpaceForce (Hertz + Hunt–Crossley, Stribeck friction): `contact`
  ProjectPoint   // romrl::Simulator's point law (ContactParams): `pointContact`
};

struct SimbodyNativeOptions {
  double incline = 0.0;           // rad, as SimulatorOptions::incline
  double controlPeriod = 1.0e-3;  // s (1 kHz zero-order hold)
  SimbodyIntegrator integrator = SimbodyIntegrator::RungeKuttaMerson;
  double accuracy = 1.0e-3;       // error-controlled integrators (also the constraint tolerance)
  double fixedStep = 5.0e-4;      // s, fixed-step integrators
  double minimumStep = 1.0e-8;    // s: a step-size collapse ends the rollout (Diverged), never a hang
  SimbodyContactParams contact{};
  SimbodyContactModel contactModel = SimbodyContactModel::SmoothSphere;
  ContactParams pointContact{};   // ProjectPoint: romrl::Simulator's contact law and defaults
  bool contactEnabled = true;
  bool reflectedInertia = false;  // rotor bodies coupled to the 10 motor joints
  bool jointLimits = false;       // romrl::Simulator's penalty springs at the URDF limits
  double limitStiffness = 5.0e3;  // N·m/rad
  double limitDamping = 50.0;     // N·m·s/rad, only while moving further into the limit
  bool gravity = true;
  bool jointDamping = true;
  bool saturate = true;           // clamp u to the joint-side motor limits
  double rodTolerance = 1.0e-3;   // m: rod error beyond this = diverged
  double fallHeight = 0.2;        // m: pelvis z − toe-origin z below this = fallen
  double maxSpeed = 1.0e3;        // |v|∞ beyond this = diverged

  // The physics of romrl::Simulator under `sim`: reflected inertia, its contact law and
  // friction, joint limits, damping, gravity, saturation and outcome bounds; only the
  // integration differs (RungeKuttaMerson at `accuracy`).
  static SimbodyNativeOptions likeForLike(const SimulatorOptions& sim = {}, double accuracy = 1.0e-3);
};

namespace detail {
struct SimbodyNativeSystem;
}

template <class Variant = Springed>
class SimbodyNativeSimulator {
 public:
  using Model = CassieModel<Variant>;
  using Options = SimbodyNativeOptions;

  // Builds the Simbody system from `urdfPath` (the file `model` was built from; default
  // the model's default) and checks that its q/v layout matches `model`'s.
  // Throws UrdfError / std::runtime_error on a mismatch.
  SimbodyNativeSimulator(const Model& model, const SimbodyNativeOptions& options = {},
                         const std::string& urdfPath = Model::defaultUrdfPath());
  ~SimbodyNativeSimulator();
  SimbodyNativeSimulator(const SimbodyNativeSimulator&) = delete;
  SimbodyNativeSimulator& operator=(const SimbodyNativeSimulator&) = delete;

  // Sets q, v (CassieModel layout) at time `time`, projects onto the rods and
  // initializes the integrator. Diverged (message()) if that fails.
  Outcome setState(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v,
                   double time = 0.0);
  // Runs to `tEnd`, calling controller(t, q, v, u) every controlPeriod and holding u.
  // Never throws (Simbody exceptions become Diverged); every loop is bounded.
  template <class Controller>
  Outcome stepTo(double tEnd, Controller&& controller);

  double time() const { return t_; }
  const Eigen::VectorXd& q() const { return q_; }
  const Eigen::VectorXd& v() const { return v_; }
  const Eigen::VectorXd& u() const { return u_; }  // the torques applied now (saturated)
  Outcome outcome() const { return outcome_; }
  const std::string& message() const { return message_; }
  double maxRodError() const { return maxRodErr_; }     // m, sampled at every control tick
  double maxPenetration() const { return maxPen_; }     // m, sampled at every control tick
  long steps() const;                                   // integrator steps since setState
  long realizations() const;                            // integrator realizations since setState
  const SimbodyNativeOptions& options() const { return opt_; }
  // Simbody's mass matrix (calcM) at configuration q, reduced to the model's speeds
  // (with rotors: Tᵀ M T for the coupling map T; without: the rigid-body M).
  void massMatrix(const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Ref<Eigen::MatrixXd> M);
  // Simbody's forward dynamics at (q, v) with joint-side torques u (saturated as in
  // stepTo): v̇ from every force element, the rods and the rotor couplers. Leaves the
  // rollout's state alone. Returns false (vdot untouched) if Simbody throws.
  bool acceleration(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v,
                    const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> vdot);
  // World-frame contact forces at the current state (left front, left rear, right front,
  // right rear), ProjectPoint model only (zero otherwise).
  Eigen::Matrix<double, 3, 4> contactForces() const;
  int rotors() const;  // rotor bodies (10 with reflectedInertia, else 0)

 private:
  // The pieces of the constructor, in order.
  void addJointForces();
  void addRods();
  void addGround();
  void addRotors();
  void finishLayout();
  Outcome fail(Outcome o, const std::string& why);
  Outcome advance(double tTick);  // integrate to tTick with the held control
  void readState();
  Outcome checkOutcome();

  const Model& model_;
  SimbodyNativeOptions opt_;
  std::unique_ptr<detail::SimbodyNativeSystem> sys_;
  double t_ = 0;
  Outcome outcome_ = Outcome::Running;
  std::string message_;
  double maxRodErr_ = 0, maxPen_ = 0;
  Eigen::VectorXd q_, v_, u_, uCmd_;
};

}  // namespace romrl

#include "romrl/sim/simbody_native_impl.hpp"

static_assert(romrl::RobotSimulator<romrl::SimbodyNativeSimulator<romrl::Springed>>,
              "SimbodyNativeSimulator must model romrl::RobotSimulator");
