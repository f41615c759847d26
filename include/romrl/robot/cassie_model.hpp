#pragma once
// Cassie's full-order model: a Simbody multibody tree built at run time from the
// project's URDF (data/cassie/cassie.urdf) plus the parts a URDF cannot express, added
// from named constants (cassie_constants.hpp): leaf springs, achilles rods, reflected
// motor inertia and the 10 actuators.
//
// This header is Simbody-free (pimpl); the definitions live in cassie_model_impl.hpp,
// pulled in by <romrl/sim.hpp>. A program with many translation units can include this
// header alone plus `extern template class romrl::CassieModel<romrl::Springed>;` and
// instantiate the template once in a file that includes <romrl/sim.hpp>.
//
// Coordinates (Simbody's order, fixed by the URDF tree, depth first, children by name):
//   q = [pelvis quaternion (w, x, y, z); pelvis position (x, y, z); joint angles]
//   v = [pelvis angular velocity in the world frame; pelvis origin velocity in the world
//        frame; joint rates]
// Look indices up by name (positionIndex / velocityIndex / actuatorIndex) rather than
// hard-coding them. Joint rates equal joint-angle derivatives; only the base differs
// (see integrate()).
//
// Equations of motion, as the OSC uses them (DynamicModel):
//   M(q) v̇ + h(q, v) = B u + Jcᵀ λc + Jhᵀ λh
//   M : rigid-body mass matrix + diag(reflected motor inertia) at the 10 motor joints.
//   h : Coriolis/centrifugal + gravity + spring restoring torques k·q (spring joints)
//       + viscous joint damping c·v (URDF <dynamics damping>). gravityForces() and
//       passiveForces() give those parts separately.
//   B : joint-side torques of the 10 motors (unit entries).
//   Jh: the two achilles-rod distance constraints, |p_thigh − p_heel| = 0.5012 m.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "romrl/core/assert.hpp"
#include "romrl/core/explicit_instantiation.hpp"
#include "romrl/core/side.hpp"
#include "romrl/robot/cassie_constants.hpp"
#include "romrl/robot/robot_model.hpp"
#include "romrl/robot/urdf_error.hpp"

namespace romrl {

// Compile-time variants of the model.
struct Springed {  // knee and heel leaf springs as passive joints (the paper's model)
  static constexpr int nq = 23, nv = 22;
  static constexpr bool kSprings = true;
  static constexpr const char* kName = "springed";
};
struct FixedSpring {  // the four spring joints welded
  static constexpr int nq = 19, nv = 18;
  static constexpr bool kSprings = false;
  static constexpr const char* kName = "fixed-spring";
};

// Where setState takes the body poses, velocities and Coriolis accelerations from.
// Recursive (the default): the model's own forward kinematics over the tree, joint frames
// and axes Simbody built (no Simbody realization per state). Simbody: Simbody's position
// and velocity stages, read from its caches. Both give the same numbers to rounding
// (tests/robot: 1e-10); every other query is the model's own code either way.
enum class KinematicsSource { Recursive, Simbody };
inline const char* toString(KinematicsSource k) { return k == KinematicsSource::Simbody ? "simbody" : "recursive"; }

template <class V>
concept CassieVariant = requires {
  { V::nq } -> std::convertible_to<int>;
  { V::nv } -> std::convertible_to<int>;
  { V::kSprings } -> std::convertible_to<bool>;
};

namespace testing {
struct CassieReference;  // robot/testing/cassie_reference.hpp
}  // namespace testing

namespace detail {
struct CassieSystem;     // the Simbody system (shared, immutable after construction)
struct CassieWorkspace;  // a Simbody State plus per-state caches
}  // namespace detail

// A closed kinematic loop's rod: a point of body A kept at `length` from a point of body B
// (points in the bodies' frames; bodies as in pointPosition).
struct RodAttachment {
  int bodyA = -1;
  Eigen::Vector3d pointA = Eigen::Vector3d::Zero();
  int bodyB = -1;
  Eigen::Vector3d pointB = Eigen::Vector3d::Zero();
  double length = 0.0;
};

template <class Variant = Springed>
class CassieModel {
  static_assert(CassieVariant<Variant>, "CassieModel<V>: V must be romrl::Springed or romrl::FixedSpring");

 public:
  static constexpr int kNq = Variant::nq;
  static constexpr int kNv = Variant::nv;
  static constexpr int kNu = 10;
  static constexpr int kNLoop = 2;
  using VectorQ = Eigen::Matrix<double, kNq, 1>;
  using VectorV = Eigen::Matrix<double, kNv, 1>;
  using VectorU = Eigen::Matrix<double, kNu, 1>;

  // Per-thread workspace: the state and everything computed from it.
  class Data {
   public:
    Data(Data&&) noexcept;
    Data& operator=(Data&&) noexcept;
    ~Data();

