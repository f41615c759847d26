#pragma once
// Definitions for qp_solver.hpp. Notation follows Goldfarb & Idnani (1983): in the reduced
// variables w (x = x_p + Z w) every active one-sided constraint reads nᵀw ≥ b; J = L⁻ᵀQ and
// R hold the QR factorization of L⁻¹N for the active normals N, so that JᵀN = [R; 0].
#include <algorithm>
#include <cmath>

#include "romrl/control/qp/qp_solver.hpp"

namespace romrl::control {

namespace qp_detail {
constexpr double kInf = std::numeric_limits<double>::infinity();

// Plane rotation that maps (a, b) to (h, 0).
struct Givens {
  double c, s, h;
};
inline Givens givens(double a, double b) noexcept {
  // Plain sqrt: the entries here are O(1)–O(1e6), far from over- or underflow, and
  // std::hypot costs a library call per rotation.
  const double h = std::sqrt(a * a + b * b);
  return {a / h, b / h, h};
}
// All entries finite, in one vectorizable pass: x·0 is NaN exactly for NaN and ±inf.
template <typename Derived>
inline bool allFinite(const Eigen::DenseBase<Derived>& m) noexcept {
  return m.size() == 0 || (m.derived().array() * 0.0).sum() == 0.0;
}
// (x, y) ← (c x + s y, −s x + c y) over n entries.
inline void rotate(double* __restrict x, double* __restrict y, int n, double c, double s) noexcept {
  for (int i = 0; i < n; ++i) {
    const double xi = x[i], yi = y[i];
    x[i] = c * xi + s * yi;
    y[i] = c * yi - s * xi;
  }
}
}  // namespace qp_detail

template <class Tag>
detail::BasicQpSolver<Tag>::BasicQpSolver(int nMax, int nEqMax, int nIneqMax, QpSettings settings)
    : nMax_(std::max(nMax, 1)),
      neqMax_(std::max(nEqMax, 0)),
      ninMax_(std::max(nIneqMax, 0)),
      settings_(settings) {
  const int n = nMax_, m = neqMax_, p = ninMax_;
  At_.resize(n, m);
  tau_.resize(m);
  perm_.resize(m);
  colnorm_.resize(m);
  eqres_.resize(m);
  Z_.resize(n, n);
  V_.resize(n, m);
  T_.resize(m, m);
  W_.resize(m, n);
  Zt_.resize(n, n);
  znorm_.resize(n);
  HZ_.resize(n, n);
  L_.resize(n, n);
  J0_.resize(n, n);
  xp_.resize(n);
  gr_.resize(n);
  CZt_.resize(n, p);
  cnorm_.resize(p);
  craw_.resize(p);
  cxp_.resize(p);
  J_.resize(n, n);
  R_.resize(n, n);
  w_.resize(n);
  d_.resize(n);
  z_.resize(n);
  r_.resize(n);
  u_.resize(n);
  work_.resize(std::max({n, m, p}) + 1);
  active_.assign(static_cast<std::size_t>(n), 0);
  inActive_.assign(static_cast<std::size_t>(2 * (p + n)), 0);
  x_.resize(n);
  cx_.resize(p);
  y_.resize(m);
  zin_.resize(p);
  zb_.resize(n);
  rho_.resize(std::max(n, m));
  warm_.assign(static_cast<std::size_t>(n), QpActiveConstraint{});
}

template <class Tag>
void detail::BasicQpSolver<Tag>::setActiveSet(std::span<const QpActiveConstraint> active) noexcept {
  nwarm_ = static_cast<int>(std::min(active.size(), warm_.size()));
  std::copy_n(active.begin(), nwarm_, warm_.begin());
}

template <class Tag>
bool detail::BasicQpSolver<Tag>::validate(const QpProblem& p) noexcept {
  const Eigen::Index n = p.H.rows();
  const Eigen::Index neq = p.Aeq.rows(), nin = p.C.rows();
  const Eigen::Index nb = p.xLower.size();
  if (n < 1 || n > nMax_ || p.H.cols() != n || p.g.size() != n) return false;
  if (neq > neqMax_ || p.beq.size() != neq || (neq > 0 && p.Aeq.cols() != n)) return false;
  if (nin > ninMax_ || p.cLower.size() != nin || p.cUpper.size() != nin || (nin > 0 && p.C.cols() != n))
    return false;
  if ((nb != 0 && nb != n) || p.xUpper.size() != nb) return false;
  if (!(settings_.regularization >= 0.0) || !std::isfinite(settings_.regularization)) return false;
  using qp_detail::allFinite;
  if (!allFinite(p.H) || !allFinite(p.g)) return false;
  if (neq > 0 && (!allFinite(p.Aeq) || !allFinite(p.beq))) return false;
  if (nin > 0 && !allFinite(p.C)) return false;
  // Symmetry, relative to the largest entry (the OSC's JᵀWJ sums are symmetric up to rounding).
  const double hmax = p.H.cwiseAbs().maxCoeff();
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = j + 1; i < n; ++i)
      if (std::abs(p.H(i, j) - p.H(j, i)) > 1e-10 * (1.0 + hmax)) return false;
  auto sidesOk = [](const auto& lo, const auto& hi) {
    for (Eigen::Index i = 0; i < lo.size(); ++i) {
      const double a = lo[i], b = hi[i];
      if (std::isnan(a) || std::isnan(b) || a == qp_detail::kInf || b == -qp_detail::kInf || a > b) return false;
    }
    return true;
  };
  if (!sidesOk(p.cLower, p.cUpper) || !sidesOk(p.xLower, p.xUpper)) return false;
  n_ = static_cast<int>(n);
  neq_ = static_cast<int>(neq);
  nin_ = static_cast<int>(nin);
  nb_ = static_cast<int>(nb);
  return true;
}

