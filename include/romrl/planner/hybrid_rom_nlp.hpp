#pragma once
// The hybrid ROM trajectory optimisation as a dense NLP with exact gradients.
//
// Modes i = 0 … nStep−1 (one stance each, written "as left stance"); mode 0 starts at the
// current phase and keeps K0 = K − ⌊(K−1)·phase⌋ knots, later modes K knots. Timesteps are
// constants. What is fixed or linear in the variables is eliminated:
//   - knot 0 is the initial state [x0, y0, z_des, ẋ0, ẏ0, ż0] with only ż0 free
//     (ż0 = −ε, the reference's slack, costs w·ż0²);
//   - the first knot of every later mode is the touchdown reset of the previous mode's
//     last knot and footstep p: [y⁺; ẏ⁺] = [M(y⁻ − (p, 0)); M ẏ⁻], M = S_{i+1}·Rz(−Δψ_i)·S_i
//     (the mirror S and the heading change Δψ = turningRate·T_i; with Δψ = 0 this is the
//     reference's x⁺ = x⁻ − p_x, y⁺ = p_y − y⁻, ẏ⁺ = −ẏ⁻);
//   - a virtual knot after the last mode is the reset with the last footstep (it carries
//     the LIP velocity prediction and its step-region constraint).
// Variables: x = [ż0, free knots (6 each), footsteps (2 each)].
// Equalities: Hermite–Simpson collocation, 6 per interval.
// Inequalities (g ≤ 0): step region (x, y) of every post-impact knot, 4 each.
// Bounds: state box on the free knots (step region on the last knot of modes ≥ 1),
// footstep bounds.
#include <Eigen/Core>

#include <vector>

#include "romrl/core/explicit_instantiation.hpp"
#include "romrl/planner/types.hpp"
#include "romrl/rom/reduced_order_model.hpp"

namespace romrl {

enum class KnotKind { Initial, Free, Reset };

struct KnotInfo {
  KnotKind kind = KnotKind::Free;
  int var = -1;   // Free: first of 6 variables; Initial: index of ż0
  int src = -1;   // Reset: the knot it is the reset of
  int foot = -1;  // Reset: first of the 2 footstep variables
  int mode = 0;   // mode it belongs to (the virtual knot: nModes)
  double tau = 0.0;    // time since the touchdown that started its mode
  double scale = 1.0;  // factor on ẍ, ÿ (double support)
};

struct IntervalInfo {
  int k0 = 0, k1 = 0;
  double h = 0.0;
  double scaleMid = 1.0;
};

template <class A>
class HybridRomNlp {
 public:
  using Rom = ReducedOrderModel<A>;
  using Theta = typename Rom::Theta;

  HybridRomNlp(const Rom& rom, const PlannerOptions& options);

  // Sets up the problem for this state and task (no allocation: sized at construction).
  // False when the options/state/task are out of range (then nothing else is valid).
  bool configure(const PlannerState& state, const PlannerTask& task, const Theta& theta);

  int numVariables() const noexcept { return nVar_; }
  int numEqualities() const noexcept { return nEq_; }
  int numInequalities() const noexcept { return nIneq_; }
  int numKnots() const noexcept { return nKnots_; }   // without the virtual knot
  int numModes() const noexcept { return nModes_; }
  int modeKnots(int i) const noexcept { return modeKnots_[i]; }
  int modeFirstKnot(int i) const noexcept { return modeFirst_[i]; }
  double modeDuration(int i) const noexcept { return modeT_[i]; }
  double modeDt(int i) const noexcept { return modeDt_[i]; }
  double modeYaw(int i) const noexcept { return modeYaw_[i]; }
  Side modeStance(int i) const noexcept { return modeStance_[i]; }
  int footVar(int i) const noexcept { return footVar_ + 2 * i; }
  const KnotInfo& knot(int k) const noexcept { return knots_[k]; }
  int virtualKnot() const noexcept { return nKnots_; }
  const std::vector<double>& lowerBounds() const noexcept { return lb_; }
  const std::vector<double>& upperBounds() const noexcept { return ub_; }
  const Eigen::Matrix3d& resetMatrix(int i) const noexcept { return M_[i]; }
  const Vector6d& initialState() const noexcept { return zInit_; }
  const Eigen::Vector2d& desiredPosition() const noexcept { return pDes_; }
  const Eigen::Vector2d& desiredVelocity() const noexcept { return vDes_; }
  const Theta& theta() const noexcept { return theta_; }
  const Rom& rom() const noexcept { return *rom_; }

  // The NLP functions (allocation-free). grad may be null; constraint gradients are
  // row-major (rows × numVariables), as NLopt lays them out.
  double objective(const double* x, double* grad);
  void equalities(double* c, const double* x, double* grad);
  void inequalities(double* c, const double* x, double* grad);
  // Max of |equalities|, positive inequalities and bound violations at x.
  double maxViolation(const double* x);

