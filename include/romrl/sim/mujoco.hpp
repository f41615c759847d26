#pragma once
// The same Cassie simulated by MuJoCo (target romrl::mujoco, optional: built when
// libmujoco-dev is found; ROMRL_HAVE_MUJOCO is defined for its users). A third engine,
// independent of Simbody and of romrl::Simulator's contact law and integrator, to check a
// controller in the engine most robotics users run (docs/sim.md, "MuJoCo").
//
// The MuJoCo model is generated (MJCF, mjcf()) from romrl's own Cassie description:
// the URDF tree the CassieModel is built from (same bodies, lumped masses, inertias, joint
// frames and axes) plus the model's constants:
//   free base        a free joint on the pelvis
//   leaf springs     joint stiffness about the reference angle 0 (1500 / 1250 N·m/rad)
//   joint damping    the URDF <dynamics damping> (the model's jointDamping())
//   reflected        joint armature = the model's reflectedInertia() (exact, as in M)
//   motor inertia
//   joint ranges     the URDF limits, MuJoCo's limit constraints (solrefLimit)
//   achilles rods    a spatial tendon between the model's two rod points, held at
//                    0.5012 m by a tendon equality (solrefRod, solimpRod)
//   foot contact     a small sphere at each toe-front/rear point against the tilted
//                    ground plane, moved down by the radius so that a sphere's distance
//                    is its point's height above the ground; one explicit contact pair each
//   motors           10 joint motors, gear 1, ctrlrange = the joint-side torque limits
// q and v keep CassieModel's layout; MujocoStateMap (detail/mujoco_state_map.hpp) is the
// one place that maps them to MuJoCo's qpos/qvel (base: MuJoCo's position before its
// quaternion, and its angular velocity in the body frame, not the world frame).
//
//   const romrl::Cassie model;
//   romrl::MujocoSimulator<> sim(model, romrl::MujocoOptions{});
//   sim.setState(pose.q, pose.v);  sim.stepTo(5.0, controller);   // RobotSimulator
#include <Eigen/Core>
#include <memory>
#include <string>

#include "romrl/robot/cassie_model.hpp"
#include "romrl/sim/simulator.hpp"  // Outcome
#include "romrl/sim/simulator_concept.hpp"

struct mjModel_;
struct mjData_;

namespace romrl {

enum class MujocoIntegrator { Euler, Implicit, RungeKutta4 };  // mjINT_EULER, mjINT_IMPLICIT, mjINT_RK4
enum class MujocoCone { Pyramidal, Elliptic };
const char* toString(MujocoIntegrator i);
const char* toString(MujocoCone c);

struct MujocoOptions {
  double incline = 0.0;           // rad, as SimulatorOptions::incline
  double controlPeriod = 1.0e-3;  // s (1 kHz zero-order hold)
  // s, MuJoCo's timestep; must divide controlPeriod (substeps). 0.5 ms: two steps per tick,
  // so the rods can be as stiff as solrefRod below (at 1 ms they stretch past 1 mm in a walk).
  double timeStep = 5.0e-4;
  MujocoIntegrator integrator = MujocoIntegrator::Euler;  // semi-implicit: damping and armature implicit
  MujocoCone cone = MujocoCone::Elliptic;
  int iterations = 100;           // Newton solver iterations per step
  double tolerance = 1.0e-10;     // Newton solver tolerance
  double contactRadius = 0.005;   // m, the sphere at each toe point
  double friction = -1.0;         // μ; < 0: 0.8 flat, 1.5 inclined (as romrl::Simulator)
  // (time constant s, damping ratio): the time constant of romrl::Simulator's Kelvin–Voigt contact
  // (k = 1e5 N/m, b = 2e3 N·s/m, a quarter of the robot on each point: ω ≈ 110 rad/s,
  // ζ ≈ 1.1), τ = 1/(d·ω); MuJoCo's default 0.005 walks the turns 3–5 cm apart (docs/sim.md).
  double solrefContact[2] = {0.01, 1.0};
  double solimpContact[3] = {0.9, 0.95, 0.001};   // MuJoCo's defaults
  double solrefRod[2] = {0.001, 1.0};             // the stiffest refsafe allows at 0.5 ms (2·timeStep)
  double solimpRod[3] = {0.99, 0.999, 0.001};
  double solrefLimit[2] = {0.005, 1.0};
  double solimpLimit[3] = {0.9, 0.95, 0.001};
  bool refsafe = true;            // MuJoCo's guard: every time constant ≥ 2·timeStep (mjDSBL_REFSAFE off)
  bool contactEnabled = true;
  bool jointLimits = true;
  bool jointDamping = true;
  bool gravity = true;
  bool saturate = true;           // clamp u to the joint-side motor limits
  double rodTolerance = 1.0e-3;   // m: rod error beyond this = diverged
  bool stopOnFall = true;
  double fallHeight = 0.2;        // m: pelvis z − toe-origin z below this = fallen
  double maxSpeed = 1.0e3;        // |v|∞ beyond this = diverged

