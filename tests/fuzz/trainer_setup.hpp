#pragma once
// The trainer the checkpoint fuzz target resumes (and tools/make_seeds writes the seed
// run of): CMA-ES over 3 parameters, population 4, the paper's task grid, validation on
// two fixed tasks every other generation. The environment and the policy are the least
// that satisfies romrl::Environment and romrl::ParametricPolicy: resume() never runs a
// rollout, and the seed run's rollouts come from a formula (SerialEvaluator).
#include <Eigen/Core>

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "romrl/env/environment.hpp"
#include "romrl/learn/curriculum.hpp"
#include "romrl/learn/rollout_evaluator.hpp"
#include "romrl/learn/trainer.hpp"
#include "romrl/optim/cmaes.hpp"
#include "romrl/planner/types.hpp"
#include "../support/null_env.hpp"

namespace romrl::fuzz {

using NullEnv = testing::NullEnv<WalkingTask>;
using NullPolicy = testing::NullPolicy<WalkingTask>;

static_assert(Environment<NullEnv>);
static_assert(ParametricPolicy<NullPolicy, NullEnv>);

using FuzzTrainer = learn::Trainer<optim::CmaEs<>, NullEnv, NullPolicy>;
inline constexpr int kTrainerDimension = 3;

inline FuzzTrainer makeTrainer(const std::string& dir, long generations) {
  optim::CmaEsOptions eo;
  eo.populationSize = 4;
  eo.seed = 3;
  eo.termination = optim::TerminationOptions::none();
  optim::CmaEs<> es(Eigen::VectorXd::Constant(kTrainerDimension, 0.5), 0.1, eo,
                    optim::Box<>::uniform(kTrainerDimension, -2.0, 2.0));
  FuzzTrainer::Settings ts;
  ts.outDir = dir;
  ts.generations = generations;
  ts.seed = 5;
  ts.validationEvery = 2;
  ts.validationTasks = {{0.1, 0.0, 0.0}, {0.2, 0.45, 0.0}};  // stride, turning, incline
  return FuzzTrainer(std::move(es), learn::Curriculum(learn::TaskGrid{}, {}), ts);
}

// Rollouts by formula, one after another: the return falls off with the distance of θ from
// a point that depends on the task; a task succeeds when the return is high enough.
struct SerialEvaluator {
  int workers() const { return 1; }
  template <class Progress>
  void evaluate(const Eigen::MatrixXd& thetas, const std::vector<WalkingTask>& tasks,
                std::vector<learn::RolloutResult>& out, Progress&& progress) {
    out.assign(static_cast<std::size_t>(thetas.cols()) * tasks.size(), learn::RolloutResult{});
    std::size_t j = 0;
    for (Eigen::Index k = 0; k < thetas.cols(); ++k)
      for (const WalkingTask& t : tasks) {
        Eigen::VectorXd target = Eigen::VectorXd::Constant(thetas.rows(), t.strideLength);
        target[0] += t.turningRate;
        learn::RolloutResult& r = out[j++];
        r.ret = 10.0 - (thetas.col(k) - target).squaredNorm();
        r.outcome = r.ret > 9.5 ? learn::EpisodeOutcome::Success : learn::EpisodeOutcome::Fallen;
        r.steps = 10;
        r.simulated = 1.0;
        progress(j, out.size());
      }
  }
  void evaluate(const Eigen::MatrixXd& thetas, const std::vector<WalkingTask>& tasks,
                std::vector<learn::RolloutResult>& out) {
    evaluate(thetas, tasks, out, [](std::size_t, std::size_t) {});
  }
};
static_assert(learn::RolloutEvaluator<SerialEvaluator, WalkingTask>);

}  // namespace romrl::fuzz
