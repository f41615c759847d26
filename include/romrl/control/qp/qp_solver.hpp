#pragma once
// Dense convex QP solver: the Goldfarb–Idnani dual active-set method (Goldfarb & Idnani,
// "A numerically stable dual method for solving strictly convex quadratic programs",
// Math. Programming 27, 1983), after eliminating the equality constraints in a null-space
// basis.
//
//   minimize    ½ xᵀ H x + gᵀ x
//   subject to  Aeq x = beq
//               cLower ≤ C x ≤ cUpper        (two-sided, either side may be ±inf)
//               xLower ≤ x   ≤ xUpper        (simple bounds, either side may be ±inf)
//
// H must be symmetric and positive definite on the null space of Aeq (not necessarily on
// the whole space). Where it is only semidefinite there, QpSettings::regularization adds
// δ·½‖x‖² to the objective.
//
// Multiplier signs (stationarity of the returned point):
//   (H + δI) x + g = A_eqᵀ y + Cᵀ z + z_bound,
// with z_i ≥ 0 where the lower side of row i is active, z_i ≤ 0 where the upper side is
// active, 0 where inactive; the same for z_bound; y has free sign.
//
// All memory is sized in the constructor; solve() performs no heap allocation and never
// throws.
#include <Eigen/Core>
#include <Eigen/Householder>

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "romrl/core/explicit_instantiation.hpp"

namespace romrl::control {

enum class QpStatus : std::uint8_t {
  Optimal,           ///< KKT point found and verified against the data
  Infeasible,        ///< the constraints admit no point (primal infeasible)
  MaxIterations,     ///< QpSettings::maxIterations reached; the iterate is not feasible
  NotConvex,         ///< H is not positive definite on the null space of Aeq
  NumericalFailure,  ///< non-finite numbers appeared, or the result failed verification
  InvalidInput,      ///< NaN/inf data, sizes inconsistent or over capacity, lower > upper, H asymmetric
};

/// Short name of a status, for logs.
constexpr const char* toString(QpStatus s) noexcept {
  switch (s) {
    case QpStatus::Optimal: return "optimal";
    case QpStatus::Infeasible: return "infeasible";
    case QpStatus::MaxIterations: return "max_iterations";
    case QpStatus::NotConvex: return "not_convex";
    case QpStatus::NumericalFailure: return "numerical_failure";
    case QpStatus::InvalidInput: return "invalid_input";
  }
  return "unknown";
}

struct QpSettings {
  int maxIterations = 1000;             ///< primal + dual + partial steps, warm-start drops included
  double regularization = 0.0;          ///< δ ≥ 0 added to the diagonal of H
  double feasibilityTolerance = 1e-9;   ///< a constraint counts as violated beyond this (scaled by its row norm)
  double rankTolerance = 1e-11;         ///< relative pivot size below which equality rows are dependent
  double dependenceTolerance = 1e-10;   ///< sin of the angle below which a constraint depends on the active set
  double convexityTolerance = 1e-13;    ///< relative Cholesky pivot below which H is not positive definite
  double verifyTolerance = 1e-6;        ///< a final violation beyond this·(1+|rhs|) is a numerical failure
};

/// Non-owning view of one problem. Bind Eigen::MatrixXd / VectorXd objects or blocks of
/// them (e.g. M.topLeftCorner(m, n)): those bind without a copy. An expression of another
/// type is copied into the Ref when the view is built, not in solve().
/// Empty Aeq / C (0 rows) mean no such constraints; empty xLower / xUpper mean no bounds.
struct QpProblem {
  Eigen::Ref<const Eigen::MatrixXd> H;
  Eigen::Ref<const Eigen::VectorXd> g;
  Eigen::Ref<const Eigen::MatrixXd> Aeq;
  Eigen::Ref<const Eigen::VectorXd> beq;
  Eigen::Ref<const Eigen::MatrixXd> C;
  Eigen::Ref<const Eigen::VectorXd> cLower;
  Eigen::Ref<const Eigen::VectorXd> cUpper;
  Eigen::Ref<const Eigen::VectorXd> xLower;
  Eigen::Ref<const Eigen::VectorXd> xUpper;
};

/// One active one-sided constraint: row `index` of C, or bound on x[index], on its lower or
/// upper side.
struct QpActiveConstraint {
  enum class Kind : std::uint8_t { Inequality, Bound };
  Kind kind = Kind::Inequality;
  bool upper = false;
  int index = 0;
  friend bool operator==(const QpActiveConstraint&, const QpActiveConstraint&) = default;
};

struct QpSolveOptions {
  /// Start from the active set of the previous solve (or the one given to setActiveSet()).
  bool warmStart = false;
  /// The caller promises that H, Aeq, the regularization and all sizes are the same as in
  /// the previous successful solve: the null-space basis and the Cholesky factor are reused.
  bool reuseFactorization = false;
};

struct QpInfo {
  QpStatus status = QpStatus::InvalidInput;
  int iterations = 0;            ///< active-set steps (plus warm-start drops)
  int activeCount = 0;           ///< inequality and bound sides active at the solution
  int equalityRank = 0;          ///< numerical rank of Aeq
  double objective = std::numeric_limits<double>::quiet_NaN();  ///< ½xᵀHx + gᵀx (δ excluded)
  double maxViolation = std::numeric_limits<double>::quiet_NaN();   ///< worst constraint violation, data units
  bool warmStarted = false;          ///< a warm active set was used
  bool factorizationReused = false;
};

namespace detail {
// The solver is a class template only so that its members are compiled where they are used:
// as plain inline functions, their Eigen code cost every translation unit that includes this
// header about 10 s of template instantiation, used or not. Use it as QpSolver.
template <class = void>
class BasicQpSolver {
 public:
  /// Capacity: at most nMax variables, nEqMax equality rows, nIneqMax rows of C.
  BasicQpSolver(int nMax, int nEqMax, int nIneqMax, QpSettings settings = {});

