#pragma once
// Swing-foot trajectory of the walking controller (PIPELINE §4, "saved_traj_receiver"):
// three waypoints — lift-off point, an apex midway, the planned footstep — joined by a
// clamped cubic with continuous second derivatives and zero end velocities.
//  - apex height above the lift-off/touchdown mean: 0.1 m; on an incline (adaptive) it is
//    0.1 + 0.5·slope·sign(v_x), clamped to [0.05, 0.25] m;
//  - the touchdown point gets x·slope added to its height on an incline and the toe
//    mid-contact vs toe-origin x offset (−0.0197 m) is applied by the caller's choice of
//    tracked point;
//  - the z feedback gain is scheduled 1 → 1 → 0.3 at t = 0, T/2, T, and the feed-forward
//    z acceleration is dropped after 3T/4 (so the foot does not push into the ground at
//    touchdown).
// Positions are in whatever frame the caller tracks them (the reference: relative to the
// CoM, pelvis-yaw frame). Fixed capacity; refit each step without allocation.
#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>

#include "romrl/control/spline.hpp"
#include "romrl/control/trajectories/regularization.hpp"

namespace romrl::control {

struct SwingFootSettings {
  double apexHeight = 0.1;       // m
  bool adaptiveApex = true;      // slope-adaptive apex on an incline
  double apexMin = 0.05, apexMax = 0.25;
  double zGainEnd = 0.3;         // z feedback multiplier at touchdown
  double feedForwardCutoff = 0.75;  // fraction of T after which ÿ_z feed-forward is 0
};

class SwingFootTrajectory {
 public:
  explicit SwingFootTrajectory(SwingFootSettings s = {}) : s_(s) {}

  // Fits the step from `liftOff` at t0 to `touchdown` at t0 + duration. `slope` is the
  // ground slope along the walking direction (rad, the reference's sign: positive =
  // downhill), `forwardSpeed` the sign source of the adaptive apex. Returns false (and
  // keeps the previous fit) on invalid input.
  bool fit(double t0, double duration, const Eigen::Vector3d& liftOff, const Eigen::Vector3d& touchdown,
           double slope = 0.0, double forwardSpeed = 0.0) noexcept {
    if (!(duration > 0.0) || !std::isfinite(t0) || !std::isfinite(slope) || !std::isfinite(forwardSpeed)) return false;
    double apex = s_.apexHeight;
    if (s_.adaptiveApex && slope != 0.0)
      apex = adaptiveApexHeight(s_.apexHeight, slope, forwardSpeed, s_.apexMin, s_.apexMax);
    const std::array<double, 3> t{t0, t0 + 0.5 * duration, t0 + duration};
    std::array<Eigen::Vector3d, 3> p{liftOff, 0.5 * (liftOff + touchdown), touchdown};
    p[1].z() = std::max(liftOff.z(), touchdown.z()) + apex;
    if (spline_.fit(t, p, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()) != SplineStatus::Ok) return false;
    t0_ = t0;
    T_ = duration;
    return true;
  }

  // Desired position/velocity/acceleration at time t (clamped to the step).
  SplineSample sample(double t) const noexcept {
    SplineSample s = spline_.evaluate(t);
    if (phase(t) > s_.feedForwardCutoff) s.acceleration.z() = 0.0;
    return s;
  }
  // Multiplier of the z feedback gain at time t: 1 until T/2, then linear to zGainEnd at T.
  double zGainScale(double t) const noexcept {
    const double ph = phase(t);
    return ph <= 0.5 ? 1.0 : 1.0 + (s_.zGainEnd - 1.0) * (ph - 0.5) / 0.5;
  }
  double phase(double t) const noexcept { return T_ > 0.0 ? std::clamp((t - t0_) / T_, 0.0, 1.0) : 0.0; }
  double startTime() const noexcept { return t0_; }
  double duration() const noexcept { return T_; }
  const SwingFootSettings& settings() const noexcept { return s_; }

 private:
  SwingFootSettings s_;
  CubicSpline3d<3> spline_;
  double t0_ = 0.0, T_ = 0.0;
};

}  // namespace romrl::control
