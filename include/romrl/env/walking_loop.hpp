#pragma once
// The closed loop of one walking rollout: simulator ↔ walking controller at 1 kHz, the
// ROM planner (the policy) at 20 Hz, all in one process and one thread, paced by
// simulated time only. Deterministic when the planner stops on its evaluation cap rather
// than on its wall-clock limit: build it with walkingPlannerOptions() (a 1 s safety limit
// that a 20 Hz solve never reaches), and the same task and θ give the same rollout on any
// machine and under any load.
//
//   t = 0, 50 ms, 100 ms, … : PlannerState ← controller (FSM phase, ROM state y, ẏ)
//                             plan = planner.plan(state, task, θ)   → used from t + delay
//   every 1 ms              : u = controller.update(t, q, v)        → simulator.step(u)
//
// The rollout ends at the requested duration or when the simulator reports a fall or a
// divergence; it never throws. Per touchdown it records the achieved stride, side step,
// pelvis height and yaw against the task, and the torque cost; per stage it measures
// CPU-side wall time (simulation, model queries + QP setup, QP solve, planner), in the
// manner of MuJoCo MPC's testspeed.
#include <Eigen/Core>

#include <array>
#include <string>
#include <type_traits>
#include <vector>

#include "romrl/control/walking/walking_controller.hpp"
#include "romrl/planner/types.hpp"
#include "romrl/robot/state_map.hpp"
#include "romrl/sim/rollout_log.hpp"
#include "romrl/sim/simulator.hpp"
#include "romrl/sim/standing_pose.hpp"

namespace romrl {

struct WalkOptions {
  double duration = 10.0;       // s of simulated time
  double plannerPeriod = 0.05;  // s (20 Hz)
  double plannerDelay = 0.0;    // s from the planner's input state to the plan's first use (< period)
  control::WalkingSettings controller{};
  SimulatorOptions sim{};       // its incline is taken from the task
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
};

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
  double planner = 0.0;     // planner calls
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

struct WalkResult {
  Outcome outcome = Outcome::Running;  // Running = the robot walked the whole duration
  std::string message;                 // why it ended early (simulator's message)
  double time = 0.0;                   // simulated time reached, s
  std::vector<StepRecord> steps;
  WalkSummary summary{};
  double torque_cost = 0.0;            // ∫ uᵀu dt over the rollout
  StageTimes times{};
  long ticks = 0, qp_failures = 0;
  int planner_calls = 0;
  std::array<int, 8> planner_status{};  // counts by PlanStatus
  std::vector<double> qp_solve_seconds;  // per tick (when WalkLoop::recordQpTimes)
  bool walked() const { return outcome == Outcome::Running; }
};

// The walking rollout runner. One per thread: it owns the workspaces; each run() builds
// the simulator and the controller for the task's incline.
//
// SimVariant is the simulated robot, ControlVariant the model of the controller's QP. By
// default the springed Cassie is simulated and the QP uses the fixed-spring model with
// the springed robot's state mapped onto it (spring deflections dropped), as the reference
// pipeline does: a QP with the springs in it spends its effort fighting the fast passive
// spring modes at every lift-off (measured: torques saturate within 10 ms and the stance
// foot slips). The planner's input comes from the QP model as well (see
// WalkOptions::plannerStateFromSimulatedModel).
template <class Planner, class SimVariant = Springed, class ControlVariant = FixedSpring>
class WalkingLoop {
  static_assert(romrl::Planner<Planner>, "WalkingLoop<P>: P must satisfy romrl::Planner (plan(state, task, θ), thetaSize(), reset())");

 public:
  using SimModel = CassieModel<SimVariant>;
  using ControlModel = CassieModel<ControlVariant>;
  using Controller = control::WalkingController<ControlModel>;

  WalkingLoop(const SimModel& simModel, const ControlModel& controlModel, Planner& planner, WalkOptions options = {})
      : simModel_(simModel), controlModel_(controlModel), planner_(planner), options_(std::move(options)),
        map_(simModel, controlModel), simData_(simModel.makeData()), controlData_(controlModel.makeData()),
        embedding_(simModel, options_.controller.embedding), embeddingData_(embedding_.makeData()),
        qc_(Eigen::VectorXd::Zero(controlModel.nq())), vc_(Eigen::VectorXd::Zero(controlModel.nv())) {
    if constexpr (!std::is_same_v<SimVariant, ControlVariant>) {
      if (options_.foldKneeSprings)
        for (const char* side : {"left", "right"})
          map_.fold(simModel, controlModel, std::string("knee_joint_") + side, std::string("knee_") + side);
    }
  }

  // Walks from the standing pose on the task's incline. `log` (optional) records the
  // simulator's rows. Invalid options or θ size give a result with outcome Diverged and
  // a message; nothing throws.
  WalkResult run(const PlannerTask& task, const Eigen::Ref<const Eigen::VectorXd>& theta, RolloutLog* log = nullptr) {
    return run(task, theta, log, NoObserver{});
  }
  // The same with an observer called after every control tick as
  //   observer(t, simData, controller)   (simData: the simulated model at the tick's state)
  // for traces and custom metrics; it must not throw.
  template <class Observer>
  WalkResult run(const PlannerTask& task, const Eigen::Ref<const Eigen::VectorXd>& theta, RolloutLog* log,
                 Observer&& observer);

  bool recordQpTimes = false;
  const WalkOptions& options() const { return options_; }

 private:
  // Without an observer the simulated model's state is only set on the ticks that read it
  // (planner ticks and touchdowns): a Simbody realization per tick saved.
  struct NoObserver {
    void operator()(double, typename SimModel::Data&, const Controller&) const noexcept {}
  };
  const SimModel& simModel_;
  const ControlModel& controlModel_;
  Planner& planner_;
  WalkOptions options_;
  StateMap map_;
  typename SimModel::Data simData_;
  typename ControlModel::Data controlData_;
  RomEmbedding<SimModel> embedding_;
  EmbeddingData embeddingData_;
  Eigen::VectorXd qc_, vc_;
};

// Planner options for rollouts: the timing of `settings`, the closed-loop cost weights,
// and a wall-clock limit far above any 20 Hz solve, so that solves end on the evaluation
// cap (deterministic).
inline PlannerOptions walkingPlannerOptions(const control::WalkingSettings& settings = {});

// Summary statistics of the steps after `settleTime`.
inline WalkSummary summarizeSteps(const std::vector<StepRecord>& steps, double settleTime);

}  // namespace romrl

#include "romrl/env/walking_loop_impl.hpp"
