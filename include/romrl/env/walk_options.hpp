#pragma once
// Settings and records of a walking rollout, shared by the walking environment
// (cassie_walking_env.hpp), the closed-loop driver (walking_loop.hpp) and the learning
// and evaluation layers above them.
#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "romrl/control/walking/walking_controller.hpp"
#include "romrl/env/reward.hpp"
#include "romrl/planner/types.hpp"
#include "romrl/sim/simulator.hpp"

namespace romrl {

// SimOptions: the simulator's options type (SimulatorOptions for romrl::Simulator,
// SimbodyNativeOptions for SimbodyNativeSimulator).
template <class SimOptions>
struct BasicWalkOptions {
  double duration = 10.0;       // s of simulated time: the episode's time limit
  double plannerPeriod = 0.05;  // s (20 Hz): one environment step
  double plannerDelay = 0.0;    // s from the planner's input state to the plan's first use (< period)
  double warmup = 0.0;          // s: rewards of steps that end before it are not scored
  control::WalkingSettings controller{};
  SimOptions sim{};             // its incline is taken from the task
  double settleTime = 2.0;      // s: steps before it are left out of the summary statistics
  bool standAtTaskHeight = true;  // start from a standing pose with the CoM at the task's height
  // With a fixed-spring QP model: fold the springed robot's knee-spring deflection into
  // the knee angle (see StateMap::fold); false drops it.
  bool foldKneeSprings = true;
  // The planner's ROM state: from the controller's QP model (default: the same coordinates
  // the OSC tracks the plan in, so a plan starts where the tracking says the robot is), or
  // from the simulated robot's springed kinematics, which differ by the spring deflection
  // (≈ 6 mm in x; tracked with Kp_x = 40 that bias alone decelerates the CoM by 0.24 m/s²).
  bool plannerStateFromSimulatedModel = false;
  RewardWeights reward{};
  bool recordQpTimes = false;   // keep every tick's QP solve time (WalkResult::qp_solve_seconds)

  // Why the options cannot be used, or empty.
  std::string validate() const {
    const double dt = sim.controlPeriod;
    if (!(dt > 0.0) || !std::isfinite(dt)) return "control period must be positive";
    if (!(duration >= 0.0) || !std::isfinite(duration)) return "duration must be finite and ≥ 0";
    if (!(plannerPeriod >= dt) || !std::isfinite(plannerPeriod)) return "planner period must be ≥ the control period";
    if (!(plannerDelay >= 0.0) || !(plannerDelay < plannerPeriod)) return "planner delay must be in [0, period)";
    if (!(warmup >= 0.0) || !std::isfinite(warmup)) return "warm-up must be finite and ≥ 0";
    return {};
  }
};

using WalkOptions = BasicWalkOptions<SimulatorOptions>;

// Why a task cannot be walked, or empty (the incline limit is PlannerTask::kMaxIncline).
inline std::string validateTask(const PlannerTask& t) {
  if (!std::isfinite(t.stride_length) || !std::isfinite(t.turning_rate) || !std::isfinite(t.ground_incline) ||
      !std::isfinite(t.com_height) || !std::isfinite(t.yaw_offset))
    return "task has a non-finite entry";
  if (std::abs(t.ground_incline) > PlannerTask::kMaxIncline)
    return "ground incline must be within ±" + std::to_string(PlannerTask::kMaxIncline) + " rad";
  return {};
}

// One touchdown (end of a single support).
struct StepRecord {
  int index = 0;
  double time = 0.0;               // s
  Stance stance = Stance::Left;    // the stance foot of the step that just ended
  double stride = 0.0;             // m: new foot − stance foot along the pelvis heading
  double stride_desired = 0.0;     // m: the task
  double stride_planned = 0.0;     // m: the plan's footstep, same measure
  double side_step = 0.0;          // m: lateral distance between the feet
  double pelvis_height = 0.0;      // m above the ground below the pelvis
  double yaw = 0.0, yaw_desired = 0.0;  // rad, continuous (not wrapped to ±π)
  double torque_cost = 0.0;        // ∫ uᵀu dt over the step, N²m²s
  double mean_torque_sq = 0.0;     // the same per second of the step, N²m²
};

// Wall time per stage, seconds.
struct StageTimes {
  double simulation = 0.0;  // integrator steps
  double model = 0.0;       // model queries, tracking objectives and QP assembly
  double qp = 0.0;          // QP solves
  double planner = 0.0;     // planner (policy) calls
  double total = 0.0;       // the whole rollout
  double realTimeFactor(double simulated) const { return total > 0.0 ? simulated / total : 0.0; }
};

struct WalkSummary {
  int steps = 0;                  // touchdowns after the settle time
  double stride_mean = 0.0, stride_max_error = 0.0;  // m, vs the task
  double side_step_mean = 0.0, pelvis_height_mean = 0.0;
  double yaw_rate = 0.0;          // rad/s, achieved over the settled steps
  double torque_cost_per_second = 0.0;
};

// Planner options for rollouts: the timing of `settings`, the closed-loop cost weights,
// and a wall-clock limit far above any 20 Hz solve, so that solves end on the evaluation
// cap (deterministic).
inline PlannerOptions walkingPlannerOptions(const control::WalkingSettings& settings = {}) {
  PlannerOptions o = settings.timing.double_support > 0.0 ? PlannerOptions{} : PlannerOptions::fixedSpring();
  o.double_support = settings.timing.double_support;
  o.solver.time_limit = 1.0;
  return o;
}

// Summary statistics of the steps after `settleTime`.
inline WalkSummary summarizeSteps(const std::vector<StepRecord>& steps, double settleTime) {
  WalkSummary s;
  const StepRecord* first = nullptr;
  const StepRecord* last = nullptr;
  double cost = 0.0;
  for (const StepRecord& r : steps) {
    if (r.time < settleTime) continue;
    if (!first) first = &r;
    last = &r;
    ++s.steps;
    s.stride_mean += r.stride;
    s.side_step_mean += r.side_step;
    s.pelvis_height_mean += r.pelvis_height;
    s.stride_max_error = std::max(s.stride_max_error, std::abs(r.stride - r.stride_desired));
    cost += r.torque_cost;
  }
  if (s.steps == 0) return s;
  s.stride_mean /= s.steps;
  s.side_step_mean /= s.steps;
  s.pelvis_height_mean /= s.steps;
  if (last->time > first->time) {
    s.yaw_rate = (last->yaw - first->yaw) / (last->time - first->time);
    s.torque_cost_per_second = (cost - first->torque_cost) / (last->time - first->time);
  }
  return s;
}

}  // namespace romrl
