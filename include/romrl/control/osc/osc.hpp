#pragma once
// Operational space controller: one QP per control tick for
//
//   minimize   Σ_objectives ‖J v̇ + J̇v − ÿ_cmd‖²_W + w_soft Σᵢ ‖Jcᵢ v̇ + J̇cᵢ v‖²
//              + w_accel ‖v̇‖² + w_input ‖u‖² + w_force ‖λc‖²
//   subject to M v̇ + h = B u + Σ Jcᵢᵀ λcᵢ + Jhᵀ λh      (full dynamics)
//              Jh v̇ + J̇h v = 0                          (loop closures, hard)
//              |tₖ·λcᵢ| ≤ μ n·λcᵢ, n·λcᵢ ≥ 0             (linearized friction pyramid)
//              −τ_max ≤ u ≤ τ_max                         (joint-side torque limits)
//
// where the stance contacts are soft: their acceleration Jcᵢ v̇ + J̇cᵢ v (the slack εᵢ)
// is penalized, not forced to zero. Two equivalent formulations (OscFormulation):
//  - Reduced (default): ε substituted into the cost, v̇ eliminated through the dynamics,
//    v̇ = M⁻¹(B u + Jcᵀ λc + Jhᵀ λh − h), and λh through the loop closures (it has no bound
//    and no cost), so the QP is over z = [u (nu) | λc (3 per active point)] with no
//    equality at all and v̇ = Â z + â₀. Every point of the Full problem's feasible set is a
//    z of this one and back, with the same cost up to a constant: the minimizer is the same.
//  - Full: the original form over x = [v̇ | u | λc | λh | ε] with the dynamics
//    (nv rows), loop closures and Jcᵢ v̇ − εᵢ = −J̇cᵢ v as equalities. Kept as the
//    reference the reduced form is tested against (and measured against, docs/benchmarks.md).
//
// Contact forces are world-frame vectors at the contact points; the pyramid uses the
// ground normal n and two tangents. The small w_accel / w_input / w_force terms make the
// QP strictly convex (internal forces between the feet and the passive directions are
// otherwise seen by no cost). In the reduced form the Hessian in z is
// AᵀH_v̇A + diag(2w_input, 2w_force, 0): AᵀH_v̇A is only semidefinite (B, Jcᵀ, Jhᵀ
// together have more columns than nv in double support), so strict convexity comes
// from w_input / w_force on the null space of [B Jcᵀ Jhᵀ], exactly as in the full form.
// w_accel = 1e-2 is 1e-3 of the stand's CoM weight; with 1e-4 an OSC stand of the
// springed model shows a slowly growing front/rear foot-rocking oscillation (the feet
// lift at ≈ 2 s), with 1e-2 it holds 6 s with < 2 mm CoM error (measured with the
// [.trace] test of tests/control/osc_test.cpp).
//
// All memory is sized in the constructor and add(); solve() does not allocate (given
// objectives that do not) and never throws. When the QP fails, u() keeps the last good
// torque and the status says why.
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/QR>

#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "romrl/control/osc/tracking.hpp"
#include "romrl/control/qp/qp_solver.hpp"
#include "romrl/robot/robot_model.hpp"

namespace romrl::control {

struct ContactPoint {
  int body = -1;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // in the body frame
};

// How the QP is posed (see the header comment); both give the same solution.
enum class OscFormulation { Reduced, Full };

struct OscSettings {
  double mu = 0.8;              // friction coefficient of the pyramid
  double wSoftContact = 80.0;   // PIPELINE §4 w_soft_constraint
  double wAccel = 1e-2;         // regularization (see header comment); also damps the foot-rocking mode
  double wInput = 1e-6;
  double wForce = 1e-8;
  Eigen::Vector3d groundNormal = Eigen::Vector3d::UnitZ();
  Eigen::VectorXd torqueLimits;  // nu, joint side; empty = the model's torqueLimits()
  OscFormulation formulation = OscFormulation::Reduced;
  QpSettings qp{};
};

template <DynamicModel Model>
class OperationalSpaceController {
 public:
  using Objective = TrackingObjective<Model>;

