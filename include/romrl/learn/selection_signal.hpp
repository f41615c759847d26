#pragma once
// Does a generation's selection carry signal? The split-half rank correlation of the
// candidates' scores: the generation's tasks are split into two random halves, each
// candidate is scored on each half alone, and the two rankings are compared (Spearman).
// Where a candidate's rank is a property of θ, the halves agree (→ 1); where it is decided
// by what happened on a few tasks (falls, chaotic jitter), they do not (→ 0). Averaged over
// many random splits, so one generation's figure does not hang on one split.
//
//   Eigen::MatrixXd u(λ, N);  // u(k, i): candidate k's utility on task i (what its fitness averages)
//   double s = splitHalfSignal(u, deriveSeed(seed, generation));   // NaN when N < 2 or λ < 3
//
// A function of u and the seed alone (its own generator: the run's draws are untouched).
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <vector>

#include "romrl/core/rng.hpp"

namespace romrl::learn {

// Ranks 0 … n−1 of x (ties share their mean rank).
inline std::vector<double> averageRanks(const std::vector<double>& x) {
  const std::size_t n = x.size();
  std::vector<std::size_t> idx(n);
  std::iota(idx.begin(), idx.end(), std::size_t{0});
  std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return x[a] < x[b]; });
  std::vector<double> r(n, 0.0);
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i;
    while (j + 1 < n && x[idx[j + 1]] == x[idx[i]]) ++j;
    const double mean = 0.5 * static_cast<double>(i + j);
    for (std::size_t k = i; k <= j; ++k) r[idx[k]] = mean;
    i = j + 1;
  }
  return r;
}

// Spearman's rank correlation of a and b (same length ≥ 2); NaN when either is constant.
inline double spearman(const std::vector<double>& a, const std::vector<double>& b) {
  const std::vector<double> ra = averageRanks(a), rb = averageRanks(b);
  const double n = static_cast<double>(ra.size());
  const double m = 0.5 * (n - 1.0);
  double sab = 0.0, saa = 0.0, sbb = 0.0;
  for (std::size_t i = 0; i < ra.size(); ++i) {
    sab += (ra[i] - m) * (rb[i] - m);
    saa += (ra[i] - m) * (ra[i] - m);
    sbb += (rb[i] - m) * (rb[i] - m);
  }
  if (!(saa > 0.0 && sbb > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  return sab / std::sqrt(saa * sbb);
}

// The mean over `splits` random halvings of the columns (tasks) of u of the Spearman
// correlation between the candidates' row sums over either half. Columns whose values are
// all equal (no candidate differs there) carry no ranking and are left out first. NaN when
// fewer than 2 columns remain or u has fewer than 3 rows; splits whose halves give a
// constant score are skipped (NaN if all are).
inline double splitHalfSignal(const Eigen::MatrixXd& u, std::uint64_t seed, int splits = 32) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Eigen::Index lambda = u.rows();
  std::vector<Eigen::Index> cols;
  for (Eigen::Index i = 0; i < u.cols(); ++i) {
    const auto c = u.col(i);
    if (c.allFinite() && c.maxCoeff() > c.minCoeff()) cols.push_back(i);
  }
  const std::size_t n = cols.size();
  if (lambda < 3 || n < 2 || splits < 1) return nan;
  Rng rng(seed, /*stream=*/0x7369676eULL);
  std::vector<double> a(static_cast<std::size_t>(lambda)), b(a.size());
  double sum = 0.0;
  int used = 0;
  for (int s = 0; s < splits; ++s) {
    for (std::size_t i = 0; i + 1 < n; ++i)  // Fisher–Yates
      std::swap(cols[i], cols[i + static_cast<std::size_t>(rng.below(n - i))]);
    std::fill(a.begin(), a.end(), 0.0);
    std::fill(b.begin(), b.end(), 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      std::vector<double>& half = i < n / 2 ? a : b;
      for (Eigen::Index k = 0; k < lambda; ++k) half[static_cast<std::size_t>(k)] += u(k, cols[i]);
    }
    const double r = spearman(a, b);
    if (std::isfinite(r)) {
      sum += r;
      ++used;
    }
  }
  return used ? sum / used : nan;
}

}  // namespace romrl::learn
