#pragma once
// The learning loop of the paper (Algorithms 1 and 2): an optimizer over θ, a curriculum
// over tasks, and rollouts of an environment with a parametric policy.
//
//   per generation g:
//     candidates θ_1..θ_λ = optimizer.ask()
//     tasks γ_1..γ_N      = curriculum.sample(rng)              (the same for every θ_k)
//     R_ki                = episode return of θ_k on γ_i        (λ·N rollouts, in parallel)
//     J(θ_k)              = Σ_i R_ki / N;  optimizer.tell(−J)    (CMA-ES minimises; the paper's
//                           fitness, or per-task ranks: settings.fitness, learn/fitness.hpp)
//     curriculum.record(success of every rollout); every N_c generations it grows
//     logs, θ files and a checkpoint (atomically) → a run killed at any moment resumes
//     bit-identically from the last finished generation
//
// Composed by the user in one translation unit:
//   Trainer<optim::CmaEs<90>, CassieWalkingEnv<>, RomPolicy<LipMonomial2>> trainer(es, curriculum, settings);
//   RolloutWorkers<CassieWalkingEnv<>, RomPolicy<LipMonomial2>> workers(n, makeEnv, makePolicy);
//   ThreadedEvaluator evaluator(n, std::ref(workers));     // or MpiEvaluator (ranks × threads)
//   trainer.train(evaluator, callbacks...);
//
// Callbacks are found by detection (all optional):
//   bool onGeneration(const Trainer&, const GenerationRecord&)   (return true to stop; or void)
//   void onRollout(std::size_t done, std::size_t total)           (live progress within a generation)
//   void onCheckpoint(const Trainer&, const std::string& path)
//
// Output folder (settings.outDir; every path of it in learn/run_folder.hpp: RunFolder):
//   generations.csv  generation,best_return,mean_return,median_return,sigma,active_tasks,
//                    sampled_tasks,success_rate,rollouts,mean_distance,validation_return,
//                    signal,seconds,rss_mb,peak_rss_mb,commit (signal: the split-half rank
//                    correlation of the fitness, learn/selection_signal.hpp; a run started
//                    before it existed keeps its columns)
//   rollouts.csv     generation,candidate,task,stride,turning,incline,return,outcome,steps,
//                    viable,cost (1/0 and the viable gait's torque cost H with a judge of the
//                    gait, RolloutWorkers' Judge, else empty; a run started before they
//                    existed keeps its columns: layout 4 has viable only)
//   validation.csv   generation,validation_return,success_rate,return_0,…  (the learned
//                    estimate, the optimizer's mean, on the fixed validation tasks)
//   guard.csv        generation,viable_stride_turning,viable_stride_incline,lost,gained,action,
//                    sigma,lost_tasks (with settings.guardEvery: the region guard's checks;
//                    generation 0 is θ0's, which sets the region)
//   theta/gen_<g>.csv (the generation's best candidate), theta/mean_<g>.csv (the optimizer's
//   mean after it: the learned estimate), theta/best.csv (the best J so far), theta/mean.csv
//   checkpoint/state.bin, state_<g>.bin, optimizer_<g>.bin (the last few generations)
// Every column but the last four of generations.csv is a function of the seed alone.
//
// Durability: logs and θ files are fsynced before the checkpoint that records their
// lengths, and the last settings.keepCheckpoints checkpoints are kept. A copy of the folder
// taken at any instant (files copied at different moments) resumes from the newest
// checkpoint that its logs cover. One process at a time holds the folder (a lock file).
#include <Eigen/Core>

#include <atomic>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "romrl/core/file_lock.hpp"
#include "romrl/core/rng.hpp"
#include "romrl/core/timer.hpp"
#include "romrl/env/environment.hpp"
#include "romrl/learn/curriculum.hpp"
#include "romrl/learn/episode.hpp"
#include "romrl/learn/fitness.hpp"
#include "romrl/learn/rollout_evaluator.hpp"
#include "romrl/learn/run_folder.hpp"
#include "romrl/env/task_grid.hpp"
#include "romrl/optim/optimizer.hpp"

