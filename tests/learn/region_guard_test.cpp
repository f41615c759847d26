// The trainer's region guard (TrainerSettings::guardEvery): the learned estimate checked on
// the grid at intervals and rolled back, σ shrunk, when a plane has fewer viable cells than
// θ0 has there. Over a
// task type of its own (no Simbody); < 2 s.
#include <catch2/catch.hpp>

#include <Eigen/Core>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "romrl/learn/curriculum.hpp"
#include "romrl/learn/trainer.hpp"
#include "romrl/optim/cmaes.hpp"
#include "support/null_env.hpp"

namespace {
using namespace romrl;
using learn::RolloutResult;

struct Point {
  double x = 0.0, y = 0.0, z = 0.0;
};
inline Point withCoordinates(Point, double s, double t, double i) noexcept { return {s, t, i}; }

// The return pulls θ towards (0.3, −0.2, 0.1) on every task; a task's gait is viable while
// θ₀ < 0.1 + 0.5·(stride + 0.1), so the return's optimum loses the short strides.
bool viableAt(const Eigen::VectorXd& theta, const Point& t) { return theta[0] < 0.1 + 0.5 * (t.x + 0.1); }

// Marginal cells: on the flat turning-free plane a cell's verdict flips with θ₀ in steps of
// 0.05, alternating along the stride axis, so every step loses some cells and gains as many.
bool flipping(const Eigen::VectorXd& theta, const Point& t) {
  if (t.z != 0.0) return true;  // the stride × incline plane (but its flat row) always walks
  const long s = std::lround(t.x * 10.0 + 10.0), k = static_cast<long>(std::floor(theta[0] / 0.05));
  return (s + k) % 2 == 0;
}

struct RegionEvaluator {
  bool (*viable)(const Eigen::VectorXd&, const Point&) = viableAt;
  bool judged = true;
  long rollouts = 0;
  int workers() const { return 1; }
  template <class Progress>
  void evaluate(const Eigen::MatrixXd& thetas, const std::vector<Point>& tasks, std::vector<RolloutResult>& out,
                Progress&& progress) {
    out.assign(static_cast<std::size_t>(thetas.cols()) * tasks.size(), RolloutResult{});
    std::size_t j = 0;
    for (Eigen::Index k = 0; k < thetas.cols(); ++k)
      for (const Point& t : tasks) {
        const Eigen::VectorXd th = thetas.col(k);
        auto& r = out[j++];
        r.ret = 70.0 - (th - Eigen::Vector3d(0.3, -0.2, 0.1)).squaredNorm();
        r.outcome = EpisodeOutcome::Success;
        r.steps = 1;
        if (judged) r.viable = viable(th, t) ? 1 : 0;
        ++rollouts;
        progress(j, out.size());
      }
  }
  void evaluate(const Eigen::MatrixXd& thetas, const std::vector<Point>& tasks, std::vector<RolloutResult>& out) {
    evaluate(thetas, tasks, out, [](std::size_t, std::size_t) {});
  }
};
using PointTrainer = learn::Trainer<optim::CmaEs<>, testing::NullEnv<Point>, testing::NullPolicy<Point>>;

PointTrainer guarded(const std::string& dir, long generations, long guardEvery) {
  optim::CmaEsOptions eo;
  eo.populationSize = 8;
  eo.seed = 7;
  eo.termination = optim::TerminationOptions::none();
  PointTrainer::Settings ts;
  ts.outDir = dir;
  ts.generations = generations;
  ts.fitness = learn::FitnessKind::TaskRanks;  // sees no gait: the guard alone keeps the region
  ts.guardEvery = guardEvery;
  learn::CurriculumOptions co;
  co.minTasks = 4;
  return PointTrainer(optim::CmaEs<>(Eigen::VectorXd::Zero(3), 0.1, eo, optim::Box<>::uniform(3, -2.0, 2.0)),
                      learn::Curriculum(learn::TaskGrid{}, co), ts);
}

// The grid tasks θ0 = 0 walks viably on that θ does not.
int lostCells(const PointTrainer& t, const Eigen::VectorXd& theta) {
  int lost = 0;
  for (int id = 0; id < t.curriculum().grid().size(); ++id) {
    const Point p = t.curriculum().grid().task<Point>(id);
    lost += viableAt(Eigen::Vector3d::Zero(), p) && !viableAt(theta, p);
  }
  return lost;
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}
}  // namespace

