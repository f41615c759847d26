// What a TrainConfig makes (learn/train_setup.hpp), the precedence of its settings
// (overrideSettings, fixedOnResume) and the ROMs chosen by name (rom/registry.hpp).
#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "romrl/env/walking_task.hpp"
#include "romrl/learn/run_folder.hpp"
#include "romrl/learn/train_config.hpp"
#include "romrl/learn/train_config_json.hpp"
#include "romrl/learn/train_setup.hpp"
#include "romrl/rom/registry.hpp"

using namespace romrl;
using namespace romrl::learn;

TEST_CASE("overrideSettings: only the named settings are taken from the flags", "[learn][config]") {
  TrainConfig base = TrainConfig::paper();
  TrainConfig flags;
  flags.generations = 12;
  flags.seed = 99;
  flags.sigma0 = 0.5;
  flags.validationTasks = {{0.3, 0.0, 0.0}};
  CHECK(overrideSettings(base, flags, {"generations", "validationTasks"}).empty());
  CHECK(base.generations == 12);
  CHECK(base.validationTasks == flags.validationTasks);
  CHECK(base.seed == TrainConfig::paper().seed);      // not named: the base's
  CHECK(base.sigma0 == TrainConfig::paper().sigma0);  // 4e-3, not the flags' 0.5

  // Every field can be named, and naming all of them copies the flags whole.
  TrainConfig all;
  all.rom = "fixed-lip-monomial1";
  all.theta0 = "x.csv";
  all.sigmaNormalized = true;
  TrainConfig to;
  CHECK(overrideSettings(to, all,
                         {"rom", "generations", "seed", "episodeSteps", "warmup", "sigma0", "sigmaNormalized",
                          "population", "bound", "comHeight", "density", "minTasks", "growEvery", "theta0",
                          "validateEvery", "validationTasks", "fitness", "optimizer", "maxRollouts"})
            .empty());
  CHECK(to.rom == "fixed-lip-monomial1");
  CHECK(to.theta0 == "x.csv");
  CHECK(to.sigmaNormalized);

  CHECK(overrideSettings(to, all, {"seed", "sigma"}) == "sigma");  // an unknown name is named
}

TEST_CASE("the default learner is romrl's, --paper the paper's; a config without the learner's keys is the paper's",
          "[learn][config]") {
  const TrainConfig d;
  CHECK(d.fitness == "task-ranks");
  CHECK(d.optimizer == "sep-cmaes");
  CHECK(d.sigma0 == 3e-2);
  const TrainConfig p = TrainConfig::paper();
  CHECK(p.fitness == "mean-return");
  CHECK(p.optimizer == "cmaes");
  CHECK(p.sigma0 == 4e-3);
  // The paper's run's config.json (written before fitness and optimizer existed) resumes as
  // what it is, not as today's default.
  std::ifstream in(std::string(ROMRL_SOURCE_DIR) + "/data/training/paper_experiment/config.json");
  std::stringstream text;
  text << in.rdbuf();
  REQUIRE(!text.str().empty());
  const TrainConfigParse old = parseTrainConfig(text.str());
  REQUIRE(old.ok());
  CHECK(old.config.fitness == "mean-return");
  CHECK(old.config.optimizer == "cmaes");
  CHECK(old.config.sigma0 == 4e-3);
  // A config that names them keeps them.
  const TrainConfigParse named = parseTrainConfig(R"({"fitness": "task-ranks", "optimizer": "sep-cmaes"})");
  REQUIRE(named.ok());
  CHECK(named.config.fitness == "task-ranks");
  CHECK(named.config.optimizer == "sep-cmaes");
  CHECK_FALSE(parseTrainConfig(R"({"fitness": "ranks"})").ok());
  CHECK_FALSE(parseTrainConfig(R"({"optimizer": "de"})").ok());
  CHECK_FALSE(parseTrainConfig(R"({"maxRollouts": -5})").ok());
}

TEST_CASE("fixedOnResume: a resumed run may only go further", "[learn][config]") {
  CHECK(fixedOnResume({}).empty());
  CHECK(fixedOnResume({"generations"}).empty());
  CHECK(fixedOnResume({"generations", "maxRollouts"}).empty());
  CHECK(fixedOnResume({"fitness"}) == "fitness");
  CHECK(fixedOnResume({"generations", "seed"}) == "seed");
  CHECK(fixedOnResume({"validationTasks"}) == "validationTasks");
}

