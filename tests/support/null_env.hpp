#pragma once
// The least that satisfies romrl::Environment and romrl::ParametricPolicy for a task type:
// for tests of the learning layer whose rollouts come from a formula (an evaluator of the
// test's own), so the environment itself never runs.
#include <Eigen/Core>

#include "romrl/env/environment.hpp"

namespace romrl::testing {

template <class TaskT>
struct NullEnv {
  using Task = TaskT;
  using Observation = Eigen::VectorXd;
  using Action = Eigen::VectorXd;
  const Observation& reset(const Task& t) {
    task_ = t;
    return obs_;
  }
  StepResult step(const Action&) { return {0.0, false, true, true}; }
  const Observation& observation() const { return obs_; }
  const Task& task() const { return task_; }
  bool done() const { return true; }
  double time() const { return 0.0; }

 private:
  Task task_{};
  Observation obs_ = Eigen::VectorXd::Zero(1);
};

// θ of `dimension` entries, held and handed back; the action is a constant.
template <class TaskT, int dimension = 3>
struct NullPolicy {
  const Eigen::VectorXd& act(const Eigen::VectorXd&, const TaskT&) { return action_; }
  void reset() {}
  int parameterCount() const { return static_cast<int>(theta_.size()); }
  void setParameters(const Eigen::VectorXd& t) { theta_ = t; }
  const Eigen::VectorXd& parameters() const { return theta_; }

 private:
  Eigen::VectorXd theta_ = Eigen::VectorXd::Zero(dimension), action_ = Eigen::VectorXd::Zero(1);
};

}  // namespace romrl::testing
