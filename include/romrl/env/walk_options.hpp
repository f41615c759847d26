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
#include "romrl/env/walking_task.hpp"
#include "romrl/planner/types.hpp"
#include "romrl/sim/simulator.hpp"
#include "romrl/sim/standing_pose.hpp"

namespace romrl {

// A walk's settings but the simulator's options: one piece, so that a conversion to another
// simulator's options (withSimulatorOptions) copies every field, a new one included.
struct WalkOptionsBase {
  double duration = 10.0;       // s of simulated time: the episode's time limit
  double plannerPeriod = 0.05;  // s (20 Hz): one environment step
  double plannerDelay = 0.0;    // s from the planner's input state to the plan's first use (< period)
  double warmup = 0.0;          // s: rewards of steps that end before it are not scored
  control::WalkingSettings controller{};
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
  bool recordQpTimes = false;   // keep every tick's QP solve time (WalkResult::qpSolveSeconds)
};

// SimOptions: the simulator's options type (SimulatorOptions for romrl::Simulator,
// SimbodyNativeOptions for SimbodyNativeSimulator).
template <class SimOptions>
struct BasicWalkOptions : WalkOptionsBase {
  SimOptions sim{};             // its incline is taken from the task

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

namespace detail {
// BasicWalkOptions as it must stay: the common part and `sim`, nothing else.
template <class SimOptions>
struct WalkOptionsLayout : WalkOptionsBase {
  SimOptions sim{};
};
}  // namespace detail

// The same walk settings with another simulator's options (e.g. a walk on
// SimbodyNativeSimulator with the settings of a WalkOptions); the control period is kept.
template <class ToSim, class FromSim>
BasicWalkOptions<ToSim> withSimulatorOptions(const BasicWalkOptions<FromSim>& from, ToSim sim) {
  static_assert(sizeof(BasicWalkOptions<ToSim>) == sizeof(detail::WalkOptionsLayout<ToSim>) &&
                    sizeof(BasicWalkOptions<FromSim>) == sizeof(detail::WalkOptionsLayout<FromSim>),
                "a walk setting belongs in WalkOptionsBase: one added to BasicWalkOptions would be dropped here");
  BasicWalkOptions<ToSim> to;
  static_cast<WalkOptionsBase&>(to) = static_cast<const WalkOptionsBase&>(from);
  to.sim = std::move(sim);
  to.sim.controlPeriod = from.sim.controlPeriod;
  return to;
}

// comHeightOf with the reference of `model` (NaN if its standing pose does not converge):
// what a program prints before a walk is what the walk's planner is given.
template <class Variant>
double comHeightOf(const WalkingTask& task, const CassieModel<Variant>& model) {
  return comHeightOf(task, [&] { return referenceComHeight(model); });
}

// The planner's input for `task` on a walk with this controller: the command, the
// controller's single-support duration as the step duration (a walk's steps last what its
// state machine says) and `comHeight` (comHeightOf the task).
inline PlannerTask plannerTaskFor(const WalkingTask& task, const control::WalkingSettings& controller,
                                  double comHeight) noexcept {
  PlannerTask p;
  p.strideLength = task.strideLength;
  p.turningRate = task.turningRate;
  p.groundIncline = task.groundIncline;
  p.stepDuration = controller.timing.singleSupport;
  p.comHeight = comHeight;
  p.yawOffset = task.yawOffset;
  p.pelvisYawOffset = task.pelvisYawOffset;
  static_assert(sizeof(PlannerTask) == 7 * sizeof(double) && sizeof(WalkingTask) == 6 * sizeof(double),
                "a field added to PlannerTask or WalkingTask must be set here");
  return p;
}

// One touchdown (end of a single support).
struct StepRecord {
  int index = 0;
  double time = 0.0;               // s
  Side stance = Side::Left;        // the stance foot of the step that just ended
  double stride = 0.0;             // m: new foot − stance foot along the pelvis heading
  double strideDesired = 0.0;      // m: the task
  double stridePlanned = 0.0;      // m: the plan's footstep, same measure
  double sideStep = 0.0;           // m: lateral distance between the feet
  double pelvisHeight = 0.0;       // m above the ground below the pelvis
  double yaw = 0.0, yawDesired = 0.0;   // rad, continuous (not wrapped to ±π)
  double torqueCost = 0.0;         // ∫ uᵀu dt over the step, N²m²s
  double meanTorqueSq = 0.0;       // the same per second of the step, N²m²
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
  double strideMean = 0.0, strideMaxError = 0.0;     // m, vs the task
  double sideStepMean = 0.0, pelvisHeightMean = 0.0;
  double yawRate = 0.0;           // rad/s, achieved over the settled steps
  double torqueCostPerSecond = 0.0;
};

// Planner options for rollouts: the timing of `settings`, the closed-loop cost weights,
// and a wall-clock limit far above any 20 Hz solve, so that solves end on the evaluation
// cap (deterministic).
inline PlannerOptions walkingPlannerOptions(const control::WalkingSettings& settings = {}) {
  PlannerOptions o = settings.timing.doubleSupport > 0.0 ? PlannerOptions{} : PlannerOptions::fixedSpring();
  o.doubleSupport = settings.timing.doubleSupport;
  o.solver.timeLimit = 1.0;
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
    s.strideMean += r.stride;
    s.sideStepMean += r.sideStep;
    s.pelvisHeightMean += r.pelvisHeight;
    s.strideMaxError = std::max(s.strideMaxError, std::abs(r.stride - r.strideDesired));
    cost += r.torqueCost;
  }
  if (s.steps == 0) return s;
  s.strideMean /= s.steps;
  s.sideStepMean /= s.steps;
  s.pelvisHeightMean /= s.steps;
  if (last->time > first->time) {
    s.yawRate = (last->yaw - first->yaw) / (last->time - first->time);
    s.torqueCostPerSecond = (cost - first->torqueCost) / (last->time - first->time);
  }
  return s;
}

}  // namespace romrl
