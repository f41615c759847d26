#include <catch2/catch.hpp>

#include <type_traits>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "learn_mpi/synthetic_rollout.hpp"
#include "romrl/learn/evaluator_factory.hpp"
#include "romrl/learn/rollout_evaluator.hpp"

using romrl::WalkingTask;
using romrl::learn::RolloutResult;
using romrl::learn::ThreadedEvaluator;
using namespace romrl::learn::testing;

namespace {

auto synthetic = [](int, const Eigen::VectorXd& theta, const WalkingTask& task) { return syntheticRollout(theta, task); };

static_assert(romrl::learn::RolloutEvaluator<ThreadedEvaluator<decltype(synthetic)>, WalkingTask>,
              "ThreadedEvaluator must model RolloutEvaluator");

}  // namespace

TEST_CASE("the synthetic rollouts differ a lot in length and some fall", "[learn_mpi]") {
  const Eigen::MatrixXd thetas = syntheticThetas(5, 7, 0);
  const auto tasks = syntheticTasks(6, 0);
  int falls = 0, shortest = 1 << 30, longest = 0;
  for (int k = 0; k < thetas.cols(); ++k)
    for (const auto& t : tasks) {
      const RolloutResult r = syntheticRollout(thetas.col(k), t);
      falls += r.outcome == romrl::EpisodeOutcome::Fallen;
      shortest = std::min(shortest, r.steps);
      longest = std::max(longest, r.steps);
    }
  CHECK(falls > 0);
  CHECK(falls < 42);
  CHECK(longest > 10 * shortest);
}

TEST_CASE("results land in their job's slot, bit-identical for 1, 2 and 3 workers", "[learn_mpi]") {
  for (int generation = 0; generation < 2; ++generation) {
    const Eigen::MatrixXd thetas = syntheticThetas(5, 7, generation);
    const auto tasks = syntheticTasks(6, generation);
    std::vector<RolloutResult> reference;
    for (int k = 0; k < thetas.cols(); ++k)
      for (const auto& t : tasks) reference.push_back(syntheticRollout(thetas.col(k), t));

    for (int workers : {1, 2, 3}) {
      std::atomic<int> maxWorker{-1};
      auto f = [&](int worker, const Eigen::VectorXd& theta, const WalkingTask& task) {
        int seen = maxWorker.load();
        while (worker > seen && !maxWorker.compare_exchange_weak(seen, worker)) {
        }
        return syntheticRollout(theta, task);
      };
      ThreadedEvaluator eval(workers, f);
      REQUIRE(eval.workers() == workers);
      std::vector<RolloutResult> out(3);  // stale contents are replaced
      for (int repeat = 0; repeat < 2; ++repeat) {  // the evaluator is reused across generations
        eval.evaluate(thetas, tasks, out);
        REQUIRE(out.size() == reference.size());
        for (std::size_t j = 0; j < out.size(); ++j) {
          INFO("workers " << workers << ", job " << j);
          REQUIRE(sameResult(out[j], reference[j]));
          REQUIRE(out[j].seconds >= 0.0);
        }
      }
      CHECK(maxWorker.load() < workers);
      CHECK(maxWorker.load() >= 0);
    }
  }
}

