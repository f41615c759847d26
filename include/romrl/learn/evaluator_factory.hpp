#pragma once
// One place where a program's rollout evaluator is made: threads on this process, or
// threads on every rank of an MPI job (with romrl::mpi, whose users get ROMRL_HAVE_MPI).
// The MPI roles live here, not in the program: rank 0 runs the caller's body with the
// evaluator, every other rank serves rollouts until rank 0 is done and returns 0.
//
//   learn::RolloutWorkers<Env, Pol> workers(n, makeEnv, makePolicy);
//   return learn::withEvaluator(mpi ? learn::Parallelism::MpiRanks : learn::Parallelism::Threads,
//                               std::ref(workers), &stopFlag,
//                               [&](auto& evaluator) { return train(evaluator); });
//
// Either way the stop flag is wired once (setStopFlag: the running episodes and the
// Trainer read it), and the results are the same bit for bit (docs/parallel.md). With
// MpiRanks, MPI must be initialized first (learn::MpiSession).
#include <atomic>
#include <cstdint>
#include <stdexcept>
#include <utility>

#include "romrl/learn/rollout_evaluator.hpp"
#if defined(ROMRL_HAVE_MPI)
#include "romrl/learn/mpi/mpi_evaluator.hpp"
#endif

namespace romrl::learn {

enum class Parallelism : std::uint8_t {
  Threads,   // ThreadedEvaluator: one thread per worker of the rollout function
  MpiRanks,  // MpiEvaluator: every rank's workers (needs romrl::mpi)
};

constexpr bool mpiAvailable() noexcept {
#if defined(ROMRL_HAVE_MPI)
  return true;
#else
  return false;
#endif
}

// body(evaluator) on rank 0 (or the only process); its result, or 0 on a serving rank.
// `f` has one environment per worker (RolloutWorkers, usually by std::ref): as many
// threads run on each rank. MpiRanks without romrl::mpi throws std::invalid_argument.
template <class F, class Body>
int withEvaluator(Parallelism parallelism, F f, const std::atomic<bool>* stop, Body&& body) {
  static_assert(detail::SizedRollout<F>,
                "withEvaluator: the rollout function must have one environment per worker (learn::RolloutWorkers, "
                "e.g. std::ref(workers)); with another one, construct ThreadedEvaluator or MpiEvaluator yourself");
  if (parallelism == Parallelism::MpiRanks) {
#if defined(ROMRL_HAVE_MPI)
    const int workers = static_cast<int>(detail::unwrapRollout(f).size());
    MpiEvaluator<F> evaluator(workers, std::move(f));
    evaluator.setStopFlag(stop);
    if (evaluator.rank() != 0) {
      evaluator.serve();  // rollouts for rank 0 until it shuts the evaluator down
      return 0;
    }
    return std::forward<Body>(body)(evaluator);
#else
    throw std::invalid_argument("withEvaluator: MPI ranks asked for, but this program is built without romrl::mpi");
#endif
  }
  ThreadedEvaluator<F> evaluator(std::move(f));
  evaluator.setStopFlag(stop);
  return std::forward<Body>(body)(evaluator);
}

}  // namespace romrl::learn
