#pragma once
// MpiEvaluator: one generation's rollouts spread over MPI ranks × threads, with results
// bit-identical to ThreadedEvaluator's for the same rollout function (each job's result
// lands in its own slot; only `seconds` differs). Part of the optional target romrl::mpi.
//
// Roles. Rank 0 runs the optimizer (the caller's code) and calls evaluate() once per
// generation; its own `workers` threads take jobs too. Every other rank calls serve(),
// which runs jobs handed to it until rank 0 calls shutdown() (its destructor does too):
//
//   MpiSession mpi(argc, argv);              // MPI_Init_thread(FUNNELED) … MPI_Finalize
//   MpiEvaluator eval(workers, rollout);     // collective: every rank constructs one
//   if (eval.rank() == 0) { train(eval); eval.shutdown(); } else { eval.serve(); }
//
// Every rank must build the same rollout function (same environments, same settings), and
// the function must be deterministic in (θ, task) for any worker id and history.
//
// Message protocol (point to point on a private duplicate of the communicator; nodes are
// assumed to share the binary's data layout, which the constructor checks):
//   construction   all ranks: Iallgather of {workers, sizeof(RolloutResult), TaskWire<Task>::kBytes,
//                  a double's bit pattern}; rank 0 refuses mismatched ranks (it shuts them down).
//   Generation     0 → r, tag kTagGeneration: int32 n, λ, m; n·λ doubles θ (column-major);
//                  m tasks, TaskWire<Task>'s bytes each (a WalkingTask: its 6 doubles in
//                  declaration order). Sent to every rank
//                  r ≥ 1 at the start of evaluate().
//   Job            0 → r, tag kTagJob: int32 job index j (candidate j / m, task j % m). Rank 0
//                  keeps at most `workers_r` jobs in flight per rank r; the first ones go out
//                  before rank 0's own threads start, so every rank gets work, and each result
//                  that comes back frees a slot for the next unclaimed job: dynamic scheduling
//                  over one shared job counter, whoever is free takes the next job.
//   Result         r → 0, tag kTagResult: int32 job, status (0 ok, 1 f threw), outcome, steps, viable;
//                  doubles ret, simulated, cost, seconds; then, when status = 1, the exception's
//                  what() as bytes. A throwing f costs that job only: the rank goes on serving,
//                  and rank 0 throws after the whole generation (lowest failing job first).
//   End            0 → r, tag kTagEnd, empty: the generation is over (all results are in).
//   Shutdown       0 → r, tag kTagShutdown, empty: serve() returns.
// MPI keeps messages between two ranks in order, so a rank reads Generation, Jobs, End in
// sequence with any-tag receives from rank 0.
//
// Waiting. OpenMPI's blocking calls busy-poll, which on a machine with fewer cores than
// threads (ranks × workers + the main threads) would take a core from the rollout workers.
// So the main thread never blocks in MPI: it polls with MPI_Iprobe / MPI_Test and between
// polls sleeps on the worker pool's condition variable (woken at once by a finished local
// job) for 10 µs growing to 1 ms while nothing happens. That costs < 1 % of a core and adds
// ≤ ~1 ms per message, nothing next to rollouts of seconds. A dedicated receiving thread
// would need MPI_THREAD_MULTIPLE and would still spin inside MPI's blocking receive.
#include <mpi.h>

#include <climits>
#include <exception>
#include <list>
#include <memory>
#include <string>
#include <vector>

#include "romrl/learn/mpi/mpi_session.hpp"
#include "romrl/learn/mpi/task_wire.hpp"
#include "romrl/learn/rollout_evaluator.hpp"

namespace romrl::learn {

namespace detail {
struct RemoteError;  // mpi_evaluator_impl.hpp

// Exponential backoff for the polling waits: 10 µs doubling up to 1 ms.
class PollBackoff {
 public:
  void reset() noexcept { us_ = 0; }
  std::chrono::microseconds next() noexcept {
    us_ = us_ == 0 ? 10 : std::min(us_ * 2, 1000);
    return std::chrono::microseconds(us_);
  }

 private:
  int us_ = 0;
};

// Non-blocking sends whose buffers live until MPI is done with them.
class MpiSendQueue {
 public:
  void post(MPI_Comm comm, int dest, int tag, std::shared_ptr<const std::vector<char>> data);
  void poll();   // drops completed sends
  void drain();  // waits (polling) until all are done
  bool empty() const noexcept { return pending_.empty(); }

