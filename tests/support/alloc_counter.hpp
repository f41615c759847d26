#pragma once
// Counts heap allocations in this process (test support only): operator new and the C
// allocator's malloc, calloc, realloc and aligned allocations, so that Eigen's and
// Simbody's count too (they call std::malloc).
// Usage: { romrl::test::AllocationScope scope; hot_call(); REQUIRE(scope.count() == 0); }
// Requires linking the romrl_alloc_counter object library, which replaces operator new
// and interposes the malloc family (glibc); under AddressSanitizer it counts through
// ASan's allocation hook instead (alloc_counter.cpp), with the same counts.
#include <atomic>
#include <cstddef>

namespace romrl::test {

// Total allocations made by the current thread since start (thread-local counter, so
// other threads of the test runner do not disturb a measurement).
std::size_t allocationCount() noexcept;

class AllocationScope {
 public:
  AllocationScope() noexcept : start_(allocationCount()) {}
  std::size_t count() const noexcept { return allocationCount() - start_; }

 private:
  std::size_t start_;
};

}  // namespace romrl::test
