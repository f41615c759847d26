#pragma once
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

#include "romrl/core/timer.hpp"
#include "romrl/planner/detail/hermite_simpson.hpp"

namespace romrl {

template <class A>
CondensedRomNlp<A>::CondensedRomNlp(Dense& dense) : dense_(&dense) {
  const PlannerOptions& o = dense.options();
  const int n = std::max(1, o.nStep);
  const int K = std::max(2, o.knotsPerMode);
  maxKnots_ = n * K;
  maxIntervals_ = n * (K - 1);
  const int np = 1 + 2 * n;
  lb_.reserve(np);
  ub_.reserve(np);
  pCached_.assign(np, 0.0);
  dp_ = Eigen::VectorXd::Zero(np);
  z_.assign(maxKnots_ + 1, Vector6d::Zero());
  f_.assign(maxKnots_ + 1, Vector6d::Zero());
  dJdz_.assign(maxKnots_ + 1, Vector6d::Zero());
  Adyn_.assign(maxKnots_ + 1, Matrix6d::Zero());
  S_.assign(maxKnots_ + 1, Sens::Zero(6, np));
  tmp_ = Sens::Zero(6, np);
  freeKnots_.reserve(maxKnots_);
}

template <class A>
void CondensedRomNlp<A>::configure() noexcept {
  const Dense& d = *dense_;
  cacheValid_ = false;
  failed_ = false;
  evaluations_ = newtonIterations_ = 0;
  callbackSeconds_ = 0.0;
  nVar_ = 1 + 2 * d.numModes();
  const auto& lb = d.lowerBounds();
  const auto& ub = d.upperBounds();
  lb_.assign(nVar_, 0.0);
  ub_.assign(nVar_, 0.0);
  lb_[0] = lb[0];
  ub_[0] = ub[0];
  for (int i = 0; i < d.numModes(); ++i)
    for (int c = 0; c < 2; ++c) {
      lb_[1 + 2 * i + c] = lb[d.footVar(i) + c];
      ub_[1 + 2 * i + c] = ub[d.footVar(i) + c];
    }
  freeKnots_.clear();
  for (int k = 0; k < d.numKnots(); ++k)
    if (d.knot(k).kind == KnotKind::Free) freeKnots_.push_back(k);
  nFree_ = static_cast<int>(freeKnots_.size());
  nIneq_ = 4 * d.numResetKnots() + 12 * nFree_;
  // Newton's first guess for each knot is the previous evaluation's; none yet.
  for (int k = 0; k <= d.numKnots(); ++k) S_[k].setZero(6, nVar_);
  tmp_.setZero(6, nVar_);
}

template <class A>
void CondensedRomNlp<A>::fromDense(const double* x, double* p) const noexcept {
  const Dense& d = *dense_;
  p[0] = x[0];
  for (int i = 0; i < d.numModes(); ++i) {
    p[1 + 2 * i] = x[d.footVar(i)];
    p[2 + 2 * i] = x[d.footVar(i) + 1];
  }
}

template <class A>
bool CondensedRomNlp<A>::toDense(const double* p, double* x) {
  evaluate(p);
  if (failed_) return false;
  const Dense& d = *dense_;
  x[0] = p[0];
  for (int k : freeKnots_) Eigen::Map<Vector6d>(x + d.knot(k).var) = z_[k];
  for (int i = 0; i < d.numModes(); ++i) {
    x[d.footVar(i)] = p[1 + 2 * i];
    x[d.footVar(i) + 1] = p[2 + 2 * i];
  }
  return true;
}

// The touchdown reset of knot k (from its source knot and footstep), and its sensitivity.
template <class A>
void CondensedRomNlp<A>::resetKnot(int k, const double* p) {
  const Dense& d = *dense_;
  const KnotInfo& kn = d.knot(k);
  const Eigen::Matrix3d& M = d.resetMatrix(kn.mode - 1);
  const int pf = 1 + 2 * (kn.mode - 1);
  const Vector6d& zs = z_[kn.src];
  const Eigen::Vector3d foot(p[pf], p[pf + 1], 0.0);
  z_[k].template head<3>() = M * (zs.template head<3>() - foot);
  z_[k].template tail<3>() = M * zs.template tail<3>();
  Sens& S = S_[k];
  S.template topRows<3>().noalias() = M * S_[kn.src].template topRows<3>();
  S.template bottomRows<3>().noalias() = M * S_[kn.src].template bottomRows<3>();
  S.col(pf).template head<3>() -= M.col(0);
  S.col(pf + 1).template head<3>() -= M.col(1);
}

// Interval j: Newton on its end state z1 until the Hermite–Simpson residual
//   r = (z1 − z0)/h − (f0 + 4 f(zc) + f1)/6,  zc = (z0 + z1)/2 + h/8 (f0 − f1)
// vanishes; then S_1 = −D1⁻¹ D0 S_0 (D0, D1: ∂r/∂z0, ∂r/∂z1, as in the dense equalities).
template <class A>
bool CondensedRomNlp<A>::solveInterval(int j) {
  const Dense& d = *dense_;
  const IntervalInfo& iv = d.interval(j);
  const double h = iv.h;
  const Vector6d& z0 = z_[iv.k0];
  const Vector6d& f0 = f_[iv.k0];
  const double scale1 = d.knot(iv.k1).scale;
  // First guess: the previous evaluation's end state moved along its sensitivity,
  // z1 + S1 (p − p_prev) (one Newton step fewer near convergence), else an Euler step.
  Vector6d z1 = z0 + h * f0;
  if (cacheValid_) {
    z1 = z_[iv.k1];
    z1.noalias() += S_[iv.k1] * dp_.head(nVar_);
  }
  Vector6d f1, fc, r;
  Matrix6d A1, Ac, D1;
  Eigen::PartialPivLU<Matrix6d> lu;
  double lastStep = std::numeric_limits<double>::infinity();
  for (int it = 0;; ++it) {
    d.dynamics(z1, scale1, f1, &A1);
    d.dynamics(detail::hsMidpoint(z0, z1, f0, f1, h), iv.scaleMid, fc, &Ac);
    r = detail::hsResidual(z0, z1, f0, fc, f1, h);
    if (!r.allFinite()) return false;
    D1 = detail::hsResidualDz1(A1, Ac, h);
    lu.compute(D1);
    // Converged: a residual at round-off, or (for the short intervals of a mode that is
    // almost over, where (z1 − z0)/h amplifies the rounding of z by 1/h) a last step at
    // round-off of z.
    const double tol = kResidualTolerance * (1.0 + std::max(f0.template lpNorm<Eigen::Infinity>(),
                                                            f1.template lpNorm<Eigen::Infinity>()));
    if (r.template lpNorm<Eigen::Infinity>() <= tol) break;
    if (lastStep <= kStepTolerance * (1.0 + z1.template lpNorm<Eigen::Infinity>())) break;
    if (it == kMaxNewtonIterations) return false;
    ++newtonIterations_;
    const Vector6d dz = lu.solve(r);
    z1 -= dz;
    lastStep = dz.template lpNorm<Eigen::Infinity>();
  }
  z_[iv.k1] = z1;
  f_[iv.k1] = f1;
  Adyn_[iv.k1] = A1;
  const Matrix6d minusD0 = -detail::hsResidualDz0(Adyn_[iv.k0], Ac, h);
  tmp_.noalias() = minusD0 * S_[iv.k0];
  S_[iv.k1] = lu.solve(tmp_);
  return S_[iv.k1].allFinite();
}

template <class A>
void CondensedRomNlp<A>::evaluate(const double* p) {
  if (cacheValid_ && std::memcmp(p, pCached_.data(), sizeof(double) * nVar_) == 0) return;
  const Dense& d = *dense_;
  if (cacheValid_)
    for (int i = 0; i < nVar_; ++i) dp_[i] = p[i] - pCached_[static_cast<std::size_t>(i)];
  failed_ = false;
  bool ok = true;
  int j = 0;
  for (int k = 0; k <= d.numKnots() && ok; ++k) {
    const KnotInfo& kn = d.knot(k);
    switch (kn.kind) {
      case KnotKind::Initial:
        z_[k] = d.initialState();
        z_[k][5] = p[0];
        S_[k].setZero();
        S_[k](5, 0) = 1.0;
        break;
      case KnotKind::Reset: resetKnot(k, p); break;
      case KnotKind::Free: ok = solveInterval(j++); break;  // knot k ends interval j
    }
    if (ok && kn.kind != KnotKind::Free && k < d.numKnots()) d.dynamics(z_[k], kn.scale, f_[k], &Adyn_[k]);
  }
  std::memcpy(pCached_.data(), p, sizeof(double) * nVar_);
  // A failed point leaves the next Newton without a usable guess.
  cacheValid_ = ok;
  failed_ = !ok;
}

template <class A>
double CondensedRomNlp<A>::objective(const double* p, double* grad) {
  const Stopwatch sw;
  ++evaluations_;
  evaluate(p);
  if (failed_) {
    if (grad) std::fill(grad, grad + nVar_, 0.0);
    callbackSeconds_ += sw.seconds();
    return std::numeric_limits<double>::infinity();
  }
  const Dense& d = *dense_;
  const double J = d.knotCost(z_.data(), p[0], grad ? dJdz_.data() : nullptr);
  if (grad) {
    Eigen::Map<Eigen::RowVectorXd> g(grad, nVar_);
    g.setZero();
    for (int k = 0; k <= d.numKnots(); ++k) g.noalias() += dJdz_[k].transpose() * S_[k];
    grad[0] += 2.0 * d.options().weights.slack * p[0];
  }
  callbackSeconds_ += sw.seconds();
  return J;
}

template <class A>
void CondensedRomNlp<A>::inequalities(double* c, const double* p, double* grad) {
  const Stopwatch sw;
  evaluate(p);
  if (grad) std::fill(grad, grad + static_cast<std::size_t>(nIneq_) * nVar_, 0.0);
  if (failed_) {
    std::fill(c, c + nIneq_, std::numeric_limits<double>::infinity());
    callbackSeconds_ += sw.seconds();
    return;
  }
  const Dense& d = *dense_;
  auto row = [&](int r) { return Eigen::Map<Eigen::RowVectorXd>(grad + static_cast<std::size_t>(r) * nVar_, nVar_); };
  const int nr = d.numResetKnots();
  for (int q = 0; q < nr; ++q) {
    const int k = d.resetKnot(q);
    d.stepRegion(z_[k], c + 4 * q);
    if (grad) {
      row(4 * q + 0) = S_[k].row(0);
      row(4 * q + 1) = -S_[k].row(0);
      row(4 * q + 2) = S_[k].row(1);
      row(4 * q + 3) = -S_[k].row(1);
    }
  }
  const auto& lb = d.lowerBounds();
  const auto& ub = d.upperBounds();
  for (int q = 0; q < nFree_; ++q) {
    const int k = freeKnots_[q], var = d.knot(k).var, r0 = 4 * nr + 12 * q;
    for (int i = 0; i < 6; ++i) {
      c[r0 + 2 * i] = z_[k][i] - ub[var + i];
      c[r0 + 2 * i + 1] = lb[var + i] - z_[k][i];
      if (grad) {
        row(r0 + 2 * i) = S_[k].row(i);
        row(r0 + 2 * i + 1) = -S_[k].row(i);
      }
    }
  }
  callbackSeconds_ += sw.seconds();
}

template <class A>
std::size_t CondensedRomNlp<A>::workspaceBytes() const noexcept {
  auto bytes = [](const auto& v) { return v.capacity() * sizeof(typename std::decay_t<decltype(v)>::value_type); };
  std::size_t s = sizeof(*this) + bytes(lb_) + bytes(ub_) + bytes(pCached_) + bytes(z_) + bytes(f_) + bytes(dJdz_) +
                  bytes(Adyn_) + bytes(S_) + bytes(freeKnots_) + sizeof(double) * tmp_.size();
  for (const Sens& S : S_) s += sizeof(double) * S.size();
  return s;
}

}  // namespace romrl
