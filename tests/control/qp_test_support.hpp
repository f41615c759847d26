#pragma once
// Random QPs and a KKT checker shared by the QP tests.
#include <Eigen/Core>
#include <Eigen/QR>

#include <cmath>
#include <limits>
#include <random>

#include "romrl/control/qp/qp_solver.hpp"

namespace romrl::test {

inline constexpr double kQpInf = std::numeric_limits<double>::infinity();

struct RandomQp {
  Eigen::MatrixXd H, A, C;
  Eigen::VectorXd g, b, cl, cu, lo, hi, xFeasible;
  control::QpProblem view() const { return {H, g, A, b, C, cl, cu, lo, hi}; }
};

inline Eigen::MatrixXd randomMatrix(std::mt19937& rng, Eigen::Index r, Eigen::Index c) {
  std::normal_distribution<double> nd;
  Eigen::MatrixXd m(r, c);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = nd(rng);
  return m;
}

/// SPD matrix with eigenvalues log-uniform in [10^-lg, 10^lg].
inline Eigen::MatrixXd randomSpd(std::mt19937& rng, int n, double lg = 2.0) {
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(randomMatrix(rng, n, n));
  const Eigen::MatrixXd Q = qr.householderQ();
  Eigen::VectorXd ev(n);
  std::uniform_real_distribution<double> u(-lg, lg);
  for (int i = 0; i < n; ++i) ev[i] = std::pow(10.0, u(rng));
  Eigen::MatrixXd H = Q * ev.asDiagonal() * Q.transpose();
  return 0.5 * (H + H.transpose());
}

/// A random QP with a known feasible point; the gradient is large so that many
/// constraints are active at the optimum.
inline RandomQp randomFeasibleQp(std::mt19937& rng, int n, int neq, int nin, bool bounds, double lg = 2.0) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  RandomQp q;
  q.H = randomSpd(rng, n, lg);
  q.g = 10.0 * randomMatrix(rng, n, 1);
  q.xFeasible = randomMatrix(rng, n, 1);
  q.A = randomMatrix(rng, neq, n);
  q.b = q.A * q.xFeasible;
  q.C = randomMatrix(rng, nin, n);
  const Eigen::VectorXd cx = q.C * q.xFeasible;
  q.cl.resize(nin);
  q.cu.resize(nin);
  for (int i = 0; i < nin; ++i) {
    const double kind = u01(rng);
    q.cl[i] = kind < 0.8 ? cx[i] - u01(rng) : -kQpInf;
    q.cu[i] = kind > 0.4 ? cx[i] + u01(rng) : kQpInf;
    if (kind > 0.97) q.cl[i] = q.cu[i] = cx[i];  // an equality written as an inequality
  }
  if (bounds) {
    q.lo.resize(n);
    q.hi.resize(n);
    for (int j = 0; j < n; ++j) {
      q.lo[j] = u01(rng) < 0.8 ? q.xFeasible[j] - u01(rng) : -kQpInf;
      q.hi[j] = u01(rng) < 0.8 ? q.xFeasible[j] + u01(rng) : kQpInf;
    }
  } else {
    q.lo.resize(0);
    q.hi.resize(0);
  }
  return q;
}

struct KktReport {
  double stationarity = 0, primal = 0, dual = 0, complementarity = 0;
  bool ok(double tol) const { return stationarity <= tol && primal <= tol && dual <= tol && complementarity <= tol; }
};

/// Scaled KKT residuals of the solver's result for problem p with regularization delta.
inline KktReport kktResiduals(const control::QpProblem& p, const control::QpSolver& s, double delta = 0.0) {
  KktReport k;
  const Eigen::VectorXd x = s.x();
  const Eigen::Index n = x.size(), nin = p.C.rows();
  Eigen::VectorXd r = p.H * x + delta * x + p.g;
  if (p.Aeq.rows() > 0) r -= p.Aeq.transpose() * s.equalityMultipliers();
  if (nin > 0) r -= p.C.transpose() * s.inequalityMultipliers();
  if (p.xLower.size() > 0) r -= s.boundMultipliers();
  const double scale = 1.0 + p.g.cwiseAbs().maxCoeff() + (p.H * x).cwiseAbs().maxCoeff();
  k.stationarity = r.cwiseAbs().maxCoeff() / scale;
  auto side = [&](double value, double lo, double hi, double z) {
    const double tl = std::isfinite(lo) ? lo : 0.0, th = std::isfinite(hi) ? hi : 0.0;
    k.primal = std::max(k.primal, std::max(lo - value, value - hi) / (1.0 + std::abs(tl) + std::abs(th)));
    // Sign: z > 0 only at an active (finite) lower side, z < 0 only at an active upper side.
    if (z > 0 && !std::isfinite(lo)) k.dual = std::max(k.dual, z);
    if (z < 0 && !std::isfinite(hi)) k.dual = std::max(k.dual, -z);
    if (z > 0 && std::isfinite(lo)) k.complementarity = std::max(k.complementarity, z * (value - lo) / (1.0 + std::abs(lo)));
    if (z < 0 && std::isfinite(hi)) k.complementarity = std::max(k.complementarity, -z * (hi - value) / (1.0 + std::abs(hi)));
  };
  if (p.Aeq.rows() > 0) {
    const Eigen::VectorXd res = p.Aeq * x - p.beq;
    for (Eigen::Index i = 0; i < res.size(); ++i)
      k.primal = std::max(k.primal, std::abs(res[i]) / (1.0 + std::abs(p.beq[i])));
  }
  const Eigen::VectorXd cx = nin > 0 ? Eigen::VectorXd(p.C * x) : Eigen::VectorXd(0);
  for (Eigen::Index i = 0; i < nin; ++i) side(cx[i], p.cLower[i], p.cUpper[i], s.inequalityMultipliers()[i]);
  if (p.xLower.size() > 0)
    for (Eigen::Index j = 0; j < n; ++j) side(x[j], p.xLower[j], p.xUpper[j], s.boundMultipliers()[j]);
  k.primal = std::max(k.primal, 0.0);
  return k;
}

}  // namespace romrl::test
