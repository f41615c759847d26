#pragma once
// RAII MPI initialization for programs that use MpiEvaluator: MPI_Init_thread with
// MPI_THREAD_FUNNELED (only the main thread calls MPI; worker threads only run rollouts),
// MPI_Finalize at the end. Construct it first in main, before any MpiEvaluator.
#include <mpi.h>

#include <stdexcept>
#include <string>

namespace romrl::learn {

class MpiSession {
 public:
  MpiSession() : MpiSession(nullptr, nullptr) {}
  MpiSession(int& argc, char**& argv) : MpiSession(&argc, &argv) {}

  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  // Finalizes only if this session initialized MPI (a program or test harness that did it
  // itself keeps ownership).
  ~MpiSession() {
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (owner_ && !finalized) MPI_Finalize();
  }

  int rank() const {
    int r = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &r);
    return r;
  }
  int size() const {
    int s = 1;
    MPI_Comm_size(MPI_COMM_WORLD, &s);
    return s;
  }
  // The thread support level MPI granted (≥ MPI_THREAD_FUNNELED).
  int threadLevel() const noexcept { return provided_; }

 private:
  MpiSession(int* argc, char*** argv) {
    int initialized = 0;
    MPI_Initialized(&initialized);
    if (initialized) {
      MPI_Query_thread(&provided_);
    } else {
      if (MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided_) != MPI_SUCCESS)
        throw std::runtime_error("romrl::learn::MpiSession: MPI_Init_thread failed");
      owner_ = true;
    }
    if (provided_ < MPI_THREAD_FUNNELED) {
      if (owner_) MPI_Finalize();
      owner_ = false;
      throw std::runtime_error("romrl::learn::MpiSession: the MPI library grants thread level " + std::to_string(provided_) +
                               ", below MPI_THREAD_FUNNELED (" + std::to_string(MPI_THREAD_FUNNELED) +
                               ") which the threaded rollout workers need");
    }
  }

  bool owner_ = false;
  int provided_ = MPI_THREAD_SINGLE;
};

}  // namespace romrl::learn