template <class Tag>
QpStatus detail::BasicQpSolver<Tag>::factorize(const QpProblem& p) noexcept {
  factorizationValid_ = false;
  delta_ = settings_.regularization;
  rank_ = 0;
  if (neq_ > 0) factorizeEqualities(p);
  nr_ = n_ - rank_;
  identityBasis_ = (rank_ == 0);
  reduceHessian(p);
  if (!choleskyOfReducedHessian()) return QpStatus::NotConvex;
  if (!invertCholeskyFactor()) return QpStatus::NumericalFailure;
  factorizationValid_ = true;
  return QpStatus::Optimal;
}

template <class Tag>
void detail::BasicQpSolver<Tag>::factorizeEqualities(const QpProblem& p) noexcept {
  // Householder QR with column pivoting of A_eqᵀ: rank-revealing, so dependent equality
  // rows are detected instead of spoiling the basis.
  const int n = n_, m = neq_;
  auto At = At_.topLeftCorner(n, m);
  At = p.Aeq.transpose();
  // Remaining column norms² are downdated after each step and recomputed where the
  // downdate has cancelled most of the value (the LAPACK xGEQP3 safeguard).
  double largest = 0.0;
  auto norm2 = colnorm_.head(m);
  auto exact2 = eqres_.head(m);  // the norms² when last computed exactly
  for (int j = 0; j < m; ++j) {
    perm_[j] = j;
    norm2[j] = exact2[j] = At.col(j).squaredNorm();
    largest = std::max(largest, norm2[j]);
  }
  largest = std::sqrt(largest);
  const int kmax = std::min(n, m);
  for (int k = 0; k < kmax; ++k) {
    int best = k;
    for (int j = k + 1; j < m; ++j)
      if (norm2[j] > norm2[best]) best = j;
    if (!(std::sqrt(std::max(norm2[best], 0.0)) > settings_.rankTolerance * largest) || largest == 0.0) break;
    if (best != k) {
      At.col(k).swap(At.col(best));
      std::swap(perm_[k], perm_[best]);
      std::swap(norm2[k], norm2[best]);
      std::swap(exact2[k], exact2[best]);
    }
    double beta = 0.0;
    At.col(k).segment(k, n - k).makeHouseholderInPlace(tau_[k], beta);
    At(k, k) = beta;  // the reflector's essential part stays below the diagonal
    if (k + 1 < m)
      At.block(k, k + 1, n - k, m - k - 1)
          .applyHouseholderOnTheLeft(At.col(k).segment(k + 1, n - k - 1), tau_[k], work_.data());
    rank_ = k + 1;
    for (int j = k + 1; j < m; ++j) {
      norm2[j] -= At(k, j) * At(k, j);
      if (norm2[j] < 1e-4 * exact2[j]) norm2[j] = exact2[j] = At.col(j).tail(n - k - 1).squaredNorm();
    }
  }
}

