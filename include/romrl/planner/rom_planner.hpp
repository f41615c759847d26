#pragma once
// RomPlanner<A>: the policy. Solves the hybrid ROM NLP with NLopt's SLSQP using exact
// gradients, warm-started from its previous plan moved into the current frame, under a
// time limit. By default SLSQP sees the condensed NLP (ż0 and the footsteps; the knots
// from the collocation, CondensedRomNlp), and the dense one (HybridRomNlp) when a
// condensed solve fails or SolverSettings::formulation asks for it. plan() never throws:
// every failure gives a defined fallback plan (a LIP rollout with heuristic footsteps)
// and a status saying why.
#include <nlopt.hpp>

#include <Eigen/Core>

#include <memory>
#include <vector>

#include "romrl/core/explicit_instantiation.hpp"
#include "romrl/planner/condensed_rom_nlp.hpp"
#include "romrl/planner/hybrid_rom_nlp.hpp"
#include "romrl/planner/types.hpp"
#include "romrl/rom/reduced_order_model.hpp"

namespace romrl {

template <class A>
class RomPlanner {
 public:
  using Rom = ReducedOrderModel<A>;
  using Theta = typename Rom::Theta;
  static constexpr int kThetaSize = Rom::kParameters;

  explicit RomPlanner(Rom rom = Rom{}, PlannerOptions options = {});
  RomPlanner(const RomPlanner&) = delete;
  RomPlanner& operator=(const RomPlanner&) = delete;

  // Plans from the current ROM state for the task with parameters θ (size kThetaSize).
  // The returned reference stays valid until the next call.
  const Plan& plan(const PlannerState& state, const PlannerTask& task,
                   const Eigen::Ref<const Eigen::VectorXd>& theta) noexcept;

  // The heuristic plan alone (the fallback's LIP rollout and rule-based footsteps, LIP θ0),
  // status Heuristic: a policy without optimization.
  const Plan& heuristicPlan(const PlannerState& state, const PlannerTask& task) noexcept;

  void reset() noexcept { havePrevious_ = false; }
  int thetaSize() const noexcept { return kThetaSize; }
  const Rom& rom() const noexcept { return rom_; }
  const PlannerOptions& options() const noexcept { return opt_; }
  // The NLP as last configured (for inspection and tests), and its condensed form.
  HybridRomNlp<A>& nlp() noexcept { return nlp_; }
  CondensedRomNlp<A>& condensedNlp() noexcept { return cnlp_; }
  const Plan& lastPlan() const noexcept { return plan_; }
  // The variable vector of the last solve (size nlp().numVariables()).
  const std::vector<double>& lastSolution() const noexcept { return *xCurrent_; }

 private:
  struct Solver {
    std::unique_ptr<nlopt::opt> opt;
    std::vector<double> x;
  };
  // Built once per first-mode knot count (the only thing that changes the NLPs' sizes).
  Solver* solverFor(int firstModeKnots);
  Solver* condensedSolverFor(int firstModeKnots);
  // One SLSQP run from x within [lb, ub]; the status, and whether NLopt reported success.
  PlanStatus runSolver(nlopt::opt& o, std::vector<double>& x, const std::vector<double>& lb,
                       const std::vector<double>& ub, double timeLimit, bool& converged) noexcept;
  bool solveCondensed(std::vector<double>& x, PlanStatus& status, bool& converged);
  bool warmGuess(const PlannerState& state, double* x) const noexcept;
  // plan()'s steps. configureFor: θ checked and the NLP set up (false: the fallback is taken).
  bool configureFor(const PlannerState& state, const PlannerTask& task,
                    const Eigen::Ref<const Eigen::VectorXd>& theta) noexcept;
  // From the guess in x: the condensed NLP first (when chosen), else or on its failure the dense one.
  PlanStatus solveFrom(Solver& solver, bool& converged);  // solver.x: the guess, then the solution
  // x becomes the plan if it is finite and feasible; otherwise the fallback, with x's stats.
  void takeOrFallBack(std::vector<double>& x, PlanStatus status, bool converged, const PlannerState& state,
                      const PlannerTask& task) noexcept;
  void fillPlan(const double* x, const PlannerState& state, const PlannerTask& task, bool lipAccelerations) noexcept;
  void fallback(PlanStatus status, const PlannerState& state, const PlannerTask& task) noexcept;
  static PlannerState sanitized(PlannerState s, const PlannerTask& t, const PlannerBounds& b) noexcept;
  static PlannerTask sanitized(PlannerTask t, const PlannerBounds& b) noexcept;

  // SLSQP sees the objective (and its gradient) times SolverSettings::objectiveScale.
  double scaledObjective(double f, double* grad, unsigned n) const noexcept {
    const double scale = opt_.solver.objectiveScale;
    if (grad)
      for (unsigned i = 0; i < n; ++i) grad[i] *= scale;
    return scale * f;
  }
  static double objectiveCallback(unsigned n, const double* x, double* grad, void* data) {
    auto* self = static_cast<RomPlanner*>(data);
    return self->scaledObjective(self->nlp_.objective(x, grad), grad, n);
  }
  static void equalityCallback(unsigned, double* c, unsigned, const double* x, double* grad, void* data) {
    static_cast<RomPlanner*>(data)->nlp_.equalities(c, x, grad);
  }
  static void inequalityCallback(unsigned, double* c, unsigned, const double* x, double* grad, void* data) {
    static_cast<RomPlanner*>(data)->nlp_.inequalities(c, x, grad);
  }
  // A condensed point whose collocation Newton fails stops SLSQP (then the dense retry).
  static double condensedObjectiveCallback(unsigned n, const double* p, double* grad, void* data) {
    auto* self = static_cast<RomPlanner*>(data);
    const double f = self->cnlp_.objective(p, grad);
    if (self->cnlp_.failed()) throw nlopt::forced_stop();
    return self->scaledObjective(f, grad, n);
  }
  static void condensedInequalityCallback(unsigned, double* c, unsigned, const double* p, double* grad, void* data) {
    auto* self = static_cast<RomPlanner*>(data);
    self->cnlp_.inequalities(c, p, grad);
    if (self->cnlp_.failed()) throw nlopt::forced_stop();
  }

  // Configuration: fixed at construction (a planner with other options is another planner).
  const Rom rom_;
  const PlannerOptions opt_;
  // Workspace: what plan() changes. The NLPs (configured for each plan), their SLSQP solvers
  // (built on first use), the warm start and the plans; allocated here, reused by every plan.
  HybridRomNlp<A> nlp_;
  CondensedRomNlp<A> cnlp_;      // over nlp_'s configuration
  std::vector<Solver> solvers_, condensedSolvers_;  // indexed by the first mode's knot count
  std::vector<double> condensedX_;                  // the condensed solution as dense variables
  std::vector<double> fallbackX_;
  std::vector<double>* xCurrent_ = &fallbackX_;
  Theta theta_ = Theta::Zero();
  Plan plan_, previous_;
  bool havePrevious_ = false;
};

ROMRL_DECLARE_INSTANCES(ROMRL_INSTANCES_ROM_PLANNER)

}  // namespace romrl

#include "romrl/planner/rom_planner_impl.hpp"
