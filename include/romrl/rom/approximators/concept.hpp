#pragma once
// The Approximator concept: a feature map φ(y, ẏ) for ROM dynamics ÿ = Θ·φ(y, ẏ), a small
// immutable object with a compile-time feature count. The ROM state is (y, ẏ) ∈ R^3 × R^3,
// y = CoM − stance contact point. Variable order everywhere: 0 = x, 1 = y, 2 = z,
// 3 = ẋ, 4 = ẏ, 5 = ż. Also the optional DirectJacobians fast path and its generic fallback.
#include <Eigen/Core>

#include <concepts>

namespace romrl {

// Standard gravity, the value the reference ROM uses (9.80665 m/s², not 9.81).
inline constexpr double kStandardGravity = 9.80665;

using RomVector = Eigen::Vector3d;

template <int N>
using FeatureVector = Eigen::Matrix<double, N, 1>;
// ∂φ/∂y or ∂φ/∂ẏ: N × 3.
template <int N>
using FeatureJacobian = Eigen::Matrix<double, N, 3>;

// A compile-time feature map. `evaluate` writes φ; `evaluateWithJacobians` writes φ,
// ∂φ/∂y and ∂φ/∂ẏ. Both are const, allocation-free and noexcept.
template <class A>
concept Approximator = requires(const A& a, const RomVector& y, const RomVector& yd,
                                FeatureVector<A::kFeatures>& phi, FeatureJacobian<A::kFeatures>& dy,
                                FeatureJacobian<A::kFeatures>& dyd) {
  { A::kFeatures } -> std::convertible_to<int>;
  requires(A::kFeatures > 0);
  { a.evaluate(y, yd, phi) } noexcept;
  { a.evaluateWithJacobians(y, yd, phi, dy, dyd) } noexcept;
};

// Θ's columns that multiply one approximator's features: T(i, k) = data[i·stride + k]
// (Θ is 3 × N, row-major, as θ stores it).
struct ThetaColumns {
  const double* data;
  int stride;
  double operator()(int i, int k) const noexcept { return data[i * stride + k]; }
  ThetaColumns shifted(int k0) const noexcept { return {data + k0, stride}; }
};

// ∂ÿ/∂(y, ẏ) as one 3 × 6 block.
using RomStateJacobian = Eigen::Matrix<double, 3, 6>;

// Optional, for speed: an approximator that adds Θ·φ to ÿ and Θ·∂φ/∂(y, ẏ) to J itself,
// without forming the N × 3 feature Jacobians (the planner's collocation needs ÿ and J at
// every knot and midpoint of every evaluation). ReducedOrderModel uses it when present.
template <class A>
concept DirectJacobians = requires(const A& a, ThetaColumns T, const RomVector& y, const RomVector& yd, RomVector& ydd,
                                   RomStateJacobian& J) {
  { a.accumulateAcceleration(T, y, yd, ydd, J) } noexcept;
};

// The same from evaluateWithJacobians, for an approximator without it.
template <class A>
void accumulateAccelerationGeneric(const A& a, ThetaColumns T, const RomVector& y, const RomVector& yd, RomVector& ydd,
                                   RomStateJacobian& J) noexcept {
  constexpr int N = A::kFeatures;
  FeatureVector<N> phi;
  FeatureJacobian<N> dy, dyd;
  a.evaluateWithJacobians(y, yd, phi, dy, dyd);
  for (int k = 0; k < N; ++k)
    for (int i = 0; i < 3; ++i) {
      const double t = T(i, k);
      ydd[i] += t * phi[k];
      for (int v = 0; v < 3; ++v) {
        J(i, v) += t * dy(k, v);
        J(i, 3 + v) += t * dyd(k, v);
      }
    }
}

// Readable failure for templates that take an approximator.
template <class A>
constexpr bool checkApproximator() {
  static_assert(Approximator<A>,
                "romrl: the type is not an Approximator: it needs `static constexpr int kFeatures` and "
                "noexcept const evaluate(y, yd, phi) / evaluateWithJacobians(y, yd, phi, dphi_dy, dphi_dyd) "
                "with fixed-size Eigen outputs (FeatureVector<kFeatures>, FeatureJacobian<kFeatures>)");
  return true;
}

}  // namespace romrl
