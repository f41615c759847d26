#pragma once
// Two θ on the same tasks and the same episodes: what `train` ends with (the learned
// estimate against θ0 on the initial curriculum, DIR/comparison.csv). The rollouts go
// through any RolloutEvaluator, so a comparison runs exactly as training's episodes.
//
//   const ModelComparison c = compareOnTasks(evaluator, theta0, learned, tasks, coordinates);
//   writeComparisonCsv(dir + "/comparison.csv", c);
#include <Eigen/Core>

#include <cstddef>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "romrl/env/task_grid.hpp"
#include "romrl/learn/rollout_evaluator.hpp"

namespace romrl::learn {

struct TaskComparison {
  TaskCoordinates task;
  RolloutResult a, b;  // the first θ's rollout and the second's
  bool bothSucceeded() const noexcept {
    return a.outcome == EpisodeOutcome::Success && b.outcome == EpisodeOutcome::Success;
  }
};

struct ModelComparison {
  std::vector<TaskComparison> tasks;
  double meanA = 0.0, meanB = 0.0;  // mean return over the tasks (a fall's return as it is)
  double change() const noexcept { return meanB - meanA; }
  double relativeChange() const noexcept { return meanA != 0.0 ? (meanB - meanA) / meanA : 0.0; }
};

// Runs a and b on every task (one batch of 2·n rollouts). `coordinates[i]` names tasks[i]
// in the results.
template <class Evaluator, class Task>
ModelComparison compareOnTasks(Evaluator& evaluator, const Eigen::VectorXd& a, const Eigen::VectorXd& b,
                               const std::vector<Task>& tasks, const std::vector<TaskCoordinates>& coordinates) {
  static_assert(RolloutEvaluator<Evaluator, Task>,
                "compareOnTasks: the evaluator must model romrl::learn::RolloutEvaluator for the tasks' type");
  if (a.size() != b.size()) throw std::invalid_argument("compareOnTasks: the two θ differ in length");
  if (coordinates.size() != tasks.size())
    throw std::invalid_argument("compareOnTasks: one coordinate triple per task is needed");
  Eigen::MatrixXd th(a.size(), 2);
  th.col(0) = a;
  th.col(1) = b;
  std::vector<RolloutResult> r(2 * tasks.size());
  evaluator.evaluate(th, tasks, r);
  ModelComparison out;
  const std::size_t n = tasks.size();
  for (std::size_t i = 0; i < n; ++i) {
    out.tasks.push_back({coordinates[i], r[i], r[n + i]});
    out.meanA += r[i].ret;
    out.meanB += r[n + i].ret;
  }
  if (n) {
    out.meanA /= static_cast<double>(n);
    out.meanB /= static_cast<double>(n);
  }
  return out;
}

// stride,turning,incline,return_theta0,outcome_theta0,return_learned,outcome_learned (the
// stream's default precision); false if the file cannot be written.
inline bool writeComparisonCsv(const std::string& path, const ModelComparison& c) {
  std::ofstream csv(path);
  csv << "stride,turning,incline,return_theta0,outcome_theta0,return_learned,outcome_learned\n";
  for (const TaskComparison& t : c.tasks)
    csv << t.task.stride << ',' << t.task.turning << ',' << t.task.incline << ',' << t.a.ret << ','
        << toString(t.a.outcome) << ',' << t.b.ret << ',' << toString(t.b.outcome) << '\n';
  csv.flush();
  return static_cast<bool>(csv);
}

}  // namespace romrl::learn
