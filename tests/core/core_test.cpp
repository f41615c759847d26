#include <catch2/catch.hpp>

#include <memory>
#include <thread>
#include <vector>

#include "romrl.hpp"
#include "support/alloc_counter.hpp"

#include "romrl/core/assert.hpp"

TEST_CASE("version macros and constants agree", "[core]") {
  REQUIRE(romrl::kVersionMajor == ROMRL_VERSION_MAJOR);
  REQUIRE(romrl::kVersionMinor == ROMRL_VERSION_MINOR);
  REQUIRE(romrl::kVersionPatch == ROMRL_VERSION_PATCH);
}

TEST_CASE("the allocation counter sees heap allocations of this thread only", "[core]") {
  romrl::test::AllocationScope scope;
  {
    std::vector<double> v(100);
    auto p = std::make_unique<int>(3);
    REQUIRE(*p == 3);
  }
  REQUIRE(scope.count() == 2);

  // Eigen (and Simbody) allocate with std::malloc, not operator new: counted too.
  romrl::test::AllocationScope cHeap;
  {
    Eigen::MatrixXd m(20, 20);
    m.setZero();
    REQUIRE(m.sum() == 0.0);
  }
  REQUIRE(cHeap.count() == 1);

  romrl::test::AllocationScope quiet;
  std::thread t([] { std::vector<int> other(10); (void)other; });
  t.join();
  // std::thread allocates its state on this thread; the worker's vector is not counted.
  const auto afterThread = quiet.count();
  double x = 0;
  for (int i = 0; i < 10; ++i) x += i;
  REQUIRE(x == 45.0);
  REQUIRE(quiet.count() == afterThread);
}

TEST_CASE("stopwatch is monotonic", "[core]") {
  romrl::Stopwatch sw;
  const double a = sw.seconds();
  const double b = sw.seconds();
  REQUIRE(a >= 0.0);
  REQUIRE(b >= a);
}

TEST_CASE("ROMRL_ASSERT evaluates its condition only in checked builds", "[core]") {
  int evaluated = 0;
  ROMRL_ASSERT((++evaluated, true), "never fails");
#if defined(NDEBUG) && !defined(ROMRL_ENABLE_CHECKS)
  CHECK(evaluated == 0);  // Release: the check is gone, its condition is not evaluated
#else
  CHECK(evaluated == 1);
#endif
}

namespace {
struct FieldCountInner {
  double a = 0.0, b = 0.0;
};
struct FieldCountOuter {
  int n = 0;
  FieldCountInner inner{};  // an aggregate member counts once
  bool flag = false;
  double values[2] = {};    // an array counts once per element (brace elision)
};
}  // namespace

TEST_CASE("fieldCount counts an aggregate's members at compile time", "[core]") {
  STATIC_REQUIRE(romrl::fieldCount<FieldCountInner>() == 2);
  STATIC_REQUIRE(romrl::fieldCount<FieldCountOuter>() == 5);
  // (sim/simulator_kind.hpp asserts SimulatorOptions' and ContactParams' counts where it
  // converts them, so a new field stops the build there.)
}
