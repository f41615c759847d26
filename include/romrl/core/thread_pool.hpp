#pragma once
// ThreadPool is the one pool of romrl, WorkerPool (core/worker_pool.hpp), under the name the
// optimizer's driver and the landscapes have always used:
//   ThreadPool pool(threads);                       // 0 = all cores (availableCores())
//   pool.parallelFor(count, [&](std::size_t i, std::size_t worker) { … });
// Results are deterministic whatever the thread count as long as the body writes only to
// slots owned by its index.
#include "romrl/core/worker_pool.hpp"

namespace romrl {

using ThreadPool = WorkerPool;

}  // namespace romrl