template <class Tag>
void detail::BasicQpSolver<Tag>::reduceHessian(const QpProblem& p) noexcept {
  const int n = n_, nr = nr_;
  auto L = L_.topLeftCorner(nr, nr);
  if (identityBasis_) {
    L = p.H;
    znorm_.head(n).setOnes();
  } else {
    // Z = Q [0; I]: the trailing columns of Q span the null space of Aeq.
    // Formed in compact WY form, Q = I − V T Vᵀ (T upper triangular), so that the work
    // is in matrix products rather than one reflector at a time: Z = E − V (T V₂ᵀ) with
    // E = [0; I] and V₂ the last nr rows of V.
    const int r = rank_;
    auto V = V_.topLeftCorner(n, r);
    V = At_.topLeftCorner(n, r).triangularView<Eigen::StrictlyLower>();
    V.diagonal().setOnes();
    auto T = T_.topLeftCorner(r, r);
    T.setZero();
    T.selfadjointView<Eigen::Upper>().rankUpdate(V.transpose());  // upper part of VᵀV
    for (int k = 0; k < r; ++k) {
      // T(0:k, k) = −τ_k T(0:k, 0:k) (Vᵀ v_k)(0:k), in place (row i only reads rows ≥ i).
      for (int i = 0; i < k; ++i) {
        double acc = 0.0;
        for (int j = i; j < k; ++j) acc += T(i, j) * T(j, k);
        T(i, k) = -tau_[k] * acc;
      }
      T(k, k) = tau_[k];
    }
    auto W = W_.topLeftCorner(r, nr);
    W.noalias() = T.triangularView<Eigen::Upper>() * V.bottomRows(nr).transpose();
    auto Z = Z_.topLeftCorner(n, nr);
    Z.setZero();
    Z.bottomRows(nr).setIdentity();
    Z.noalias() -= V * W;
    Zt_.topLeftCorner(nr, n) = Z.transpose();
    for (int j = 0; j < n; ++j) znorm_[j] = Zt_.col(j).head(nr).norm();
    HZ_.topLeftCorner(n, nr).noalias() = p.H * Z;
    L.noalias() = Z.transpose() * HZ_.topLeftCorner(n, nr);
  }
  L.diagonal().array() += delta_;
}

template <class Tag>
bool detail::BasicQpSolver<Tag>::choleskyOfReducedHessian() noexcept {
  // In place, lower triangle.
  const int nr = nr_;
  auto L = L_.topLeftCorner(nr, nr);
  const double dmax = nr > 0 ? L.diagonal().cwiseAbs().maxCoeff() : 0.0;
  for (int j = 0; j < nr; ++j) {
    const double dj = L(j, j) - L.row(j).head(j).squaredNorm();
    if (!(dj > settings_.convexityTolerance * dmax) || !std::isfinite(dj)) return false;
    const double ljj = std::sqrt(dj);
    L(j, j) = ljj;
    const int below = nr - j - 1;
    if (below > 0) {
      L.col(j).tail(below).noalias() -= L.block(j + 1, 0, below, j) * L.row(j).head(j).transpose();
      L.col(j).tail(below) /= ljj;
    }
  }
  return true;
}

template <class Tag>
bool detail::BasicQpSolver<Tag>::invertCholeskyFactor() noexcept {
  // J0 = L⁻ᵀ, upper triangular: column j solves Lᵀ x = e_j by back substitution, and x is
  // zero below j, so only rows 0..j are visited (a third of a general triangular solve).
  const int nr = nr_;
  auto L = L_.topLeftCorner(nr, nr);
  auto J0 = J0_.topLeftCorner(nr, nr);
  J0.setZero();
  for (int j = 0; j < nr; ++j) {
    auto x = J0.col(j);
    x[j] = 1.0 / L(j, j);
    for (int i = j - 1; i >= 0; --i) x[i] = -L.col(i).segment(i + 1, j - i).dot(x.segment(i + 1, j - i)) / L(i, i);
  }
  return J0.allFinite();
}

