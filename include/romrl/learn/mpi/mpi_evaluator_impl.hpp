#pragma once
// Implementation of MpiEvaluator (included by mpi_evaluator.hpp); the protocol is described there.
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <type_traits>

#include "romrl/learn/mpi/mpi_evaluator.hpp"

namespace romrl::learn {

namespace detail {

inline void mpiCheck(int code, const char* what) {
  if (code == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(code, text, &length);
  throw std::runtime_error(std::string("romrl::learn::MpiEvaluator: ") + what + ": " + std::string(text, static_cast<std::size_t>(length)));
}

class ByteWriter {
 public:
  template <class T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    putBytes(reinterpret_cast<const char*>(&value), sizeof(T));
  }
  void putBytes(const char* p, std::size_t n) {
    if (n == 0) return;
    bytes.insert(bytes.end(), p, p + n);  // (resize + memcpy trips GCC 12's -Warray-bounds)
  }
  std::vector<char> bytes;
};

class ByteReader {
 public:
  explicit ByteReader(const std::vector<char>& bytes) : bytes_(bytes) {}
  template <class T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    if (remaining() < sizeof(T)) throw std::runtime_error("romrl::learn::MpiEvaluator: truncated message");
    T value;
    std::memcpy(&value, bytes_.data() + offset_, sizeof(T));
    offset_ += sizeof(T);
    return value;
  }
  // The next n bytes, in place (valid while the message lives).
  const char* getBytes(std::size_t n) {
    if (remaining() < n) throw std::runtime_error("romrl::learn::MpiEvaluator: truncated message");
    const char* p = bytes_.data() + offset_;
    offset_ += n;
    return p;
  }
  std::string rest() {
    std::string s(bytes_.data() + offset_, remaining());
    offset_ = bytes_.size();
    return s;
  }
  std::size_t remaining() const noexcept { return bytes_.size() - offset_; }

 private:
  const std::vector<char>& bytes_;
  std::size_t offset_ = 0;
};

inline std::shared_ptr<const std::vector<char>> messageOf(ByteWriter&& w) {
  return std::make_shared<const std::vector<char>>(std::move(w.bytes));
}

inline std::shared_ptr<const std::vector<char>> emptyMessage() { return std::make_shared<const std::vector<char>>(); }

// Receives the message that MPI_Iprobe reported in status.
inline std::vector<char> receiveProbed(MPI_Comm comm, const MPI_Status& status) {
  int count = 0;
  MPI_Status probed = status;
  mpiCheck(MPI_Get_count(&probed, MPI_BYTE, &count), "MPI_Get_count");
  std::vector<char> bytes(static_cast<std::size_t>(count));
  mpiCheck(MPI_Recv(bytes.data(), count, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, comm, MPI_STATUS_IGNORE), "MPI_Recv");
  return bytes;
}

inline void MpiSendQueue::post(MPI_Comm comm, int dest, int tag, std::shared_ptr<const std::vector<char>> data) {
  auto& p = pending_.emplace_back();
  p.data = std::move(data);
  // MPI-3 takes a const buffer; the cast keeps older headers happy.
  mpiCheck(MPI_Isend(const_cast<char*>(p.data->data()), static_cast<int>(p.data->size()), MPI_BYTE, dest, tag, comm,
                     &p.request),
           "MPI_Isend");
}

inline void MpiSendQueue::poll() {
  for (auto it = pending_.begin(); it != pending_.end();) {
    int flag = 0;
    mpiCheck(MPI_Test(&it->request, &flag, MPI_STATUS_IGNORE), "MPI_Test");
    it = flag ? pending_.erase(it) : std::next(it);
  }
}

inline void MpiSendQueue::drain() {
  PollBackoff backoff;
  for (poll(); !pending_.empty(); poll()) std::this_thread::sleep_for(backoff.next());
}

struct RemoteError {
  int job = INT_MAX;
  int rank = 0;
  std::string what;
};

}  // namespace detail