  // Why the options cannot be simulated, or empty (setState reports it as Diverged).
  std::string validate() const;
};

namespace detail {
struct MujocoSystem;
}

template <class Variant = Springed>
class MujocoSimulator {
 public:
  using Model = CassieModel<Variant>;
  using Options = MujocoOptions;
  static constexpr int kNq = Model::kNq, kNv = Model::kNv, kNu = Model::kNu;

  // Generates the MJCF from `urdfPath` (the file `model` was built from) and the model's
  // constants, compiles it and maps every joint by name. Throws UrdfError /
  // std::runtime_error (with MuJoCo's message) if that fails.
  MujocoSimulator(const Model& model, const MujocoOptions& options = {},
                  const std::string& urdfPath = Model::defaultUrdfPath());
  ~MujocoSimulator();
  MujocoSimulator(const MujocoSimulator&) = delete;
  MujocoSimulator& operator=(const MujocoSimulator&) = delete;

  // Sets q, v (CassieModel layout) at `time`, Newton-projects q onto the rods and v onto
  // their tangent (as romrl::Simulator), and runs mj_forward. Diverged if that fails.
  Outcome setState(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v,
                   double time = 0.0);
  // Runs to `tEnd`: every controlPeriod calls controller(t, q, v, u) and holds u
  // (saturated, NaN → 0) for controlPeriod / timeStep MuJoCo steps. Never throws.
  template <class Controller>
  Outcome stepTo(double tEnd, Controller&& controller);

  double time() const { return t_; }
  const Eigen::VectorXd& q() const { return q_; }
  const Eigen::VectorXd& v() const { return v_; }
  const Eigen::VectorXd& u() const { return u_; }
  Outcome outcome() const { return outcome_; }
  const std::string& message() const { return message_; }
  double rodError() const;                            // m, |tendon length − 0.5012|∞ now
  double maxRodError() const { return maxRodErr_; }   // m, sampled every step
  double maxPenetration() const { return maxPen_; }   // m, deepest toe point, every step
  long steps() const { return steps_; }               // MuJoCo steps since setState
  const MujocoOptions& options() const { return opt_; }
  const Model& model() const { return model_; }
  double friction() const { return mu_; }
  const std::string& mjcf() const;                    // the generated model
  // World-frame contact forces on the feet (left front, left rear, right front, right
  // rear), from MuJoCo's contacts at the current state.
  Eigen::Matrix<double, 3, 4> contactForces() const;

  // MuJoCo's own quantities at (q, v) in the model's coordinates (a scratch mjData; the
  // rollout's state is left alone), for the checks against CassieModel:
  //   M = Tᵀ M_mj T, with qvel = T v (MujocoStateMap::velocityMap)
  //   h = Tᵀ (qfrc_bias − qfrc_passive): Coriolis, gravity, springs and damping, as in
  //       CassieModel::biasForces (the base map has Ṫ v = 0, so no extra term)
  //   v̇ from mj_forward with joint torques u (rods, contacts and limits included)
  void massMatrix(const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Ref<Eigen::MatrixXd> M);
  void biasForces(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v,
                  Eigen::Ref<Eigen::VectorXd> h);
  void acceleration(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v,
                    const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> vdot);
  const mjModel_* mujocoModel() const;
  const mjData_* mujocoData() const;

 private:
  Outcome fail(Outcome o, const std::string& why);
  bool project();  // rods: q then v, with the model's constraint (as romrl::Simulator)
  void applyControl();
  void readState();
  Outcome checkOutcome();

  const Model& model_;
  MujocoOptions opt_;
  typename Model::Data data_;
  std::unique_ptr<detail::MujocoSystem> sys_;
  double mu_ = 0;
  double t_ = 0;
  long steps_ = 0;
  Outcome outcome_ = Outcome::Running;
  std::string message_;
  double maxRodErr_ = 0, maxPen_ = 0;
  Eigen::VectorXd q_, v_, u_, uCmd_, uTick_;
};

}  // namespace romrl

#include "romrl/sim/mujoco_impl.hpp"

static_assert(romrl::RobotSimulator<romrl::MujocoSimulator<romrl::Springed>>,
              "MujocoSimulator must model romrl::RobotSimulator");
