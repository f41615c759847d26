#pragma once
// 3D piecewise cubic through waypoints with continuous first and second derivatives and
// given velocities at both ends (a clamped cubic spline), for the swing-foot trajectory
// (lift-off, apex, touchdown). Fixed capacity, so fitting one per step in the control loop
// allocates nothing.
#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <span>

namespace romrl::control {

enum class SplineStatus : std::uint8_t {
  Ok,
  InvalidInput,  ///< fewer than 2 or more than MaxKnots waypoints, sizes differ, times not
                  ///< strictly increasing, or non-finite data
};

struct SplineSample {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
};

template <int MaxKnots = 8>
class CubicSpline3d {
  static_assert(MaxKnots >= 2, "CubicSpline3d needs room for at least two waypoints");

 public:
  /// Fits the spline through (times[i], points[i]) with velocity vStart at the first and
  /// vEnd at the last waypoint. On InvalidInput the previous fit is kept.
  SplineStatus fit(std::span<const double> times, std::span<const Eigen::Vector3d> points,
                   const Eigen::Vector3d& vStart, const Eigen::Vector3d& vEnd) noexcept {
    const auto n = times.size();
    if (n < 2 || n > static_cast<std::size_t>(MaxKnots) || points.size() != n || !vStart.allFinite() ||
        !vEnd.allFinite())
      return SplineStatus::InvalidInput;
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(times[i]) || !points[i].allFinite()) return SplineStatus::InvalidInput;
      if (i > 0 && !(times[i] > times[i - 1])) return SplineStatus::InvalidInput;
    }
    const int k = static_cast<int>(n);
    for (int i = 0; i < k; ++i) t_[i] = times[i], p_[i] = points[i];
    // Knot slopes m_i: m_0, m_{k−1} given; C² continuity at the interior knots gives the
    // tridiagonal system  h_i m_{i−1} + 2(h_{i−1} + h_i) m_i + h_{i−1} m_{i+1}
    //                     = 3 (h_i δ_{i−1} + h_{i−1} δ_i),  δ_i = (p_{i+1} − p_i)/h_i.
    m_[0] = vStart;
    m_[k - 1] = vEnd;
    if (k > 2) {
      std::array<double, MaxKnots> diag{}, upper{};
      std::array<Eigen::Vector3d, MaxKnots> rhs{};
      for (int i = 1; i < k - 1; ++i) {
        const double h0 = t_[i] - t_[i - 1], h1 = t_[i + 1] - t_[i];
        const Eigen::Vector3d d0 = (p_[i] - p_[i - 1]) / h0, d1 = (p_[i + 1] - p_[i]) / h1;
        diag[i] = 2.0 * (h0 + h1);
        upper[i] = h0;  // coefficient of m_{i+1}
        rhs[i] = 3.0 * (h1 * d0 + h0 * d1);
        const double lower = h1;  // coefficient of m_{i−1}
        if (i == 1) rhs[i] -= lower * m_[0];
        if (i == k - 2) rhs[i] -= upper[i] * m_[k - 1];
        if (i > 1) {  // Thomas elimination of m_{i−1} (the matrix is diagonally dominant)
          const double f = lower / diag[i - 1];
          diag[i] -= f * upper[i - 1];
          rhs[i] -= f * rhs[i - 1];
        }
      }
      for (int i = k - 2; i >= 1; --i) {
        Eigen::Vector3d r = rhs[i];
        if (i < k - 2) r -= upper[i] * m_[i + 1];
        m_[i] = r / diag[i];
      }
    }
    knots_ = k;
    return SplineStatus::Ok;
  }

  /// Position, velocity and acceleration at time t; t is clamped to the waypoint times.
  SplineSample evaluate(double t) const noexcept {
    SplineSample s;
    if (knots_ < 2) return s;
    const double tc = std::clamp(std::isfinite(t) ? t : t_[0], t_[0], t_[knots_ - 1]);
    int i = 0;
    while (i < knots_ - 2 && tc >= t_[i + 1]) ++i;
    const double h = t_[i + 1] - t_[i];
    const double u = (tc - t_[i]) / h;
    // Cubic Hermite basis on [t_i, t_{i+1}] and its derivatives in t.
    const double u2 = u * u, u3 = u2 * u;
    const double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
    const double d00 = (6 * u2 - 6 * u) / h, d10 = 3 * u2 - 4 * u + 1, d01 = (-6 * u2 + 6 * u) / h, d11 = 3 * u2 - 2 * u;
    const double a00 = (12 * u - 6) / (h * h), a10 = (6 * u - 4) / h, a01 = (-12 * u + 6) / (h * h), a11 = (6 * u - 2) / h;
    const auto& p0 = p_[i];
    const auto& p1 = p_[i + 1];
    const auto& m0 = m_[i];
    const auto& m1 = m_[i + 1];
    s.position = h00 * p0 + h10 * h * m0 + h01 * p1 + h11 * h * m1;
    s.velocity = d00 * p0 + d10 * m0 + d01 * p1 + d11 * m1;
    s.acceleration = a00 * p0 + a10 * m0 + a01 * p1 + a11 * m1;
    return s;
  }

  int knots() const noexcept { return knots_; }
  double startTime() const noexcept { return knots_ > 0 ? t_[0] : 0.0; }
  double endTime() const noexcept { return knots_ > 0 ? t_[knots_ - 1] : 0.0; }

 private:
  int knots_ = 0;
  std::array<double, MaxKnots> t_{};
  std::array<Eigen::Vector3d, MaxKnots> p_{};
  std::array<Eigen::Vector3d, MaxKnots> m_{};  // velocities at the waypoints
};

}  // namespace romrl::control
