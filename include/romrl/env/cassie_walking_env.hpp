#pragma once
// The Cassie walking environment: everything of a rollout except the policy. One step is
// one policy decision (20 Hz): the action (a plan: the ROM/CoM trajectory and footsteps)
// is handed to the walking controller, and the 1 kHz simulator ↔ controller loop runs to
// the next decision, where the next observation is read.
//
//   t = 0, 50 ms, 100 ms, … : observation (q, v, u, task, stance, phase, planner input)
//                             ← the policy's action is used from t + plannerDelay
//   every 1 ms              : u = controller.update(t, q, v)   → simulator.step(u)
//
// Deterministic: the same task and actions give the same rollout on any machine (the
// loop is paced by simulated time only). Never throws from reset/step: a bad task, a
// fall or a diverging simulation ends the episode (terminated) with a message. Per
// touchdown it records the achieved stride, side step, pelvis height and yaw against the
// task and the torque cost; per stage it measures CPU-side wall time (simulation, model
// queries + QP setup, QP solve), in the manner of MuJoCo MPC's testspeed.
//
// Sim is any RobotSimulator (romrl::Simulator by default, SimbodyNativeSimulator for a
// second opinion). The controller's QP uses ControlVariant's model with the simulated
// robot's state mapped onto it (spring deflections folded or dropped), as the reference
// pipeline does: a QP with the springs in it spends its effort fighting the fast passive
// spring modes at every lift-off (measured: torques saturate within 10 ms and the stance
// foot slips). The planner's input comes from the QP model as well (see
// BasicWalkOptions::plannerStateFromSimulatedModel).
#include <Eigen/Core>

#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "romrl/core/explicit_instantiation.hpp"
#include "romrl/control/cassie_controllers.hpp"  // the controller's instantiation mode
#include "romrl/control/walking/walking_controller.hpp"
#include "romrl/env/environment.hpp"
#include "romrl/env/episode_outcome.hpp"
#include "romrl/env/observation.hpp"
#include "romrl/env/walk_options.hpp"
#include "romrl/robot/state_map.hpp"
#include "romrl/rom/embedding.hpp"
#include "romrl/sim/rollout_log.hpp"
#include "romrl/sim/simbody_native.hpp"  // the second simulator's standard loop below
#include "romrl/sim/simulator.hpp"
#include "romrl/sim/simulator_concept.hpp"
#include "romrl/sim/standing_pose.hpp"

namespace romrl {

template <RobotSimulator Sim = Simulator<Springed>, class ControlVariant = FixedSpring>
class CassieWalkingEnv {
 public:
  using Simulator = Sim;
  using SimModel = typename Sim::Model;
  using ControlModel = CassieModel<ControlVariant>;
  using Controller = control::WalkingController<ControlModel>;
  using Options = BasicWalkOptions<typename Sim::Options>;
  using Task = PlannerTask;
  using Observation = WalkingObservation;
  using Action = Plan;

  CassieWalkingEnv(const SimModel& simModel, const ControlModel& controlModel, Options options = {});

  // Starts an episode on `task` from a standing pose on its incline. Returns the first
  // observation; if the task or options are invalid or no standing state exists, the
  // episode is over at once (outcome() Diverged, message() says why).
  const Observation& reset(const Task& task);
  // One policy step with `action`. After a terminal step, further steps do nothing.
  StepResult step(const Action& action) { return step(action, nullptr, NoObserver{}); }
  // The same, recording the simulator's rows into `log` (when the simulator supports a
  // log) and calling observer(t, simData, controller) after every control tick (for
  // traces and replays; it must not throw; it makes the loop evaluate the simulated
  // model at every tick).
  template <class Observer>
  StepResult step(const Action& action, RolloutLog* log, Observer&& observer);

  const Observation& observation() const noexcept { return obs_; }
  bool done() const noexcept { return done_; }
  Outcome outcome() const noexcept { return outcome_; }  // Running = no fall so far
  // How a terminated episode ended, for the learning layer: a fall is Fallen, anything else
  // (a diverged simulation, a refused setup) Diverged.
  EpisodeOutcome episodeOutcome() const noexcept {
    return outcome_ == Outcome::Fallen ? EpisodeOutcome::Fallen : EpisodeOutcome::Diverged;
  }
  const std::string& message() const noexcept { return message_; }
  double time() const noexcept { return sim_ ? sim_->time() : 0.0; }  // simulated time reached
  const Task& task() const noexcept { return task_; }  // as the episode runs it: walkTask(reset's task)
  const Options& options() const noexcept { return options_; }
  // The episode's length from the next reset() on: time limit and unscored warm-up, s. The
  // rest of the options is fixed at construction (the state map and the embedding are built
  // from it, and a walk's records are read against it).
  void setEpisodeLength(double duration, double warmup) noexcept {
    options_.duration = duration;
    options_.warmup = warmup;
  }

