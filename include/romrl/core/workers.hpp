#pragma once
// "0 workers = all cores", read one way by every pool and program: the cores this process
// may run on (its CPU affinity where the OS tells: taskset, a container, an MPI launcher
// that binds ranks), else the hardware's thread count.
#include <algorithm>
#include <stdexcept>
#include <string>
#include <thread>

#ifdef __linux__
#include <sched.h>
#endif

namespace romrl {

inline int availableCores() {
#ifdef __linux__
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) == 0 && CPU_COUNT(&set) > 0) return CPU_COUNT(&set);
#endif
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

// workers, or availableCores() for 0; a negative count is refused with `who` in the message.
inline int resolveWorkers(int workers, const char* who) {
  if (workers < 0)
    throw std::invalid_argument(std::string(who) + ": workers must be >= 0 (0 = all cores), got " + std::to_string(workers));
  return workers == 0 ? availableCores() : workers;
}

}  // namespace romrl
