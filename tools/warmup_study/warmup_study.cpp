// warmup_study: how the training episode's warm-up was chosen (docs/learning.md). θ0 (the
// LIP by default) walks the curriculum's initial tasks once per warm-up, with the run's
// episode (T scored steps after the warm-up), and the mean return and each task's are
// printed: a warm-up is long enough when a longer one no longer changes the returns.
//
//   warmup_study                                  the paper's settings, warm-ups 1, 2, 3, 5 s
//   warmup_study --config runs/paper/config.json --theta0 runs/paper/theta/gen_24.csv
//
// The rollouts are training's (learn::RolloutWorkers and a threaded evaluator): the same
// episodes as a generation's on these tasks. Exit status: 0 done, 1 a run-time failure,
// 2 bad arguments, θ, config or model file.
#include <CLI/CLI.hpp>

#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "common/cli.hpp"
#include "romrl/core/workers.hpp"
#include "romrl/env.hpp"
#include "romrl/learn/rollout_evaluator.hpp"
#include "romrl/learn/rollout_workers.hpp"
#include "romrl/learn/train_config_json.hpp"
#include "romrl/learn/train_setup.hpp"
#include "romrl/rom.hpp"
#include "romrl/rom/registry.hpp"

using namespace romrl;

namespace {

struct Args {
  learn::TrainConfig cfg = learn::TrainConfig::paper();
  std::string configFile, theta0, warmups = "1,2,3,5";
  std::vector<double> warmupValues;
  int workers = 0;
};

template <class A>
int study(const Args& a) {
  using Env = CassieWalkingEnv<>;
  using Pol = RomPolicy<A>;
  const learn::TrainConfig& cfg = a.cfg;
  const Cassie model;
  const CassieFixedSpring qpModel;
  WalkingTask taskTemplate;  // every grid task is this at its coordinates, as in training
  taskTemplate.comHeight = cfg.comHeight;
  WalkOptions wo;
  wo.warmup = cfg.warmup;
  wo.duration = learn::episodeDuration(cfg, wo.plannerPeriod);
  const int nWorkers = resolveWorkers(a.workers, "warmup_study");
  learn::RolloutWorkers<Env, Pol> workers(
      nWorkers, [&] { return std::make_unique<Env>(model, qpModel, wo); },
      [&] { return std::make_unique<Pol>(walkingPlannerOptions(wo.controller)); });
  learn::ThreadedEvaluator evaluator(std::ref(workers));

  Eigen::VectorXd theta0 = ReducedOrderModel<A>::lipTheta();
  if (!a.theta0.empty()) theta0 = readThetaCsv(a.theta0, {ReducedOrderModel<A>::kParameters}).values;  // checked
  const learn::Curriculum curriculum(learn::TaskGrid{}, learn::curriculumOptions(cfg));
  std::vector<WalkingTask> tasks;
  for (int id : curriculum.activeWithoutTwins()) tasks.push_back(curriculum.grid().task(id, taskTemplate));
  std::printf("warm-up study: θ %s, %zu initial tasks, T = %d scored steps, CoM height %.4f m\n",
              a.theta0.empty() ? "= the LIP (θ0)" : a.theta0.c_str(), tasks.size(), cfg.episodeSteps,
              comHeightOf(taskTemplate, model));
  std::printf("%8s %12s %s\n", "warmup", "mean return", "per task");
  for (double w : a.warmupValues) {
    learn::TrainConfig c = cfg;
    c.warmup = w;
    for (int k = 0; k < workers.size(); ++k) workers.environment(k).setEpisodeLength(learn::episodeDuration(c, wo.plannerPeriod), w);
    std::vector<learn::RolloutResult> res(tasks.size());
    Eigen::MatrixXd th(theta0.size(), 1);
    th.col(0) = theta0;
    evaluator.evaluate(th, tasks, res);
    double s = 0;
    for (const auto& r : res) s += r.ret;
    std::printf("%7.1fs %12.4f", w, s / static_cast<double>(tasks.size()));
    for (std::size_t i = 0; i < tasks.size(); ++i)
      std::printf("  %+.1f m: %.3f (%s)", tasks[i].strideLength, res[i].ret, toString(res[i].outcome));
    std::printf("\n");
  }
  return 0;
}

// The settings: the paper's, or a config.json's. ≥ 0: exit with that status.
int resolve(CLI::App& app, Args& a) {
  if (!a.configFile.empty()) {
    std::ifstream in(a.configFile, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    if (!in) return examples::usageError(app, "--config: " + a.configFile + ": cannot read");
    const learn::TrainConfigParse parsed = learn::parseTrainConfig(text.str());
    if (!parsed.ok()) return examples::usageError(app, "--config: " + a.configFile + ": " + parsed.error);
    a.cfg = parsed.config;
    if (const std::string why = learn::checkTrainConfig(a.cfg); !why.empty())
      return examples::usageError(app, "--config: " + a.configFile + ": " + why);
  }
  examples::parseNumberList(a.warmups, a.warmupValues);  // checked by the flag's validator
  if (!a.theta0.empty()) {
    const ThetaFile tf = readThetaCsv(a.theta0, {romParameterCount(a.cfg.rom)});
    if (!tf.ok()) return examples::usageError(app, "--theta0: " + tf.message);
  }
  return -1;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  CLI::App app{"warmup_study: the returns of θ0 on the curriculum's initial tasks for several episode warm-ups\n"
               "Exit status: 0 done, 1 a run-time failure, 2 bad arguments, θ, config or model file.",
               "warmup_study"};
  examples::useDefaults(app);
  app.add_option("--config", a.configFile, "a run's config.json (default: the paper's settings)");
  app.add_option("--theta0", a.theta0, "CSV of θ0 (default: the LIP)");
  app.add_option("--warmups", a.warmups, "warm-ups to try, s")
      ->check(examples::numberList(examples::Interval{0.0, learn::TrainConfigLimits::kMaxWarmup}));
  app.add_option("--workers", a.workers, "rollout threads (0 = all cores)")->check(examples::integer(0, 1024));
  if (const int rc = examples::parse(app, argc, argv); rc >= 0) return rc;
  if (const int rc = resolve(app, a); rc >= 0) return rc;
  return examples::guardedMain("warmup_study", [&] {
    return withRom(
        a.cfg.rom, [&]<class A>() { return study<A>(a); },
        [&] { return examples::usageError(app, "rom '" + a.cfg.rom + "' is not one of warmup_study's"); });
  });
}
