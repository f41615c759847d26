// train: learns the θ of a reduced-order model by CMA-ES over closed-loop walking
// rollouts of the springed Cassie (the paper's Algorithms 1 and 2), with a curriculum over
// stride, turning rate and incline. Crash-safe: every generation is checkpointed, and
// `train --resume DIR` continues bit for bit. `train --help` lists every flag.
//
//   train                              the main job: the initial curriculum, 30 generations
//   train --paper --out runs/paper     the paper's experiment (1857 generations)
//   train --resume runs/paper          continue a run (after a kill, Ctrl-C or the end)
//   mpirun -np R train …               ranks × threads (when built with MPI)
//
// Exit status: 0 done or interrupted (resumable), 1 a run-time failure, 2 bad arguments or model file.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <csignal>
#include <cstdarg>
#include <ctime>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <unistd.h>

#include "common/cli.hpp"
#include "romrl/core/file_lock.hpp"
#include "romrl/core/workers.hpp"
#include "romrl_build_id.h"
#include "romrl/env.hpp"
#include "romrl/eval/landscape.hpp"
#include "romrl/learn/evaluator_factory.hpp"  // threads or MPI ranks (with romrl::mpi)
#include "romrl/learn/learning_curve.hpp"
#include "romrl/learn/model_comparison.hpp"
#include "romrl/learn/train_config_json.hpp"
#include "romrl/learn/rollout_evaluator.hpp"
#include "romrl/learn/rollout_workers.hpp"
#include "romrl/learn/run_folder.hpp"
#include "romrl/learn/train_setup.hpp"
#include "romrl/learn/trainer.hpp"
#include "romrl/optim.hpp"
#include "romrl/rom.hpp"
#include "romrl/rom/registry.hpp"
#include "romrl/viz/walk_replay.hpp"

using namespace romrl;

namespace {

// Every setting of a run (learn/train_config.hpp): written to DIR/config.json, read back by
// --config and --resume.
using learn::TrainConfig;

// The console's lines also go to DIR/train.log (appended), so a run's folder keeps its log.
std::FILE* gLog = nullptr;
[[gnu::format(printf, 1, 2)]] void say(const char* fmt, ...) {
  std::va_list a, b;
  va_start(a, fmt);
  va_copy(b, a);
  std::vprintf(fmt, a);
  std::fflush(stdout);
  if (gLog) {
    std::vfprintf(gLog, fmt, b);
    std::fflush(gLog);
  }
  va_end(b);
  va_end(a);
}

std::atomic<bool> gStop{false};

bool launchedByMpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(v)) return true;
  return false;
}
extern "C" void onSignal(int) { gStop.store(true); }

std::string duration(double s) {
  char b[64];
  if (!std::isfinite(s) || s < 0) return "?";
  const long t = std::lround(s);
  if (t >= 3600) std::snprintf(b, sizeof b, "%ldh%02ldm", t / 3600, (t / 60) % 60);
  else if (t >= 60) std::snprintf(b, sizeof b, "%ldm%02lds", t / 60, t % 60);
  else std::snprintf(b, sizeof b, "%lds", t);
  return b;
}

