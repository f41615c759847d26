#pragma once
// The walking controller's "regularization trajectories" (PIPELINE §4; the paper:
// horizontal pelvis, swing foot parallel to the surface, hip yaw aligned with the heading)
// and the gain ramps over a stance phase. Pure functions of the task and the phase.
#include <algorithm>
#include <cmath>

namespace romrl::control {

// Linear ramp of a gain ratio from `from` to `to` over the first `over` fraction of the
// stance phase, constant afterwards (the reference ramps ROM and swing hip yaw 0 → 1,
// balance 0.5 → 1, over the first half of stance).
constexpr double phaseRamp(double phase, double from, double to, double over = 0.5) noexcept {
  if (!(over > 0.0)) return to;
  const double s = phase <= 0.0 ? 0.0 : (phase >= over ? 1.0 : phase / over);
  return from + (to - from) * s;
}

// Pelvis yaw ("heading"): the reference tracks it with Kp = 0, Kd = 10, so what matters
// is the desired rate (the turning-rate task); the desired yaw looks `lookAhead` seconds
// ahead of the current one. `yawOffset` turns the pelvis relative to the walking heading
// (the turned-pelvis task).
struct HeadingTarget {
  double yaw = 0.0;   // rad
  double rate = 0.0;  // rad/s
};
inline HeadingTarget headingTarget(double currentYaw, double turningRate, double yawOffset = 0.0,
                                   double lookAhead = 0.1) noexcept {
  return {currentYaw + turningRate * lookAhead + yawOffset, turningRate};
}

// Swing toe angle: the foot parallel to the ground. `flatToeAngle` is the toe joint angle
// that makes the foot level for the current leg configuration (computed by the caller from
// the kinematics); on an incline the reference adds atan(slope).
inline double swingToeTarget(double flatToeAngle, double slope) noexcept { return flatToeAngle + std::atan(slope); }

// Apex height of the swing foot on an incline (also used inside SwingFootTrajectory).
constexpr double adaptiveApexHeight(double apex, double slope, double forwardSpeed, double lo = 0.05,
                                    double hi = 0.25) noexcept {
  return std::clamp(apex + 0.5 * slope * (forwardSpeed >= 0.0 ? 1.0 : -1.0), lo, hi);
}

}  // namespace romrl::control
