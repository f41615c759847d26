#pragma once
// Order statistics for tests and benchmarks (timings, per-step errors).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

namespace romrl::testing {

// The p-quantile (p in [0, 1]) by linear interpolation between order statistics
// (p = 0.5 is the median, 1 the maximum); NaN for an empty sample.
inline double percentile(std::vector<double> x, double p) {
  if (x.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(x.begin(), x.end());
  const double pos = std::clamp(p, 0.0, 1.0) * static_cast<double>(x.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, x.size() - 1);
  const double w = pos - static_cast<double>(lo);
  return (1.0 - w) * x[lo] + w * x[hi];
}

inline double median(std::vector<double> x) { return percentile(std::move(x), 0.5); }

}  // namespace romrl::testing