// One line per generation; on a terminal, a live bar within the generation.
struct Progress {
  long target = 0;
  long startGeneration = 0;
  double startElapsed = 0.0;
  bool tty = false, quiet = false;
  long generation = 0;
  template <class T>
  Progress(const T& trainer, bool quietRun)
      : target(trainer.settings().generations), startGeneration(trainer.generation()),
        startElapsed(trainer.elapsedSeconds()), tty(::isatty(::fileno(stderr)) != 0), quiet(quietRun),
        generation(trainer.generation()) {}
  void onRollout(std::size_t done, std::size_t total) {
    if (!tty || quiet) return;
    std::fprintf(stderr, "\r  generation %ld: %zu/%zu rollouts", generation + 1, done, total);
    std::fflush(stderr);
  }
  template <class T>
  void onGeneration(const T& tr, const learn::GenerationRecord& r) {
    generation = r.generation;
    // A long run's curve stays current (every 10 generations; gnuplot takes a fraction of a second).
    if (r.generation % 10 == 0) (void)learn::renderLearningCurve(tr.settings().outDir);
    if (quiet) return;
    if (tty) std::fprintf(stderr, "\r%60s\r", "");
    const double el = tr.elapsedSeconds();
    const double per = (el - startElapsed) / static_cast<double>(std::max(1L, r.generation - startGeneration));
    char val[48] = "";
    if (std::isfinite(r.validationReturn)) std::snprintf(val, sizeof val, "  validation %8.3f", r.validationReturn);
    char sig[32] = "";
    if (std::isfinite(r.signal)) std::snprintf(sig, sizeof sig, "  signal %+.2f", r.signal);
    char guard[40] = "";
    if (r.rolledBack) std::snprintf(guard, sizeof guard, "  guard: %d lost, rolled back", r.guardLost);
    else if (r.guardLost >= 0) std::snprintf(guard, sizeof guard, "  guard: kept");
    say("gen %4ld/%ld  best %8.3f  mean %8.3f  median %8.3f  sigma %.2e  |m-θ0| %.3f%s  tasks %3d (N=%d)  "
                "success %5.1f%%%s%s  %5.1f rollouts/s  elapsed %s  ETA %s\n",
                r.generation, target, r.best, r.mean, r.median, r.sigma, r.meanDistance, val, r.activeTasks,
                r.sampledTasks, 100.0 * r.successRate, sig, guard,
                r.seconds > 0 ? static_cast<double>(r.rollouts) / r.seconds : 0.0, duration(el).c_str(),
                duration(per * static_cast<double>(target - r.generation)).c_str());
  }
};

using Env = CassieWalkingEnv<>;


struct Run {
  TrainConfig cfg;
  std::string out;
  bool resume = false;
  int workers = 0;
  bool quiet = false;
  bool compare = true;
  bool check = false;                           // --check: say whether --resume would work, change nothing
  int replayGeneration = -1;                    // ≥ 0: write that generation's replay and exit
  std::vector<double> replayTask{0.1, 0.0, 0.0};  // stride, turning rate, incline
  std::string replayFile;                       // default OUT/replay/gen_<g>.html
};

// The best θ of one generation (OUT/theta/gen_<g>.csv) walking one task for a training
// episode, as a self-contained HTML replay (docs/replay.md).
template <class A>
int writeGenerationReplay(const Run& run, const WalkOptions& wo, WalkingTask task) {
  const std::string g = std::to_string(run.replayGeneration);
  const learn::RunFolder folder{run.out};
  const std::string thetaPath = folder.bestTheta(run.replayGeneration);
  const ThetaFile tf = readThetaCsv(thetaPath, {ReducedOrderModel<A>::kParameters});
  if (!tf.ok()) {
    std::fprintf(stderr, "train: --replay-generation: %s\n", tf.message.c_str());
    return 2;
  }
  task = withCoordinates(task, run.replayTask[0], run.replayTask[1], run.replayTask[2]);
  const std::string path = run.replayFile.empty() ? folder.replay(run.replayGeneration) : run.replayFile;
  std::error_code ec;
  if (const auto dir = std::filesystem::path(path).parent_path(); !dir.empty()) std::filesystem::create_directories(dir, ec);
  const WalkResult r = viz::writeWalkReplay<A>(path, tf.values, task, wo, "Cassie, generation " + g + "'s best θ (" + run.out + ")");
  std::printf("replay: %s (generation %s, stride %+.2f m, turning %+.2f rad/s, incline %+.2f rad, %.1f s: %s)\n",
              path.c_str(), g.c_str(), task.strideLength, task.turningRate, task.groundIncline, wo.duration,
              r.walked() ? "walked" : r.message.c_str());
  return 0;
}

// --check: reads the folder as a resume would and says what it found; writes nothing.
template <class T>
int checkRun(T& trainer, const Run& run) {
  if (!trainer.check()) {
    std::fprintf(stderr, "train: %s has no checkpoint (a resume would start the run anew)\n", run.out.c_str());
    return 1;
  }
  std::printf("%s: resumes at generation %ld of %ld (%ld rollouts, %s of training; last validation %.4f)%s%s\n",
              run.out.c_str(), trainer.generation(), run.cfg.generations, trainer.rollouts(),
              duration(trainer.elapsedSeconds()).c_str(), trainer.lastValidationReturn(),
              trainer.resumeNote().empty() ? "" : "\n  ", trainer.resumeNote().c_str());
  return 0;
}

