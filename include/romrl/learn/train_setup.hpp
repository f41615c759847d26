#pragma once
// What a TrainConfig makes: the curriculum, the optimizer, the trainer's settings and the
// episode length, each in one place, so that `train`, the tests and a user's own program
// compose the same run from the same config.json.
//
//   const TrainConfig cfg = TrainConfig::paper();
//   Trainer<optim::CmaEs<>, Env, Pol> trainer(makeOptimizer(cfg, theta0), Curriculum(TaskGrid{}, curriculumOptions(cfg)),
//                                             trainerSettings(cfg, "runs/paper", taskTemplate, buildId));
#include <Eigen/Core>

#include <string>
#include <utility>

#include "romrl/env/task_grid.hpp"
#include "romrl/learn/curriculum.hpp"
#include "romrl/learn/train_config.hpp"
#include "romrl/learn/trainer.hpp"
#include "romrl/optim/cmaes.hpp"

namespace romrl::learn {

inline CurriculumOptions curriculumOptions(const TrainConfig& c) {
  CurriculumOptions o;
  o.samplingRatio = c.density;
  o.minTasks = c.minTasks;
  o.growthPeriod = c.growEvery;
  return o;
}

// CMA-ES (full, or separable for "sep-cmaes") from θ0 at σ0 in the box [−bound, bound]ⁿ,
// with the config's λ and seed, and a fixed budget (no stop of its own, as the paper's study).
inline optim::CmaEs<> makeOptimizer(const TrainConfig& c, const Eigen::VectorXd& theta0) {
  optim::CmaEsOptions eo;
  eo.populationSize = c.population;
  eo.seed = c.seed;
  eo.normalizeToBox = c.sigmaNormalized;
  eo.separable = c.optimizer == "sep-cmaes";
  eo.termination = optim::TerminationOptions::none();
  const int n = static_cast<int>(theta0.size());
  return optim::CmaEs<>(theta0, c.sigma0, eo, optim::Box<>::uniform(n, -c.bound, c.bound));
}

// The trainer's settings: the run's folder, budget, seed and validation; every task is
// `taskTemplate` at a grid point.
template <GridTaskType Task>
TrainerSettings<Task> trainerSettings(const TrainConfig& c, std::string outDir, Task taskTemplate, std::string buildId) {
  TrainerSettings<Task> s;
  s.outDir = std::move(outDir);
  s.generations = c.generations;
  s.maxRollouts = c.maxRollouts;
  s.seed = c.seed;
  s.taskTemplate = std::move(taskTemplate);
  s.validationEvery = c.validateEvery;
  for (const auto& v : c.validationTasks) s.validationTasks.push_back({v[0], v[1], v[2]});
  s.buildId = std::move(buildId);
  s.fitness = parseFitnessKind(c.fitness).value_or(FitnessKind::MeanReturn);  // checkTrainConfig refuses others
  s.guardEvery = c.guardEvery;
  s.guardShrink = c.guardShrink;
  return s;
}

// An episode's simulated length: the warm-up, then T scored steps of the planner's period.
inline double episodeDuration(const TrainConfig& c, double plannerPeriod) noexcept {
  return c.warmup + c.episodeSteps * plannerPeriod;
}

}  // namespace romrl::learn