TEST_CASE("ROM registry: every name is a valid config and picks its type", "[learn][config][rom]") {
  for (std::string_view name : kRomNames) {
    TrainConfig c;
    c.rom = std::string(name);
    CHECK(checkTrainConfig(c).empty());
    CHECK(isRomName(name));
  }
  CHECK_FALSE(isRomName("lip"));
  CHECK(romParameterCount("lip-monomial2") == 90);
  CHECK(romParameterCount("fixed-lip-monomial1") == 27);
  CHECK(romParameterCount("nope") == 0);
  const bool paper = withRom(
      "lip-monomial2", []<class A>() { return std::is_same_v<A, LipMonomial2>; }, [] { return false; });
  CHECK(paper);
}

TEST_CASE("train_setup: the config's curriculum, optimizer, settings and episode", "[learn][config]") {
  TrainConfig c = TrainConfig::paper();
  c.density = 0.2;
  c.minTasks = 5;
  c.growEvery = 7;
  c.population = 6;
  c.seed = 4;
  const CurriculumOptions co = curriculumOptions(c);
  CHECK(co.samplingRatio == 0.2);
  CHECK(co.minTasks == 5);
  CHECK(co.growthPeriod == 7);

  const Eigen::VectorXd theta0 = Eigen::VectorXd::Constant(4, 0.25);
  auto es = makeOptimizer(c, theta0);
  CHECK(es.populationSize() == 6);
  CHECK(es.mean().isApprox(theta0));
  CHECK(es.sigma() == Approx(4e-3));

  WalkingTask t;
  t.comHeight = 0.75;
  const TrainerSettings<WalkingTask> s = trainerSettings(c, "out", t, "abc");
  CHECK(s.outDir == "out");
  CHECK(s.generations == 1857);
  CHECK(s.seed == 4);
  CHECK(s.taskTemplate.comHeight == 0.75);
  CHECK(s.buildId == "abc");
  CHECK(s.validationEvery == c.validateEvery);
  REQUIRE(s.validationTasks.size() == c.validationTasks.size());
  for (std::size_t i = 0; i < s.validationTasks.size(); ++i) {
    CHECK(s.validationTasks[i].stride == c.validationTasks[i][0]);
    CHECK(s.validationTasks[i].turning == c.validationTasks[i][1]);
    CHECK(s.validationTasks[i].incline == c.validationTasks[i][2]);
  }
  CHECK(episodeDuration(c, 0.05) == c.warmup + 100 * 0.05);
}

TEST_CASE("Curriculum: the active tasks without twins walk each straight flat task once", "[learn][curriculum]") {
  const Curriculum cur(TaskGrid{}, {});
  const std::vector<int> all = cur.active(), once = cur.activeWithoutTwins();
  CHECK(all.size() == 8);   // strides −0.1…0.2, straight and flat, in both planes
  CHECK(once.size() == 4);  // each once: the stride-turning plane's copy
  for (int id : once) {
    CHECK(cur.grid().at(id).plane == TaskPlane::StrideTurning);
    CHECK(cur.grid().twin(id) >= 0);
  }
}

TEST_CASE("run folder: the file names a resume of an existing run depends on", "[learn]") {
  // data/training/paper_experiment and every other run on disk use these names: a change
  // here is a change of format (docs/learning.md, "Output folder").
  const romrl::learn::RunFolder f{"runs/paper"};
  CHECK(f.generations() == "runs/paper/generations.csv");
  CHECK(f.rollouts() == "runs/paper/rollouts.csv");
  CHECK(f.validation() == "runs/paper/validation.csv");
  CHECK(f.config() == "runs/paper/config.json");
  CHECK(f.bestTheta(736) == "runs/paper/theta/gen_736.csv");
  CHECK(f.meanTheta(0) == "runs/paper/theta/mean_0.csv");
  CHECK(f.bestThetaSoFar() == "runs/paper/theta/best.csv");
  CHECK(f.newestMeanTheta() == "runs/paper/theta/mean.csv");
  CHECK(f.state() == "runs/paper/checkpoint/state.bin");
  CHECK(f.state(12) == "runs/paper/checkpoint/state_12.bin");
  CHECK(f.optimizer(12) == "runs/paper/checkpoint/optimizer_12.bin");
  CHECK(f.lock() == "runs/paper/.lock");
  CHECK(f.replay(3) == "runs/paper/replay/gen_3.html");
}