  // Episode records.
  const std::vector<StepRecord>& steps() const noexcept { return steps_; }
  double torqueCost() const noexcept { return torqueCost_; }  // ∫ uᵀu dt, N²m²s
  long ticks() const noexcept { return tick_; }
  long qpFailures() const noexcept { return qpFailures_; }
  const StageTimes& times() const noexcept { return times_; }  // simulation, model, qp
  const std::vector<double>& qpSolveSeconds() const noexcept { return qpSeconds_; }
  const RewardTerms& lastReward() const noexcept { return lastReward_; }

  const SimModel& simModel() const noexcept { return simModel_; }
  const ControlModel& controlModel() const noexcept { return controlModel_; }
  // Valid after a successful reset().
  Sim& simulator() { return *sim_; }
  Controller& controller() { return *ctrl_; }
  const Controller& controller() const { return *ctrl_; }

  // The observer that observes nothing: step() recognizes it by type and then sets the
  // simulated model's state only on the ticks that read it (touchdowns), not every tick.
  // Wrappers that forward "no observer" (WalkingLoop) must pass this type, not their own.
  struct NoObserver {
    void operator()(double, typename SimModel::Data&, const Controller&) const noexcept {}
  };

 private:
  void end(Outcome o, std::string why);
  void observe();  // fills obs_ from the simulator's current state
  template <class Observer>
  void controlTick(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v, Eigen::Ref<Eigen::VectorXd> u,
                   Observer& observer);
  void recordTouchdown(double t, typename SimModel::Data& sd, Side stance);

  const SimModel& simModel_;
  const ControlModel& controlModel_;
  Options options_;
  StateMap map_;
  typename SimModel::Data simData_;
  typename ControlModel::Data controlData_;
  RomEmbedding<SimModel> embedding_;
  EmbeddingData embeddingData_;
  Eigen::VectorXd qc_, vc_;
  std::optional<Sim> sim_;
  std::optional<Controller> ctrl_;

  // Episode state.
  Task task_{};
  Observation obs_{};
  Outcome outcome_ = Outcome::Diverged;
  std::string message_ = "reset() not called";
  bool done_ = true;
  long tick_ = 0, plannerEvery_ = 50, delayTicks_ = 0, pendingDue_ = -1, qpFailures_ = 0;
  Plan pending_;
  double yaw0_ = 0.0, yawPrev_ = 0.0, yawUnwrapped_ = 0.0;  // the pelvis yaw, continuous over turns
  bool haveYaw0_ = false;
  control::GaitState lastState_{};
  double stepCost_ = 0.0, stepStart_ = 0.0, torqueCost_ = 0.0, controllerSeconds_ = 0.0;
  bool simSet_ = false;  // simData_ holds this tick's state
  std::vector<StepRecord> steps_;
  StageTimes times_{};
  std::vector<double> qpSeconds_;
  RewardTerms lastReward_{};
};

static_assert(Environment<CassieWalkingEnv<>>, "CassieWalkingEnv must model romrl::Environment");

// The standard closed loop: springed Cassie simulated, fixed-spring OSC.
ROMRL_EXTERN_TEMPLATE(class RomEmbedding<CassieModel<Springed>>)
ROMRL_EXTERN_TEMPLATE(class RomEmbedding<CassieModel<FixedSpring>>)
ROMRL_EXTERN_TEMPLATE(class CassieWalkingEnv<Simulator<Springed>, FixedSpring>)
ROMRL_EXTERN_TEMPLATE(StepResult CassieWalkingEnv<romrl::Simulator<Springed>, FixedSpring>::step(
    const Plan&, RolloutLog*, CassieWalkingEnv<romrl::Simulator<Springed>, FixedSpring>::NoObserver&&))
// The same loop on Simbody's own integrators (SimulatorKind::SimbodyNative), which every
// program with a --simulator choice instantiates too.
ROMRL_EXTERN_TEMPLATE(class SimbodyNativeSimulator<Springed>)
ROMRL_EXTERN_TEMPLATE(class CassieWalkingEnv<SimbodyNativeSimulator<Springed>, FixedSpring>)
ROMRL_EXTERN_TEMPLATE(StepResult CassieWalkingEnv<SimbodyNativeSimulator<Springed>, FixedSpring>::step(
    const Plan&, RolloutLog*, CassieWalkingEnv<SimbodyNativeSimulator<Springed>, FixedSpring>::NoObserver&&))

}  // namespace romrl

#include "romrl/env/cassie_walking_env_impl.hpp"
