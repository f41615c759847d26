#pragma once
// Evaluation of a Plan: cubic Hermite through the knots of each mode.
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace romrl {

inline int Plan::modeAt(double t) const noexcept {
  if (nModes == 0) return 0;
  for (int i = 0; i < nModes - 1; ++i)
    if (t < modes[i].tEnd()) return i;
  return nModes - 1;
}

// Cubic Hermite through one mode's knots (positions with the knot velocities as
// tangents); t is clamped to the mode.
inline void sampleMode(const PlanMode& m, double t, Eigen::Vector3d& y, Eigen::Vector3d& ydot,
                       Eigen::Vector3d& yddot) noexcept {
  const double tc = std::clamp(t, m.t0, m.tEnd());
  int j = m.dt > 0 ? static_cast<int>(std::floor((tc - m.t0) / m.dt)) : 0;
  j = std::clamp(j, 0, m.knots - 2);
  const double h = m.dt;
  const double s = std::clamp((tc - (m.t0 + j * h)) / h, 0.0, 1.0);
  const Vector6d& a = m.z[j];
  const Vector6d& b = m.z[j + 1];
  const double s2 = s * s, s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
  const double d00 = 6 * s2 - 6 * s, d10 = 3 * s2 - 4 * s + 1, d01 = -6 * s2 + 6 * s, d11 = 3 * s2 - 2 * s;
  const double e00 = 12 * s - 6, e10 = 6 * s - 4, e01 = -12 * s + 6, e11 = 6 * s - 2;
  const auto p0 = a.head<3>(), m0 = a.tail<3>(), p1 = b.head<3>(), m1 = b.tail<3>();
  y = h00 * p0 + h10 * h * m0 + h01 * p1 + h11 * h * m1;
  ydot = (d00 * p0 + d10 * h * m0 + d01 * p1 + d11 * h * m1) / h;
  yddot = (e00 * p0 + e10 * h * m0 + e01 * p1 + e11 * h * m1) / (h * h);
}

inline RomSample Plan::rom(double t) const noexcept {
  RomSample out;
  if (nModes == 0) return out;
  const int i = modeAt(t);
  out.mode = i;
  out.stance = modes[i].stance;
  sampleMode(modes[i], t, out.y, out.ydot, out.yddot);
  // Incline: the plan is made over flat ground; the ground height under the CoM changes
  // by slope·x, so the ROM height target follows it (as the reference does).
  out.y.z() += groundSlope * out.y.x();
  out.ydot.z() += groundSlope * out.ydot.x();
  out.yddot.z() += groundSlope * out.yddot.x();
  return out;
}

inline WorldSample Plan::comWorld(double t) const noexcept {
  WorldSample w;
  if (nModes == 0) return w;
  const RomSample r = rom(t);
  const PlanMode& m = modes[r.mode];
  const double sgn = lateralSign(m.stance);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(m.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  auto toWorld = [&](Eigen::Vector3d v) {
    v.y() *= sgn;
    return Eigen::Vector3d(R * v);
  };
  w.position = m.footWorld + toWorld(r.y);
  w.velocity = toWorld(r.ydot);
  w.acceleration = toWorld(r.yddot);
  return w;
}

}  // namespace romrl

namespace romrl {

// The planner input a ROM that tracks `plan` exactly would give at time t: the ROM state
// in the frame of the mode containing t (its stance foot and yaw), and the phase within
// that mode. modeDuration = single + double support. Used to replay the policy along its
// own plans (warm-start studies, benchmarks, examples).
inline PlannerState stateAlongPlan(const Plan& plan, double t, double modeDuration) noexcept {
  PlannerState s;
  if (!plan.usable()) return s;
  const int i = plan.modeAt(t);
  const PlanMode& m = plan.modes[i];
  Eigen::Vector3d ydd;
  sampleMode(m, t, s.y, s.ydot, ydd);
  s.time = t;
  s.stance = m.stance;
  s.stanceFootWorld = m.footWorld;
  s.pelvisYaw = m.yaw;
  s.phase = std::clamp((m.tau0 + (t - m.t0)) / modeDuration, 0.0, 1.0 - 1e-9);
  return s;
}

}  // namespace romrl
