#pragma once
// The steepest ground the walking stack accepts, and its one test. In core/ because both
// the planner (PlannerTask, the walking controller) and the environment (WalkingTask,
// validateTask) read it, and env/ may not depend on planner/ for one constant.
#include <cmath>

namespace romrl {

// rad (the paper's evaluation grid reaches ±0.7 rad; its training grid ±0.6).
inline constexpr double kMaxGroundIncline = 0.7;

// Whether a ground incline is finite and within ±kMaxGroundIncline.
inline bool groundInclineInRange(double incline) noexcept {
  return std::isfinite(incline) && std::abs(incline) <= kMaxGroundIncline;
}

}  // namespace romrl