TEST_CASE("region guard: the learned estimate keeps θ0's viable cells; without it the return trades them away",
          "[learn][trainer][guard]") {
  namespace fs = std::filesystem;
  const fs::path root = fs::temp_directory_path() / ("romrl_guard_" + std::to_string(::getpid()));
  fs::remove_all(root);
  RegionEvaluator ev;
  PointTrainer free = guarded((root / "free").string(), 40, 0);
  REQUIRE_FALSE(free.resume());
  const learn::TrainResult rf = free.train(ev);
  CHECK(lostCells(free, rf.learnedTheta) > 0);
  CHECK_FALSE(fs::exists(root / "free" / "guard.csv"));

  PointTrainer t = guarded((root / "whole").string(), 40, 5);
  REQUIRE_FALSE(t.resume());
  const learn::TrainResult r = t.train(ev);
  REQUIRE(r.generations == 40);
  CHECK(lostCells(t, r.learnedTheta) == 0);  // generation 40 is a check: what it kept passed
  CHECK(r.learnedTheta[0] > 0.02);           // and it still moved towards the return's optimum
  // guard.csv: θ0's region first, then one row per check (every 5 generations), some rolled back.
  std::ifstream in((root / "whole" / "guard.csv").string());
  std::string line;
  std::getline(in, line);
  CHECK(line == "generation,viable_stride_turning,viable_stride_incline,lost,gained,action,sigma,lost_tasks");
  std::getline(in, line);
  CHECK(line.rfind("0,72,104,0,0,region,", 0) == 0);  // θ0 walks every cell of both planes
  int checks = 0, rollbacks = 0;
  while (std::getline(in, line)) {
    ++checks;
    rollbacks += line.find("rolled back to") != std::string::npos;
  }
  CHECK(checks == 8);
  CHECK(rollbacks > 0);

  // Resumed from its checkpoint at generation 23 (between two checks, after rollbacks), it
  // ends as the run in one piece.
  {
    PointTrainer a = guarded((root / "parts").string(), 23, 5);
    REQUIRE_FALSE(a.resume());
    RegionEvaluator e;
    a.train(e);
  }
  PointTrainer b = guarded((root / "parts").string(), 40, 5);
  REQUIRE(b.resume());
  RegionEvaluator e;
  b.train(e);
  for (const char* f : {"guard.csv", "rollouts.csv", "theta/mean.csv"})
    CHECK(slurp(root / "parts" / f) == slurp(root / "whole" / f));

  // Rollouts without a verdict are refused, with the reason.
  RegionEvaluator blind;
  blind.judged = false;
  PointTrainer c = guarded((root / "blind").string(), 5, 5);
  REQUIRE_FALSE(c.resume());
  CHECK_THROWS_WITH(c.train(blind), Catch::Contains("GaitJudge"));
  fs::remove_all(root);
}

TEST_CASE("region guard: cells that flip both ways do not roll back, the count per plane is kept",
          "[learn][trainer][guard]") {
  namespace fs = std::filesystem;
  const fs::path root = fs::temp_directory_path() / ("romrl_guard_flip_" + std::to_string(::getpid()));
  fs::remove_all(root);
  RegionEvaluator ev;
  ev.viable = flipping;
  PointTrainer t = guarded(root.string(), 30, 5);
  REQUIRE_FALSE(t.resume());
  t.train(ev);
  std::ifstream in((root / "guard.csv").string());
  std::string line, region;
  std::getline(in, line);
  std::getline(in, region);
  int checks = 0, rollbacks = 0, flipped = 0;
  while (std::getline(in, line)) {
    ++checks;
    rollbacks += line.find("rolled back") != std::string::npos;
    std::stringstream ss(line);
    std::string c[5];
    for (auto& x : c) std::getline(ss, x, ',');
    if (std::stoi(c[3]) > 0) {
      ++flipped;
      CHECK(c[3] == c[4]);  // lost as many as gained
      CHECK(c[1] + ',' + c[2] == region.substr(2, c[1].size() + 1 + c[2].size()));
    }
  }
  CHECK(checks == 6);
  CHECK(flipped > 0);     // the mean crossed flips
  CHECK(rollbacks == 0);  // and kept every plane's count
  fs::remove_all(root);
}

TEST_CASE("region guard: bad settings are refused", "[learn][trainer][guard]") {
  PointTrainer t = guarded("unused", 1, 1);
  auto with = [&](long every, double shrink) {
    PointTrainer::Settings s = t.settings();
    s.guardEvery = every;
    s.guardShrink = shrink;
    return PointTrainer(t.optimizer(), t.curriculum(), s);
  };
  CHECK_THROWS_WITH(with(-1, 0.5), Catch::Contains("guardEvery"));
  CHECK_THROWS_WITH(with(5, 0.0), Catch::Contains("guardShrink"));
  CHECK_THROWS_WITH(with(5, 1.5), Catch::Contains("guardShrink"));
  CHECK_NOTHROW(with(5, 1.0));
}