  // z of knot k (0 … numKnots(), the last being the virtual post-impact knot).
  void knotState(const double* x, int k, Vector6d& z) const noexcept;
  // ROM acceleration at a knot state (double-support factor applied).
  Eigen::Vector3d knotAcceleration(int k, const Vector6d& z) const noexcept;
  // ż = f(z) with ẍ, ÿ scaled by `scale`, and its Jacobian A = ∂f/∂z when asked.
  void dynamics(const Vector6d& z, double scale, Vector6d& f, Matrix6d* Adyn) const noexcept;
  // The cost at the knot states z[0 … numKnots()] (the virtual knot last) and ż0, and
  // ∂J/∂z_k into dJdz[k] when given (the slack's own 2·w·ż0 is the caller's to add: it
  // is variable 0 in both formulations).
  double knotCost(const Vector6d* z, double zdot0, Vector6d* dJdz) const noexcept;

  int numIntervals() const noexcept { return nIntervals_; }
  const IntervalInfo& interval(int j) const noexcept { return intervals_[j]; }
  // The post-impact knots (first knot of every mode ≥ 1, then the virtual knot), whose
  // (x, y) the step-region inequalities hold: 4 rows each, in this order.
  int numResetKnots() const noexcept { return nIneq_ / 4; }
  int resetKnot(int r) const noexcept { return resetKnots_[r]; }
  // The 4 step-region rows (g ≤ 0) of a post-impact state: x − x_max, x_min − x,
  // y − y_max, y_min − y.
  void stepRegion(const Vector6d& z, double* c) const noexcept;
  const PlannerOptions& options() const noexcept { return opt_; }

  // A heuristic guess: LIP rollout (z = z_des) from the initial state with footsteps that
  // put each post-impact state on its targets, clamped to the bounds. Also the fallback.
  void heuristicGuess(double* x) const noexcept;

  // Counters (reset by configure).
  int evaluations() const noexcept { return evaluations_; }
  // Bytes of the preallocated layout and caches (what one planner holds besides NLopt).
  std::size_t workspaceBytes() const noexcept;
  double callbackSeconds() const noexcept { return callbackSeconds_; }

 private:
  void evaluate(const double* x);  // fills the caches for x (skipped if x is cached)
  // grad_row(s) += G · ∂z_k/∂x for a block G of `rows` rows × 6, rows at stride nVar_.
  void scatter(int k, const double* G, int rows, double* grad) const noexcept;
  bool inRange(const PlannerState& state, const PlannerTask& task) const noexcept;
  // The pieces of configure(), in order.
  void layoutModes(const PlannerState& state, const PlannerTask& task) noexcept;
  void layoutFrames(const PlannerState& state, const PlannerTask& task) noexcept;
  void layoutKnots(const PlannerState& state, const PlannerTask& task) noexcept;
  void setBounds(const PlannerState& state);
  void setTargets(const PlannerState& state, const PlannerTask& task) noexcept;
  double accelScaleAt(double tau, double singleSupport) const noexcept;

  const Rom* rom_;
  PlannerOptions opt_;
  Theta theta_ = Theta::Zero();

  // capacities
  int maxKnots_, maxIntervals_, maxVar_;
  // layout
  int nModes_ = 0, nKnots_ = 0, nIntervals_ = 0, nVar_ = 0, nEq_ = 0, nIneq_ = 0, footVar_ = 0;
  std::vector<int> modeKnots_, modeFirst_;
  std::vector<double> modeT_, modeDt_, modeYaw_;
  std::vector<Side> modeStance_;
  std::vector<Eigen::Matrix3d> M_;
  std::vector<KnotInfo> knots_;        // nKnots_ + 1 (virtual)
  std::vector<IntervalInfo> intervals_;
  std::vector<int> resetKnots_;        // post-impact knots (modes ≥ 1 and the virtual one)
  std::vector<double> lb_, ub_;
  std::vector<Vector6d> zReg_;
  Vector6d zInit_ = Vector6d::Zero();
  Eigen::Vector2d pDes_ = Eigen::Vector2d::Zero(), vDes_ = Eigen::Vector2d::Zero();
  double predA_ = 0.0, predB_ = 1.0, zDes_ = 0.8;

  // caches
  std::vector<double> xCached_;
  bool cacheValid_ = false;
  std::vector<Vector6d> z_, f_;
  std::vector<Matrix6d> Adyn_;
  std::vector<Vector6d> zc_, fc_;
  std::vector<Matrix6d> Ac_;
  std::vector<Vector6d> dJdz_;
  std::vector<double> scratch_;  // 6 × 6 row-major blocks

  int evaluations_ = 0;
  double callbackSeconds_ = 0.0;
};

ROMRL_DECLARE_INSTANCES(ROMRL_INSTANCES_HYBRID_NLP)

}  // namespace romrl

#include "romrl/planner/hybrid_rom_nlp_impl.hpp"
