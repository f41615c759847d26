#pragma once
// ROM dynamics ÿ = Θ·φ(y, ẏ) with Θ ∈ R^{3×N} stored row-major in θ ∈ R^{3N}:
// θ[N·i + k] multiplies feature k in output i (i = 0 ẍ, 1 ÿ, 2 z̈), as in the reference.
#include <Eigen/Core>

#include <cmath>
#include <utility>

#include "romrl/core/explicit_instantiation.hpp"
#include "romrl/rom/approximator.hpp"

namespace romrl {

enum class ThetaStatus {
  Ok,
  WrongSize,  // θ does not have 3·kFeatures entries
  NonFinite,  // NaN or ±inf
  TooLarge,   // some |θ_j| above the model's bound
};

constexpr const char* toString(ThetaStatus s) noexcept {
  switch (s) {
    case ThetaStatus::Ok: return "ok";
    case ThetaStatus::WrongSize: return "wrong size";
    case ThetaStatus::NonFinite: return "non-finite";
    case ThetaStatus::TooLarge: return "too large";
  }
  return "?";
}

template <class A>
class ReducedOrderModel {
  static_assert(checkApproximator<A>());

 public:
  using ApproximatorType = A;
  static constexpr int kFeatures = A::kFeatures;
  static constexpr int kParameters = 3 * kFeatures;
  using Theta = Eigen::Matrix<double, kParameters, 1>;
  using ThetaMatrix = Eigen::Matrix<double, 3, kFeatures, Eigen::RowMajor>;
  using Features = FeatureVector<kFeatures>;
  using FeatureJac = FeatureJacobian<kFeatures>;
  using ThetaJacobian = Eigen::Matrix<double, 3, kParameters>;

  // maxAbsTheta: any |θ_j| above it is rejected as garbage (CMA-ES searches [−2, 2]).
  explicit ReducedOrderModel(A approximator = A{}, double maxAbsTheta = 1e3)
      : approx_(std::move(approximator)), maxAbsTheta_(maxAbsTheta) {}

  const A& approximator() const noexcept { return approx_; }
  double maxAbsTheta() const noexcept { return maxAbsTheta_; }

  // θ0 = the LIP: ẍ = g·x/z, ÿ = g·y/z, z̈ = 0 (entries 0 and N + 1 set to 1).
  static Theta lipTheta() {
    static_assert(LeadsWithLipTerms<A>::value,
                  "romrl: lipTheta() needs an approximator whose first two features are LIP terms");
    Theta t = Theta::Zero();
    t[0] = 1.0;
    t[kFeatures + 1] = 1.0;
    return t;
  }

  template <class Derived>
  ThetaStatus validate(const Eigen::MatrixBase<Derived>& theta) const noexcept {
    if (theta.size() != kParameters) return ThetaStatus::WrongSize;
    bool tooLarge = false;
    for (Eigen::Index j = 0; j < theta.size(); ++j) {
      const double v = theta.derived().coeff(j);
      if (!std::isfinite(v)) return ThetaStatus::NonFinite;
      if (std::abs(v) > maxAbsTheta_) tooLarge = true;
    }
    return tooLarge ? ThetaStatus::TooLarge : ThetaStatus::Ok;
  }

  static Eigen::Map<const ThetaMatrix> thetaMatrix(const Theta& theta) noexcept {
    return Eigen::Map<const ThetaMatrix>(theta.data());
  }

  void features(const RomVector& y, const RomVector& yd, Features& phi) const noexcept {
    approx_.evaluate(y, yd, phi);
  }

  // ÿ = Θ·φ(y, ẏ).
  RomVector acceleration(const Theta& theta, const RomVector& y, const RomVector& yd) const noexcept {
    Features phi;
    approx_.evaluate(y, yd, phi);
    return thetaMatrix(theta) * phi;
  }

  // ÿ and its Jacobians ∂ÿ/∂y = Θ·∂φ/∂y, ∂ÿ/∂ẏ = Θ·∂φ/∂ẏ (3 × 3 each).
  // Approximators with accumulateAcceleration (DirectJacobians) skip the N × 3 feature
  // Jacobians; the result is the same up to the order of the sums.
  void accelerationWithJacobians(const Theta& theta, const RomVector& y, const RomVector& yd, RomVector& ydd,
                                 Eigen::Matrix3d& dyddDy, Eigen::Matrix3d& dyddDyd) const noexcept {
    if constexpr (DirectJacobians<A>) {
      RomStateJacobian J = RomStateJacobian::Zero();
      ydd.setZero();
      approx_.accumulateAcceleration(ThetaColumns{theta.data(), kFeatures}, y, yd, ydd, J);
      dyddDy = J.template leftCols<3>();
      dyddDyd = J.template rightCols<3>();
      return;
    }
    Features phi;
    FeatureJac dy, dyd;
    approx_.evaluateWithJacobians(y, yd, phi, dy, dyd);
    const auto T = thetaMatrix(theta);
    ydd.noalias() = T * phi;
    dyddDy.noalias() = T * dy;
    dyddDyd.noalias() = T * dyd;
  }

  // ∂ÿ/∂θ (3 × 3N): block-diagonal with φᵀ in each row, since ÿ is linear in θ.
  void accelerationThetaJacobian(const RomVector& y, const RomVector& yd, ThetaJacobian& J) const noexcept {
    Features phi;
    approx_.evaluate(y, yd, phi);
    J.setZero();
    for (int i = 0; i < 3; ++i) J.template block<1, kFeatures>(i, i * kFeatures) = phi.transpose();
  }

 private:
  A approx_;
  double maxAbsTheta_;
};

ROMRL_DECLARE_INSTANCES(ROMRL_INSTANCES_ROM)

}  // namespace romrl
