#pragma once
// The per-step reward of the paper's learning loop, in the form of the reference code
// (shared/reference/PIPELINE.md §1.3):
//
//   r = w_u·exp(−‖u‖²/8000) + w_task·[½·exp(−10·(vₓ − vₓ*)²) + ½·exp(−1000·(z − z*)²)]
//
// with u the 10 motor torques, vₓ and z the CoM velocity along the heading and the CoM
// height above the stance contact point, both in the planner's yaw-aligned frame, vₓ* =
// stride / step period (stride clamped to the planner's 0.5 m per step) and z* the task's
// CoM height. A step's reward lies in [0, w_u + w_task] = [0, 1.5].
#include <Eigen/Core>

#include <algorithm>
#include <cmath>

namespace romrl {

struct RewardWeights {
  double torque = 1.0;          // w_u
  double torqueScale = 8000.0;  // ‖u‖² scale, N²m²
  double task = 0.5;            // w_task
  double velocity = 10.0;       // k_v on (vₓ − vₓ*)², s²/m²
  double height = 1000.0;       // k_z on (z − z*)², 1/m²
  double maxStride = 0.5;       // m per step: the desired stride's clamp (the planner's)
};

struct RewardTerms {
  double torque = 0.0, velocity = 0.0, height = 0.0;  // each exp(·) ∈ [0, 1]
  double total = 0.0;
};

// The reward of one policy step. `u` the motor torques, `comVelocityX` and `comHeight`
// in the planner's frame, `stride` the task's stride (m per step), `stepPeriod` the
// duration of one step (single + double support), `comHeightDesired` the task's.
inline RewardTerms walkingReward(const Eigen::Ref<const Eigen::VectorXd>& u, double comVelocityX, double comHeight,
                                 double stride, double stepPeriod, double comHeightDesired,
                                 const RewardWeights& w = {}) noexcept {
  RewardTerms r;
  const double s = std::clamp(stride, -w.maxStride, w.maxStride);
  const double vDesired = stepPeriod > 0.0 ? s / stepPeriod : 0.0;
  const double dv = comVelocityX - vDesired, dz = comHeight - comHeightDesired;
  r.torque = std::exp(-u.squaredNorm() / w.torqueScale);
  r.velocity = std::exp(-w.velocity * dv * dv);
  r.height = std::exp(-w.height * dz * dz);
  r.total = w.torque * r.torque + w.task * (0.5 * r.velocity + 0.5 * r.height);
  // A non-finite state (a diverging robot) earns nothing rather than NaN.
  if (!std::isfinite(r.total)) r = RewardTerms{};
  return r;
}

}  // namespace romrl
