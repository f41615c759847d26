#pragma once
// What the optimizer ranks: a generation's rollouts (λ candidates × N shared tasks) made into
// one fitness per candidate.
//
//   mean-return  the paper's: J(θ_k) = Σ_i R_ki / N. A fall cuts a return by ≈ 10 of ≈ 70,
//                while what θ changes on a walked task is ≈ 0.15 (docs/learning.md, "Why the
//                paper's CMA-ES random-walks"): the ranking is decided by which candidate
//                fell on the few marginal tasks.
//   task-ranks   per task, the candidates' returns ranked among themselves and centred to
//                [−½, ½]; the fitness is the mean over the tasks on which at least one
//                candidate walked. Every task weighs the same whatever its scale, a fall is
//                the lowest rank on its task (below every walker) and no more, and a task on
//                which every candidate fell (≈ 18 % of the paper run's rollouts) says nothing.
//                Invariant to any increasing transform of each task's returns.
//   viable-ranks task-ranks with the gait first: per task, a candidate that walked a viable
//                gait (periodic and on task: RolloutResult::viable, GaitJudge) ranks above one
//                that only walked, which ranks above a fall; returns order each tier. The
//                return does not see gait regularity: task-ranks learned models that walk a
//                cell but no longer periodically (docs/learning.md, "Keeping the viable
//                region"). Needs judged rollouts (RolloutWorkers<Env, Pol, GaitJudge>).
//   viable-cost  viable-ranks with the cost beside the return among the viable gaits: each
//                viable candidate's key is its rank by return plus its rank by the periodic
//                stretch's torque cost H (RolloutResult::cost, lower is better) among the
//                task's viable candidates. Near the paper run's mean 97 % of the return's
//                spread across candidates is its tracking terms and a higher return means a
//                costlier gait (docs/learning.md, "Reward against cost"); H is what the
//                cost study measures. The return keeps the task's tracking in the ranking.
//
// Both give utility(k, i), the per-task term that the fitness averages: the selection
// signal (selection_signal.hpp) is measured on it.
#include <Eigen/Core>

#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "romrl/env/episode_outcome.hpp"
#include "romrl/learn/rollout_evaluator.hpp"
#include "romrl/learn/selection_signal.hpp"

