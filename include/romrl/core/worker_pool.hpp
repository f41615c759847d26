#pragma once
// WorkerPool: persistent worker threads, numbered 0 .. size()-1, that run one batch of jobs
// at a time. Two ways in:
//   parallelFor(count, body)        blocking, body(index, worker) for every index (the
//                                   optimizer's driver, the landscapes)
//   start / claim / push / collect / finish
//                                   a batch the caller coordinates while it runs (the
//                                   rollout evaluators: progress, stop, MPI)
// Results are deterministic whatever the thread count as long as a body writes only to
// slots owned by its index (the pool decides where a job runs, never what it computes).
#include <atomic>
#include <chrono>
#include <climits>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "romrl/core/workers.hpp"

namespace romrl {

// Persistent worker threads that run one batch of jobs at a time: the one pool of romrl,
// behind the optimizer's parallel driver, the landscapes and the rollout evaluators. The
// calling thread only coordinates (it never runs a job of a batch), so progress callbacks
// and, with MPI, all communication stay on it while the workers compute. Jobs come either
// from a shared atomic counter over [0, count) (taken in index order by whichever worker is
// free: dynamic scheduling, since rollouts that fall end early) or from a queue the
// coordinator feeds (an MPI rank's share).
class WorkerPool {
 public:
  struct Done {
    int job = 0;
    std::exception_ptr error;  // null when the job succeeded
  };

  // workers threads (0 = availableCores(), resolveWorkers).
  explicit WorkerPool(std::size_t workers = 1) {
    if (workers > static_cast<std::size_t>(INT_MAX)) throw std::invalid_argument("romrl::WorkerPool: too many workers");
    const int n = resolveWorkers(static_cast<int>(workers), "romrl::WorkerPool");
    threads_.reserve(static_cast<std::size_t>(n));
    for (int w = 0; w < n; ++w) threads_.emplace_back([this, w] { workerLoop(w); });
  }
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;
  ~WorkerPool() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    for (auto& t : threads_) t.join();
  }

  // Worker ids are 0 .. size()-1.
  std::size_t size() const noexcept { return threads_.size(); }

  // Calls body(index, worker) for every index in [0, count) and returns when all are done:
  // a batch in counter mode, taken in index order by whichever worker is free. With one
  // worker (or one index) the calling thread runs the bodies itself, as worker 0. If bodies
  // throw, the exception of the lowest index is rethrown here after all indices have
  // finished (deterministic). Not reentrant: a body that calls parallelFor on its own pool,
  // or a second caller during a batch, gets std::logic_error.
  template <class Body>
  void parallelFor(std::size_t count, Body&& body) {
    if (count == 0) return;
    if (count > static_cast<std::size_t>(INT_MAX)) throw std::invalid_argument("romrl::WorkerPool::parallelFor: too many indices");
    if (size() == 1 || count == 1) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (active_) throw std::logic_error("romrl::WorkerPool: a batch is already running");
      }
      for (std::size_t i = 0; i < count; ++i) body(i, std::size_t{0});
      return;
    }
    auto run = [&body](int i, int w) { body(static_cast<std::size_t>(i), static_cast<std::size_t>(w)); };
    start(run, static_cast<int>(count));
    std::size_t collected = 0;
    int errorIndex = -1;
    std::exception_ptr error;
    std::vector<Done> batch;
    while (collected < count) {
      collect(batch, std::chrono::hours(1));
      collected += batch.size();
      for (const Done& d : batch)
        if (d.error && (errorIndex < 0 || d.job < errorIndex)) {
          errorIndex = d.job;
          error = d.error;
        }
    }
    finish();
    if (error) std::rethrow_exception(error);
  }

  // Starts a batch whose jobs are [first, count), handed out in order by claim(); count < 0 =
  // queue mode (jobs come from push()). run(job, worker) must outlive the batch (until finish()).
  template <class Run>
  void start(Run& run, int count, int first = 0) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (active_) throw std::logic_error("romrl::WorkerPool: a batch is already running");
    context_ = &run;
    call_ = [](void* c, int job, int worker) { (*static_cast<Run*>(c))(job, worker); };
    queueMode_ = count < 0;
    count_ = queueMode_ ? 0 : count;
    next_.store(first, std::memory_order_relaxed);
    queue_.clear();
    done_.clear();
    closed_ = false;
    active_ = true;
    ++epoch_;
    wake_.notify_all();
  }

  // Counter mode: the next unclaimed job index (≥ count = none left). A coordinator may
  // claim jobs here too, to hand them to other processes.
  int claim() noexcept { return next_.fetch_add(1, std::memory_order_relaxed); }

  // Queue mode: hands one job to the workers.
  void push(int job) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      queue_.push_back(job);
    }
    wake_.notify_all();  // wake_ is shared with idle workers: notify_one could wake one that is not taking
  }

  // Moves finished jobs into out (cleared first), waiting up to timeout for the first one.
  void collect(std::vector<Done>& out, std::chrono::microseconds timeout) {
    out.clear();
    std::unique_lock<std::mutex> lock(mutex_);
    if (done_.empty()) finished_.wait_for(lock, timeout, [&] { return !done_.empty(); });
    out.swap(done_);
  }

  // Ends the batch: no more jobs are handed out (unclaimed ones are dropped), and it returns
  // once every worker has finished its current job and left. Call it after all jobs of the
  // batch have been collected, or to abandon the batch when the coordinator fails.
  void finish() {
    next_.store(count_, std::memory_order_relaxed);
    std::unique_lock<std::mutex> lock(mutex_);
    queue_.clear();
    closed_ = true;
    active_ = false;
    wake_.notify_all();
    finished_.wait(lock, [&] { return attached_ == 0; });
  }

 private:
  int take() {
    if (!queueMode_) {
      const int j = claim();
      return j < count_ ? j : -1;
    }
    std::unique_lock<std::mutex> lock(mutex_);
    wake_.wait(lock, [&] { return stopping_ || closed_ || !queue_.empty(); });
    if (queue_.empty()) return -1;
    const int j = queue_.front();
    queue_.pop_front();
    return j;
  }

  void workerLoop(int worker) {
    std::size_t seenEpoch = 0;
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [&] { return stopping_ || (active_ && epoch_ != seenEpoch); });
        if (stopping_) return;
        seenEpoch = epoch_;
        ++attached_;
      }
      for (int job; (job = take()) >= 0;) {
        Done d{job, nullptr};
        try {
          call_(context_, job, worker);
        } catch (...) {
          d.error = std::current_exception();
        }
        {
          std::lock_guard<std::mutex> lock(mutex_);
          done_.push_back(std::move(d));
        }
        finished_.notify_all();
      }
      {
        std::lock_guard<std::mutex> lock(mutex_);
        --attached_;
      }
      finished_.notify_all();
    }
  }

  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::condition_variable wake_;      // workers: a batch started, a job was queued, stop
  std::condition_variable finished_;  // coordinator: a job finished, a worker left the batch
  void* context_ = nullptr;
  void (*call_)(void*, int, int) = nullptr;
  bool queueMode_ = false;
  int count_ = 0;
  std::atomic<int> next_{0};
  std::deque<int> queue_;        // guarded by mutex_
  std::vector<Done> done_;       // guarded by mutex_
  bool closed_ = false;          // guarded by mutex_
  bool active_ = false;          // guarded by mutex_
  bool stopping_ = false;        // guarded by mutex_
  int attached_ = 0;             // workers inside the current batch; guarded by mutex_
  std::size_t epoch_ = 0;        // guarded by mutex_
};

}  // namespace romrl
