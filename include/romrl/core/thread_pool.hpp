#pragma once
// A small fixed-size thread pool with one primitive: a blocking parallel-for over indices.
// Results are deterministic whatever the thread count as long as the body writes only to
// slots owned by its index (the pool never decides *what* is computed, only *where*).
#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "romrl/core/workers.hpp"

namespace romrl {

class ThreadPool {
 public:
  // threads = total workers including the calling thread; 0 = all cores (availableCores()).
  explicit ThreadPool(std::size_t threads = 1) {
    if (threads == 0) threads = static_cast<std::size_t>(availableCores());
    size_ = threads;
    workers_.reserve(threads - 1);
    for (std::size_t w = 1; w < threads; ++w) workers_.emplace_back([this, w] { workerLoop(w); });
  }

  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  ~ThreadPool() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    for (auto& t : workers_) t.join();
  }

  // Number of workers, the calling thread included. Worker ids are 0 .. size()-1.
  std::size_t size() const noexcept { return size_; }

  // Calls body(index, worker) for every index in [0, count) and returns when all are done.
  // Not reentrant: a body must not call parallelFor on the same pool (std::logic_error).
  // worker < size() identifies the executing thread (0 = the caller) so bodies can use
  // per-worker scratch space. If bodies throw, the exception of the lowest index is
  // rethrown here (deterministic) after all indices have finished.
  template <class Body>
  void parallelFor(std::size_t count, Body&& body) {
    if (count == 0) return;
    if (size_ == 1 || count == 1) {
      for (std::size_t i = 0; i < count; ++i) body(i, std::size_t{0});
      return;
    }
    Job job;
    job.count = count;
    job.run = [&body](std::size_t i, std::size_t w) { body(i, w); };
    {
      std::lock_guard<std::mutex> lock(mutex_);
      // One job at a time: a nested call from a body, or a second caller, would need worker
      // ids the pool cannot give out consistently.
      if (job_ != nullptr) throw std::logic_error("romrl::ThreadPool::parallelFor: nested or concurrent call");
      job_ = &job;
      ++epoch_;
    }
    wake_.notify_all();
    work(job, 0);
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [&] { return job.finished == count && job.attached == 0; });
    job_ = nullptr;
    if (job.error) std::rethrow_exception(job.error);
  }

 private:
  struct Job {
    std::size_t count = 0;
    std::function<void(std::size_t, std::size_t)> run;
    std::atomic<std::size_t> next{0};
    std::size_t finished = 0;     // guarded by mutex_
    std::size_t attached = 0;     // workers currently inside work(); guarded by mutex_
    std::size_t errorIndex = 0;   // guarded by mutex_
    std::exception_ptr error;     // guarded by mutex_
  };

  void work(Job& job, std::size_t worker) {
    std::size_t localDone = 0;
    for (;;) {
      const std::size_t i = job.next.fetch_add(1, std::memory_order_relaxed);
      if (i >= job.count) break;
      try {
        job.run(i, worker);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex_);
        if (!job.error || i < job.errorIndex) {
          job.error = std::current_exception();
          job.errorIndex = i;
        }
      }
      ++localDone;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    job.finished += localDone;
  }

  void workerLoop(std::size_t worker) {
    std::size_t seenEpoch = 0;
    for (;;) {
      Job* job = nullptr;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [&] { return stopping_ || (job_ != nullptr && epoch_ != seenEpoch); });
        if (stopping_) return;
        seenEpoch = epoch_;
        job = job_;
        ++job->attached;
      }
      work(*job, worker);
      {
        std::lock_guard<std::mutex> lock(mutex_);
        --job->attached;
      }
      done_.notify_all();
    }
  }

  std::size_t size_ = 1;
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  Job* job_ = nullptr;
  std::size_t epoch_ = 0;
  bool stopping_ = false;
};

}  // namespace romrl
