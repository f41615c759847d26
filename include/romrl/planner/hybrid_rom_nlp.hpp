#pragma once
// The hybrid ROM trajectory optimisation as a dense NLP with exact gradients.
//
// Modes i = 0 … n_step−1 (one stance each, written "as left stance"); mode 0 starts at the
// current phase and keeps K0 = K − ⌊(K−1)·phase⌋ knots, later modes K knots. Timesteps are
// constants. What is fixed or linear in the variables is eliminated:
//   - knot 0 is the initial state [x0, y0, z_des, ẋ0, ẏ0, ż0] with only ż0 free
//     (ż0 = −ε, the reference's slack, costs w·ż0²);
//   - the first knot of every later mode is the touchdown reset of the previous mode's
//     last knot and footstep p: [y⁺; ẏ⁺] = [M(y⁻ − (p, 0)); M ẏ⁻], M = S_{i+1}·Rz(−Δψ_i)·S_i
//     (the mirror S and the heading change Δψ = turning_rate·T_i; with Δψ = 0 this is the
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
  int mode = 0;   // mode it belongs to (the virtual knot: n_modes)
  double tau = 0.0;    // time since the touchdown that started its mode
  double scale = 1.0;  // factor on ẍ, ÿ (double support)
};

struct IntervalInfo {
  int k0 = 0, k1 = 0;
  double h = 0.0;
  double scale_mid = 1.0;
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

  int numVariables() const noexcept { return n_var_; }
  int numEqualities() const noexcept { return n_eq_; }
  int numInequalities() const noexcept { return n_ineq_; }
  int numKnots() const noexcept { return n_knots_; }  // without the virtual knot
  int numModes() const noexcept { return n_modes_; }
  int modeKnots(int i) const noexcept { return mode_knots_[i]; }
  int modeFirstKnot(int i) const noexcept { return mode_first_[i]; }
  double modeDuration(int i) const noexcept { return mode_T_[i]; }
  double modeDt(int i) const noexcept { return mode_dt_[i]; }
  double modeYaw(int i) const noexcept { return mode_yaw_[i]; }
  Stance modeStance(int i) const noexcept { return mode_stance_[i]; }
  int footVar(int i) const noexcept { return foot_var_ + 2 * i; }
  const KnotInfo& knot(int k) const noexcept { return knots_[k]; }
  int virtualKnot() const noexcept { return n_knots_; }
  const std::vector<double>& lowerBounds() const noexcept { return lb_; }
  const std::vector<double>& upperBounds() const noexcept { return ub_; }
  const Eigen::Matrix3d& resetMatrix(int i) const noexcept { return M_[i]; }
  const Vector6d& initialState() const noexcept { return z_init_; }
  const Eigen::Vector2d& desiredPosition() const noexcept { return p_des_; }
  const Eigen::Vector2d& desiredVelocity() const noexcept { return v_des_; }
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

  // A heuristic guess: LIP rollout (z = z_des) from the initial state with footsteps that
  // put each post-impact state on its targets, clamped to the bounds. Also the fallback.
  void heuristicGuess(double* x) const noexcept;

  // Counters (reset by configure).
  int evaluations() const noexcept { return evaluations_; }
  // Bytes of the preallocated layout and caches (what one planner holds besides NLopt).
  std::size_t workspaceBytes() const noexcept;
  double callbackSeconds() const noexcept { return callback_seconds_; }

 private:
  void evaluate(const double* x);  // fills the caches for x (skipped if x is cached)
  void dynamics(const Vector6d& z, double scale, Vector6d& f, Matrix6d* Adyn) const noexcept;
  // grad_row(s) += G · ∂z_k/∂x for a block G of `rows` rows × 6, rows at stride n_var_.
  void scatter(int k, const double* G, int rows, double* grad) const noexcept;
  bool inRange(const PlannerState& state, const PlannerTask& task) const noexcept;

  const Rom* rom_;
  PlannerOptions opt_;
  Theta theta_ = Theta::Zero();

  // capacities
  int max_knots_, max_intervals_, max_var_;
  // layout
  int n_modes_ = 0, n_knots_ = 0, n_intervals_ = 0, n_var_ = 0, n_eq_ = 0, n_ineq_ = 0, foot_var_ = 0;
  std::vector<int> mode_knots_, mode_first_;
  std::vector<double> mode_T_, mode_dt_, mode_yaw_;
  std::vector<Stance> mode_stance_;
  std::vector<Eigen::Matrix3d> M_;
  std::vector<KnotInfo> knots_;        // n_knots_ + 1 (virtual)
  std::vector<IntervalInfo> intervals_;
  std::vector<int> reset_knots_;       // post-impact knots (modes ≥ 1 and the virtual one)
  std::vector<double> lb_, ub_;
  std::vector<Vector6d> z_reg_;
  Vector6d z_init_ = Vector6d::Zero();
  Eigen::Vector2d p_des_ = Eigen::Vector2d::Zero(), v_des_ = Eigen::Vector2d::Zero();
  double pred_a_ = 0.0, pred_b_ = 1.0, z_des_ = 0.8;

  // caches
  std::vector<double> x_cached_;
  bool cache_valid_ = false;
  std::vector<Vector6d> z_, f_;
  std::vector<Matrix6d> Adyn_;
  std::vector<Vector6d> zc_, fc_;
  std::vector<Matrix6d> Ac_;
  std::vector<double> scratch_;  // 6 × 6 row-major blocks

  int evaluations_ = 0;
  double callback_seconds_ = 0.0;
};

ROMRL_EXTERN_TEMPLATE(class HybridRomNlp<LipMonomial2>)

}  // namespace romrl

#include "romrl/planner/hybrid_rom_nlp_impl.hpp"