namespace romrl::learn {

// Task: the environment's task type (Trainer<O, Env, Pol>::Settings names it).
template <GridTaskType Task>
struct TrainerSettings {
  std::string outDir;              // where logs, θ files and checkpoints go (created)
  long generations = 30;           // stop after this many (a resumed run continues to it)
  long maxRollouts = 0;            // and after the generation that reaches this many rollouts (0 = no limit)
  std::uint64_t seed = 1;          // task sampling; the optimizer has its own seed
  Task taskTemplate{};             // every grid task is this with the grid's coordinates set
  bool thetaPerGeneration = true;  // theta/gen_<g>.csv and theta/mean_<g>.csv for every generation
  bool checkpoints = true;
  int keepCheckpoints = 3;         // checkpoints kept (≥ 1): older copies of the folder stay resumable
  // The learned estimate (the optimizer's mean) on fixed tasks every validationEvery
  // generations (0 = never) and before the first: a learning curve free of the sampled
  // tasks' noise. Each is taskTemplate at these coordinates.
  std::vector<TaskCoordinates> validationTasks;
  long validationEvery = 0;
  std::string buildId;             // written per generation (the `commit` column): which build ran it
  // What the optimizer ranks (learn/fitness.hpp): the paper's mean return, or per-task ranks.
  FitnessKind fitness = FitnessKind::MeanReturn;
  // The region guard (0 = off): every guardEvery generations the learned estimate walks
  // every grid task (judged rollouts: RolloutResult::viable); if a plane of the grid has
  // fewer viable cells than θ0 has there, the optimizer goes back to its state at the last
  // check it passed, with σ times guardShrink, and the run goes on from there (guard.csv logs
  // every check). The
  // training reward does not see a gait's regularity, so a learner may trade viable cells for
  // return; the guard keeps the region that θ0 has. Needs an optimizer that can be copied
  // (and, for the shrink, scaleSigma).
  long guardEvery = 0;
  double guardShrink = 0.5;
};

// One generation, as its row of generations.csv.
struct GenerationRecord {
  long generation = 0;             // 1, 2, …
  double best = 0.0, mean = 0.0, median = 0.0;  // of J over the candidates
  double sigma = 0.0;              // the optimizer's step size after tell (NaN if it has none)
  int activeTasks = 0, sampledTasks = 0;
  double successRate = 0.0;        // of this generation's rollouts
  long rollouts = 0;               // this generation's
  double meanDistance = 0.0;       // ‖mean − θ0‖ after this generation
  double validationReturn = std::numeric_limits<double>::quiet_NaN();  // NaN: not validated this generation
  // Split-half rank correlation of the fitness over this generation's tasks (NaN with < 2
  // tasks that tell the candidates apart): whether the selection carries signal.
  double signal = std::numeric_limits<double>::quiet_NaN();
  int scoredTasks = 0;             // tasks that entered the fitness (task-ranks leaves out all-fall tasks)
  int guardLost = -1;              // the region guard's check after it: cells lost (−1: not checked)
  bool rolledBack = false;         // … and the optimizer went back to the last state that passed
  double seconds = 0.0;            // wall time of this generation (not reproducible)
  double rssMb = 0.0, peakRssMb = 0.0;  // resident memory after it, now and at most (not reproducible)
  std::vector<int> tasks;          // sampled task ids
};

struct TrainResult {
  long generations = 0;     // completed, in total
  bool interrupted = false; // stopped by the stop flag (the last checkpoint is the last finished generation)
  bool stoppedByCallback = false;
  double bestReturn = 0.0;  // best J seen
  Eigen::VectorXd bestTheta;     // the candidate with that J (over that generation's tasks only)
  Eigen::VectorXd learnedTheta;  // the learned estimate: the optimizer's mean (bestTheta if it has none)
};

// Thrown by resume() when another process holds the output folder.
class RunLockedError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {
struct GenerationScores;  // trainer_impl.hpp
}

template <optim::Optimizer O, class Env, class Pol>
class Trainer {
  static_assert(Environment<Env>, "Trainer<O, Env, Pol>: Env must model romrl::Environment (reset, step, observation)");
  static_assert(ParametricPolicy<Pol, Env>,
                "Trainer<O, Env, Pol>: Pol must model romrl::ParametricPolicy for Env (act, reset, setParameters)");
  static_assert(GridTaskType<typename Env::Task>,
                "Trainer<O, Env, Pol>: the curriculum makes Env::Task from grid points; Env::Task must model "
                "romrl::GridTaskType (withCoordinates(task, stride, turning, incline) found by ADL)");

 public:
  using Task = typename Env::Task;
  using Settings = TrainerSettings<Task>;
  // Reads 1 … 3 (their logs keep their own columns: 1 without validation, 2 without signal);
  // 4 adds the region guard's state.
  static constexpr std::uint32_t kStateVersion = 4;
  // The logs' layout a new run writes (the state records the one a run started with): 3
  // added generations.csv's signal, 4 rollouts.csv's viable, 5 its cost.
  static constexpr std::uint32_t kLogLayout = 5;

  Trainer(O optimizer, Curriculum curriculum, Settings settings);

  // Continues the run saved in settings.outDir from its newest checkpoint that the logs
  // cover (returns true), or starts a new one (false). Takes the folder's lock first
  // (RunLockedError names the holder's PID). Throws std::runtime_error, saying what is
  // wrong with each checkpoint, when none is usable, and when the folder holds logs of
  // several generations but no checkpoint.
  bool resume();
  // Reads the folder as resume() would — the newest usable checkpoint and the optimizer
  // state — without the lock and without touching any file: whether it would resume, and at
  // which generation (generation()). Throws as resume() does; false for a folder with no
  // checkpoint.
  bool check();
  // What resume() or check() did, for the program to print ("" for a new run).
  const std::string& resumeNote() const noexcept { return resumeNote_; }

