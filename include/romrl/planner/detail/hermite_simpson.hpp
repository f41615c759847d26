#pragma once
// Hermite–Simpson collocation of ż = f(z) on one interval of length h. The dense NLP (its
// equality rows and their Jacobian) and the condensed one (Newton on each interval's end
// state, then the sensitivities) both use these, so both solve the same equations.
#include "romrl/planner/types.hpp"

namespace romrl::detail {

// The midpoint state zc = (z0 + z1)/2 + h/8 (f0 − f1).
inline Vector6d hsMidpoint(const Vector6d& z0, const Vector6d& z1, const Vector6d& f0, const Vector6d& f1,
                           double h) {
  return 0.5 * (z0 + z1) + (h / 8.0) * (f0 - f1);
}

// The residual r = (z1 − z0)/h − (f0 + 4 fc + f1)/6, fc = f(zc).
inline Vector6d hsResidual(const Vector6d& z0, const Vector6d& z1, const Vector6d& f0, const Vector6d& fc,
                           const Vector6d& f1, double h) {
  return (z1 - z0) / h - (f0 + 4.0 * fc + f1) / 6.0;
}

// ∂r/∂z0 = −I/h − (A0 + 4 Ac (I/2 + h/8 A0))/6, with A0 = ∂f/∂z at z0 and Ac at zc.
inline Matrix6d hsResidualDz0(const Matrix6d& A0, const Matrix6d& Ac, double h) {
  const Matrix6d I = Matrix6d::Identity();
  return -I / h - (A0 + 4.0 * Ac * (0.5 * I + (h / 8.0) * A0)) / 6.0;
}

// ∂r/∂z1 = I/h − (A1 + 4 Ac (I/2 − h/8 A1))/6.
inline Matrix6d hsResidualDz1(const Matrix6d& A1, const Matrix6d& Ac, double h) {
  const Matrix6d I = Matrix6d::Identity();
  return I / h - (A1 + 4.0 * Ac * (0.5 * I - (h / 8.0) * A1)) / 6.0;
}

}  // namespace romrl::detail