  OperationalSpaceController(const Model& model, std::vector<ContactPoint> contacts, OscSettings settings = {});

  // Adds an objective (owned); returns a reference to configure it each tick.
  template <class T, class... Args>
  T& add(Args&&... args) {
    static_assert(std::is_base_of_v<Objective, T>, "OSC objectives must derive from TrackingObjective<Model>");
    auto p = std::make_unique<T>(std::forward<Args>(args)...);
    T& ref = *p;
    objectives_.push_back(std::move(p));
    // Room for its (at most 3) rows in the stacked cost rows (solve()); sized here, not per tick.
    const auto rows = static_cast<Eigen::Index>(3 * (objectives_.size() + contacts_.size()));
    costJ_.resize(rows, nv_);
    costWJ_.resize(rows, nv_);
    costR_.resize(rows);
    return ref;
  }

  void setContactActive(int i, bool active) { contactActive_[static_cast<std::size_t>(i)] = active; }
  bool contactActive(int i) const { return contactActive_[static_cast<std::size_t>(i)]; }
  // Upper bound on contact i's normal force (N; +inf = none, the default). Ramping it
  // up after a touchdown lets the new foot take the weight over a chosen time.
  void setNormalForceLimit(int i, double fmax) { normalLimit_[static_cast<std::size_t>(i)] = fmax; }
  double normalForceLimit(int i) const { return normalLimit_[static_cast<std::size_t>(i)]; }
  int nContacts() const { return static_cast<int>(contacts_.size()); }
  int nActiveContacts() const;

  // Builds and solves the QP for the state already set in `data` (model.setState).
  QpStatus solve(typename Model::Data& data) noexcept;

  // Results of the last optimal solve (meaningful when status() is Optimal).
  const Eigen::VectorXd& u() const { return uOut_; }          // nu, last good torque
  const Eigen::VectorXd& vdot() const { return vdot_; }       // nv
  // Force of contact point i (zero when inactive), world frame.
  Eigen::Vector3d contactForce(int i) const;
  const Eigen::VectorXd& loopForces() const { return loopForces_; }  // nLoop
  // Jcᵢ v̇ + J̇cᵢ v of the active points, stacked in contact order (3 per point).
  auto contactSlack() const { return slack_.head(3 * nacSol_); }
  QpStatus status() const { return status_; }
  const QpInfo& qpInfo() const { return solver_.info(); }
  double lastSolveSeconds() const { return solveSeconds_; }  // QP solve only
  int nVariables() const { return n_; }  // of the last QP posed

  const Model& model() const { return model_; }
  const OscSettings& settings() const { return settings_; }
  int objectiveCount() const { return static_cast<int>(objectives_.size()); }
  Objective& objective(int i) { return *objectives_[static_cast<std::size_t>(i)]; }

 private:
  // The constructor's steps: every buffer sized once (no allocation per tick), and each
  // contact paired with the other point of its foot (partner_).
  void allocateWorkspace();
  void pairContacts() noexcept;
  // solve()'s steps, in order. layOutVariables: the active contacts and the variable
  // layout of the formulation; true when the active set is the previous tick's (warm start).
  bool layOutVariables() noexcept;
  void evaluateModel(typename Model::Data& data) noexcept;       // M, h, Jh, J̇h v, Jc, J̇c v
  void poseAccelerationCost(typename Model::Data& data) noexcept;  // Hv, gv: the tracking cost on v̇
  void poseFrictionAndTorqueBounds() noexcept;                   // C_, cl_, cu_, xl_, xu_
  void recoverSolution() noexcept;                               // xSol_ from the QP's x (optimal)
  // Poses the QP of the chosen formulation into H_, g_, Aeq_, beq_, C_, bounds (after the
  // shared part of solve() has filled the model quantities and the v̇ cost).
  void poseFull();
  bool poseReduced(typename Model::Data& data);  // false when M is not positive definite
  // The contact-force basis T from the active points' geometry when they come in pairs on
  // rigid bodies (false otherwise: poseReduced then takes the pivoted QR of Jc).
  bool pairBasis(typename Model::Data& data, Eigen::MatrixXd& T) const;
  void storeSolution();