// The console log beside the run, DIR/train.log (appended; best effort), opened with a line
// naming the time and the build.
void openRunLog(const std::string& dir) {
  gLog = std::fopen(learn::RunFolder{dir}.log().c_str(), "a");
  if (!gLog) return;
  char b[32];
  const std::time_t t = std::time(nullptr);
  std::strftime(b, sizeof b, "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&t));
  std::fprintf(gLog, "# %s: train, build %s\n", b, ROMRL_BUILD_ID);
}

// The torque cost of θ0 and of the learned θ on the same tasks, as the milestones and the
// paper's cost study measure it: a 10 s walk, the cost over its periodic window after 5 s
// (eval::runCell, N²m²/s); NaN where a walk is not periodic there.
template <class A>
std::vector<std::array<double, 2>> periodicCosts(const Eigen::VectorXd& theta0, const Eigen::VectorXd& learned,
                                                 const std::vector<TaskCoordinates>& at, double comHeight) {
  const Cassie model;
  const CassieFixedSpring qpModel;
  eval::LandscapeOptions opt;
  opt.walk.duration = 10.0;
  opt.viability.settleTime = 5.0;
  opt.comHeight = comHeight;
  std::vector<std::array<double, 2>> out;
  for (const TaskCoordinates& t : at) {
    const eval::CellTask cell{t.turning != 0.0 ? eval::Plane::StrideTurning : eval::Plane::StrideIncline, t.stride,
                              t.turning, t.incline};
    std::array<double, 2> c{};
    for (int k = 0; k < 2; ++k) {
      if (gStop.load()) return {};
      c[static_cast<std::size_t>(k)] =
          eval::runCell<A>(model, qpModel, k == 0 ? theta0 : learned, cell, opt, [](double, const auto&, const auto&) {}).cost;
    }
    out.push_back(c);
  }
  return out;
}

// The learned estimate (the CMA-ES mean, docs/learning.md) against θ0 on the initial
// curriculum's tasks, the same episodes: printed and written to DIR/comparison.csv; then the
// torque cost of both on 10 s walks of the same tasks (periodicCosts).
template <class A, class Evaluator, class T>
void compareWithStart(Evaluator& evaluator, const T& trainer, const Eigen::VectorXd& theta0,
                      const learn::TrainResult& res, const learn::Curriculum& initial, const std::string& dir,
                      double comHeight) {
  const std::vector<int> ids = initial.activeWithoutTwins();
  std::vector<TaskCoordinates> at;
  for (int id : ids) at.push_back(initial.grid().coordinates(id));
  const learn::ModelComparison c = learn::compareOnTasks(evaluator, theta0, res.learnedTheta, trainer.tasksOf(ids), at);
  if (gStop.load()) return;
  if (const std::string path = learn::RunFolder{dir}.comparison(); !learn::writeComparisonCsv(path, c))
    std::fprintf(stderr, "train: cannot write %s\n", path.c_str());
  say("learned = the CMA-ES mean after generation %ld (theta/mean.csv)\n", res.generations);
  say("%8s %8s %8s %14s %14s\n", "stride", "turning", "incline", "return θ0", "return learned");
  for (const learn::TaskComparison& t : c.tasks)
    say("%+8.2f %+8.2f %+8.2f %14.4f %14.4f%s\n", t.task.stride, t.task.turning, t.task.incline, t.a.ret, t.b.ret,
        t.bothSucceeded() ? "" : "  (a fall cut an episode short)");
  say("mean return on the initial tasks: θ0 %.4f, learned %.4f (%+.4f, %+.3f%%)\n", c.meanA, c.meanB, c.change(),
      100.0 * c.relativeChange());
  const std::vector<std::array<double, 2>> cost = periodicCosts<A>(theta0, res.learnedTheta, at, comHeight);
  if (cost.size() != at.size()) return;  // stopped
  say("torque cost, 10 s walks, periodic window after 5 s (N²m²/s; what the milestones compare):\n");
  say("%8s %8s %8s %14s %14s %8s\n", "stride", "turning", "incline", "cost θ0", "cost learned", "ratio");
  double sum = 0.0;
  int both = 0;
  for (std::size_t i = 0; i < at.size(); ++i) {
    const double r = cost[i][1] / cost[i][0];
    say("%+8.2f %+8.2f %+8.2f %14.1f %14.1f %8.4f%s\n", at[i].stride, at[i].turning, at[i].incline, cost[i][0],
        cost[i][1], r, std::isfinite(r) ? "" : "  (not periodic)");
    if (std::isfinite(r)) sum += r, ++both;
  }
  if (both)
    say("mean cost ratio learned / θ0 over the %d tasks both walk periodically: %.4f (%+.2f%%)\n", both, sum / both,
        100.0 * (sum / both - 1.0));
}

// What a training run is started with, beside its evaluator.
struct RunSetup {
  const Run& run;
  const WalkingTask& taskTemplate;  // CoM height 0 = the reference's: each rollout resolves it
  double comHeight;                 // m, the height the rollouts walk at (comHeightOf the template)
  const WalkOptions& wo;
  const Eigen::VectorXd& theta0;
  int workers, ranks;
};

// Resumes the run or starts it anew, writes config.json, opens train.log and says what
// runs. −1: go on; otherwise the exit status.
template <class T>
int openRun(T& trainer, const RunSetup& s) {
  const TrainConfig& cfg = s.run.cfg;
  bool resumed = false;
  try {
    resumed = trainer.resume();
  } catch (const learn::RunLockedError& e) {
    std::fprintf(stderr, "train: %s\n", e.what());
    return 2;
  }
  if (!trainer.resumeNote().empty()) say("train: %s\n", trainer.resumeNote().c_str());
  files::writeDurably(learn::RunFolder{s.run.out}.config(), learn::trainConfigJson(cfg));
  openRunLog(s.run.out);
  say("train: %s, θ ∈ R^%d (%s), %s, λ = %d, σ0 = %g%s, fitness %s, seed %llu, %d worker%s%s\n",
      resumed ? ("resuming at generation " + std::to_string(trainer.generation())).c_str() : "new run",
      static_cast<int>(s.theta0.size()), cfg.rom.c_str(), cfg.optimizer.c_str(), trainer.optimizer().populationSize(), cfg.sigma0,
      cfg.sigmaNormalized ? " (box-normalized)" : "", cfg.fitness.c_str(), static_cast<unsigned long long>(cfg.seed), s.workers,
      s.workers == 1 ? "" : "s", s.ranks > 1 ? (" × " + std::to_string(s.ranks) + " MPI ranks").c_str() : "");
  say("episode: %.1f s warm-up + %d scored steps at 20 Hz; CoM height task %.4f m; output %s\n", cfg.warmup,
      cfg.episodeSteps, s.comHeight, s.run.out.c_str());
  return -1;
}

// The run on rank 0 (or without MPI): --check, or training to the end (or a signal), then
// the learning curve and the comparison with θ0.
template <class Pol, class Evaluator>
int runTraining(Evaluator& evaluator, const RunSetup& s) {
  const TrainConfig& cfg = s.run.cfg;
  const learn::CurriculumOptions co = learn::curriculumOptions(cfg);
  learn::Curriculum curriculum(learn::TaskGrid{}, co);

  learn::Trainer<optim::CmaEs<>, Env, Pol> trainer(learn::makeOptimizer(cfg, s.theta0), std::move(curriculum),
                                                   learn::trainerSettings(cfg, s.run.out, s.taskTemplate, ROMRL_BUILD_ID));
  if (s.run.check) return checkRun(trainer, s.run);
  if (const int status = openRun(trainer, s); status >= 0) return status;

  Progress progress(trainer, s.run.quiet);
  const learn::TrainResult res = trainer.train(evaluator, progress);
  const PlotResult curve = learn::renderLearningCurve(s.run.out);
  if (!curve.rendered) std::fprintf(stderr, "train: %s\n", curve.message.c_str());
  if (res.interrupted) {
    say("interrupted after generation %ld (checkpointed); resume with: train --resume %s\n", res.generations,
        s.run.out.c_str());
    return 0;
  }
  say("done: %ld generations, %ld rollouts, %s of training; best J = %.4f\n", res.generations, trainer.rollouts(),
      duration(trainer.elapsedSeconds()).c_str(), res.bestReturn);
  if (s.run.compare && res.learnedTheta.size() == s.theta0.size()) {
    compareWithStart<typename Pol::Approximator>(evaluator, trainer, s.theta0, res,
                                                 learn::Curriculum(learn::TaskGrid{}, co), s.run.out, s.comHeight);
    if (gStop.load()) return 0;
  }
  say("files: %s\n", learn::RunFolder{s.run.out}.summary().c_str());
  return 0;
}

template <class A>
int train(const Run& run, int ranks, bool useMpi) {
  using Pol = RomPolicy<A>;
  using Rom = ReducedOrderModel<A>;
  const TrainConfig& cfg = run.cfg;
  const Cassie model;
  const CassieFixedSpring qpModel;
  WalkingTask taskTemplate;
  taskTemplate.comHeight = cfg.comHeight;
  const double comHeight = comHeightOf(taskTemplate, model);
  if (!std::isfinite(comHeight)) {
    std::fprintf(stderr, "train: no standing pose for the reference CoM height\n");
    return 1;
  }
  WalkOptions wo;
  wo.warmup = cfg.warmup;
  wo.duration = learn::episodeDuration(cfg, wo.plannerPeriod);
  if (run.replayGeneration >= 0) return writeGenerationReplay<A>(run, wo, taskTemplate);
  const int nWorkers = resolveWorkers(run.workers, "train");
  // Every rollout's gait is judged as a 6 s grid cell's (windows from 1 s into the scored
  // part): viable-ranks and viable-cost rank by it, and rollouts.csv logs it for every fitness.
  ViabilityCriteria gait;
  gait.settleTime = wo.warmup + 1.0;
  learn::RolloutWorkers<Env, Pol, GaitJudge> workers(
      nWorkers, [&] { return std::make_unique<Env>(model, qpModel, wo); },
      [&] { return std::make_unique<Pol>(walkingPlannerOptions(wo.controller)); }, GaitJudge(gait));

  Eigen::VectorXd theta0 = Rom::lipTheta();
  if (!cfg.theta0.empty()) theta0 = readThetaCsv(cfg.theta0, {Rom::kParameters}).values;  // checked in main
  const RunSetup setup{run, taskTemplate, comHeight, wo, theta0, nWorkers, ranks};
  // The ranks of an MPI launch when built with romrl::mpi; else this process's threads.
  const auto parallelism = useMpi && learn::mpiAvailable() ? learn::Parallelism::MpiRanks : learn::Parallelism::Threads;
  return learn::withEvaluator(parallelism, std::ref(workers), &gStop,
                              [&](auto& evaluator) { return runTraining<Pol>(evaluator, setup); });
}

// What the command line said, before the settings are resolved.
struct CommandLine {
  TrainConfig flags;  // the settings' flags (each taken only if given)
  std::vector<std::string> given;  // the settings given, by their config.json names
  std::vector<std::pair<std::string, std::string>> flagNames;  // config.json name → its flag
  std::string resumeDir, configFile, validationTasks, replayTask = "0.1,0,0";
  bool paper = false, noCompare = false, outGiven = false, replayGenerationGiven = false;
  std::string flagOf(const std::string& name) const {
    for (const auto& [n, f] : flagNames)
      if (n == name) return f;
    return name;
  }
};

// Each flag of a setting, by its config.json name (learn::overrideSettings).
using SettingFlags = std::vector<std::pair<CLI::Option*, std::string>>;

// The learner's flags: the optimizer, its step size and box, what it ranks, the guard.
void addLearnerFlags(CLI::App& app, TrainConfig& f, SettingFlags& settingFlags) {
  auto* sig = app.add_option("--sigma0", f.sigma0, "initial CMA-ES step size, in θ units")->check(examples::above(0.0, 1e6));
  auto* sn = app.add_flag("--sigma-normalized", f.sigmaNormalized, "σ0 relative to the box (Optuna >= 3.2's reading)");
  auto* pop = app.add_option("--population", f.population, "λ (0 = 4 + floor(3 ln n))")->check(examples::integer(0, 100000));
  auto* bnd = app.add_option("--bound", f.bound, "box [-bound, bound] on every θ entry")->check(examples::above(0.0, 1e6));
  auto* fit = app.add_option("--fitness", f.fitness,
                             "what CMA-ES ranks: mean-return (the paper's J), task-ranks (per-task ranks, "
                             "all-fall tasks left out), viable-ranks (the same, a periodic on-task gait ranked "
                             "above a walk) or viable-cost (viable gaits ranked by return and torque cost; "
                             "docs/learning.md)")
      ->check(CLI::IsMember({"mean-return", "task-ranks", "viable-ranks", "viable-cost"}));
  auto* opt = app.add_option("--optimizer", f.optimizer,
                             "cmaes (the paper's, full covariance) or sep-cmaes (diagonal covariance, Ros & Hansen 2008)")
      ->check(CLI::IsMember({"cmaes", "sep-cmaes"}));
  auto* grd = app.add_option("--guard-every", f.guardEvery,
                             "the region guard: every this many generations the mean walks the whole grid, and a plane "
                             "with fewer viable cells than θ0's rolls the optimizer back with σ halved (0 = off; "
                             "docs/learning.md)")
      ->check(examples::integer(0, 1000000));
  auto* shr = app.add_option("--guard-shrink", f.guardShrink, "σ's factor at each rollback of the guard")
      ->check(examples::above(0.0, 1.0));
  settingFlags.insert(settingFlags.end(), {{sig, "sigma0"}, {sn, "sigmaNormalized"}, {pop, "population"}, {bnd, "bound"},
                                           {fit, "fitness"}, {opt, "optimizer"}, {grd, "guardEvery"},
                                           {shr, "guardShrink"}});
}

// Parses the flags into `run` and `c`; ≥ 0: exit with that status (help, or a bad flag).
int parseCommandLine(int argc, char** argv, int rank, Run& run, CommandLine& c) {
  CLI::App app{"train: learn a reduced-order model's θ by CMA-ES over closed-loop Cassie walking (Algorithms 1-2)", "train"};
  app.option_defaults()->always_capture_default();
  app.add_option("--out", run.out, "output folder (created)");
  app.add_option("--resume", c.resumeDir, "continue the run in this folder (its config.json; --generations may extend it)");
  app.add_option("--config", c.configFile, "read the settings from a config.json (flags given after it override)")
      ->check(CLI::ExistingFile);
  app.add_flag("--paper", c.paper, "the paper's experiment: 1857 generations, every other setting the paper's default");
  auto* gen = app.add_option("--generations", c.flags.generations, "generations to run (in total)")->check(examples::integer(0, 10000000));
  auto* mro = app.add_option("--max-rollouts", c.flags.maxRollouts,
                             "stop after the generation that reaches this many rollouts in total (0 = no limit)")
      ->check(examples::integer(0, 1000000000000LL));
  auto* wrk = app.add_option("--workers", run.workers, "rollout threads per process (0 = all cores)")->check(examples::integer(0, 1024));
  auto* seed = app.add_option("--seed", c.flags.seed, "seed of the optimizer and the task sampling")
      ->check(examples::nonNegative<std::uint64_t>());
  auto* rom = app.add_option("--rom", c.flags.rom, "the ROM: lip-monomial2 (θ ∈ R^90, the paper's) or fixed-lip-monomial1 (R^27)")
      ->check(CLI::IsMember(std::vector<std::string>(kRomNames.begin(), kRomNames.end())));
  auto* steps = app.add_option("--episode-steps", c.flags.episodeSteps, "T: scored policy steps per episode (20 Hz)")
      ->check(examples::integer(1, 100000));
  auto* warm = app.add_option("--warmup", c.flags.warmup, "s of walking before the reward counts")->check(examples::range(0.0, 600.0));
  auto* com = app.add_option("--com-height", c.flags.comHeight, "m, the CoM-height task (0 = the reference's standing pose at 0.85 m)")
      ->check(examples::range(0.0, 1.2));
  auto* den = app.add_option("--density", c.flags.density, "ρ: tasks per generation = max(min-tasks, floor(ρ |active|))")
      ->check(examples::range(0.0, 1.0));
  auto* mt = app.add_option("--min-tasks", c.flags.minTasks, "at least this many tasks per generation")->check(examples::integer(1, 1000));
  auto* ge = app.add_option("--grow-every", c.flags.growEvery, "N_c: generations between curriculum growths")->check(examples::integer(1, 1000000));
  auto* th0 = app.add_option("--theta0", c.flags.theta0, "start from this θ file (default: the LIP)");
  SettingFlags settingFlags;
  addLearnerFlags(app, c.flags, settingFlags);
  auto* ve = app.add_option("--validate-every", c.flags.validateEvery,
                            "run the learned estimate (the CMA-ES mean) on the validation tasks every N generations (0 = never)")
      ->check(examples::integer(0, 1000000));
  auto* vt = app.add_option("--validation-tasks", c.validationTasks,
                            "the fixed validation tasks: STRIDE,TURNING,INCLINE;... (default: 9 tasks, see config.json)")
      ->check(examples::taskList(';'));
  app.add_flag("--quiet", run.quiet, "no per-generation lines");
  app.add_flag("--no-compare", c.noCompare, "skip the final learned-vs-θ0 rollouts");
  auto* rg = app.add_option("--replay-generation", run.replayGeneration,
                             "with --resume DIR: write an HTML replay of generation G's best θ (DIR/theta/gen_G.csv) "
                             "walking --replay-task for one episode, and exit")
      ->check(examples::integer(0, std::numeric_limits<int>::max()));
  app.add_option("--replay-task", c.replayTask, "the replay's task: STRIDE,TURNING,INCLINE (m, rad/s, rad)")
      ->check(examples::taskList());
  app.add_option("--replay", run.replayFile, "the replay file (default DIR/replay/gen_<G>.html)");
  app.add_flag("--check", run.check,
               "with --resume DIR: read DIR's checkpoint and logs as a resume would, say at which generation it "
               "resumes (exit 0) or what is wrong (exit 1), and change nothing");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (rank != 0) return e.get_exit_code() == 0 ? 0 : 2;
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    return examples::usageError(app, e.what());      // one line, naming the flag and its range
  }
  (void)wrk;
  run.compare = !c.noCompare;
  c.outGiven = app.get_option("--out")->count() > 0;
  c.replayGenerationGiven = rg->count() > 0;
  settingFlags.insert(settingFlags.end(),
                      {{gen, "generations"}, {seed, "seed"}, {rom, "rom"}, {steps, "episodeSteps"}, {warm, "warmup"},
                       {com, "comHeight"}, {den, "density"}, {mt, "minTasks"}, {ge, "growEvery"}, {th0, "theta0"},
                       {ve, "validateEvery"}, {vt, "validationTasks"}, {mro, "maxRollouts"}});
  for (const auto& [o, name] : settingFlags) {
    c.flagNames.emplace_back(name, o->get_name());
    if (o->count()) c.given.push_back(name);
  }
  return -1;
}

