#pragma once
// Parallel evaluation of one generation's rollouts: every candidate θ (a column of an n × λ
// matrix) on every task, job j = candidate · nTasks + task. ThreadedEvaluator runs them on
// the threads of one process; MpiEvaluator (romrl/learn/mpi/mpi_evaluator.hpp) spreads them
// over ranks × threads. Both write each job's result into its own slot, so the output is
// bit-identical for any number of workers as long as the rollout function is deterministic
// for a given (θ, task), whatever worker runs it and whatever that worker ran before.
#include <Eigen/Core>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <climits>
#include <concepts>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <limits>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

#include "romrl/core/timer.hpp"
#include "romrl/core/worker_pool.hpp"
#include "romrl/core/workers.hpp"
#include "romrl/env/episode_outcome.hpp"

namespace romrl::learn {

struct RolloutJob {
  int candidate = 0;
  int task = 0;
};

struct RolloutResult {
  double ret = 0.0;        // episode return
  EpisodeOutcome outcome = EpisodeOutcome::Success;  // how the episode ended
  int steps = 0;           // scored policy steps
  double simulated = 0.0;  // s of simulated time
  double seconds = 0.0;    // wall time of the rollout, set by the evaluator (the only non-deterministic field)
  int viable = -1;         // 1: a viable gait (periodic, on task), 0: not, −1: not judged (RolloutWorkers' Judge)
  // The torque cost H of a viable gait's periodic stretch, N²m² per second (Σ uᵀu dt / duration,
  // the cost study's measure), from a Judge with cost(); NaN otherwise.
  double cost = std::numeric_limits<double>::quiet_NaN();
};

// Job j ↔ (candidate, task) for nTasks tasks per candidate.
constexpr RolloutJob rolloutJob(int job, int nTasks) noexcept { return {job / nTasks, job % nTasks}; }
constexpr int rolloutJobIndex(RolloutJob j, int nTasks) noexcept { return j.candidate * nTasks + j.task; }

// RolloutResult f(int worker, const Eigen::VectorXd& theta, const Task& task), for the
// environment's task type (a walk's is WalkingTask). worker ∈ [0, workers()) names the
// calling thread, so f can keep one environment and one policy per worker; calls with
// different worker ids run concurrently.
template <class F, class Task>
concept RolloutFunction = std::invocable<F&, int, const Eigen::VectorXd&, const Task&> &&
    std::convertible_to<std::invoke_result_t<F&, int, const Eigen::VectorXd&, const Task&>, RolloutResult>;

namespace detail {
template <class M>
struct RolloutCallTask {};  // the task parameter of a rollout function's call operator
#define ROMRL_ROLLOUT_CALL_TASK(QUALIFIERS)                \
  template <class C, class R, class A0, class A1, class A2> \
  struct RolloutCallTask<R (C::*)(A0, A1, A2) QUALIFIERS> { \
    using type = std::remove_cvref_t<A2>;                   \
  };
ROMRL_ROLLOUT_CALL_TASK()
ROMRL_ROLLOUT_CALL_TASK(const)
ROMRL_ROLLOUT_CALL_TASK(noexcept)
ROMRL_ROLLOUT_CALL_TASK(const noexcept)
#undef ROMRL_ROLLOUT_CALL_TASK

template <class F>
struct RolloutTask : RolloutCallTask<decltype(&F::operator())> {};  // a lambda or functor with one call operator
template <class F>
  requires requires { typename F::Task; }
struct RolloutTask<F> {  // a rollout function that names its task type (RolloutWorkers)
  using type = typename F::Task;
};
template <class F>
struct RolloutTask<std::reference_wrapper<F>> : RolloutTask<F> {};
template <class R, class A0, class A1, class A2>
struct RolloutTask<R (*)(A0, A1, A2)> {
  using type = std::remove_cvref_t<A2>;
};
}  // namespace detail

// The task type a rollout function takes: F::Task when it names one (RolloutWorkers: its
// environment's), else the third parameter of its call operator.
template <class F>
using RolloutTaskOf = typename detail::RolloutTask<std::remove_cvref_t<F>>::type;

// e.evaluate(thetas, tasks, out[, progress]) fills out[k · tasks.size() + i] for every
// candidate k (column of thetas) and task i and returns when all are done. progress(done,
// total) is called on the calling thread after results come in (done rises to total).
template <class E, class Task>
concept RolloutEvaluator = requires(E& e, const Eigen::MatrixXd& thetas, const std::vector<Task>& tasks,
                                    std::vector<RolloutResult>& out) {
  e.evaluate(thetas, tasks, out);
  e.evaluate(thetas, tasks, out, [](std::size_t, std::size_t) {});
  { e.workers() } -> std::convertible_to<int>;
};

namespace detail {

// Checks a generation's shape and returns the number of jobs.
template <class Task>
int rolloutJobCount(const Eigen::MatrixXd& thetas, const std::vector<Task>& tasks, const char* who) {
  const long long jobs = static_cast<long long>(thetas.cols()) * static_cast<long long>(tasks.size());
  if (jobs > INT_MAX) throw std::invalid_argument(std::string(who) + ": too many rollouts in one generation (" + std::to_string(jobs) + ")");
  if (thetas.cols() > 0 && thetas.rows() == 0) throw std::invalid_argument(std::string(who) + ": thetas has candidates but no rows");
  return static_cast<int>(jobs);
}

// Runs f on one job and times it; the result lands in its own slot.
template <class F, class Task>
void runRollout(F& f, int worker, const Eigen::VectorXd& theta, const Task& task, RolloutResult& slot) {
  const Stopwatch watch;
  RolloutResult r = f(worker, theta, task);
  r.seconds = watch.seconds();
  slot = r;
}

// Copies the candidates out of the matrix once per generation, so f gets a contiguous
// Eigen::VectorXd without a copy per job.
inline void splitColumns(const Eigen::MatrixXd& thetas, std::vector<Eigen::VectorXd>& columns) {
  columns.resize(static_cast<std::size_t>(thetas.cols()));
  for (Eigen::Index k = 0; k < thetas.cols(); ++k) columns[static_cast<std::size_t>(k)] = thetas.col(k);
}

// Calls progress unless an earlier call threw; the first exception is kept for the end of
// the generation, so a failing progress bar never leaves jobs (or other ranks) behind.
template <class Progress>
void reportProgress(Progress& progress, std::exception_ptr& error, std::size_t done, std::size_t total) {
  if (error) return;
  try {
    progress(done, total);
  } catch (...) {
    error = std::current_exception();
  }
}

struct NoProgress {
  void operator()(std::size_t, std::size_t) const noexcept {}
};

// The rollout function behind a std::reference_wrapper (std::ref(workers)), or itself.
template <class F>
auto& unwrapRollout(F& f) noexcept {
  if constexpr (requires { typename F::type; f.get(); }) return f.get();
  else return f;
}

// A rollout function with one environment per worker (RolloutWorkers: size()).
template <class F>
concept SizedRollout = requires(F& f) { { unwrapRollout(f).size() } -> std::convertible_to<int>; };

// An evaluator's threads call f with worker ids [0, threads): a rollout function that
// keeps one environment per worker must have as many (checked once, at construction).
template <class F>
void checkWorkerCount(F& f, int threads, const char* who) {
  if constexpr (SizedRollout<F>) {
    const int have = static_cast<int>(unwrapRollout(f).size());
    if (threads > have)
      throw std::invalid_argument(std::string(who) + ": " + std::to_string(threads) +
                                  " rollout threads, but the rollout function has " + std::to_string(have) +
                                  " workers (one environment each); construct the evaluator from it (ThreadedEvaluator(f))");
  }
}

// Hands the stop flag on to a rollout function that takes one (RolloutWorkers: the running
// episodes end at their next decision).
template <class F>
void forwardStopFlag(F& f, const std::atomic<bool>* stop) noexcept {
  if constexpr (requires { unwrapRollout(f).setStopFlag(stop); }) unwrapRollout(f).setStopFlag(stop);
}

}  // namespace detail

// All rollouts of a generation on `workers` threads of this process.
template <class F>
class ThreadedEvaluator {
 public:
  using Task = RolloutTaskOf<F>;  // the environment's task type
  static_assert(RolloutFunction<F, Task>,
                "ThreadedEvaluator<F>: F must be callable as RolloutResult f(int worker, const Eigen::VectorXd& theta, "
                "const Task& task)");

