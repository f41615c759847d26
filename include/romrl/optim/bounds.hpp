#pragma once
// Box bounds by a piecewise-quadratic re-mapping (the scheme of pycma's BoundTransform):
// the CMA-ES state lives in unconstrained coordinates and every candidate is mapped into the
// box before f sees it. The map is the identity well inside the box, quadratic (C1) near
// each bound, and periodic by mirroring outside, so no sample is ever rejected or resampled
// and f is never evaluated outside [lower, upper].
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace romrl::optim {

template <typename Scalar>
struct BoundSegment {
  Scalar lower, upper, al, au;  // al/au: widths of the quadratic zones at each bound

  static BoundSegment make(Scalar lo, Scalar hi) {
    using std::abs;
    using std::isfinite;
    if (!(isfinite(lo) && isfinite(hi)) || !(lo < hi))
      throw std::invalid_argument("romrl::optim: box bounds must be finite with lower < upper");
    const Scalar half = (hi - lo) / 2;
    return {lo, hi, std::min(half, (1 + abs(lo)) / 20), std::min(half, (1 + abs(hi)) / 20)};
  }

  Scalar apply(Scalar x) const noexcept {
    using std::floor;
    if (!std::isfinite(x)) return lower + (upper - lower) / 2;  // cannot come from a finite state; stay inside
    const Scalar start = lower - al, stop = upper + au;
    const Scalar period = 2 * (stop - start);
    if (!(x >= start && x <= stop)) {
      // Shift into one period, then mirror the second half back onto [start, stop].
      x = start + (x - start) - period * floor((x - start) / period);
      if (x > stop) x = 2 * stop - x;
      if (x < start) x = start;  // rounding of the floor above
    }
    Scalar y;
    if (x < lower + al)
      y = lower + (x - start) * (x - start) / (4 * al);
    else if (x > upper - au)
      y = upper - (x - stop) * (x - stop) / (4 * au);
    else
      y = x;
    return std::clamp(y, lower, upper);  // rounding must never leave the box
  }

  // A preimage of a point inside the box (used to start the search at a given x0).
  Scalar inverse(Scalar y) const {
    using std::sqrt;
    if (!(y >= lower && y <= upper)) throw std::invalid_argument("romrl::optim: x0 lies outside the box bounds");
    if (y < lower + al) return lower - al + 2 * sqrt(al * (y - lower));
    if (y > upper - au) return upper + au - 2 * sqrt(au * (upper - y));
    return y;
  }
};

}  // namespace romrl::optim
