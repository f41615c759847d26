#pragma once
// Debug checks at the library's entry points (sizes, indices), in Eigen's manner: on in
// debug builds, gone in Release (NDEBUG) unless ROMRL_ENABLE_CHECKS is defined. A program
// may define ROMRL_ASSERT(condition, message) itself before including romrl, as a test
// does to turn a failed check into an exception. Checks never change a result: a call
// that passes them computes exactly what it computes without them.
#include <cstdio>
#include <cstdlib>

#if !defined(ROMRL_ASSERT)
#if defined(ROMRL_ENABLE_CHECKS) || !defined(NDEBUG)
#define ROMRL_ASSERT(condition, message) \
  ((condition) ? static_cast<void>(0) : ::romrl::detail::assertionFailed(#condition, message, __FILE__, __LINE__))
#else
#define ROMRL_ASSERT(condition, message) static_cast<void>(0)
#endif
#endif

namespace romrl::detail {

[[noreturn]] inline void assertionFailed(const char* condition, const char* message, const char* file,
                                         int line) noexcept {
  std::fprintf(stderr, "romrl: %s (%s) failed at %s:%d\n", message, condition, file, line);
  std::abort();
}

}  // namespace romrl::detail