template <class F>
MpiEvaluator<F>::MpiEvaluator(int workers, F f, MPI_Comm comm)
    : f_(std::move(f)), pool_(static_cast<std::size_t>(resolveWorkers(workers, "romrl::learn::MpiEvaluator"))) {
  detail::checkWorkerCount(f_, this->workers(), "romrl::learn::MpiEvaluator");
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (!initialized) throw std::logic_error("romrl::learn::MpiEvaluator: MPI is not initialized (construct an MpiSession first)");
  int level = MPI_THREAD_SINGLE;
  MPI_Query_thread(&level);
  if (level < MPI_THREAD_FUNNELED)
    throw std::logic_error("romrl::learn::MpiEvaluator: MPI was initialized below MPI_THREAD_FUNNELED; the rollout "
                           "threads need it (use MpiSession or MPI_Init_thread)");
  requireMainThread("MpiEvaluator");
  MPI_Request request = MPI_REQUEST_NULL;
  detail::mpiCheck(MPI_Comm_idup(comm, &comm_, &request), "MPI_Comm_idup");
  waitRequest(request);
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &size_);

  // Worker counts, and a check that every rank lays out the messages the same way.
  const double probe = 1.0 / 3.0;
  std::int64_t probeBits = 0;
  std::memcpy(&probeBits, &probe, sizeof(probe));
  constexpr int kHello = 5;
  const int mine[kHello] = {this->workers(), static_cast<int>(sizeof(RolloutResult)), static_cast<int>(TaskWire<Task>::kBytes),
                            static_cast<int>(probeBits & 0x7fffffff), static_cast<int>(probeBits >> 33)};
  std::vector<int> all(static_cast<std::size_t>(kHello * size_));
  detail::mpiCheck(MPI_Iallgather(mine, kHello, MPI_INT, all.data(), kHello, MPI_INT, comm_, &request), "MPI_Iallgather");
  waitRequest(request);
  rankWorkers_.resize(static_cast<std::size_t>(size_));
  for (int r = 0; r < size_; ++r) {
    const int* h = &all[static_cast<std::size_t>(kHello * r)];
    rankWorkers_[static_cast<std::size_t>(r)] = h[0];
    totalWorkers_ += h[0];
    if (rank_ == 0 && !std::equal(mine + 1, mine + kHello, h + 1)) {
      shutdown();
      throw std::runtime_error("romrl::learn::MpiEvaluator: rank " + std::to_string(r) +
                               " lays out doubles or the rollout records differently from rank 0 (mixed builds or "
                               "architectures); run the same binary on like machines");
    }
  }
  // OpenMPI binds each rank to one core by default when it starts ≤ 2 ranks: its threads would
  // then share that core. Say so once, since results stay right and only speed suffers.
  if (const int cores = availableCores(); this->workers() > cores)
    std::fprintf(stderr,
                 "romrl::learn::MpiEvaluator: rank %d runs %d rollout threads on %d allowed core(s); start mpirun with "
                 "--bind-to none (or --map-by <unit>:PE=%d) to give each rank its cores\n",
                 rank_, this->workers(), cores, this->workers());
  inFlight_.assign(static_cast<std::size_t>(size_), 0);
  jobsPerRank_.assign(static_cast<std::size_t>(size_), 0);
}

template <class F>
MpiEvaluator<F>::~MpiEvaluator() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (finalized) return;
  try {
    if (rank_ == 0) shutdown();
    sends_.drain();
  } catch (...) {
    // A destructor must not throw; the other ranks are told to stop whenever possible.
  }
  if (comm_ != MPI_COMM_NULL) MPI_Comm_free(&comm_);
}

template <class F>
void MpiEvaluator<F>::requireMainThread(const char* who) const {
  int isMain = 0;
  MPI_Is_thread_main(&isMain);
  if (!isMain)
    throw std::logic_error(std::string("romrl::learn::MpiEvaluator::") + who +
                           ": call it from the thread that initialized MPI (MPI_THREAD_FUNNELED)");
}

template <class F>
void MpiEvaluator<F>::waitRequest(MPI_Request& request) {
  detail::PollBackoff backoff;
  for (;;) {
    int flag = 0;
    detail::mpiCheck(MPI_Test(&request, &flag, MPI_STATUS_IGNORE), "MPI_Test");
    if (flag) return;
    std::this_thread::sleep_for(backoff.next());
  }
}

template <class F>
void MpiEvaluator<F>::shutdown() {
  if (rank_ != 0 || shutDown_) return;
  shutDown_ = true;
  requireMainThread("shutdown");
  for (int r = 1; r < size_; ++r) sends_.post(comm_, r, kTagShutdown, detail::emptyMessage());
  sends_.drain();
}

// evaluate()'s steps on rank 0.