// The run's settings: defaults ← --paper ← --config / the resumed run's config.json ← the
// flags given. ≥ 0: exit with that status (after `fail` said why).
template <class Fail>
int resolveSettings(CommandLine& c, Run& run, Fail&& fail) {
  if (c.replayGenerationGiven) {
    if (c.resumeDir.empty()) return fail("--replay-generation needs --resume DIR (the run to replay)");
    if (run.replayGeneration < 0) return fail("--replay-generation must be >= 0");
    std::vector<double> v;
    if (!examples::parseNumberList(c.replayTask, v) || v.size() != 3)
      return fail("--replay-task '" + c.replayTask + "': give STRIDE,TURNING,INCLINE (three numbers)");
    const WalkingTask t = withCoordinates(WalkingTask{}, v[0], v[1], v[2]);
    if (const std::string why = validateTask(t); !why.empty()) return fail("--replay-task '" + c.replayTask + "': " + why);
    run.replayTask = v;
  }
  TrainConfig base;
  if (c.paper) base = TrainConfig::paper();
  std::string cfgPath = c.configFile;
  if (!c.resumeDir.empty()) {
    run.out = c.resumeDir;
    run.resume = true;
    cfgPath = learn::RunFolder{c.resumeDir}.config();
    if (!std::filesystem::exists(cfgPath)) return fail("--resume " + c.resumeDir + ": no config.json there (not a train output folder)");
    if (const std::string f = learn::fixedOnResume(c.given); !f.empty())
      return fail("--resume: " + c.flagOf(f) + " cannot change in a resumed run (only --generations, --max-rollouts and --workers)");
    if (c.paper) return fail("--resume: --paper cannot change a resumed run (its settings are in " + cfgPath + ")");
    if (!c.configFile.empty()) return fail("--resume: --config cannot change a resumed run (its settings are in " + cfgPath + ")");
    if (c.outGiven) return fail("--resume DIR writes into DIR: leave out --out");
  }
  if (!cfgPath.empty()) {
    std::ifstream in(cfgPath, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    if (!in) return fail(cfgPath + ": cannot read");
    const learn::TrainConfigParse parsed = learn::parseTrainConfig(text.str());
    if (!parsed.ok()) return fail(cfgPath + ": " + parsed.error);
    base = parsed.config;
  }
  if (std::find(c.given.begin(), c.given.end(), "validationTasks") != c.given.end()) {
    c.flags.validationTasks.clear();
    std::stringstream ss(c.validationTasks);
    std::string one;
    while (std::getline(ss, one, ';')) {
      std::vector<double> v;
      if (!examples::parseNumberList(one, v) || v.size() != 3)
        return fail("--validation-tasks '" + one + "': give STRIDE,TURNING,INCLINE (three numbers) per task, ';' between");
      c.flags.validationTasks.push_back({v[0], v[1], v[2]});
    }
  }
  TrainConfig cfg = base;
  if (const std::string unknown = learn::overrideSettings(cfg, c.flags, c.given); !unknown.empty())
    return fail("internal: no setting named " + unknown);
  if (const std::string why = learn::checkTrainConfig(cfg); !why.empty()) return fail("config: " + why);
  if (run.check && !run.resume) return fail("--check needs --resume DIR (the run to check)");
  if (!run.resume && std::filesystem::exists(learn::RunFolder{run.out}.state()))
    return fail(run.out + " holds a run already: resume it with --resume " + run.out + " or choose another --out");
  if (!cfg.theta0.empty()) {
    const ThetaFile tf = readThetaCsv(cfg.theta0, {romParameterCount(cfg.rom)});
    if (!tf.ok()) return fail(tf.message);
  }
  run.cfg = cfg;
  return -1;
}

}  // namespace

int main(int argc, char** argv) {
  int rank = 0, ranks = 1;
  // MPI only when started by an MPI launcher (a plain run needs no MPI runtime).
  const bool useMpi = launchedByMpi();
#ifdef ROMRL_HAVE_MPI
  std::optional<learn::MpiSession> mpi;
  if (useMpi) {
    mpi.emplace(argc, argv);
    rank = mpi->rank();
    ranks = mpi->size();
  }
#endif
  Run run;
  run.out = "train_out";
  CommandLine c;
  if (const int rc = parseCommandLine(argc, argv, rank, run, c); rc >= 0) return rc;
  auto fail = [&](const std::string& msg) {
    if (rank == 0) std::fprintf(stderr, "train: %s\n", msg.c_str());
    return 2;
  };
  if (const int rc = resolveSettings(c, run, fail); rc >= 0) return rc;
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  return examples::guardedMain("train", [&] {  // a bad model file: exit 2, as a bad flag
    return withRom(
        run.cfg.rom, [&]<class A>() { return train<A>(run, ranks, useMpi); },
        [&] { return fail("rom '" + run.cfg.rom + "' is not one of train's"); });
  });
}