   private:
    friend class CassieModel;
    explicit Data(std::unique_ptr<detail::CassieWorkspace> ws);
    std::unique_ptr<detail::CassieWorkspace> ws_;
  };

  // Loads `urdfPath` (default: the installed/build-tree data/cassie/cassie.urdf).
  // Throws UrdfError on a malformed file or one that is not a Cassie.
  explicit CassieModel(const std::string& urdfPath = defaultUrdfPath(),
                       KinematicsSource kinematics = KinematicsSource::Recursive);
  static std::string defaultUrdfPath();
  KinematicsSource kinematicsSource() const { return kinematics_; }

  int nq() const { return kNq; }
  int nv() const { return kNv; }
  int nu() const { return kNu; }
  int nLoop() const { return kNLoop; }
  Data makeData() const;

  // ---- names --------------------------------------------------------------------
  int nBodies() const;                               // URDF links (merged ones too)
  int bodyIndex(std::string_view link) const;        // -1 when absent
  const std::string& bodyName(int body) const;
  int positionIndex(std::string_view name) const;    // q index; joints by joint name,
  int velocityIndex(std::string_view name) const;    // base: base_qw..base_z / base_wx..base_vz
  int actuatorIndex(std::string_view name) const;    // motor joint name, order of cassie::kMotors
  const std::string& positionName(int i) const;
  const std::string& velocityName(int i) const;
  const std::string& actuatorName(int i) const;
  int actuatorVelocityIndex(int actuator) const;     // v index the motor drives
  int pelvisBody() const { return pelvis_; }
  int toeBody(Side s) const { return toe_[sideIndex(s)]; }
  static Eigen::Vector3d toeFront() { return {cassie::kToeFront[0], cassie::kToeFront[1], cassie::kToeFront[2]}; }
  static Eigen::Vector3d toeRear() { return {cassie::kToeRear[0], cassie::kToeRear[1], cassie::kToeRear[2]}; }
  static Eigen::Vector3d toeMid() { return {cassie::kToeMid[0], cassie::kToeMid[1], cassie::kToeMid[2]}; }
  // The leg's achilles rod (the four-bar closure): thigh point, heel-spring point, length.
  const RodAttachment& achillesRod(Side s) const { return rods_[sideIndex(s)]; }

  // ---- constant properties (nv- or nu-sized) --------------------------------------
  double totalMass() const;
  const Eigen::VectorXd& reflectedInertia() const { return armature_; }   // nv
  const Eigen::VectorXd& jointStiffness() const { return stiffness_; }    // nv, springs
  const Eigen::VectorXd& jointDamping() const { return damping_; }        // nv
  const Eigen::VectorXd& lowerLimits() const { return lower_; }           // nv, -inf if none
  const Eigen::VectorXd& upperLimits() const { return upper_; }           // nv, +inf if none
  const Eigen::VectorXd& torqueLimits() const { return torqueLimit_; }    // nu, joint side
  const Eigen::VectorXd& gearRatios() const { return gear_; }             // nu
  void actuationMatrix(Eigen::Ref<Eigen::MatrixXd> B) const;              // nv × nu

  // q with an identity pelvis orientation at the origin and all joints at zero.
  Eigen::VectorXd neutralConfiguration() const;
  // q ⊕ v·dt (the pelvis quaternion rotated by the world-frame angular velocity).
  void integrate(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v,
                 double dt, Eigen::Ref<Eigen::VectorXd> qOut) const;

  // ---- state ----------------------------------------------------------------------
  // Fixes the state of `data`; every query below reads it. Kinematics are computed
  // here, dynamics on first use and cached until the next setState().
  void setState(Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                const Eigen::Ref<const Eigen::VectorXd>& v) const;
  // As setState, with the velocity level (Simbody's velocity stage: body velocities and
  // Coriolis terms) deferred to the first query that reads it. For code that may change q
  // again after reading positions only (the simulator's rod projection): the numbers of
  // every query are those after setState.
  void setStateLazy(Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                    const Eigen::Ref<const Eigen::VectorXd>& v) const;
  const Eigen::VectorXd& q(const Data& data) const;
  const Eigen::VectorXd& v(const Data& data) const;

