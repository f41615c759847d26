#pragma once
// Central differences for the derivative tests: every analytic derivative of the library
// (Jacobians, J̇v, time derivatives of trajectories, gradients of the planner's NLP) is
// checked against these. One formula, (f(x + h) − f(x − h)) / 2h, with its truncation
// error O(h²) and round-off O(ε/h); h = 1e-6 balances the two for O(1) functions.
#include <Eigen/Core>

#include <type_traits>

namespace romrl::testing {

inline constexpr double kFiniteDifferenceStep = 1e-6;

// (plus − minus) / 2h of two samples taken at x + h and x − h (a scalar or an Eigen vector).
template <class T>
T centralDifference(const T& plus, const T& minus, double h) {
  return T((plus - minus) / (2 * h));
}

// d/dt f(t): f sampled at t + h, then at t − h.
template <class F>
auto centralDerivative(F&& f, double t, double h = kFiniteDifferenceStep) {
  using R = std::decay_t<decltype(f(t))>;
  const R plus = f(t + h);
  const R minus = f(t - h);
  return centralDifference(plus, minus, h);
}

// ∂f/∂x_j: coordinate j of x moved to x_j + h, then x_j − h, and restored (x is an
// Eigen vector or a std::vector<double>; f reads it).
template <class F, class X>
auto centralPartial(F&& f, X& x, int j, double h = kFiniteDifferenceStep) {
  using R = std::decay_t<decltype(f(x))>;
  const double xj = x[j];
  x[j] = xj + h;
  const R plus = f(x);
  x[j] = xj - h;
  const R minus = f(x);
  x[j] = xj;
  return centralDifference(plus, minus, h);
}

// ∂f/∂x, one centralPartial per column (f returns an Eigen vector).
template <class F, class X>
Eigen::MatrixXd centralJacobian(F&& f, X x, double h = kFiniteDifferenceStep) {
  Eigen::MatrixXd J;
  for (int j = 0; j < static_cast<int>(x.size()); ++j) {
    const auto col = centralPartial(f, x, j, h);
    if (j == 0) J.resize(col.size(), static_cast<Eigen::Index>(x.size()));
    J.col(j) = col;
  }
  return J;
}

}  // namespace romrl::testing
