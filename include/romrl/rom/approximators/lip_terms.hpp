#pragma once
// LipTerms (g·x/z, g·y/z with a smooth, odd guard near z = 0) and FixedHeightLipTerms
// (g·x/h, g·y/h for a constant height h): the LIP's own features.
#include <cmath>

#include "romrl/rom/approximators/concept.hpp"

namespace romrl {

// ---------------------------------------------------------------------------
// LIP terms

// g·x/z and g·y/z. The exact 1/z is used for |z| ≥ zGuard; inside the guard band 1/z is
// replaced by the odd cubic w(z) = z·(2·z_g² − z²)/z_g⁴, which matches 1/z in value and
// slope at ±z_g (C¹), is 0 at z = 0, has the sign of z and is bounded by ≈1.09/z_g. So
// the features stay finite and smooth for any z, keep the sign of the pendulum
// (no spurious flip as a hard clamp of 1/z would give), and are exact — θ0 gives the LIP
// ODE to the last bit — at every height the planner allows (z ≥ 0.5 m ≫ z_g = 0.05 m).
// (The reference substitutes z = 1e-8 when z == 0 exactly, i.e. a 1e9 spike.)
class LipTerms {
 public:
  static constexpr int kFeatures = 2;

  explicit LipTerms(double gravity = kStandardGravity, double zGuard = 0.05) noexcept
      : g_(gravity), zg_(zGuard) {}

  double gravity() const noexcept { return g_; }
  double zGuard() const noexcept { return zg_; }

  // Guarded 1/z and its derivative.
  void inverseHeight(double z, double& w, double& dw) const noexcept {
    if (std::abs(z) >= zg_) {
      w = 1.0 / z;
      dw = -w * w;
    } else {
      const double zg2 = zg_ * zg_, zg4 = zg2 * zg2;
      w = z * (2.0 * zg2 - z * z) / zg4;
      dw = (2.0 * zg2 - 3.0 * z * z) / zg4;
    }
  }

  void evaluate(const RomVector& y, const RomVector&, FeatureVector<2>& phi) const noexcept {
    double w, dw;
    inverseHeight(y[2], w, dw);
    phi[0] = g_ * y[0] * w;
    phi[1] = g_ * y[1] * w;
  }

  void evaluateWithJacobians(const RomVector& y, const RomVector&, FeatureVector<2>& phi, FeatureJacobian<2>& dy,
                             FeatureJacobian<2>& dyd) const noexcept {
    double w, dw;
    inverseHeight(y[2], w, dw);
    phi[0] = g_ * y[0] * w;
    phi[1] = g_ * y[1] * w;
    dy << g_ * w, 0.0, g_ * y[0] * dw,  //
        0.0, g_ * w, g_ * y[1] * dw;
    dyd.setZero();
  }

  void accumulateAcceleration(ThetaColumns T, const RomVector& y, const RomVector&, RomVector& ydd,
                              RomStateJacobian& J) const noexcept {
    double w, dw;
    inverseHeight(y[2], w, dw);
    const Eigen::Vector3d t0(T(0, 0), T(1, 0), T(2, 0)), t1(T(0, 1), T(1, 1), T(2, 1));
    ydd += (g_ * y[0] * w) * t0 + (g_ * y[1] * w) * t1;
    J.col(0) += (g_ * w) * t0;
    J.col(1) += (g_ * w) * t1;
    J.col(2) += (g_ * y[0] * dw) * t0 + (g_ * y[1] * dw) * t1;
  }

 private:
  double g_;
  double zg_;
};

// g·x/h and g·y/h with a fixed height h (the reference's rom_option 32 uses h = 0.8 m).
class FixedHeightLipTerms {
 public:
  static constexpr int kFeatures = 2;

  explicit FixedHeightLipTerms(double height = 0.8, double gravity = kStandardGravity) noexcept
      : gOverH_(gravity / height) {}

  void evaluate(const RomVector& y, const RomVector&, FeatureVector<2>& phi) const noexcept {
    phi[0] = gOverH_ * y[0];
    phi[1] = gOverH_ * y[1];
  }
  void evaluateWithJacobians(const RomVector& y, const RomVector&, FeatureVector<2>& phi, FeatureJacobian<2>& dy,
                             FeatureJacobian<2>& dyd) const noexcept {
    phi[0] = gOverH_ * y[0];
    phi[1] = gOverH_ * y[1];
    dy << gOverH_, 0.0, 0.0, 0.0, gOverH_, 0.0;
    dyd.setZero();
  }

 private:
  double gOverH_;
};

}  // namespace romrl
