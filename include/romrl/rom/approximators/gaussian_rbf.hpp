#pragma once
// GaussianRbf<N>: N Gaussian radial basis functions on (y, ẏ).
#include <array>
#include <cmath>

#include "romrl/rom/approximators/concept.hpp"

namespace romrl {

// ---------------------------------------------------------------------------
// Gaussian radial basis functions on the 6-vector s = (y, ẏ):
//   φ_k = exp(−½ Σ_j ((s_j − c_kj) / σ_j)²)
// with centres c_k and one length scale σ_j per variable (shared by all centres).
template <int N>
class GaussianRbf {
  static_assert(N > 0, "romrl::GaussianRbf needs at least one centre");

 public:
  static constexpr int kFeatures = N;
  using Centres = Eigen::Matrix<double, N, 6>;
  using Scales = Eigen::Matrix<double, 1, 6>;

  GaussianRbf(const Centres& centres, const Scales& scales) noexcept
      : centres_(centres), invScale_(scales.cwiseInverse()) {}

  const Centres& centres() const noexcept { return centres_; }

  void evaluate(const RomVector& y, const RomVector& yd, FeatureVector<N>& phi) const noexcept {
    Eigen::Matrix<double, 1, 6> s;
    s << y.transpose(), yd.transpose();
    for (int k = 0; k < N; ++k)
      phi[k] = std::exp(-0.5 * ((s - centres_.row(k)).cwiseProduct(invScale_)).squaredNorm());
  }

  void evaluateWithJacobians(const RomVector& y, const RomVector& yd, FeatureVector<N>& phi, FeatureJacobian<N>& dy,
                             FeatureJacobian<N>& dyd) const noexcept {
    Eigen::Matrix<double, 1, 6> s;
    s << y.transpose(), yd.transpose();
    for (int k = 0; k < N; ++k) {
      const Eigen::Matrix<double, 1, 6> u = (s - centres_.row(k)).cwiseProduct(invScale_);
      const double v = std::exp(-0.5 * u.squaredNorm());
      phi[k] = v;
      // ∂φ_k/∂s_j = −φ_k · u_j / σ_j
      const Eigen::Matrix<double, 1, 6> d = -v * u.cwiseProduct(invScale_);
      dy.row(k) = d.template head<3>();
      dyd.row(k) = d.template tail<3>();
    }
  }

 private:
  Centres centres_;
  Scales invScale_;
};

}  // namespace romrl