// Sends the generation (the θ matrix and the tasks) to every other rank.
template <class F>
void MpiEvaluator<F>::broadcastGeneration(const Eigen::MatrixXd& thetas, const std::vector<Task>& tasks) {
  if (size_ <= 1) return;
  detail::ByteWriter w;
  w.put(static_cast<std::int32_t>(thetas.rows()));
  w.put(static_cast<std::int32_t>(thetas.cols()));
  w.put(static_cast<std::int32_t>(tasks.size()));
  w.putBytes(reinterpret_cast<const char*>(thetas.data()), static_cast<std::size_t>(thetas.size()) * sizeof(double));
  std::vector<char> wire(TaskWire<Task>::kBytes);
  for (const Task& t : tasks) {
    TaskWire<Task>::write(t, wire.data());
    w.putBytes(wire.data(), wire.size());
  }
  const auto message = detail::messageOf(std::move(w));
  for (int r = 1; r < size_; ++r) sends_.post(comm_, r, kTagGeneration, message);
}

// Hands job `job` to rank r.
template <class F>
void MpiEvaluator<F>::sendJob(int r, int job) {
  detail::ByteWriter w;
  w.put(static_cast<std::int32_t>(job));
  sends_.post(comm_, r, kTagJob, detail::messageOf(std::move(w)));
  ++inFlight_[static_cast<std::size_t>(r)];
}

// Takes in every result the other ranks have sent so far (the lowest failed job's error is
// kept in remoteError); returns how many came.
template <class F>
int MpiEvaluator<F>::receiveResults(std::vector<RolloutResult>& out, int jobs, detail::RemoteError& remoteError) {
  int received = 0;
  for (;;) {
    int flag = 0;
    MPI_Status status;
    detail::mpiCheck(MPI_Iprobe(MPI_ANY_SOURCE, kTagResult, comm_, &flag, &status), "MPI_Iprobe");
    if (!flag) break;
    const std::vector<char> bytes = detail::receiveProbed(comm_, status);
    detail::ByteReader rd(bytes);
    const int job = rd.get<std::int32_t>();
    const int failed = rd.get<std::int32_t>();
    const int src = status.MPI_SOURCE;
    if (job < 0 || job >= jobs || src <= 0 || src >= size_)
      throw std::runtime_error("romrl::learn::MpiEvaluator: a result for an unknown job " + std::to_string(job) +
                               " from rank " + std::to_string(src));
    RolloutResult& slot = out[static_cast<std::size_t>(job)];
    const int outcome = rd.get<std::int32_t>();
    if (outcome < 0 || outcome >= kEpisodeOutcomeCount)
      throw std::runtime_error("romrl::learn::MpiEvaluator: rank " + std::to_string(src) + " sent outcome code " +
                               std::to_string(outcome));
    slot.outcome = static_cast<EpisodeOutcome>(outcome);
    slot.steps = rd.get<std::int32_t>();
    slot.viable = rd.get<std::int32_t>();
    slot.ret = rd.get<double>();
    slot.simulated = rd.get<double>();
    slot.cost = rd.get<double>();
    slot.seconds = rd.get<double>();
    if (failed && job < remoteError.job) remoteError = {job, src, rd.rest()};
    --inFlight_[static_cast<std::size_t>(src)];
    ++jobsPerRank_[static_cast<std::size_t>(src)];
    ++received;
  }
  return received;
}

// Each free slot on another rank takes the next unclaimed job; `exhausted` once none is left.
template <class F>
void MpiEvaluator<F>::refillRanks(int jobs, bool& exhausted) {
  for (int r = 1; r < size_ && !exhausted; ++r) {
    while (inFlight_[static_cast<std::size_t>(r)] < rankWorkers_[static_cast<std::size_t>(r)]) {
      const int job = pool_.claim();
      if (job >= jobs) {
        exhausted = true;
        break;
      }
      sendJob(r, job);
    }
  }
}