template <class Tag>
QpStatus detail::BasicQpSolver<Tag>::particularSolution(const QpProblem& p) noexcept {
  const int n = n_, m = neq_, r = rank_, nr = nr_;
  auto xp = xp_.head(n);
  xp.setZero();
  if (m > 0) {
    // A_eqᵀ P = Q R  ⇒  the minimum-norm solution is Q [R11⁻ᵀ (Pᵀb)_(0:r); 0].
    for (int k = 0; k < r; ++k) xp[k] = p.beq[perm_[k]];
    At_.topLeftCorner(r, r).triangularView<Eigen::Upper>().transpose().solveInPlace(xp.head(r));
    for (int k = r - 1; k >= 0; --k)
      xp.tail(n - k).applyHouseholderOnTheLeft(At_.col(k).segment(k + 1, n - k - 1), tau_[k], work_.data());
    auto res = eqres_.head(m);
    res.noalias() = p.Aeq * xp;
    res -= p.beq;
    const double xscale = xp.cwiseAbs().maxCoeff();
    for (int i = 0; i < m; ++i) {
      const double scale = 1.0 + std::abs(p.beq[i]) + p.Aeq.row(i).cwiseAbs().maxCoeff() * xscale;
      if (!(std::abs(res[i]) <= 1e3 * settings_.feasibilityTolerance * scale)) return QpStatus::Infeasible;
    }
  }
  if (identityBasis_) {
    gr_.head(n) = p.g;
  } else {
    auto t = rho_.head(n);
    t.noalias() = p.H * xp;
    t += p.g;
    gr_.head(nr).noalias() = Zt_.topLeftCorner(nr, n) * t;
  }
  return QpStatus::Optimal;
}

template <class Tag>
void detail::BasicQpSolver<Tag>::reduceConstraints(const QpProblem& p) noexcept {
  const int n = n_, nin = nin_, nr = nr_;
  if (nin == 0) return;
  auto CZt = CZt_.topLeftCorner(nr, nin);
  if (identityBasis_) {
    CZt = p.C.transpose();
    cxp_.head(nin).setZero();
  } else {
    CZt.noalias() = Zt_.topLeftCorner(nr, n) * p.C.transpose();
    cxp_.head(nin).noalias() = p.C * xp_.head(n);
  }
  for (int i = 0; i < nin; ++i) {
    cnorm_[i] = CZt.col(i).norm();
    craw_[i] = p.C.row(i).norm();
  }
}

template <class Tag>
int detail::BasicQpSolver<Tag>::idOf(const QpActiveConstraint& c) const noexcept {
  const int side = c.upper ? 1 : 0;
  if (c.kind == QpActiveConstraint::Kind::Inequality) {
    if (c.index < 0 || c.index >= nin_) return -1;
    return 2 * c.index + side;
  }
  if (c.index < 0 || c.index >= nb_) return -1;
  return 2 * nin_ + 2 * c.index + side;
}

template <class Tag>
QpActiveConstraint detail::BasicQpSolver<Tag>::constraintOf(int id) const noexcept {
  QpActiveConstraint c;
  c.upper = (id & 1) != 0;
  if (id < 2 * nin_) {
    c.kind = QpActiveConstraint::Kind::Inequality;
    c.index = id / 2;
  } else {
    c.kind = QpActiveConstraint::Kind::Bound;
    c.index = (id - 2 * nin_) / 2;
  }
  return c;
}

template <class Tag>
double detail::BasicQpSolver<Tag>::normalNorm(int id) const noexcept {
  return id < 2 * nin_ ? cnorm_[id / 2] : znorm_[(id - 2 * nin_) / 2];
}