TEST_CASE("dynamic scheduling: while one worker is stuck in a long job the other does all the rest", "[learn_mpi]") {
  // Job 0 (taken first) only ends once the 19 others are done (or after 20 s). With any static
  // split of the jobs its worker would own some of the others, they would wait for it, and
  // the 20 s would run out.
  constexpr int kJobs = 20;
  std::atomic<int> othersDone{0};
  std::atomic<bool> timedOut{false};
  std::vector<int> workerOf(kJobs, -1);
  auto f = [&](int worker, const Eigen::VectorXd& theta, const WalkingTask& task) {
    const int job = static_cast<int>(theta(0)) * 5 + static_cast<int>(task.strideLength);
    workerOf[static_cast<std::size_t>(job)] = worker;
    if (job == 0) {
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
      while (othersDone.load() < kJobs - 1) {
        if (std::chrono::steady_clock::now() > deadline) {
          timedOut = true;
          break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
    } else {
      ++othersDone;
    }
    return RolloutResult{static_cast<double>(job), romrl::EpisodeOutcome::Success, 1, 0.0, 0.0};
  };
  Eigen::MatrixXd thetas(1, 4);
  thetas << 0, 1, 2, 3;
  std::vector<WalkingTask> tasks(5);
  for (int i = 0; i < 5; ++i) tasks[static_cast<std::size_t>(i)].strideLength = i;

  ThreadedEvaluator eval(2, f);
  std::vector<RolloutResult> out;
  eval.evaluate(thetas, tasks, out);
  REQUIRE_FALSE(timedOut.load());
  const int stuck = workerOf[0];
  REQUIRE((stuck == 0 || stuck == 1));
  for (int j = 1; j < kJobs; ++j) {
    INFO("job " << j);
    CHECK(workerOf[static_cast<std::size_t>(j)] == 1 - stuck);
    CHECK(out[static_cast<std::size_t>(j)].ret == j);
  }
}

TEST_CASE("a throwing rollout: every job still runs, then the lowest failing job's exception is rethrown",
          "[learn_mpi]") {
  const Eigen::MatrixXd thetas = syntheticThetas(3, 4, 0);
  const auto tasks = syntheticTasks(3, 0);  // 12 jobs
  for (int workers : {1, 2, 3}) {
    std::atomic<int> calls{0};
    auto f = [&](int, const Eigen::VectorXd& theta, const WalkingTask& task) {
      ++calls;
      const RolloutResult r = syntheticRollout(theta, task);
      // jobs 7 (candidate 2, task 1) and 3 (candidate 1, task 0) fail; 7 is cheap, 3 may finish later
      if (theta(0) == thetas(0, 2) && task.strideLength == tasks[1].strideLength) throw std::runtime_error("job 7");
      if (theta(0) == thetas(0, 1) && task.strideLength == tasks[0].strideLength) throw std::domain_error("job 3");
      return r;
    };
    ThreadedEvaluator eval(workers, f);
    std::vector<RolloutResult> out;
    INFO("workers " << workers);
    REQUIRE_THROWS_AS(eval.evaluate(thetas, tasks, out), std::domain_error);
    CHECK(calls.load() == 12);
    REQUIRE_THROWS_WITH(eval.evaluate(thetas, tasks, out), "job 3");
    CHECK(calls.load() == 24);
    // The other slots hold their results.
    CHECK(sameResult(out[0], syntheticRollout(thetas.col(0), tasks[0])));
    CHECK(sameResult(out[11], syntheticRollout(thetas.col(3), tasks[2])));
  }
}

TEST_CASE("progress is reported on the calling thread, rising to the total", "[learn_mpi]") {
  const Eigen::MatrixXd thetas = syntheticThetas(4, 5, 1);
  const auto tasks = syntheticTasks(4, 1);  // 20 jobs
  ThreadedEvaluator eval(2, synthetic);
  std::vector<std::size_t> seen;
  bool otherThread = false, wrongTotal = false;
  const auto caller = std::this_thread::get_id();
  std::vector<RolloutResult> out;
  eval.evaluate(thetas, tasks, out, [&](std::size_t done, std::size_t total) {
    otherThread |= std::this_thread::get_id() != caller;
    wrongTotal |= total != 20;
    seen.push_back(done);
  });
  CHECK_FALSE(otherThread);
  CHECK_FALSE(wrongTotal);
  REQUIRE_FALSE(seen.empty());
  CHECK(seen.back() == 20);
  CHECK(std::is_sorted(seen.begin(), seen.end()));
  CHECK(std::adjacent_find(seen.begin(), seen.end()) == seen.end());  // strictly rising

  // A progress callback that throws does not cut the generation short.
  std::atomic<int> calls{0};
  ThreadedEvaluator counting(2, [&](int, const Eigen::VectorXd& theta, const WalkingTask& task) {
    ++calls;
    return syntheticRollout(theta, task);
  });
  REQUIRE_THROWS_WITH(counting.evaluate(thetas, tasks, out,
                                        [](std::size_t, std::size_t) { throw std::runtime_error("progress bar broke"); }),
                      "progress bar broke");
  CHECK(calls.load() == 20);
  CHECK(sameResult(out[19], syntheticRollout(thetas.col(4), tasks[3])));
}

TEST_CASE("bad or empty input has a defined outcome", "[learn_mpi]") {
  CHECK_THROWS_AS(ThreadedEvaluator(-1, synthetic), std::invalid_argument);
  ThreadedEvaluator all(0, synthetic);
  CHECK(all.workers() >= 1);

  std::atomic<int> calls{0};
  ThreadedEvaluator eval(2, [&](int, const Eigen::VectorXd&, const WalkingTask&) {
    ++calls;
    return RolloutResult{};
  });
  std::vector<RolloutResult> out(5);
  eval.evaluate(syntheticThetas(3, 4, 0), {}, out);  // no tasks
  CHECK(out.empty());
  eval.evaluate(Eigen::MatrixXd(3, 0), syntheticTasks(2, 0), out);  // no candidates
  CHECK(out.empty());
  CHECK(calls.load() == 0);
  CHECK_THROWS_AS(eval.evaluate(Eigen::MatrixXd(0, 2), syntheticTasks(2, 0), out), std::invalid_argument);
}

TEST_CASE("ThreadedEvaluator: any environment's task type, taken from the rollout function", "[learn_mpi]") {
  struct GainTask {
    double gain = 1.0;
  };
  auto f = [](int, const Eigen::VectorXd& theta, const GainTask& t) {
    return RolloutResult{t.gain * theta.sum(), romrl::EpisodeOutcome::Success, 1, 0.0, 0.0};
  };
  ThreadedEvaluator eval(2, f);
  STATIC_REQUIRE(std::is_same_v<decltype(eval)::Task, GainTask>);
  STATIC_REQUIRE(romrl::learn::RolloutEvaluator<decltype(eval), GainTask>);
  STATIC_REQUIRE_FALSE(romrl::learn::RolloutEvaluator<decltype(eval), WalkingTask>);
  const Eigen::MatrixXd thetas = Eigen::MatrixXd::Ones(3, 2);
  const std::vector<GainTask> tasks{{1.0}, {2.0}, {-0.5}};
  std::vector<RolloutResult> out;
  eval.evaluate(thetas, tasks, out);
  REQUIRE(out.size() == 6);
  for (int k = 0; k < 2; ++k)
    for (int i = 0; i < 3; ++i) CHECK(out[static_cast<std::size_t>(k * 3 + i)].ret == 3.0 * tasks[static_cast<std::size_t>(i)].gain);
}

TEST_CASE("withEvaluator: threads, one per worker, the stop flag wired once; MPI ranks only with romrl::mpi", "[learn_mpi]") {
  // A rollout function with one "environment" per worker, as RolloutWorkers has.
  struct Sized {
    int n = 3;
    const std::atomic<bool>* stop = nullptr;
    int size() const { return n; }
    void setStopFlag(const std::atomic<bool>* s) { stop = s; }
    RolloutResult operator()(int, const Eigen::VectorXd& theta, const WalkingTask& task) const {
      return syntheticRollout(theta, task);
    }
  } rollout;
  std::atomic<bool> stop{false};
  const Eigen::MatrixXd thetas = syntheticThetas(5, 4, 1);
  const auto tasks = syntheticTasks(3, 1);
  std::vector<RolloutResult> out;
  const int rc = romrl::learn::withEvaluator(romrl::learn::Parallelism::Threads, std::ref(rollout), &stop,
                                             [&](auto& evaluator) {
                                               CHECK(evaluator.workers() == 3);
                                               CHECK(evaluator.stopFlag() == &stop);
                                               evaluator.evaluate(thetas, tasks, out);
                                               return 7;
                                             });
  CHECK(rc == 7);  // the body's result
  CHECK(rollout.stop == &stop);  // handed on to the rollout function
  REQUIRE(out.size() == 12);
  for (int k = 0; k < 4; ++k)
    for (int i = 0; i < 3; ++i)
      CHECK(out[static_cast<std::size_t>(k * 3 + i)].ret == syntheticRollout(thetas.col(k), tasks[static_cast<std::size_t>(i)]).ret);
  // This test is built without romrl::mpi.
  STATIC_REQUIRE_FALSE(romrl::learn::mpiAvailable());
  CHECK_THROWS_AS(romrl::learn::withEvaluator(romrl::learn::Parallelism::MpiRanks, std::ref(rollout), &stop,
                                              [](auto&) { return 0; }),
                  std::invalid_argument);
}