  /// Solves the problem. No heap allocation, never throws; any size up to the capacity.
  QpInfo solve(const QpProblem& problem, const QpSolveOptions& options = {}) noexcept;

  // Results of the last solve (sized to that problem). Meaningful when status is optimal;
  // after MaxIterations they hold the last iterate.
  auto x() const noexcept { return x_.head(n_); }
  auto equalityMultipliers() const noexcept { return y_.head(neq_); }
  auto inequalityMultipliers() const noexcept { return zin_.head(nin_); }
  auto boundMultipliers() const noexcept { return zb_.head(nb_); }
  std::span<const QpActiveConstraint> activeSet() const noexcept {
    return {warm_.data(), static_cast<std::size_t>(nwarm_)};
  }
  const QpInfo& info() const noexcept { return info_; }

  /// Sets the active set the next warm-started solve begins from (entries beyond the
  /// capacity are ignored; invalid or dependent entries are skipped at solve time).
  void setActiveSet(std::span<const QpActiveConstraint> active) noexcept;
  void clearActiveSet() noexcept { nwarm_ = 0; }

  const QpSettings& settings() const noexcept { return settings_; }
  void setSettings(const QpSettings& s) noexcept { settings_ = s; factorizationValid_ = false; }
  int maxVariables() const noexcept { return nMax_; }
  int maxEqualities() const noexcept { return neqMax_; }
  int maxInequalities() const noexcept { return ninMax_; }

 private:
  using Mat = Eigen::MatrixXd;
  using Vec = Eigen::VectorXd;

  bool validate(const QpProblem& p) noexcept;
  QpStatus factorize(const QpProblem& p) noexcept;
  void factorizeEqualities(const QpProblem& p) noexcept;  // At_, tau_, perm_, rank_
  void reduceHessian(const QpProblem& p) noexcept;        // Z, L = Zᵀ H Z + δ I (not yet factored)
  bool choleskyOfReducedHessian() noexcept;               // false: not convex on the null space
  bool invertCholeskyFactor() noexcept;                   // J0 = L⁻ᵀ; false: not finite
  QpStatus particularSolution(const QpProblem& p) noexcept;
  void reduceConstraints(const QpProblem& p) noexcept;
  QpStatus activeSetLoop(const QpProblem& p, bool warm) noexcept;
  // The active-set loop's steps. A status other than Optimal ends the solve with it.
  bool usable(int id) const noexcept;  // can bind, and moves on the null space of Aeq
  QpStatus startFromWarmSet(bool warm) noexcept;  // a dual feasible (w, A) to start from
  QpStatus mostViolated(const QpProblem& p, int& id) const noexcept;  // id = −1: none
  QpStatus addConstraint(int id) noexcept;  // dual steps until id is active
  void finish(const QpProblem& p) noexcept;

