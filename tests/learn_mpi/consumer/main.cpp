// Builds against the installed romrl::mpi; runs without mpiexec (a singleton MPI process).
#include <cstdio>

#include "romrl/env/walking_task.hpp"  // the task type of this rollout function
#include "romrl/learn/mpi/mpi_evaluator.hpp"

int main(int argc, char** argv) {
  romrl::learn::MpiSession mpi(argc, argv);
  auto f = [](int, const Eigen::VectorXd& theta, const romrl::WalkingTask& task) {
    return romrl::learn::RolloutResult{theta.sum() + task.strideLength, romrl::EpisodeOutcome::Success, 1, 0.0, 0.0};
  };
  romrl::learn::MpiEvaluator eval(1, f);
  static_assert(romrl::learn::RolloutEvaluator<decltype(eval), romrl::WalkingTask>);
  Eigen::MatrixXd thetas = Eigen::MatrixXd::Ones(2, 3);
  std::vector<romrl::WalkingTask> tasks(2);
  tasks[1].strideLength = 0.5;
  std::vector<romrl::learn::RolloutResult> out;
  eval.evaluate(thetas, tasks, out);
  std::printf("romrl::mpi consumer: %zu rollouts on %d rank(s), out[1].ret = %g\n", out.size(), eval.size(), out[1].ret);
  return out.size() == 6 && out[1].ret == 2.5 ? 0 : 1;
}