template <class Tag>
void detail::BasicQpSolver<Tag>::normalTimesJ(int id) noexcept {
  const int nr = nr_;
  const double sigma = (id & 1) ? -1.0 : 1.0;
  auto d = d_.head(nr);
  auto J = J_.topLeftCorner(nr, nr);
  if (id < 2 * nin_) {
    d.noalias() = J.transpose() * CZt_.col(id / 2).head(nr);
  } else {
    const int j = (id - 2 * nin_) / 2;
    if (identityBasis_)
      d = J.row(j).transpose();  // a bound's normal is a unit vector: d is a row of J
    else
      d.noalias() = J.transpose() * Zt_.col(j).head(nr);
  }
  if (sigma < 0) d = -d;
}

// The problem data are needed for the constraint sides; they are kept by pointer only for
// the duration of solve().
template <class Tag>
double detail::BasicQpSolver<Tag>::rhs(int id) const noexcept {
  const QpProblem& p = *problem_;
  if (id < 2 * nin_) {
    const int i = id / 2;
    return (id & 1) ? -(p.cUpper[i] - cxp_[i]) : (p.cLower[i] - cxp_[i]);
  }
  const int j = (id - 2 * nin_) / 2;
  return (id & 1) ? -(p.xUpper[j] - xp_[j]) : (p.xLower[j] - xp_[j]);
}

template <class Tag>
double detail::BasicQpSolver<Tag>::slack(int id) const noexcept {
  const QpProblem& p = *problem_;
  if (id < 2 * nin_) {
    const int i = id / 2;
    return (id & 1) ? p.cUpper[i] - cx_[i] : cx_[i] - p.cLower[i];
  }
  const int j = (id - 2 * nin_) / 2;
  return (id & 1) ? p.xUpper[j] - x_[j] : x_[j] - p.xLower[j];
}

template <class Tag>
double detail::BasicQpSolver<Tag>::slackDirect(int id) const noexcept {
  const int nr = nr_;
  const double sigma = (id & 1) ? -1.0 : 1.0;
  double nw;
  if (id < 2 * nin_)
    nw = CZt_.col(id / 2).head(nr).dot(w_.head(nr));
  else if (identityBasis_)
    nw = w_[(id - 2 * nin_) / 2];
  else
    nw = Zt_.col((id - 2 * nin_) / 2).head(nr).dot(w_.head(nr));
  return sigma * nw - rhs(id);
}

template <class Tag>
void detail::BasicQpSolver<Tag>::updateFullX() noexcept {
  const int n = n_, nr = nr_, nin = nin_;
  if (identityBasis_) {
    x_.head(n) = w_.head(n);
  } else {
    x_.head(n) = xp_.head(n);
    x_.head(n).noalias() += Zt_.topLeftCorner(nr, n).transpose() * w_.head(nr);
  }
  if (nin > 0) {
    cx_.head(nin) = cxp_.head(nin);
    cx_.head(nin).noalias() += CZt_.topLeftCorner(nr, nin).transpose() * w_.head(nr);
  }
}

template <class Tag>
bool detail::BasicQpSolver<Tag>::addToActiveSet(int id) noexcept {
  const int nr = nr_, q = q_;
  if (q >= nr) return false;
  auto d = d_.head(nr);
  const double full = d.norm();
  if (!(d.tail(nr - q).norm() > settings_.dependenceTolerance * full)) return false;
  // Rotate d(q+1:) into d(q), applying the same rotations to the columns of J.
  for (int j = nr - 1; j > q; --j) {
    if (d[j] == 0.0) continue;
    const auto rot = qp_detail::givens(d[j - 1], d[j]);
    d[j - 1] = rot.h;
    d[j] = 0.0;
    qp_detail::rotate(&J_(0, j - 1), &J_(0, j), nr, rot.c, rot.s);
  }
  R_.col(q).head(q + 1) = d.head(q + 1);
  active_[q] = id;
  inActive_[id] = 1;
  q_ = q + 1;
  return true;
}