  const Model& model_;
  std::vector<ContactPoint> contacts_;
  std::vector<char> contactActive_;
  std::vector<double> normalLimit_;
  std::vector<int> activeIndex_;  // per contact: slot among active ones, −1 if inactive
  std::vector<int> partner_;      // per contact: the other point on its body if it has exactly two, else −1
  OscSettings settings_;
  std::vector<std::unique_ptr<Objective>> objectives_;
  int nv_, nu_, nl_, nc_;
  // Sizes and offsets of the current QP. Full: x = [v̇ | u | λc | λh | ε] (v̇ at 0);
  // Reduced: z = [u | λc] (no v̇, no ε; λh at ih_ = n_ in xSol_ after the solve).
  int n_ = 0, neq_ = 0, nin_ = 0, nac_ = 0, iu_ = 0, il_ = 0, ih_ = 0, ie_ = 0;
  int nacSol_ = 0;  // active points of the last optimal solve (contactSlack)
  QpSolver solver_;
  // Problem storage at capacity.
  Eigen::MatrixXd H_, Aeq_, C_;
  Eigen::VectorXd g_, beq_, cl_, cu_, xl_, xu_, xSol_;
  // Model quantities of this tick: M, B, Jh, the active contact Jacobians stacked (3 rows
  // per slot) and their J̇v; the v̇ cost ½v̇ᵀHv v̇ + gvᵀv̇ (tracking + w_accel).
  Eigen::MatrixXd M_, B_, Jh_, Jc_, Hv_;
  Eigen::VectorXd h_, Jhdv_, Jcdv_, gv_;
  // The v̇ cost's rows stacked (tracking rows, then the reduced form's soft contacts): J,
  // W J and J̇v − ÿ_cmd, so Hv and gv are one product each (solve()).
  Eigen::MatrixXd costJ_, costWJ_;
  Eigen::VectorXd costR_;
  // Reduced form: the Cholesky factor of M; the contact-force basis λc = T w (T from the
  // pivoted QR of Jc); A = M⁻¹[B | Jcᵀ T], A_h = M⁻¹Jhᵀ, a₀ = −M⁻¹h, Hv·Â; the variable
  // scaling z = D z̃ (diagonal of D); the solution z = [u | w] (zw_).
  // The loop-closure forces λh = k_h0 − K_h z (Cholesky of S = Jh M⁻¹ Jhᵀ in lltS_); A_
  // holds Â = A − A_h K_h in its first n columns and A_h = M⁻¹Jhᵀ after them.
  Eigen::LLT<Eigen::MatrixXd> llt_, lltS_;
  // Per number k of active points: T (3k × 3k), and the pivoted QR of the 3k active rows of
  // Jc whose Q is T when the points are not in pairs (poseReduced), sized here so that a
  // tick neither allocates nor factors zero rows.
  struct ContactBasis {
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr;
    Eigen::MatrixXd T;
    Eigen::VectorXd work;
  };
  std::vector<ContactBasis> basis_;
  Eigen::MatrixXd A_, HvA_, CT_, Kh_, Sh_;
  Eigen::VectorXd a0_, tmp_, scale_, zw_, kh0_;
  // Results.
  Eigen::VectorXd uOut_, vdot_, loopForces_, slack_, tauMax_;
  Eigen::Matrix3Xd forces_;  // per contact point (zero columns for inactive ones)
  Eigen::Vector3d t1_, t2_, nrm_;
  std::vector<char> lastActive_;
  bool haveWarm_ = false;
  QpStatus status_ = QpStatus::InvalidInput;
  double solveSeconds_ = 0.0;
};

}  // namespace romrl::control

#include "romrl/control/osc/osc_impl.hpp"