namespace romrl::learn {

enum class FitnessKind { MeanReturn, TaskRanks, ViableRanks, ViableCost };

inline const char* toString(FitnessKind k) noexcept {
  switch (k) {
    case FitnessKind::TaskRanks: return "task-ranks";
    case FitnessKind::ViableRanks: return "viable-ranks";
    case FitnessKind::ViableCost: return "viable-cost";
    case FitnessKind::MeanReturn: break;
  }
  return "mean-return";
}
inline std::optional<FitnessKind> parseFitnessKind(std::string_view s) noexcept {
  if (s == "mean-return") return FitnessKind::MeanReturn;
  if (s == "task-ranks") return FitnessKind::TaskRanks;
  if (s == "viable-ranks") return FitnessKind::ViableRanks;
  if (s == "viable-cost") return FitnessKind::ViableCost;
  return std::nullopt;
}

struct GenerationFitness {
  std::vector<double> J;         // mean return per candidate (non-finite returns count 0): the paper's J
  Eigen::MatrixXd utility;       // λ × N: candidate k's term on task i
  std::vector<double> fitness;   // what the optimizer ranks, higher is better (= J for mean-return)
  int scoredTasks = 0;           // tasks that enter the fitness
};

// Below any return an episode can earn (a step earns at most a few units): a fall's rank key.
inline constexpr double kFallOffset = -1e12;
// Below any return, above any fall: viable-ranks' key of a walk that is not a viable gait.
inline constexpr double kNotViableOffset = -1e6;

// results are candidate-major (results[k·N + i]).
inline GenerationFitness generationFitness(FitnessKind kind, const std::vector<RolloutResult>& results,
                                           std::size_t lambda, std::size_t nTasks) {
  GenerationFitness g;
  const auto L = static_cast<Eigen::Index>(lambda), N = static_cast<Eigen::Index>(nTasks);
  Eigen::MatrixXd R(L, N);
  for (Eigen::Index k = 0; k < L; ++k)
    for (Eigen::Index i = 0; i < N; ++i) {
      const double r = results[static_cast<std::size_t>(k * N + i)].ret;
      R(k, i) = std::isfinite(r) ? r : 0.0;
    }
  // Summed in task order, as every run so far did (Eigen's reductions may reorder).
  g.J.assign(lambda, 0.0);
  for (Eigen::Index k = 0; k < L; ++k) {
    double sum = 0.0;
    for (Eigen::Index i = 0; i < N; ++i) sum += R(k, i);
    g.J[static_cast<std::size_t>(k)] = N ? sum / static_cast<double>(N) : 0.0;
  }
  if (kind == FitnessKind::MeanReturn) {
    g.utility = R;
    g.fitness = g.J;
    g.scoredTasks = static_cast<int>(N);
    return g;
  }
  // task-ranks, viable-ranks and viable-cost
  const bool byGait = kind == FitnessKind::ViableRanks || kind == FitnessKind::ViableCost;
  const bool byCost = kind == FitnessKind::ViableCost;
  if (byGait)
    for (const RolloutResult& r : results) {
      if (r.outcome == EpisodeOutcome::Success && r.viable < 0)
        throw std::invalid_argument(std::string("generationFitness: ") + toString(kind) +
                                    " needs rollouts judged for their gait (RolloutWorkers<Env, Pol, GaitJudge>)");
      if (byCost && r.outcome == EpisodeOutcome::Success && r.viable == 1 && !std::isfinite(r.cost))
        throw std::invalid_argument(
            "generationFitness: viable-cost needs the torque cost of every viable gait (a Judge with cost(): GaitJudge)");
    }
  g.utility = Eigen::MatrixXd::Zero(L, N);
  g.fitness.assign(lambda, 0.0);
  std::vector<double> col(lambda), viableRet, viableCost;
  std::vector<Eigen::Index> viable;
  for (Eigen::Index i = 0; i < N; ++i) {
    bool anyWalked = false;
    for (Eigen::Index k = 0; k < L; ++k) {
      const RolloutResult& r = results[static_cast<std::size_t>(k * N + i)];
      anyWalked = anyWalked || r.outcome == EpisodeOutcome::Success;
      // Walkers by return above every fall; falls by return (how long they lasted) below;
      // a failed simulation (non-finite return) last.
      const double fallen = r.outcome != EpisodeOutcome::Success ? kFallOffset
                            : byGait && r.viable == 0     ? kNotViableOffset
                                                          : 0.0;
      col[static_cast<std::size_t>(k)] = std::isfinite(r.ret) ? r.ret + fallen : -std::numeric_limits<double>::infinity();
    }
    if (!anyWalked) continue;  // the column stays 0: no candidate differs there
    if (byCost) {
      // The viable candidates' keys: rank by return + rank by −H among them (≥ 0, above any walk).
      viable.clear(), viableRet.clear(), viableCost.clear();
      for (Eigen::Index k = 0; k < L; ++k) {
        const RolloutResult& r = results[static_cast<std::size_t>(k * N + i)];
        if (r.outcome != EpisodeOutcome::Success || r.viable != 1) continue;
        viable.push_back(k), viableRet.push_back(R(k, i)), viableCost.push_back(-r.cost);
      }
      const std::vector<double> byRet = averageRanks(viableRet), byH = averageRanks(viableCost);
      for (std::size_t v = 0; v < viable.size(); ++v) col[static_cast<std::size_t>(viable[v])] = byRet[v] + byH[v];
    }
    const std::vector<double> rank = averageRanks(col);
    const double scale = lambda > 1 ? 1.0 / static_cast<double>(lambda - 1) : 0.0;
    for (Eigen::Index k = 0; k < L; ++k) g.utility(k, i) = rank[static_cast<std::size_t>(k)] * scale - 0.5;
    ++g.scoredTasks;
  }
  if (g.scoredTasks == 0) {
    g.fitness = g.J;  // every candidate fell everywhere: how long each survived is all there is
    return g;
  }
  for (Eigen::Index k = 0; k < L; ++k) {
    double sum = 0.0;
    for (Eigen::Index i = 0; i < N; ++i) sum += g.utility(k, i);
    g.fitness[static_cast<std::size_t>(k)] = sum / static_cast<double>(g.scoredTasks);
  }
  return g;
}

}  // namespace romrl::learn