template <class Tag>
void detail::BasicQpSolver<Tag>::dropFromActiveSet(int k) noexcept {
  const int nr = nr_, q = q_;
  inActive_[active_[k]] = 0;
  for (int c = k; c < q - 1; ++c) {
    R_.col(c).head(c + 2) = R_.col(c + 1).head(c + 2);
    active_[c] = active_[c + 1];
    u_[c] = u_[c + 1];
  }
  // R is now upper Hessenberg from column k on: restore the triangle with row rotations,
  // mirrored on the columns of J so that JᵀN = [R; 0] stays true.
  for (int j = k; j < q - 1; ++j) {
    const double b = R_(j + 1, j);
    if (b == 0.0) continue;
    const auto rot = qp_detail::givens(R_(j, j), b);
    R_(j, j) = rot.h;
    R_(j + 1, j) = 0.0;
    for (int c = j + 1; c < q - 1; ++c) {
      const double a0 = R_(j, c), a1 = R_(j + 1, c);
      R_(j, c) = rot.c * a0 + rot.s * a1;
      R_(j + 1, c) = rot.c * a1 - rot.s * a0;
    }
    qp_detail::rotate(&J_(0, j), &J_(0, j + 1), nr, rot.c, rot.s);
  }
  q_ = q - 1;
}

template <class Tag>
void detail::BasicQpSolver<Tag>::equalityConstrainedPoint() noexcept {
  // With w = J ξ: ξ(0:q) = R⁻ᵀ b_A, ξ(q:) = −J2ᵀ g, and R u = ξ(0:q) + J1ᵀ g.
  const int nr = nr_, q = q_;
  auto xi = z_.head(nr);
  auto J = J_.topLeftCorner(nr, nr);
  auto g = gr_.head(nr);
  for (int a = 0; a < q; ++a) xi[a] = rhs(active_[a]);
  auto R = R_.topLeftCorner(q, q).triangularView<Eigen::Upper>();
  R.transpose().solveInPlace(xi.head(q));
  xi.tail(nr - q).noalias() = -J.rightCols(nr - q).transpose() * g;
  w_.head(nr).noalias() = J * xi;
  u_.head(q) = xi.head(q);
  u_.head(q).noalias() += J.leftCols(q).transpose() * g;
  R.solveInPlace(u_.head(q));
}

template <class Tag>
QpStatus detail::BasicQpSolver<Tag>::activeSetLoop(const QpProblem& p, bool warm) noexcept {
  // Goldfarb–Idnani's dual method: from the unconstrained minimum (or a warm set), add the
  // most violated constraint until none is violated.
  const int nr = nr_;
  q_ = 0;
  J_.topLeftCorner(nr, nr) = J0_.topLeftCorner(nr, nr);
  std::fill_n(inActive_.begin(), 2 * (nin_ + nb_), std::uint8_t{0});
  if (const QpStatus s = startFromWarmSet(warm); s != QpStatus::Optimal) return s;
  while (true) {
    updateFullX();
    if (!w_.head(nr).allFinite()) return QpStatus::NumericalFailure;
    int pId = -1;
    if (const QpStatus s = mostViolated(p, pId); s != QpStatus::Optimal) return s;
    if (pId < 0) return QpStatus::Optimal;
    if (const QpStatus s = addConstraint(pId); s != QpStatus::Optimal) return s;
  }
}

template <class Tag>
bool detail::BasicQpSolver<Tag>::usable(int id) const noexcept {
  // A side at ±inf never binds; a normal that vanishes on the null space is constant.
  const double b = rhs(id);
  return std::isfinite(b) && normalNorm(id) > 1e-9 * (id < 2 * nin_ ? craw_[id / 2] : 1.0);
}

template <class Tag>
QpStatus detail::BasicQpSolver<Tag>::startFromWarmSet(bool warm) noexcept {
  const int nr = nr_;
  if (warm && nwarm_ > 0) {
    info_.warmStarted = true;
    for (int a = 0; a < nwarm_ && q_ < nr; ++a) {
      const int id = idOf(warm_[a]);
      if (id < 0 || inActive_[id] || !usable(id)) continue;
      normalTimesJ(id);
      addToActiveSet(id);  // skipped when dependent on those already in
    }
  }
  equalityConstrainedPoint();
  // A warm set may hold constraints that are no longer binding: drop negative multipliers
  // until (w, A) is a dual feasible pair, the invariant the dual method starts from.
  while (q_ > 0) {
    int k = 0;
    for (int a = 1; a < q_; ++a)
      if (u_[a] < u_[k]) k = a;
    if (!(u_[k] < 0.0)) break;
    if (++info_.iterations > settings_.maxIterations) return QpStatus::MaxIterations;
    dropFromActiveSet(k);
    equalityConstrainedPoint();
  }
  return QpStatus::Optimal;
}