  // ---- kinematics (KinematicModel) --------------------------------------------------
  Eigen::Vector3d comPosition(Data& data) const;
  Eigen::Vector3d comVelocity(Data& data) const;
  void comJacobian(Data& data, Eigen::Ref<Eigen::MatrixXd> J) const;  // 3 × nv
  Eigen::Vector3d comJdotV(Data& data) const;
  Eigen::Vector3d pointPosition(Data& data, int body, const Eigen::Vector3d& p) const;
  Eigen::Vector3d pointVelocity(Data& data, int body, const Eigen::Vector3d& p) const;
  void pointJacobian(Data& data, int body, const Eigen::Vector3d& p, Eigen::Ref<Eigen::MatrixXd> J) const;
  Eigen::Vector3d pointJdotV(Data& data, int body, const Eigen::Vector3d& p) const;
  Eigen::Matrix3d bodyRotation(Data& data, int body) const;  // R_WB
  Eigen::Vector3d bodyAngularVelocity(Data& data, int body) const;
  void bodyAngularJacobian(Data& data, int body, Eigen::Ref<Eigen::MatrixXd> J) const;
  Eigen::Vector3d bodyAngularJdotV(Data& data, int body) const;
  // Frame (origin p in the body, orientation of the body): 6 × nv, rows [angular; linear].
  void frameJacobian(Data& data, int body, const Eigen::Vector3d& p, Eigen::Ref<Eigen::MatrixXd> J) const;
  Eigen::Matrix<double, 6, 1> frameJdotV(Data& data, int body, const Eigen::Vector3d& p) const;

  // ---- dynamics (DynamicModel) -----------------------------------------------------
  void massMatrix(Data& data, Eigen::Ref<Eigen::MatrixXd> M) const;          // nv × nv
  const Eigen::MatrixXd& massMatrix(Data& data) const;                       // cached
  void biasForces(Data& data, Eigen::Ref<Eigen::VectorXd> h) const;          // all of h
  void gravityForces(Data& data, Eigen::Ref<Eigen::VectorXd> g) const;       // part of h
  void passiveForces(Data& data, Eigen::Ref<Eigen::VectorXd> f) const;       // −(k q + c v): a generalized force, h contains −f
  void loopConstraintJacobian(Data& data, Eigen::Ref<Eigen::MatrixXd> J) const;  // 2 × nv
  void loopConstraintJdotV(Data& data, Eigen::Ref<Eigen::VectorXd> b) const;     // 2
  Eigen::Vector2d loopConstraintError(Data& data) const;  // rod length − 0.5012 m (left, right)

  double kineticEnergy(Data& data) const;    // ½ vᵀ M v (reflected inertia included)
  double potentialEnergy(Data& data) const;  // gravity (zero at z = 0) + springs

 private:
  // Simbody's own paths, which the fast ones are tested against; reached through
  // romrl/robot/testing/cassie_reference.hpp (tests and benchmarks only).
  friend struct testing::CassieReference;
  void setStateReference(Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                         const Eigen::Ref<const Eigen::VectorXd>& v) const;
  void simbodyMassMatrix(Data& data, Eigen::Ref<Eigen::MatrixXd> M) const;
  void simbodyBiasForces(Data& data, Eigen::Ref<Eigen::VectorXd> h) const;

  // The pieces of the constructor, in order.
  static std::shared_ptr<detail::CassieSystem> buildSystem(const std::string& urdfPath);
  void locateBodies(detail::CassieSystem& sys, const std::string& urdfPath);
  void setJointParameters(detail::CassieSystem& sys, const std::string& urdfPath);
  void storeState(detail::CassieWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q,
                  const Eigen::Ref<const Eigen::VectorXd>& v) const;
  // Body poses (R, p) and velocities (ω, v_origin, Coriolis accelerations): from Simbody's
  // position / velocity stage (`arrays`: read its caches as one array each, only where
  // ws.contiguousCaches, else one accessor call per body), or recursively (no Simbody).
  void posesFromSimbody(detail::CassieWorkspace& ws, bool arrays) const;
  void velocitiesFromSimbody(detail::CassieWorkspace& ws, bool arrays) const;
  void posesRecursive(detail::CassieWorkspace& ws) const;
  void velocitiesRecursive(detail::CassieWorkspace& ws) const;
  // What the other queries read, from the poses / velocities: CoMs, motion subspace,
  // subtree masses; CoM velocity.
  void finishPositions(detail::CassieWorkspace& ws) const;
  void finishVelocities(detail::CassieWorkspace& ws) const;
  // Both levels of the state stored in ws, from the chosen source.
  void computePositions(detail::CassieWorkspace& ws) const;
  void computeVelocities(detail::CassieWorkspace& ws) const;
  void completeVelocity(detail::CassieWorkspace& ws) const;  // the deferred part of setStateLazy
  std::shared_ptr<const detail::CassieSystem> sys_;
  KinematicsSource kinematics_ = KinematicsSource::Recursive;
  int pelvis_ = -1;
  int toe_[2] = {-1, -1};
  RodAttachment rods_[2];
  Eigen::VectorXd armature_, stiffness_, damping_, lower_, upper_, torqueLimit_, gear_;
  std::vector<int> actuatorV_;  // v index per actuator
};

using Cassie = CassieModel<Springed>;
using CassieFixedSpring = CassieModel<FixedSpring>;

// Compiled once in explicit-instantiation mode (romrl/core/explicit_instantiation.hpp).
ROMRL_DECLARE_INSTANCES(ROMRL_INSTANCES_CASSIE_MODEL)

}  // namespace romrl
