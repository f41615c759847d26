#include <catch2/catch.hpp>

#include <atomic>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <vector>

#include "romrl/core/worker_pool.hpp"

using romrl::WorkerPool;

TEST_CASE("parallelFor visits every index exactly once for any pool size", "[core][threads]") {
  for (std::size_t threads : {1u, 2u, 3u, 8u}) {
    WorkerPool pool(threads);
    REQUIRE(pool.size() == threads);
    for (std::size_t count : {0u, 1u, 2u, 7u, 1000u}) {
      std::vector<std::atomic<int>> hits(count);
      std::vector<std::size_t> worker(count, 99);
      pool.parallelFor(count, [&](std::size_t i, std::size_t w) {
        hits[i].fetch_add(1);
        worker[i] = w;
      });
      for (std::size_t i = 0; i < count; ++i) {
        REQUIRE(hits[i].load() == 1);
        REQUIRE(worker[i] < threads);
      }
    }
  }
}

TEST_CASE("results written per index do not depend on the thread count", "[core][threads]") {
  auto compute = [](std::size_t threads) {
    WorkerPool pool(threads);
    std::vector<double> out(257);
    for (int rep = 0; rep < 20; ++rep)
      pool.parallelFor(out.size(), [&](std::size_t i, std::size_t) { out[i] += std::sin(static_cast<double>(i * rep)); });
    return out;
  };
  const auto one = compute(1);
  REQUIRE(compute(2) == one);
  REQUIRE(compute(4) == one);
}

TEST_CASE("the exception of the lowest failing index is rethrown after all finish", "[core][threads]") {
  WorkerPool pool(3);
  std::atomic<int> done{0};
  try {
    pool.parallelFor(100, [&](std::size_t i, std::size_t) {
      done.fetch_add(1);
      if (i == 17 || i == 60) throw std::runtime_error("index " + std::to_string(i));
    });
    FAIL("no exception");
  } catch (const std::runtime_error& e) {
    REQUIRE(std::string(e.what()) == "index 17");
  }
  REQUIRE(done.load() == 100);
  // The pool is still usable afterwards.
  std::atomic<int> again{0};
  pool.parallelFor(10, [&](std::size_t, std::size_t) { again.fetch_add(1); });
  REQUIRE(again.load() == 10);
}

TEST_CASE("many short jobs in a row complete (no lost wake-ups)", "[core][threads]") {
  WorkerPool pool(2);
  long total = 0;
  std::vector<long> slot(4);
  for (int rep = 0; rep < 5000; ++rep) {
    pool.parallelFor(slot.size(), [&](std::size_t i, std::size_t) { slot[i] = static_cast<long>(i) + rep; });
    total += std::accumulate(slot.begin(), slot.end(), 0L);
  }
  REQUIRE(total == 5000L * 6 + 4L * (4999L * 5000 / 2));
}

TEST_CASE("a nested parallelFor on the same pool is refused with an error", "[core][threads]") {
  WorkerPool pool(2);
  REQUIRE_THROWS_AS(pool.parallelFor(4, [&](std::size_t, std::size_t) { pool.parallelFor(2, [](std::size_t, std::size_t) {}); }),
                    std::logic_error);
  std::atomic<int> after{0};
  pool.parallelFor(3, [&](std::size_t, std::size_t) { after.fetch_add(1); });
  REQUIRE(after.load() == 3);
}
