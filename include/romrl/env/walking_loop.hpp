#pragma once
// The closed loop of one walking rollout, as a driver over the walking environment
// (CassieWalkingEnv: simulator ↔ walking controller at 1 kHz) and the ROM planner with θ
// (the policy, at 20 Hz), all in one process and one thread, paced by simulated time
// only. Deterministic when the planner stops on its evaluation cap rather than on its
// wall-clock limit: build it with walkingPlannerOptions() (a 1 s safety limit
// that a 20 Hz solve never reaches), and the same task and θ give the same rollout on any
// machine and under any load.
//
//   t = 0, 50 ms, 100 ms, … : PlannerState ← controller (FSM phase, ROM state y, ẏ)
//                             plan = planner.plan(state, task, θ)   → used from t + delay
//   every 1 ms              : u = controller.update(t, q, v)        → simulator.step(u)
//
// The rollout ends at the requested duration or when the simulator reports a fall or a
// divergence; it never throws. It is the episode driver (env/episode.hpp, the one training
// uses) with the walk's observers (env/walk_observers.hpp): per touchdown the achieved
// stride, side step, pelvis height and yaw against the task, and the torque cost
// (StepRecorder); planner and QP counts (WalkCounts); per stage the CPU-side wall time
// (simulation, model queries + QP setup, QP solve, planner; StageTimer), in the manner of
// MuJoCo MPC's testspeed; the simulator's rows (SimulatorLog).
#include <Eigen/Core>

#include <array>
#include <string>
#include <type_traits>
#include <vector>

#include "romrl/core/explicit_instantiation.hpp"
#include "romrl/env/cassie_walking_env.hpp"
#include "romrl/env/episode.hpp"
#include "romrl/env/policies.hpp"
#include "romrl/env/walk_observers.hpp"
#include "romrl/env/walk_options.hpp"
#include "romrl/planner/types.hpp"
#include "romrl/sim/rollout_log.hpp"

namespace romrl {

struct WalkResult {
  Outcome outcome = Outcome::Running;  // Running = the robot walked the whole duration
  std::string message;                 // why it ended early (simulator's message)
  double time = 0.0;                   // simulated time reached, s
  std::vector<StepRecord> steps;
  WalkSummary summary{};
  double torqueCost = 0.0;             // ∫ uᵀu dt over the rollout
  StageTimes times{};
  long ticks = 0, qpFailures = 0;
  int plannerCalls = 0;
  std::array<int, kPlanStatusCount> plannerStatus{};   // counts by PlanStatus
  std::vector<double> qpSolveSeconds;    // per tick (when options().recordQpTimes)
  bool walked() const { return outcome == Outcome::Running; }
};

// The walking rollout runner. One per thread: it owns the environment (its workspaces);
// each run() resets it for the task's incline and drives it with the planner and θ.
//
// Sim is the simulated robot (any RobotSimulator over a Cassie model), ControlVariant the
// model of the controller's QP (see CassieWalkingEnv). WalkingLoop<P, Springed> simulates
// CassieModel<Springed> with romrl::Simulator, the default.
template <class Planner, class SimVariant = Springed, class ControlVariant = FixedSpring,
          RobotSimulator Sim = romrl::Simulator<SimVariant>>
class WalkingLoop {
  static_assert(romrl::Planner<Planner>, "WalkingLoop<P>: P must satisfy romrl::Planner (plan(state, task, θ), thetaSize(), reset())");

 public:
  using Env = CassieWalkingEnv<Sim, ControlVariant>;
  using SimModel = typename Env::SimModel;
  using ControlModel = typename Env::ControlModel;
  using Controller = typename Env::Controller;
  using Options = typename Env::Options;

  WalkingLoop(const SimModel& simModel, const ControlModel& controlModel, Planner& planner, Options options = {})
      : env_(simModel, controlModel, std::move(options)), planner_(planner) {}

  // Walks from the standing pose on the task's incline for options().duration. `log`
  // (optional) records the simulator's rows. Invalid options, task or θ size give a
  // result with outcome Diverged and a message; nothing throws.
  WalkResult run(const WalkingTask& task, const Eigen::Ref<const Eigen::VectorXd>& theta, RolloutLog* log = nullptr) {
    return run(task, theta, log, NoObserver{});
  }
  // The same with one more observer: an observer of the episode driver and of the
  // environment (e.g. viz::RolloutRecorder; see CassieWalkingEnv for the events), or a
  // callable called after every control tick as
  //   observer(t, simData, controller)   (simData: the simulated model at the tick's state)
  // for traces and custom metrics. It must not throw.
  template <class Observer>
  WalkResult run(const WalkingTask& task, const Eigen::Ref<const Eigen::VectorXd>& theta, RolloutLog* log,
                 Observer&& observer);

  const Options& options() const { return env_.options(); }
  Env& environment() { return env_; }

  // The observer that observes nothing (run() without one). The simulated model's state
  // is set only on the ticks that read it (touchdowns; planner ticks with
  // plannerStateFromSimulatedModel; an observer's ControlTick::simData()).
  struct NoObserver {};

 private:
  Env env_;
  Planner& planner_;
};

ROMRL_DECLARE_INSTANCES(ROMRL_INSTANCES_WALKING_LOOP)  // on Simbody's integrators: env/simbody_native_walk.hpp

}  // namespace romrl

#include "romrl/env/walking_loop_impl.hpp"