template <class F>
template <class Progress>
void MpiEvaluator<F>::evaluate(const Eigen::MatrixXd& thetas, const std::vector<Task>& tasks,
                               std::vector<RolloutResult>& out, Progress&& progress) {
  if (rank_ != 0) throw std::logic_error("romrl::learn::MpiEvaluator::evaluate: only rank 0 evaluates; other ranks call serve()");
  if (shutDown_) throw std::logic_error("romrl::learn::MpiEvaluator::evaluate: called after shutdown()");
  requireMainThread("evaluate");
  const int jobs = detail::rolloutJobCount(thetas, tasks, "romrl::learn::MpiEvaluator::evaluate");
  out.assign(static_cast<std::size_t>(jobs), RolloutResult{});
  std::fill(jobsPerRank_.begin(), jobsPerRank_.end(), 0);
  if (jobs == 0) return;
  const int nTasks = static_cast<int>(tasks.size());
  detail::splitColumns(thetas, columns_);

  broadcastGeneration(thetas, tasks);

  // The first jobs go to the other ranks before the local threads start, so every rank gets work.
  int next = 0;
  std::fill(inFlight_.begin(), inFlight_.end(), 0);
  for (int r = 1; r < size_; ++r)
    for (int c = 0; c < rankWorkers_[static_cast<std::size_t>(r)] && next < jobs; ++c) sendJob(r, next++);

  auto run = [&](int job, int worker) {
    const RolloutJob j = rolloutJob(job, nTasks);
    detail::runRollout(f_, worker, columns_[static_cast<std::size_t>(j.candidate)], tasks[static_cast<std::size_t>(j.task)],
                       out[static_cast<std::size_t>(job)]);
  };
  pool_.start(run, jobs, next);

  int done = 0;
  bool exhausted = next >= jobs;
  int localErrorJob = INT_MAX;
  std::exception_ptr localError, progressError;
  detail::RemoteError remoteError;
  backoff_.reset();
  try {
    while (done < jobs) {
      const int before = done;
      done += receiveResults(out, jobs, remoteError);
      refillRanks(jobs, exhausted);
      sends_.poll();
      // Local results; the wait is cut short by the first one.
      pool_.collect(finished_, done > before ? std::chrono::microseconds(0) : backoff_.next());
      for (const auto& d : finished_) {
        if (d.error && d.job < localErrorJob) {
          localErrorJob = d.job;
          localError = d.error;
        }
      }
      done += static_cast<int>(finished_.size());
      jobsPerRank_[0] += static_cast<int>(finished_.size());
      if (done > before) {
        backoff_.reset();
        detail::reportProgress(progress, progressError, static_cast<std::size_t>(done), static_cast<std::size_t>(jobs));
      }
    }
  } catch (...) {
    pool_.finish();  // the workers reference this frame; the other ranks abort on the next message
    throw;
  }
  pool_.finish();
  for (int r = 1; r < size_; ++r) sends_.post(comm_, r, kTagEnd, detail::emptyMessage());
  sends_.drain();

  if (localError && localErrorJob < remoteError.job) std::rethrow_exception(localError);
  if (remoteError.job != INT_MAX) {
    const RolloutJob j = rolloutJob(remoteError.job, nTasks);
    throw std::runtime_error("romrl::learn::MpiEvaluator: rollout " + std::to_string(remoteError.job) + " (candidate " +
                             std::to_string(j.candidate) + ", task " + std::to_string(j.task) + ") failed on rank " +
                             std::to_string(remoteError.rank) + ": " + remoteError.what);
  }
  if (progressError) std::rethrow_exception(progressError);
}

template <class F>
void MpiEvaluator<F>::serve() {
  if (rank_ == 0) throw std::logic_error("romrl::learn::MpiEvaluator::serve: rank 0 evaluates; only other ranks serve");
  requireMainThread("serve");
  try {
    backoff_.reset();
    for (;;) {
      int flag = 0;
      MPI_Status status;
      detail::mpiCheck(MPI_Iprobe(0, MPI_ANY_TAG, comm_, &flag, &status), "MPI_Iprobe");
      if (!flag) {
        sends_.poll();
        std::this_thread::sleep_for(backoff_.next());
        continue;
      }
      backoff_.reset();
      const std::vector<char> bytes = detail::receiveProbed(comm_, status);
      if (status.MPI_TAG == kTagShutdown) break;
      if (status.MPI_TAG != kTagGeneration)
        throw std::runtime_error("unexpected message tag " + std::to_string(status.MPI_TAG) + " between generations");
      serveGeneration(bytes);
    }
    sends_.drain();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "romrl::learn::MpiEvaluator::serve on rank %d: %s; aborting the MPI job\n", rank_, e.what());
    std::fflush(stderr);
    MPI_Abort(comm_, 3);
  }
}