  // workers = threads that run rollouts (0 = all cores); the calling thread only waits. A
  // rollout function with one environment per worker (RolloutWorkers) must have at least
  // as many (std::invalid_argument otherwise).
  explicit ThreadedEvaluator(int workers, F f)
      : f_(std::move(f)), pool_(static_cast<std::size_t>(resolveWorkers(workers, "romrl::learn::ThreadedEvaluator"))) {
    detail::checkWorkerCount(f_, this->workers(), "romrl::learn::ThreadedEvaluator");
  }
  // One thread per worker of the rollout function: ThreadedEvaluator(std::ref(workers)).
  explicit ThreadedEvaluator(F f)
    requires detail::SizedRollout<F>
      : f_(std::move(f)), pool_(static_cast<std::size_t>(detail::unwrapRollout(f_).size())) {}

  int workers() const noexcept { return static_cast<int>(pool_.size()); }

  // The one place a run's stop flag is wired: handed on to the rollout function (its running
  // episodes end at their next decision), and read by the Trainer that runs this evaluator.
  void setStopFlag(const std::atomic<bool>* stop) noexcept {
    stop_ = stop;
    detail::forwardStopFlag(f_, stop);
  }
  const std::atomic<bool>* stopFlag() const noexcept { return stop_; }

  // Fills out (resized to thetas.cols() · tasks.size()) with out[k · tasks.size() + i] =
  // f(worker, θ_k, task_i). If f throws, every other job still runs, then the exception of
  // the lowest failing job is rethrown (deterministic). progress(done, total) runs on the
  // calling thread; an exception from it is rethrown after the generation.
  template <class Progress>
  void evaluate(const Eigen::MatrixXd& thetas, const std::vector<Task>& tasks, std::vector<RolloutResult>& out,
                Progress&& progress) {
    const int jobs = detail::rolloutJobCount(thetas, tasks, "romrl::learn::ThreadedEvaluator::evaluate");
    out.assign(static_cast<std::size_t>(jobs), RolloutResult{});
    if (jobs == 0) return;
    detail::splitColumns(thetas, columns_);
    const int nTasks = static_cast<int>(tasks.size());
    auto run = [&](int job, int worker) {
      const RolloutJob j = rolloutJob(job, nTasks);
      detail::runRollout(f_, worker, columns_[static_cast<std::size_t>(j.candidate)],
                         tasks[static_cast<std::size_t>(j.task)], out[static_cast<std::size_t>(job)]);
    };
    pool_.start(run, jobs);
    int done = 0;
    int errorJob = INT_MAX;
    std::exception_ptr error, progressError;
    while (done < jobs) {
      pool_.collect(finished_, std::chrono::hours(1));
      for (const auto& d : finished_) {
        if (d.error && d.job < errorJob) {
          errorJob = d.job;
          error = d.error;
        }
      }
      if (finished_.empty()) continue;
      done += static_cast<int>(finished_.size());
      detail::reportProgress(progress, progressError, static_cast<std::size_t>(done), static_cast<std::size_t>(jobs));
    }
    pool_.finish();
    if (error) std::rethrow_exception(error);
    if (progressError) std::rethrow_exception(progressError);
  }

  void evaluate(const Eigen::MatrixXd& thetas, const std::vector<Task>& tasks, std::vector<RolloutResult>& out) {
    evaluate(thetas, tasks, out, detail::NoProgress{});
  }

 private:
  F f_;
  WorkerPool pool_;
  const std::atomic<bool>* stop_ = nullptr;
  std::vector<Eigen::VectorXd> columns_;
  std::vector<WorkerPool::Done> finished_;
};

}  // namespace romrl::learn
