#pragma once
// Monotonic wall-clock stopwatch for solve-time limits and stage breakdowns.
// Results never depend on it except where a caller opts into a time limit.
#include <chrono>

namespace romrl {

class Stopwatch {
 public:
  using Clock = std::chrono::steady_clock;
  Stopwatch() noexcept : start_(Clock::now()) {}
  void restart() noexcept { start_ = Clock::now(); }
  double seconds() const noexcept { return std::chrono::duration<double>(Clock::now() - start_).count(); }
  double microseconds() const noexcept { return seconds() * 1e6; }

 private:
  Clock::time_point start_;
};

}  // namespace romrl
