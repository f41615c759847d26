#pragma once
// The walking environment's task γ, and the one place where the planner's input is made
// from it.
//
// A WalkingTask is the command a rollout is asked to follow: what the curriculum's grid,
// the landscapes, the MPI wire and the programs' flags speak of. The planner is given a
// PlannerTask (planner/types.hpp), which has two more things the walk decides, not the
// task: the step duration (the walking controller's state machine) and a CoM height that
// is never "the default". plannerTaskFor() (env/walk_options.hpp) adds both;
// CassieWalkingEnv::reset is its caller, so every walk, every rollout of training and
// every landscape cell derives its planner input the same way.
#include <cmath>
#include <string>
#include <type_traits>

#include "romrl/core/ground.hpp"

namespace romrl {

struct WalkingTask {
  double strideLength = 0.0;    // m per step, along the heading
  double turningRate = 0.0;     // rad/s, positive = turning left (counter-clockwise)
  double groundIncline = 0.0;   // rad, positive = walking downhill (the reference's sign)
  // m, desired CoM height above the stance contact point; 0 = the robot's reference
  // (referenceComHeight: the standing pose with the pelvis at 0.85 m).
  double comHeight = 0.0;
  double yawOffset = 0.0;       // rad, extra heading change at the first touchdown (0 = none)
  // rad: the pelvis turned by this much from the walking direction (the paper's §V-D);
  // see PlannerTask::pelvisYawOffset.
  double pelvisYawOffset = 0.0;

  static constexpr double kMaxIncline = kMaxGroundIncline;  // the steepest ground walked (core/ground.hpp)
};

// The one reading of "CoM height 0": the task's own height when it is positive, else
// `reference()` (called only then; the reference costs a standing-pose solve). With a
// model: comHeightOf(task, model) in env/walk_options.hpp.
template <class Reference>
  requires std::is_invocable_r_v<double, Reference>
double comHeightOf(const WalkingTask& task, Reference&& reference) {
  return task.comHeight > 0.0 ? task.comHeight : static_cast<double>(reference());
}
// Why a task cannot be walked, or empty (the incline limit is WalkingTask::kMaxIncline).
inline std::string validateTask(const WalkingTask& t) {
  if (!std::isfinite(t.strideLength) || !std::isfinite(t.turningRate) || !std::isfinite(t.groundIncline) ||
      !std::isfinite(t.comHeight) || !std::isfinite(t.yawOffset) || !std::isfinite(t.pelvisYawOffset))
    return "task has a non-finite entry";
  if (!groundInclineInRange(t.groundIncline))
    return "ground incline must be within ±" + std::to_string(WalkingTask::kMaxIncline) + " rad";
  if (t.comHeight < 0.0) return "CoM height must be positive (or 0 for the reference's)";
  return {};
}

}  // namespace romrl
