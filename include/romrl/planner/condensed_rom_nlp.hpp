#pragma once
// The hybrid ROM trajectory optimisation condensed onto its decisions.
//
// HybridRomNlp hands SLSQP every free knot state and enforces the Hermite–Simpson
// collocation as 6 equalities per interval. But given ż0 and the footsteps, those
// equalities fix every knot: each interval's 6 equations determine its end state z1 from
// its start state z0. CondensedRomNlp solves them inside each evaluation (Newton on
// z1, a 6 × 6 system per interval, to a residual of 1e-11; the first guess is the
// previous evaluation's z1 moved along its sensitivity), so SLSQP sees only
//   p = [ż0, footsteps (2 each)]   (1 + 2·nStep variables, no equality),
// with the knot-state bounds of the dense problem as inequalities. It is the same
// problem: the same cost, the same constraints, at knot states that satisfy the
// collocation to Newton's tolerance instead of to the solver's. SLSQP's subproblem is dense
// and grows as O(n³), so 5 variables instead of 29–41 make each iteration far cheaper.
// Gradients by forward sensitivities S_k = ∂z_k/∂p through the implicit function
// theorem: S_k1 = −D1⁻¹·D0·S_k0 with D0, D1 the collocation Jacobians of the interval.
//
// The layout, targets and bounds are those of a configured HybridRomNlp (configure that
// first); this class adds the caches of the condensed evaluation.
#include <Eigen/Core>
#include <Eigen/LU>

#include <vector>

#include "romrl/core/explicit_instantiation.hpp"
#include "romrl/planner/hybrid_rom_nlp.hpp"

namespace romrl {

template <class A>
class CondensedRomNlp {
 public:
  using Dense = HybridRomNlp<A>;

  explicit CondensedRomNlp(Dense& dense);

  // Takes the dense NLP's current configuration (call after dense.configure()).
  void configure() noexcept;

  int numVariables() const noexcept { return nVar_; }
  int numInequalities() const noexcept { return nIneq_; }
  // Bounds of p (ż0 and the footsteps, from the dense problem's bounds).
  const std::vector<double>& lowerBounds() const noexcept { return lb_; }
  const std::vector<double>& upperBounds() const noexcept { return ub_; }

  // The NLP functions (allocation-free). A point whose collocation Newton does not
  // converge (or turns non-finite) gives J = +inf / c = +inf and sets failed().
  double objective(const double* p, double* grad);
  // Rows: the step region of every post-impact knot (4 each, as the dense problem), then
  // the box of every free knot (12 each: z_c − ub_c, lb_c − z_c for c = 0 … 5).
  void inequalities(double* c, const double* p, double* grad);
  bool failed() const noexcept { return failed_; }

  // p from a dense variable vector, and the dense vector of the knots p gives (false:
  // the collocation did not converge at p).
  void fromDense(const double* x, double* p) const noexcept;
  bool toDense(const double* p, double* x);

  // Knot state k (0 … dense.numKnots(), the virtual knot last) at the last evaluation.
  const Vector6d& knotState(int k) const noexcept { return z_[k]; }
  int evaluations() const noexcept { return evaluations_; }
  int newtonIterations() const noexcept { return newtonIterations_; }
  double callbackSeconds() const noexcept { return callbackSeconds_; }
  std::size_t workspaceBytes() const noexcept;

  // Newton stops at ‖r‖∞ ≤ kResidualTolerance·(1 + ‖f‖∞) (the dense problem asks 1e-7 of
  // SLSQP), or after a step ‖Δz‖∞ ≤ kStepTolerance·(1 + ‖z‖∞).
  static constexpr double kResidualTolerance = 1e-11;
  static constexpr double kStepTolerance = 1e-13;
  static constexpr int kMaxNewtonIterations = 30;

 private:
  using Sens = Eigen::Matrix<double, 6, Eigen::Dynamic>;
  void evaluate(const double* p);   // knots and sensitivities (skipped if p is cached)
  bool solveInterval(int j);        // z of the interval's end knot, and its sensitivity
  void resetKnot(int k, const double* p);

  Dense* dense_;
  int maxKnots_ = 0, maxIntervals_ = 0;
  int nVar_ = 0, nIneq_ = 0, nFree_ = 0;
  std::vector<double> lb_, ub_;
  std::vector<double> pCached_;
  Eigen::VectorXd dp_;  // p − pCached_ of the evaluation in progress (Newton's predictor)
  bool cacheValid_ = false, failed_ = false;
  std::vector<Vector6d> z_, f_, dJdz_;
  std::vector<Matrix6d> Adyn_;
  std::vector<Sens> S_;
  Sens tmp_;
  std::vector<int> freeKnots_;

  int evaluations_ = 0, newtonIterations_ = 0;
  double callbackSeconds_ = 0.0;
};

ROMRL_DECLARE_INSTANCES(ROMRL_INSTANCES_CONDENSED_NLP)

}  // namespace romrl

#include "romrl/planner/condensed_rom_nlp_impl.hpp"