template <class Tag>
QpStatus detail::BasicQpSolver<Tag>::mostViolated(const QpProblem& p, int& pId) const noexcept {
  // Measured as distance in the reduced space.
  const int ncons = 2 * (nin_ + nb_);
  const double tol = settings_.feasibilityTolerance;
  pId = -1;
  double worst = 0.0;
  for (int id = 0; id < ncons; ++id) {
    if (inActive_[id]) continue;
    const double s = slack(id);
    if (!(s < 0.0)) continue;
    const int i = id < 2 * nin_ ? id / 2 : (id - 2 * nin_) / 2;
    const double bound = id < 2 * nin_ ? ((id & 1) ? p.cUpper[i] : p.cLower[i])
                                       : ((id & 1) ? p.xUpper[i] : p.xLower[i]);
    if (!std::isfinite(bound) || s >= -tol * (1.0 + std::abs(bound))) continue;
    if (!usable(id)) return QpStatus::Infeasible;  // violated, and no point of Aeq x = beq moves it
    const double dist = -s / normalNorm(id);
    if (dist > worst) worst = dist, pId = id;
  }
  return QpStatus::Optimal;
}

template <class Tag>
QpStatus detail::BasicQpSolver<Tag>::addConstraint(int pId) noexcept {
  const int nr = nr_;
  double up = 0.0;  // multiplier of the constraint being added
  double sp = slackDirect(pId);
  while (true) {
    if (++info_.iterations > settings_.maxIterations) return QpStatus::MaxIterations;
    const int q = q_;
    normalTimesJ(pId);
    auto d = d_.head(nr);
    auto J = J_.topLeftCorner(nr, nr);
    // Primal direction z = J2 d2, dual direction r = R⁻¹ d1.
    z_.head(nr).noalias() = J.rightCols(nr - q) * d.tail(nr - q);
    r_.head(q) = d.head(q);
    R_.topLeftCorner(q, q).triangularView<Eigen::Upper>().solveInPlace(r_.head(q));
    // Partial step: the largest step that keeps the multipliers ≥ 0.
    double t1 = qp_detail::kInf;
    int k = -1;
    const double rmax = q > 0 ? r_.head(q).cwiseAbs().maxCoeff() : 0.0;
    for (int a = 0; a < q; ++a) {
      if (r_[a] > 1e-13 * rmax) {
        const double ratio = u_[a] / r_[a];
        if (ratio < t1) t1 = ratio, k = a;
      }
    }
    // Full step: the step that makes constraint p active.
    const double d2sq = d.tail(nr - q).squaredNorm();
    const bool independent = d2sq > std::pow(settings_.dependenceTolerance, 2) * d.squaredNorm();
    const double t2 = independent ? -sp / d2sq : qp_detail::kInf;
    if (t1 == qp_detail::kInf && t2 == qp_detail::kInf) return QpStatus::Infeasible;
    if (!independent) {
      // Dual step only: constraint p depends on the active set; release constraint k.
      u_.head(q) -= t1 * r_.head(q);
      up += t1;
      dropFromActiveSet(k);
      continue;
    }
    const double t = std::min(t1, t2);
    w_.head(nr) += t * z_.head(nr);
    u_.head(q) -= t * r_.head(q);
    up += t;
    if (t2 <= t1) {
      if (!addToActiveSet(pId)) return QpStatus::NumericalFailure;
      u_[q_ - 1] = up;
      return QpStatus::Optimal;
    }
    dropFromActiveSet(k);
    sp = slackDirect(pId);
  }
}