namespace detail {
// A rank's result of one job, as rank 0 reads it: job, error flag, outcome, steps, viable, return,
// simulated, cost and wall seconds, and the error's what() when it failed.
inline std::shared_ptr<const std::vector<char>> resultMessage(int job, const std::exception_ptr& error,
                                                             const RolloutResult& r) {
  ByteWriter w;
  w.put(static_cast<std::int32_t>(job));
  w.put(static_cast<std::int32_t>(error ? 1 : 0));
  w.put(static_cast<std::int32_t>(r.outcome));
  w.put(static_cast<std::int32_t>(r.steps));
  w.put(static_cast<std::int32_t>(r.viable));
  w.put(r.ret);
  w.put(r.simulated);
  w.put(r.cost);
  w.put(r.seconds);
  if (error) {
    std::string what = "unknown exception";
    try {
      std::rethrow_exception(error);
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
    }
    w.putBytes(what.data(), what.size());
  }
  return messageOf(std::move(w));
}
}  // namespace detail

// A generation message (n, λ, m, the λ columns of θ, the m tasks) into columns_ and tasks_;
// returns the number of jobs, λ·m.
template <class F>
int MpiEvaluator<F>::readGeneration(const std::vector<char>& message) {
  detail::ByteReader rd(message);
  const int n = rd.get<std::int32_t>();
  const int lambda = rd.get<std::int32_t>();
  const int nTasks = rd.get<std::int32_t>();
  if (n < 0 || lambda < 0 || nTasks < 0 ||
      rd.remaining() != static_cast<std::size_t>(n) * lambda * sizeof(double) +
                            static_cast<std::size_t>(nTasks) * TaskWire<Task>::kBytes)
    throw std::runtime_error("malformed generation message");
  columns_.resize(static_cast<std::size_t>(lambda));
  for (auto& c : columns_) {
    c.resize(n);
    for (int i = 0; i < n; ++i) c[i] = rd.get<double>();
  }
  tasks_.resize(static_cast<std::size_t>(nTasks));
  for (Task& t : tasks_) t = TaskWire<Task>::read(rd.getBytes(TaskWire<Task>::kBytes));
  const int jobs = lambda * nTasks;
  results_.assign(static_cast<std::size_t>(jobs), RolloutResult{});
  return jobs;
}

// Hands every job message rank 0 has sent so far to the workers; `ended` at the generation's
// end message. True if any message came.
template <class F>
bool MpiEvaluator<F>::takeJobs(int jobs, int& received, bool& ended) {
  bool progressed = false;
  for (;;) {
    int flag = 0;
    MPI_Status status;
    detail::mpiCheck(MPI_Iprobe(0, MPI_ANY_TAG, comm_, &flag, &status), "MPI_Iprobe");
    if (!flag) break;
    const std::vector<char> bytes = detail::receiveProbed(comm_, status);
    progressed = true;
    if (status.MPI_TAG == kTagEnd) {
      ended = true;
      break;
    }
    if (status.MPI_TAG != kTagJob)
      throw std::runtime_error("unexpected message tag " + std::to_string(status.MPI_TAG) + " within a generation");
    detail::ByteReader jr(bytes);
    const int job = jr.get<std::int32_t>();
    if (job < 0 || job >= jobs) throw std::runtime_error("job index " + std::to_string(job) + " out of range");
    pool_.push(job);
    ++received;
  }
  return progressed;
}

template <class F>
void MpiEvaluator<F>::serveGeneration(const std::vector<char>& message) {
  const int jobs = readGeneration(message);
  const int nTasks = static_cast<int>(tasks_.size());
  auto run = [&](int job, int worker) {
    const RolloutJob j = rolloutJob(job, nTasks);
    detail::runRollout(f_, worker, columns_[static_cast<std::size_t>(j.candidate)],
                       tasks_[static_cast<std::size_t>(j.task)], results_[static_cast<std::size_t>(job)]);
  };
  pool_.start(run, -1);
  int received = 0, reported = 0;
  bool ended = false;
  backoff_.reset();
  try {
    while (!ended || reported < received) {
      bool progressed = takeJobs(jobs, received, ended);
      pool_.collect(finished_, progressed ? std::chrono::microseconds(0) : backoff_.next());
      for (const auto& d : finished_) {
        sends_.post(comm_, 0, kTagResult,
                    detail::resultMessage(d.job, d.error, results_[static_cast<std::size_t>(d.job)]));
        ++reported;
      }
      if (!finished_.empty()) progressed = true;
      sends_.poll();
      if (progressed) backoff_.reset();
    }
  } catch (...) {
    pool_.finish();
    throw;
  }
  pool_.finish();
}

}  // namespace romrl::learn
