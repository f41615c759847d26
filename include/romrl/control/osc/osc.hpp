#pragma once
// Operational space controller: one QP per control tick over
//   x = [v̇ (nv) | u (nu) | λc (3 per active contact point) | λh (nLoop) | ε (3 per active point)]
//
//   minimize   Σ_objectives ‖J v̇ + J̇v − ÿ_cmd‖²_W + w_soft ‖ε‖²
//              + w_accel ‖v̇‖² + w_input ‖u‖² + w_force ‖λc‖²
//   subject to M v̇ + h = B u + Σ Jcᵢᵀ λcᵢ + Jhᵀ λh      (full dynamics)
//              Jh v̇ + J̇h v = 0                          (loop closures, hard)
//              Jcᵢ v̇ + J̇cᵢ v = εᵢ                       (stance contacts, soft)
//              |tₖ·λcᵢ| ≤ μ n·λcᵢ, n·λcᵢ ≥ 0             (linearized friction pyramid)
//              −τ_max ≤ u ≤ τ_max                         (joint-side torque limits)
//
// Contact forces are world-frame vectors at the contact points; the pyramid uses the
// ground normal n and two tangents. The small w_accel / w_input / w_force terms make the
// QP strictly convex on the null space of the equalities (internal forces between the
// feet and the passive directions are otherwise seen by no cost). w_accel = 1e-2 is
// 1e-3 of the stand's CoM weight; with 1e-4 an OSC stand of the springed model shows a
// slowly growing front/rear foot-rocking oscillation (the feet lift at ≈ 2 s), with 1e-2
// it holds 6 s with < 2 mm CoM error (measured with the [.trace] test of tests/walk).
//
// All memory is sized in the constructor; update() + solve() do not allocate (given
// objectives that do not) and never throw. When the QP fails, u() keeps the last good
// torque and the status says why.
#include <Eigen/Core>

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

struct OscSettings {
  double mu = 0.8;              // friction coefficient of the pyramid
  double wSoftContact = 80.0;   // PIPELINE §4 w_soft_constraint
  double wAccel = 1e-2;         // regularization (see header comment); also damps the foot-rocking mode
  double wInput = 1e-6;
  double wForce = 1e-8;
  Eigen::Vector3d groundNormal = Eigen::Vector3d::UnitZ();
  Eigen::VectorXd torqueLimits;  // nu, joint side; empty = the model's torqueLimits()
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
    return ref;
  }

  void setContactActive(int i, bool active) { contactActive_[static_cast<std::size_t>(i)] = active; }
  bool contactActive(int i) const { return contactActive_[static_cast<std::size_t>(i)]; }
  int nContacts() const { return static_cast<int>(contacts_.size()); }
  int nActiveContacts() const;

  // Builds and solves the QP for the state already set in `data` (model.setState).
  QpStatus solve(typename Model::Data& data) noexcept;

  // Results of the last solve (meaningful when status() is kOptimal).
  const Eigen::VectorXd& u() const { return uOut_; }          // nu, last good torque
  auto vdot() const { return xSol_.head(nv_); }
  // Force of contact point i (zero when inactive), world frame.
  Eigen::Vector3d contactForce(int i) const;
  auto loopForces() const { return xSol_.segment(ih_, nl_); }
  auto contactSlack() const { return xSol_.segment(ie_, 3 * nac_); }
  QpStatus status() const { return status_; }
  const QpInfo& qpInfo() const { return solver_.info(); }
  double lastSolveSeconds() const { return solveSeconds_; }  // QP solve only
  int nVariables() const { return n_; }

  const Model& model() const { return model_; }
  const OscSettings& settings() const { return settings_; }
  int objectiveCount() const { return static_cast<int>(objectives_.size()); }
  Objective& objective(int i) { return *objectives_[static_cast<std::size_t>(i)]; }

 private:
  const Model& model_;
  std::vector<ContactPoint> contacts_;
  std::vector<char> contactActive_;
  std::vector<int> activeIndex_;  // per contact: slot among active ones, −1 if inactive
  OscSettings settings_;
  std::vector<std::unique_ptr<Objective>> objectives_;
  int nv_, nu_, nl_, nc_;
  int n_ = 0, neq_ = 0, nin_ = 0, nac_ = 0, iu_ = 0, il_ = 0, ih_ = 0, ie_ = 0;
  QpSolver solver_;
  // Problem storage at capacity.
  Eigen::MatrixXd H_, Aeq_, C_, M_, B_, Jh_, Jc_, WJ_;
  Eigen::VectorXd g_, beq_, cl_, cu_, xl_, xu_, h_, Jhdv_, xSol_, uOut_, tauMax_;
  Eigen::Vector3d t1_, t2_, nrm_;
  std::vector<char> lastActive_;
  bool haveWarm_ = false;
  QpStatus status_ = QpStatus::kInvalidInput;
  double solveSeconds_ = 0.0;
};

}  // namespace romrl::control

#include "romrl/control/osc/osc_impl.hpp"
