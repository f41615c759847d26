// The trainer is generic over its environment's task: a task type of the user's own, with
// withCoordinates found by ADL, trains, logs its grid coordinates and resumes; nothing of
// the walking planner's task is needed. Rollouts by formula (no Simbody); < 2 s.
#include <catch2/catch.hpp>

#include <Eigen/Core>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "romrl/env/environment.hpp"
#include "romrl/learn/curriculum.hpp"
#include "romrl/learn/rollout_evaluator.hpp"
#include "romrl/learn/trainer.hpp"
#include "romrl/optim/cmaes.hpp"
#include "support/null_env.hpp"

namespace point {

// A task of the user's own: a target point, and a weight the grid knows nothing of.
struct Target {
  double x = 0.0, y = 0.0, z = 0.0;
  double weight = 1.0;
};
inline Target withCoordinates(Target base, double stride, double turning, double incline) noexcept {
  base.x = stride;
  base.y = turning;
  base.z = incline;
  return base;
}

using Env = romrl::testing::NullEnv<Target>;
using Policy = romrl::testing::NullPolicy<Target>;

// J falls off with θ's distance from the task's point, scaled by its weight; every task
// seen is kept, to check what the trainer handed over.
struct Evaluator {
  std::vector<Target> seen;
  int workers() const { return 1; }
  template <class Progress>
  void evaluate(const Eigen::MatrixXd& thetas, const std::vector<Target>& tasks,
                std::vector<romrl::learn::RolloutResult>& out, Progress&& progress) {
    out.assign(static_cast<std::size_t>(thetas.cols()) * tasks.size(), romrl::learn::RolloutResult{});
    seen.insert(seen.end(), tasks.begin(), tasks.end());
    std::size_t j = 0;
    for (Eigen::Index k = 0; k < thetas.cols(); ++k)
      for (const Target& t : tasks) {
        const Eigen::Vector3d p(t.x, t.y, t.z);
        auto& r = out[j++];
        r.ret = t.weight * (10.0 - (thetas.col(k) - p).squaredNorm());
        r.outcome = r.ret > 9.0 ? romrl::EpisodeOutcome::Success : romrl::EpisodeOutcome::Fallen;
        r.steps = 1;
        progress(j, out.size());
      }
  }
  void evaluate(const Eigen::MatrixXd& thetas, const std::vector<Target>& tasks,
                std::vector<romrl::learn::RolloutResult>& out) {
    evaluate(thetas, tasks, out, [](std::size_t, std::size_t) {});
  }
};

}  // namespace point

namespace {
using namespace romrl;
using Trainer = learn::Trainer<optim::CmaEs<>, point::Env, point::Policy>;

static_assert(GridTaskType<point::Target>);
static_assert(!GridTaskType<int>);
static_assert(std::is_same_v<Trainer::Task, point::Target>);
static_assert(learn::RolloutEvaluator<point::Evaluator, point::Target>);

Trainer makeTrainer(const std::string& dir, long generations) {
  optim::CmaEsOptions eo;
  eo.populationSize = 4;
  eo.seed = 11;
  eo.termination = optim::TerminationOptions::none();
  optim::CmaEs<> es(Eigen::VectorXd::Zero(3), 0.1, eo, optim::Box<>::uniform(3, -2.0, 2.0));
  Trainer::Settings ts;
  ts.outDir = dir;
  ts.generations = generations;
  ts.seed = 3;
  ts.taskTemplate.weight = 0.5;
  ts.validationEvery = 2;
  ts.validationTasks = {{0.1, 0.45, 0.0}, {0.2, 0.0, -0.1}};
  return Trainer(std::move(es), learn::Curriculum(learn::TaskGrid{}, {}), ts);
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

TEST_CASE("Trainer: a task type of the user's own trains, logs its coordinates and resumes", "[learn][trainer]") {
  namespace fs = std::filesystem;
  const fs::path root = fs::temp_directory_path() / ("romrl_trainer_task_" + std::to_string(::getpid()));
  fs::remove_all(root);
  const std::string whole = (root / "whole").string(), parts = (root / "parts").string();

  point::Evaluator ev;
  Trainer t = makeTrainer(whole, 4);
  REQUIRE_FALSE(t.resume());
  const learn::TrainResult r = t.train(ev);
  REQUIRE(r.generations == 4);

  // Every task handed over is the template (weight kept) at a grid point or a validation point.
  const TaskGrid grid;
  REQUIRE(!ev.seen.empty());
  for (const point::Target& s : ev.seen) CHECK(s.weight == 0.5);
  const std::vector<point::Target> v = t.tasksOf({0, 37, 130});
  REQUIRE(v.size() == 3);
  for (std::size_t i = 0; i < v.size(); ++i) {
    const int id = std::vector<int>{0, 37, 130}[i];
    CHECK(v[i].x == grid.at(id).stride);
    CHECK(v[i].y == grid.at(id).turning);
    CHECK(v[i].z == grid.at(id).incline);
    CHECK(v[i].weight == 0.5);
  }
  const auto valid = std::count_if(ev.seen.begin(), ev.seen.end(), [](const point::Target& s) {
    return (s.x == 0.1 && s.y == 0.45 && s.z == 0.0) || (s.x == 0.2 && s.y == 0.0 && s.z == -0.1);
  });
  CHECK(valid >= 2 * 3);  // generations 0, 2 and 4 validate both tasks

  // rollouts.csv carries each row's grid coordinates, as the grid holds them.
  std::ifstream in(whole + "/rollouts.csv");
  std::string line;
  std::getline(in, line);
  CHECK(line == "generation,candidate,task,stride,turning,incline,return,outcome,steps,viable,cost");
  int rows = 0;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string c[9];
    for (auto& x : c) std::getline(ss, x, ',');
    const GridTask& g = grid.at(std::stoi(c[2]));
    CHECK(line.substr(line.size() - 2) == ",,");  // no judge of the gait: viable and cost are empty
    CHECK(std::stod(c[3]) == g.stride);
    CHECK(std::stod(c[4]) == g.turning);
    CHECK(std::stod(c[5]) == g.incline);
    ++rows;
  }
  long logged = 0;  // the rollouts column of generations.csv
  std::ifstream gens(whole + "/generations.csv");
  std::getline(gens, line);
  while (std::getline(gens, line)) {
    std::stringstream ss(line);
    std::string c;
    for (int i = 0; i < 9; ++i) std::getline(ss, c, ',');
    logged += std::stol(c);
  }
  CHECK(rows == logged);
  CHECK(rows % 4 == 0);  // λ = 4 candidates per task

  // Two generations, then a resume to four: the same logs, byte for byte.
  {
    point::Evaluator e2;
    Trainer a = makeTrainer(parts, 2);
    REQUIRE_FALSE(a.resume());
    a.train(e2);
  }
  point::Evaluator e3;
  Trainer b = makeTrainer(parts, 4);
  REQUIRE(b.resume());
  b.train(e3);
  CHECK(slurp(parts + "/rollouts.csv") == slurp(whole + "/rollouts.csv"));
  CHECK(slurp(parts + "/validation.csv") == slurp(whole + "/validation.csv"));
  CHECK(slurp(parts + "/theta/mean.csv") == slurp(whole + "/theta/mean.csv"));
  fs::remove_all(root);
}
