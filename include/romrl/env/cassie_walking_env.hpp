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
// fall or a diverging simulation ends the episode (terminated) with a message. It holds
// only what the dynamics and the reward need; what a walk records (touchdown records, the
// 100 Hz log, the replay, stage times) are observers of the episode driver
// (env/episode.hpp, env/walk_observers.hpp), which step(action, observers) calls:
//
//   void onTickStart(const Env&)                        at the start of every control tick
//   void onControlTick(const Env&, const ControlTick&)  after the controller's tick
//   void onTouchdown(const Env&, const Touchdown&)      at the end of every single support
//   RolloutLog* rolloutLog()                            where the simulator writes its rows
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
#include "romrl/env/episode.hpp"
#include "romrl/env/episode_outcome.hpp"
#include "romrl/env/observation.hpp"
#include "romrl/env/walk_options.hpp"
#include "romrl/env/walking_task.hpp"
#include "romrl/robot/state_map.hpp"
#include "romrl/rom/embedding.hpp"
#include "romrl/sim/rollout_log.hpp"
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
  using Task = WalkingTask;  // the command; the planner's input is plannerTask()
  using Observation = WalkingObservation;
  using Action = Plan;

  CassieWalkingEnv(const SimModel& simModel, const ControlModel& controlModel, Options options = {});

  // Starts an episode on `task` from a standing pose on its incline. Returns the first
  // observation; if the task or options are invalid or no standing state exists, the
  // episode is over at once (outcome() Diverged, message() says why). The planner's input
  // is made here, and only here (plannerTaskFor): the controller's step duration, and the
  // simulated robot's reference CoM height where the task's is 0.
  const Observation& reset(const Task& task);
  // One policy step with `action`. After a terminal step, further steps do nothing.
  StepResult step(const Action& action) {
    ObserverSet<> none;
    return step(action, none);
  }
  // The same, calling the observers' events (above) as the control ticks run. An observer
  // must not throw. The simulated model is evaluated at a tick's state only when an
  // observer asks for it (ControlTick::simData(); a touchdown's).
  template <class... Os>
  StepResult step(const Action& action, ObserverSet<Os...>& observers);

  // What onControlTick sees: the tick's state, the controller's command (the simulator
  // saturates it: the torques the robot receives are observation().u after the step) and
  // the controller with its model at this state.
  struct ControlTick {
    double t;
    const Eigen::VectorXd& q;
    const Eigen::VectorXd& v;
    const Eigen::Ref<Eigen::VectorXd>& u;
    control::QpStatus status;
    const Controller& controller;
    const ControlModel& controlModel;
    typename ControlModel::Data& controlData;  // non-const: queries fill its caches
    // The simulated model at the tick's state (set on the first call of the tick).
    typename SimModel::Data& simData() const { return env.simStateAt(q, v); }
    CassieWalkingEnv& env;
  };
  // What onTouchdown sees: the end of a single support on `stance`.
  struct Touchdown {
    double t;
    Side stance;
    typename SimModel::Data& simData;  // the simulated model at the tick's state
    const Controller& controller;
  };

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
  const Task& task() const noexcept { return task_; }  // reset()'s task
  // The task as the planner and the controller are given it (also observation().plannerTask).
  const PlannerTask& plannerTask() const noexcept { return plannerTask_; }
  // The simulated robot's reference CoM height (referenceComHeight; NaN if its standing pose
  // does not converge): what a task with CoM height 0 walks at. Solved once, on first use.
  double referenceComHeight();
  const Options& options() const noexcept { return options_; }
  // The episode's length from the next reset() on: time limit and unscored warm-up, s. The
  // rest of the options is fixed at construction (the state map and the embedding are built
  // from it, and a walk's records are read against it).
  void setEpisodeLength(double duration, double warmup) noexcept {
    options_.duration = duration;
    options_.warmup = warmup;
  }

  long ticks() const noexcept { return tick_; }  // control ticks run
  const RewardTerms& lastReward() const noexcept { return lastReward_; }

  const SimModel& simModel() const noexcept { return simModel_; }
  const ControlModel& controlModel() const noexcept { return controlModel_; }
  // Valid after a successful reset().
  Sim& simulator() { return *sim_; }
  Controller& controller() { return *ctrl_; }
  const Controller& controller() const { return *ctrl_; }
  // The ROM embedding on the simulated model (feet, for the touchdown records).
  const RomEmbedding<SimModel>& embedding() const noexcept { return embedding_; }

 private:
  void end(Outcome o, std::string why);
  void observe();  // fills obs_ from the simulator's current state
  template <class... Os>
  void controlTick(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v, Eigen::Ref<Eigen::VectorXd> u,
                   ObserverSet<Os...>& observers);
  typename SimModel::Data& simStateAt(const Eigen::VectorXd& q, const Eigen::VectorXd& v);

  static StateMap makeStateMap(const SimModel& simModel, const ControlModel& controlModel, const Options& o);

  // Configuration: the two models (shared, immutable), the options (fixed at construction
  // but for the episode length: setEpisodeLength), the state map and the ROM embedding.
  const SimModel& simModel_;
  const ControlModel& controlModel_;
  Options options_;
  const StateMap map_;
  const RomEmbedding<SimModel> embedding_;

  // Workspace: the models' data, the mapped state, this episode's simulator and controller
  // (made by reset()), the reference CoM height (solved once), and the episode's state.
  typename SimModel::Data simData_;
  typename ControlModel::Data controlData_;
  EmbeddingData embeddingData_;
  Eigen::VectorXd qc_, vc_;
  std::optional<Sim> sim_;
  std::optional<Controller> ctrl_;
  std::optional<double> referenceComHeight_;
  Task task_{};
  PlannerTask plannerTask_{};
  Observation obs_{};
  Outcome outcome_ = Outcome::Diverged;
  std::string message_ = "reset() not called";
  bool done_ = true;
  long tick_ = 0, plannerEvery_ = 50, delayTicks_ = 0, pendingDue_ = -1;
  Plan pending_;
  control::GaitState lastState_{};  // the gait state of the last tick (touchdowns)
  bool simSet_ = false;             // simData_ holds this tick's state
  RewardTerms lastReward_{};
};

static_assert(Environment<CassieWalkingEnv<>>, "CassieWalkingEnv must model romrl::Environment");

// The standard closed loop: springed Cassie simulated, fixed-spring OSC (the same on
// Simbody's own integrators: env/simbody_native_walk.hpp).
ROMRL_DECLARE_INSTANCES(ROMRL_INSTANCES_EMBEDDING)
ROMRL_DECLARE_INSTANCES(ROMRL_INSTANCES_WALKING_ENV)

}  // namespace romrl

#include "romrl/env/cassie_walking_env_impl.hpp"