  // One-sided constraint ids: general row i → 2i + side, bound j → 2·nin + 2j + side
  // (side 1 = upper). In reduced form every one is  nᵀw ≥ b.
  int idOf(const QpActiveConstraint& c) const noexcept;
  QpActiveConstraint constraintOf(int id) const noexcept;
  void normalTimesJ(int id) noexcept;  // d = Jᵀ n_id
  double rhs(int id) const noexcept;   // b_id
  double slack(int id) const noexcept; // n_idᵀ w − b_id, from the current full x (data units)
  double slackDirect(int id) const noexcept;  // the same from w
  double normalNorm(int id) const noexcept;
  bool addToActiveSet(int id) noexcept;  // QR update with d; false when d depends on the active set
  void dropFromActiveSet(int k) noexcept;
  void equalityConstrainedPoint() noexcept;  // w, u for the current active set
  void updateFullX() noexcept;               // x = x_p + Z w, cx = C x

  int nMax_, neqMax_, ninMax_;
  QpSettings settings_;
  const QpProblem* problem_ = nullptr;  // set during solve() only

  // sizes of the current problem
  int n_ = 0, neq_ = 0, nin_ = 0, nb_ = 0, rank_ = 0, nr_ = 0;
  bool identityBasis_ = true;   // no equality constraints of rank > 0: Z = I
  bool factorizationValid_ = false;
  double delta_ = 0.0;

  // equality elimination: A_eqᵀ P = Q R (Householder, column pivoting), Z = Q[:, r:]
  Mat At_;                 // n × neq: reflectors below the diagonal, R on and above
  Vec tau_;                // neq
  Eigen::VectorXi perm_;   // neq: column k of the factor is equality row perm_[k]
  Vec colnorm_;            // neq
  Vec eqres_;              // neq: equality residual
  Mat V_, T_, W_;          // compact WY form of Q: V (n × r), T (r × r), W = T V₂ᵀ (r × nr)
  Mat Z_;                  // n × nr
  Mat Zt_;                 // nr × n: Zᵀ, so that a row of Z (a bound's normal) is contiguous
  Vec znorm_;              // n: row norms of Z
  Mat HZ_;                 // n × nr
  Mat L_;                  // nr × nr: Cholesky of the reduced Hessian (lower)
  Mat J0_;                 // nr × nr: L⁻ᵀ
  Vec xp_;                 // n: minimum-norm solution of Aeq x = beq
  Vec gr_;                 // nr: reduced gradient
  Mat CZt_;                // nr × nin: (C Z)ᵀ, one reduced normal per column
  Vec cnorm_;              // nin: row norms of CZ
  Vec craw_;               // nin: row norms of C
  Vec cxp_;                // nin: C x_p

  // dual active-set state
  Mat J_;                  // nr × nr: L⁻ᵀ Q of the active set
  Mat R_;                  // nr × nr: upper triangular, q columns used
  Vec w_, d_, z_, r_, u_, work_;
  std::vector<int> active_;   // ids, q entries used
  std::vector<std::uint8_t> inActive_;   // per id
  int q_ = 0;

  // results
  Vec x_, cx_, y_, zin_, zb_, rho_;
  std::vector<QpActiveConstraint> warm_;  // active set of the last solve / next warm start
  int nwarm_ = 0;
  QpInfo info_;
};
}  // namespace detail

using QpSolver = detail::BasicQpSolver<>;

}  // namespace romrl::control

namespace romrl {
ROMRL_DECLARE_INSTANCES(ROMRL_INSTANCES_QP_SOLVER)
}  // namespace romrl

#include "romrl/control/qp/qp_solver_impl.hpp"