 private:
  struct Pending {
    MPI_Request request = MPI_REQUEST_NULL;
    std::shared_ptr<const std::vector<char>> data;
  };
  std::list<Pending> pending_;  // a list: MPI holds the request's address until it completes
};

}  // namespace detail

template <class F>
class MpiEvaluator {
 public:
  using Task = RolloutTaskOf<F>;  // the environment's task type; it travels as TaskWire<Task>
  static_assert(RolloutFunction<F, Task>,
                "MpiEvaluator<F>: F must be callable as RolloutResult f(int worker, const Eigen::VectorXd& theta, "
                "const Task& task)");

  static constexpr int kTagGeneration = 1;
  static constexpr int kTagJob = 2;
  static constexpr int kTagEnd = 3;
  static constexpr int kTagResult = 4;
  static constexpr int kTagShutdown = 5;

  // Collective over comm: every rank constructs one, from the thread that initialized MPI
  // (at least MPI_THREAD_FUNNELED; use MpiSession). workers = rollout threads on this rank
  // (0 = all its cores); ranks may differ.
  MpiEvaluator(int workers, F f, MPI_Comm comm = MPI_COMM_WORLD);
  MpiEvaluator(const MpiEvaluator&) = delete;
  MpiEvaluator& operator=(const MpiEvaluator&) = delete;
  ~MpiEvaluator();  // rank 0: shutdown(); then frees the private communicator

  int rank() const noexcept { return rank_; }
  int size() const noexcept { return size_; }
  int workers() const noexcept { return static_cast<int>(pool_.size()); }  // on this rank
  // As ThreadedEvaluator's: handed on to the rollout function on this rank, read by the Trainer.
  void setStopFlag(const std::atomic<bool>* stop) noexcept {
    stop_ = stop;
    detail::forwardStopFlag(f_, stop);
  }
  const std::atomic<bool>* stopFlag() const noexcept { return stop_; }
  int totalWorkers() const noexcept { return totalWorkers_; }       // over all ranks
  // Rollouts each rank ran in the last generation (rank 0 only; index = rank).
  const std::vector<int>& jobsPerRank() const noexcept { return jobsPerRank_; }

  // Rank 0 only. Same contract as ThreadedEvaluator::evaluate: out[k · m + i] = f(θ_k, task_i)
  // for every candidate k and task i; if any f threw (on any rank), all other jobs still run
  // and the lowest failing job's error is thrown afterwards: the original exception when it
  // was thrown on rank 0, else std::runtime_error naming the job, the rank and what().
  // progress(done, total) runs on the calling thread.
  template <class Progress>
  void evaluate(const Eigen::MatrixXd& thetas, const std::vector<Task>& tasks, std::vector<RolloutResult>& out,
                Progress&& progress);
  void evaluate(const Eigen::MatrixXd& thetas, const std::vector<Task>& tasks, std::vector<RolloutResult>& out) {
    evaluate(thetas, tasks, out, detail::NoProgress{});
  }

  // Ranks ≠ 0: serve generations until rank 0 calls shutdown(). An internal failure here
  // (a malformed message, out of memory) aborts the MPI job rather than leave rank 0 waiting.
  void serve();

  // Rank 0: tells every other rank to leave serve(). Idempotent; a no-op on other ranks.
  void shutdown();

 private:
  void requireMainThread(const char* who) const;
  void waitRequest(MPI_Request& request);
  void serveGeneration(const std::vector<char>& message);
  int readGeneration(const std::vector<char>& message);
  bool takeJobs(int jobs, int& received, bool& ended);
  // evaluate()'s steps (rank 0).
  void broadcastGeneration(const Eigen::MatrixXd& thetas, const std::vector<Task>& tasks);
  void sendJob(int rank, int job);
  int receiveResults(std::vector<RolloutResult>& out, int jobs, detail::RemoteError& remoteError);
  void refillRanks(int jobs, bool& exhausted);

  F f_;
  WorkerPool pool_;
  const std::atomic<bool>* stop_ = nullptr;
  MPI_Comm comm_ = MPI_COMM_NULL;
  int rank_ = 0;
  int size_ = 1;
  int totalWorkers_ = 0;
  bool shutDown_ = false;
  std::vector<int> rankWorkers_;  // workers per rank
  std::vector<int> inFlight_;     // rank 0: jobs handed to each rank, result not yet back
  std::vector<int> jobsPerRank_;
  std::vector<Eigen::VectorXd> columns_;
  std::vector<Task> tasks_;                // ranks ≠ 0: the generation's tasks
  std::vector<RolloutResult> results_;     // ranks ≠ 0: this rank's results, by job
  std::vector<WorkerPool::Done> finished_;
  detail::MpiSendQueue sends_;
  detail::PollBackoff backoff_;
};

}  // namespace romrl::learn

#include "romrl/learn/mpi/mpi_evaluator_impl.hpp"