template <class Tag>
void detail::BasicQpSolver<Tag>::finish(const QpProblem& p) noexcept {
  const int n = n_, m = neq_, nin = nin_, nb = nb_, r = rank_;
  updateFullX();
  auto x = x_.head(n);
  zin_.head(nin).setZero();
  zb_.head(nb).setZero();
  for (int a = 0; a < q_; ++a) {
    const int id = active_[a];
    const double sigma = (id & 1) ? -1.0 : 1.0;
    if (id < 2 * nin_)
      zin_[id / 2] = sigma * u_[a];
    else
      zb_[(id - 2 * nin_) / 2] = sigma * u_[a];
  }
  auto hx = rho_.head(n);
  hx.noalias() = p.H * x;
  info_.objective = 0.5 * x.dot(hx) + p.g.dot(x);
  if (m > 0) {
    // A_eqᵀ y = (H + δI)x + g − Cᵀz − z_bound, solved with the QR of A_eqᵀ (rows found
    // dependent get multiplier 0).
    hx += delta_ * x + p.g;
    if (nin > 0) hx.noalias() -= p.C.transpose() * zin_.head(nin);
    if (nb > 0) hx -= zb_.head(nb);
    for (int k = 0; k < r; ++k)
      hx.tail(n - k).applyHouseholderOnTheLeft(At_.col(k).segment(k + 1, n - k - 1), tau_[k], work_.data());
    At_.topLeftCorner(r, r).triangularView<Eigen::Upper>().solveInPlace(hx.head(r));
    y_.head(m).setZero();
    for (int k = 0; k < r; ++k) y_[perm_[k]] = hx[k];
  }
  // Violation of every constraint in the data's own units.
  double worst = 0.0;
  bool verified = x.allFinite();
  auto check = [&](double v, double scale) {
    worst = std::max(worst, v);
    if (!(v <= settings_.verifyTolerance * (1.0 + std::abs(scale)))) verified = false;
  };
  if (m > 0) {
    auto res = eqres_.head(m);
    res.noalias() = p.Aeq * x;
    res -= p.beq;
    for (int i = 0; i < m; ++i) check(std::abs(res[i]), p.beq[i]);
  }
  for (int i = 0; i < nin; ++i) {
    if (p.cLower[i] > -qp_detail::kInf) check(std::max(0.0, p.cLower[i] - cx_[i]), p.cLower[i]);
    if (p.cUpper[i] < qp_detail::kInf) check(std::max(0.0, cx_[i] - p.cUpper[i]), p.cUpper[i]);
  }
  for (int j = 0; j < nb; ++j) {
    if (p.xLower[j] > -qp_detail::kInf) check(std::max(0.0, p.xLower[j] - x[j]), p.xLower[j]);
    if (p.xUpper[j] < qp_detail::kInf) check(std::max(0.0, x[j] - p.xUpper[j]), p.xUpper[j]);
  }
  info_.maxViolation = x.allFinite() ? worst : qp_detail::kInf;
  info_.activeCount = q_;
  if (info_.status == QpStatus::Optimal && !verified) info_.status = QpStatus::NumericalFailure;
  if (info_.status == QpStatus::Optimal || info_.status == QpStatus::MaxIterations) {
    nwarm_ = q_;
    for (int a = 0; a < q_; ++a) warm_[a] = constraintOf(active_[a]);
  }
}

template <class Tag>
QpInfo detail::BasicQpSolver<Tag>::solve(const QpProblem& p, const QpSolveOptions& options) noexcept {
  const int prevN = n_, prevNeq = neq_;
  info_ = QpInfo{};
  if (!validate(p)) {
    n_ = neq_ = nin_ = nb_ = 0;
    factorizationValid_ = false;
    info_.status = QpStatus::InvalidInput;
    return info_;
  }
  problem_ = &p;
  const bool reuse = options.reuseFactorization && factorizationValid_ && prevN == n_ && prevNeq == neq_ &&
                     delta_ == settings_.regularization;
  QpStatus status = QpStatus::Optimal;
  if (!reuse) status = factorize(p);
  info_.factorizationReused = reuse;
  info_.equalityRank = rank_;
  if (status == QpStatus::Optimal) status = particularSolution(p);
  if (status == QpStatus::Optimal) {
    reduceConstraints(p);
    status = activeSetLoop(p, options.warmStart);
    info_.status = status;
    finish(p);
  } else {
    info_.status = status;
    if (status == QpStatus::Infeasible) x_.head(n_) = xp_.head(n_);
  }
  problem_ = nullptr;
  return info_;
}

}  // namespace romrl::control
