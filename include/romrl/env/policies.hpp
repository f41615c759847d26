#pragma once
// Policies for the walking environment. The paper's policy is the ROM planner with θ:
// RomPolicy<A> owns a RomPlanner<A> and its θ; PlannerPolicy<P> lends θ to a planner the
// caller owns (the closed-loop driver uses it). HeuristicLipPolicy is a policy that is
// not an optimizer: LIP footsteps by rule, no NLP.
//
// Each plans for the observation's planner task (observation.plannerTask), which the
// environment made from the walking task it was reset with (plannerTaskFor); the task
// argument of act() is that walking task, for a policy that wants it.
#include <Eigen/Core>

#include <stdexcept>
#include <string>

#include "romrl/env/observation.hpp"
#include "romrl/env/walk_options.hpp"
#include "romrl/env/walking_task.hpp"
#include "romrl/planner/rom_planner.hpp"
#include "romrl/planner/types.hpp"
#include "romrl/rom/reduced_order_model.hpp"

namespace romrl {

// Any romrl::Planner with θ, as a policy: act() plans from the observation's planner input.
template <class P>
class PlannerPolicy {
  static_assert(romrl::Planner<P>, "PlannerPolicy<P>: P must satisfy romrl::Planner (plan(state, task, θ), thetaSize(), reset())");

 public:
  PlannerPolicy(P& planner, Eigen::VectorXd theta) : planner_(&planner), theta_(std::move(theta)) {}
  const Plan& act(const WalkingObservation& obs, const WalkingTask&) { return planner_->plan(obs.planner, obs.plannerTask, theta_); }
  void reset() { planner_->reset(); }
  int parameterCount() const { return planner_->thetaSize(); }
  // θ of the wrong size is refused here (the planner would plan a fallback from it).
  void setParameters(const Eigen::VectorXd& theta) {
    if (theta.size() != parameterCount())
      throw std::invalid_argument("PlannerPolicy: θ has " + std::to_string(theta.size()) + " entries, the planner needs " +
                                  std::to_string(parameterCount()));
    theta_ = theta;
  }
  const Eigen::VectorXd& parameters() const { return theta_; }
  P& planner() { return *planner_; }

 private:
  P* planner_;
  Eigen::VectorXd theta_;
};

// The paper's policy: the hybrid ROM planner of approximator A with parameters θ
// (initially the LIP, θ0), planner options for closed-loop walking by default.
template <class A>
class RomPolicy {
 public:
  using Approximator = A;
  using Rom = ReducedOrderModel<A>;
  static constexpr int kParameters = Rom::kParameters;

  explicit RomPolicy(PlannerOptions options = walkingPlannerOptions(), Rom rom = Rom{})
      : planner_(std::move(rom), std::move(options)), theta_(Rom::lipTheta()) {}
  const Plan& act(const WalkingObservation& obs, const WalkingTask&) { return planner_.plan(obs.planner, obs.plannerTask, theta_); }
  void reset() noexcept { planner_.reset(); }
  int parameterCount() const noexcept { return kParameters; }
  void setParameters(const Eigen::VectorXd& theta) {
    if (theta.size() != kParameters)
      throw std::invalid_argument("RomPolicy: θ has " + std::to_string(theta.size()) + " entries, the ROM needs " +
                                  std::to_string(kParameters));
    theta_ = theta;
  }
  const Eigen::VectorXd& parameters() const noexcept { return theta_; }
  RomPlanner<A>& planner() noexcept { return planner_; }

 private:
  RomPlanner<A> planner_;
  Eigen::VectorXd theta_;
};

// LIP footsteps by rule (no optimization): the planner's heuristic plan — a LIP rollout
// of the current mode and footsteps placed for the task's stride and the lateral offset.
// A baseline, and proof that a policy need not be a planner.
template <class A = LipMonomial2>
class HeuristicLipPolicy {
 public:
  explicit HeuristicLipPolicy(PlannerOptions options = walkingPlannerOptions())
      : planner_(ReducedOrderModel<A>{}, std::move(options)) {}
  const Plan& act(const WalkingObservation& obs, const WalkingTask&) {
    return planner_.heuristicPlan(obs.planner, obs.plannerTask);
  }
  void reset() noexcept { planner_.reset(); }

 private:
  RomPlanner<A> planner_;
};

}  // namespace romrl