  // Trains until settings.generations (or settings.maxRollouts), the optimizer's own stop, a
  // callback's stop or the stop flag. Rollouts run through `evaluator` (a RolloutEvaluator).
  template <class Evaluator, class... Callbacks>
  TrainResult train(Evaluator& evaluator, Callbacks&&... callbacks);

  // Set (e.g. from a signal handler), the running generation is abandoned at its next
  // decision and train() returns; nothing of that generation is kept. Without one, train()
  // reads its evaluator's (ThreadedEvaluator::setStopFlag, the one place a run wires it).
  void setStopFlag(const std::atomic<bool>* stop) noexcept { stop_ = stop; }

  const O& optimizer() const noexcept { return opt_; }
  const Curriculum& curriculum() const noexcept { return curriculum_; }
  const Settings& settings() const noexcept { return settings_; }
  long generation() const noexcept { return generation_; }  // completed
  long rollouts() const noexcept { return rollouts_; }
  double elapsedSeconds() const noexcept { return elapsed_; }
  double bestReturn() const noexcept { return bestReturn_; }
  const Eigen::VectorXd& bestTheta() const noexcept { return bestTheta_; }
  // The learned estimate: the optimizer's mean (the best candidate if it has none).
  Eigen::VectorXd learnedTheta() const;
  const Eigen::VectorXd& initialMean() const noexcept { return theta0_; }
  double lastValidationReturn() const noexcept { return lastValidation_; }  // NaN before the first
  RunFolder folder() const { return {settings_.outDir}; }  // the run's files
  std::string statePath() const { return folder().state(); }
  // The tasks of one generation as the environments get them.
  std::vector<Task> tasksOf(const std::vector<int>& ids) const;

 private:
  template <class Archive>
  void serializeState(Archive& ar, std::uint32_t version);
  bool validating() const noexcept;
  void openLogs(bool fresh);
  bool loadCheckpoint(const std::string& path, std::string& why);
  bool loadNewest(bool writable);
  template <class Evaluator>
  bool validate(Evaluator& evaluator, const Eigen::VectorXd& theta, long generation, std::string& row);
  template <class Evaluator>
  bool validateStart(Evaluator& evaluator);
  template <class Evaluator>
  bool guardStart(Evaluator& evaluator);
  template <class Evaluator>
  bool guardCheck(Evaluator& evaluator, long g, int& lost, bool& rolledBack);
  template <class Evaluator>
  bool viableOn(Evaluator& evaluator, const Eigen::VectorXd& theta, const std::vector<int>& ids,
                std::vector<int>& notViable);
  template <class Evaluator, class Batch>
  bool tellAndValidate(Evaluator& evaluator, const Batch& batch, const typename O::FitnessVector& fitness, long g,
                       bool validateNow, std::string& validationRow, int& guardLost, bool& rolledBack);
  GenerationRecord keepGeneration(long g, const Rng& taskRng, const Eigen::MatrixXd& thetas,
                                  const detail::GenerationScores& scores, const std::vector<int>& ids, bool validated,
                                  const Stopwatch& sw);
  void writeGeneration(const GenerationRecord& rec, const Eigen::MatrixXd& thetas, const std::vector<double>& J,
                       const std::vector<RolloutResult>& results, const std::vector<int>& ids,
                       const std::string& validationRow);
  void saveCheckpoint();

  O opt_;
  Curriculum curriculum_;
  Settings settings_;
  Rng taskRng_;
  long generation_ = 0, rollouts_ = 0;
  double elapsed_ = 0.0;
  double bestReturn_ = 0.0;
  bool haveBest_ = false;
  Eigen::VectorXd bestTheta_;
  std::uint64_t generationsBytes_ = 0, rolloutsBytes_ = 0;  // the logs' sizes at the last checkpoint
  std::uint64_t validationBytes_ = 0;
  Eigen::VectorXd theta0_;         // the optimizer's mean before the first generation
  double lastValidation_ = std::numeric_limits<double>::quiet_NaN();
  // The region guard: θ0's viable grid tasks, the optimizer's state at the last check passed
  // (and at which generation), the rollbacks so far, guard.csv's size at the last checkpoint.
  bool guardReady_ = false;
  std::vector<int> guardRegion_;
  std::optional<O> guardSnapshot_;
  long guardPassed_ = 0, guardRollbacks_ = 0;
  std::uint64_t guardBytes_ = 0;
  std::string guardRow_;  // this generation's guard.csv line, written with the generation
  bool guardSnapshotLoad_ = false;  // while loading: the state names a guard_<g>.bin
  std::uint32_t logColumns_ = kLogLayout;  // the logs' layout the run started with (1 … kLogLayout)
  std::string resumeNote_;
  std::shared_ptr<FileLock> lock_;  // shared: a Trainer stays movable
  const std::atomic<bool>* stop_ = nullptr;
};

}  // namespace romrl::learn

#include "romrl/learn/trainer_impl.hpp"
