#pragma once
// A deterministic stand-in for a walking rollout: cheap, but its cost varies strongly from
// job to job (horizons of 200 … 20 200 steps) and some episodes "fall" and end early, as
// real rollouts do.
#include <Eigen/Core>

#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include "romrl/env/walking_task.hpp"  // the walk's task type, which these rollouts take
#include "romrl/learn/rollout_evaluator.hpp"

namespace romrl::learn::testing {


inline RolloutResult syntheticRollout(const Eigen::VectorXd& theta, const WalkingTask& task) {
  const int horizon = 200 + static_cast<int>(std::abs(std::sin(7.0 * theta(0) + 13.0 * task.turningRate)) * 20000.0);
  double x = 0.1 * theta.sum() + task.strideLength;
  RolloutResult r;
  r.outcome = EpisodeOutcome::Success;
  for (r.steps = 0; r.steps < horizon;) {
    x = std::sin(3.7 * x + theta(r.steps % theta.size())) + 0.5 * task.groundIncline;
    r.ret += 1.0 - x * x;
    ++r.steps;
    if (x > 0.9995) {
      r.outcome = EpisodeOutcome::Fallen;
      break;
    }
  }
  r.simulated = 0.05 * r.steps;
  return r;
}

// A generation: candidates that differ per column and generation, tasks that differ per index.
inline Eigen::MatrixXd syntheticThetas(int n, int lambda, int generation) {
  Eigen::MatrixXd thetas(n, lambda);
  for (int k = 0; k < lambda; ++k)
    for (int i = 0; i < n; ++i) thetas(i, k) = std::sin(1.3 * i + 2.9 * k + 0.77 * generation);
  return thetas;
}

inline std::vector<WalkingTask> syntheticTasks(int m, int generation) {
  std::vector<WalkingTask> tasks(static_cast<std::size_t>(m));
  for (int i = 0; i < m; ++i) {
    tasks[static_cast<std::size_t>(i)].strideLength = 0.05 * i - 0.1;
    tasks[static_cast<std::size_t>(i)].turningRate = 0.1 * i + 0.03 * generation;
    tasks[static_cast<std::size_t>(i)].groundIncline = 0.02 * (i % 3) - 0.02;
  }
  return tasks;
}

// Equal in every deterministic field, bit for bit (seconds is wall time).
inline bool sameResult(const RolloutResult& a, const RolloutResult& b) {
  return std::bit_cast<std::uint64_t>(a.ret) == std::bit_cast<std::uint64_t>(b.ret) && a.outcome == b.outcome &&
         a.steps == b.steps && std::bit_cast<std::uint64_t>(a.simulated) == std::bit_cast<std::uint64_t>(b.simulated);
}

}  // namespace romrl::learn::testing
