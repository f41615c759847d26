// The fitness the optimizer ranks (learn/fitness.hpp) and the selection signal measured on it
// (learn/selection_signal.hpp); and a trainer run with task-ranks writing its signal column.
// No Simbody; < 2 s.
#include <catch2/catch.hpp>

#include <Eigen/Core>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "romrl/core/rng.hpp"
#include "romrl/learn/curriculum.hpp"
#include "romrl/learn/fitness.hpp"
#include "romrl/learn/selection_signal.hpp"
#include "romrl/learn/trainer.hpp"
#include "romrl/optim/cmaes.hpp"
#include "support/null_env.hpp"

namespace {
using namespace romrl;
using learn::RolloutResult;

RolloutResult walked(double ret) { return {ret, EpisodeOutcome::Success, 100}; }
RolloutResult fell(double ret) { return {ret, EpisodeOutcome::Fallen, 40}; }

// λ × N results, candidate-major, from a matrix of returns and a matrix of falls.
std::vector<RolloutResult> results(const Eigen::MatrixXd& R, const Eigen::MatrixXi& fallen) {
  std::vector<RolloutResult> r;
  for (Eigen::Index k = 0; k < R.rows(); ++k)
    for (Eigen::Index i = 0; i < R.cols(); ++i) r.push_back(fallen(k, i) ? fell(R(k, i)) : walked(R(k, i)));
  return r;
}
}  // namespace

TEST_CASE("averageRanks and spearman: ties share their mean rank, a monotone map correlates 1", "[learn][signal]") {
  CHECK(learn::averageRanks({3.0, 1.0, 2.0}) == std::vector<double>{2.0, 0.0, 1.0});
  CHECK(learn::averageRanks({1.0, 5.0, 1.0, 0.0}) == std::vector<double>{1.5, 3.0, 1.5, 0.0});
  CHECK(learn::spearman({1, 2, 3, 4}, {10, 20, 30, 400}) == Approx(1.0));
  CHECK(learn::spearman({1, 2, 3, 4}, {4, 3, 2, 1}) == Approx(-1.0));
  CHECK(std::isnan(learn::spearman({1, 2, 3}, {5, 5, 5})));
}

TEST_CASE("splitHalfSignal: near 1 when θ decides the rank, near 0 when each task decides alone", "[learn][signal]") {
  Rng rng(5);
  const int lambda = 17, n = 12;
  Eigen::MatrixXd trend(lambda, n), noise(lambda, n);
  for (int k = 0; k < lambda; ++k)
    for (int i = 0; i < n; ++i) {
      trend(k, i) = 0.1 * k + 0.01 * rng.normal();  // the candidate's quality, on every task
      noise(k, i) = rng.normal();                    // nothing shared between tasks
    }
  CHECK(learn::splitHalfSignal(trend, 1) > 0.95);
  // Pure noise: the mean over many generations is ≈ 0 (one generation's figure varies).
  double sum = 0.0;
  const int gens = 200;
  for (int g = 0; g < gens; ++g) {
    for (int k = 0; k < lambda; ++k)
      for (int i = 0; i < n; ++i) noise(k, i) = rng.normal();
    sum += learn::splitHalfSignal(noise, static_cast<std::uint64_t>(g));
  }
  CHECK(std::abs(sum / gens) < 0.05);
  // A function of u and the seed alone.
  CHECK(learn::splitHalfSignal(noise, 42) == learn::splitHalfSignal(noise, 42));
  // Columns that tell nobody apart are left out; too few tasks or candidates give NaN.
  Eigen::MatrixXd two = trend.leftCols(2);
  Eigen::MatrixXd withFlat(lambda, 3);
  withFlat << two, Eigen::VectorXd::Constant(lambda, 7.0);
  CHECK(learn::splitHalfSignal(withFlat, 3) == learn::splitHalfSignal(two, 3));
  CHECK(std::isnan(learn::splitHalfSignal(trend.leftCols(1), 1)));
  CHECK(std::isnan(learn::splitHalfSignal(trend.topRows(2), 1)));
}

TEST_CASE("generationFitness mean-return: the paper's J, summed in task order", "[learn][fitness]") {
  Eigen::MatrixXd R(3, 2);
  R << 70.0, 60.0, 71.0, 20.0, 69.0, std::numeric_limits<double>::quiet_NaN();
  Eigen::MatrixXi F(3, 2);
  F << 0, 0, 0, 1, 0, 0;
  const learn::GenerationFitness g = learn::generationFitness(learn::FitnessKind::MeanReturn, results(R, F), 3, 2);
  CHECK(g.J == std::vector<double>{65.0, 45.5, 34.5});  // a non-finite return counts 0
  CHECK(g.fitness == g.J);
  CHECK(g.scoredTasks == 2);
  CHECK(g.utility(2, 1) == 0.0);
}

TEST_CASE("generationFitness task-ranks: each task ranks its candidates; falls lowest; all-fall tasks out",
          "[learn][fitness]") {
  // Task 0: a walked task whose returns differ by hundredths. Task 1: candidate 1 fell,
  // with a return that a walker on another scale could have. Task 2: every candidate fell.
  Eigen::MatrixXd R(3, 3);
  R << 70.01, 60.0, 30.0,  //
      70.03, 65.0, 10.0,   //
      70.02, 58.0, 20.0;
  Eigen::MatrixXi F(3, 3);
  F << 0, 0, 1, 0, 1, 1, 0, 0, 1;
  const learn::GenerationFitness g = learn::generationFitness(learn::FitnessKind::TaskRanks, results(R, F), 3, 3);
  CHECK(g.scoredTasks == 2);
  // Task 0 ranks 0, 2, 1 → −½, ½, 0; task 1: the faller is lowest although its return is highest.
  CHECK(g.utility(0, 0) == -0.5);
  CHECK(g.utility(1, 0) == 0.5);
  CHECK(g.utility(2, 0) == 0.0);
  CHECK(g.utility(1, 1) == -0.5);
  CHECK(g.utility(0, 1) == 0.5);
  CHECK(g.utility(2, 1) == 0.0);
  CHECK(g.utility.col(2).isZero());  // all fell: no rank
  CHECK(g.fitness[0] == Approx(0.0));
  CHECK(g.fitness[1] == Approx(0.0));
  CHECK(g.fitness[2] == Approx(0.0));
  // The paper's J is still reported.
  CHECK(g.J[1] == Approx((70.03 + 65.0 + 10.0) / 3));

  // Invariant to an increasing transform of each task's returns (here a different one per task).
  Eigen::MatrixXd T = R;
  T.col(0) = ((R.col(0).array() - 70.0) * 100.0).exp();
  T.col(1) = R.col(1).array().cube() - 5.0;
  const learn::GenerationFitness h = learn::generationFitness(learn::FitnessKind::TaskRanks, results(T, F), 3, 3);
  CHECK(h.fitness == g.fitness);
  CHECK(h.utility == g.utility);

  // Every candidate fell everywhere: the mean return is all there is.
  Eigen::MatrixXi all = Eigen::MatrixXi::Ones(3, 3);
  const learn::GenerationFitness a = learn::generationFitness(learn::FitnessKind::TaskRanks, results(R, all), 3, 3);
  CHECK(a.scoredTasks == 0);
  CHECK(a.fitness == a.J);
}

TEST_CASE("generationFitness viable-ranks: a viable gait above a walk, above a fall; unjudged walks refused",
          "[learn][fitness]") {
  // Task 0: candidate 1 has the highest return but no viable gait; candidate 2 fell.
  // Task 1: nobody is viable, so it ranks as task-ranks does.
  Eigen::MatrixXd R(3, 2);
  R << 70.0, 61.0,  //
      71.0, 60.0,   //
      80.0, 62.0;
  Eigen::MatrixXi F(3, 2);
  F << 0, 0, 0, 0, 1, 0;
  std::vector<RolloutResult> res = results(R, F);
  for (RolloutResult& r : res) r.viable = 0;
  res[0 * 2 + 0].viable = 1;  // candidate 0, task 0
  const learn::GenerationFitness g = learn::generationFitness(learn::FitnessKind::ViableRanks, res, 3, 2);
  CHECK(g.scoredTasks == 2);
  CHECK(g.utility(0, 0) == 0.5);   // viable, though its return is the lowest of the walkers
  CHECK(g.utility(1, 0) == 0.0);   // walked
  CHECK(g.utility(2, 0) == -0.5);  // fell, though its return is the highest
  const learn::GenerationFitness t = learn::generationFitness(learn::FitnessKind::TaskRanks, res, 3, 2);
  CHECK(g.utility.col(1) == t.utility.col(1));
  CHECK(t.utility(0, 0) == 0.0);  // task-ranks does not see the gait
  CHECK(g.fitness[0] > g.fitness[1]);
  CHECK(t.utility(1, 0) > t.utility(0, 0));
  // A fall needs no verdict; a walk does.
  res[2 * 2 + 0].viable = -1;
  CHECK_NOTHROW(learn::generationFitness(learn::FitnessKind::ViableRanks, res, 3, 2));
  res[1 * 2 + 0].viable = -1;
  CHECK_THROWS_WITH(learn::generationFitness(learn::FitnessKind::ViableRanks, res, 3, 2),
                    Catch::Contains("GaitJudge"));
  CHECK_NOTHROW(learn::generationFitness(learn::FitnessKind::TaskRanks, res, 3, 2));
}

TEST_CASE("generationFitness viable-cost: viable gaits by return and cost together, below them as viable-ranks",
          "[learn][fitness]") {
  // One task, four candidates: three viable (returns 70, 71, 72; costs 100, 90, 120), one walked.
  Eigen::MatrixXd R(4, 1);
  R << 70.0, 71.0, 72.0, 90.0;
  Eigen::MatrixXi F = Eigen::MatrixXi::Zero(4, 1);
  std::vector<RolloutResult> res = results(R, F);
  const double cost[4] = {100.0, 90.0, 120.0, 50.0};
  for (int k = 0; k < 4; ++k) {
    res[static_cast<std::size_t>(k)].viable = k < 3 ? 1 : 0;
    res[static_cast<std::size_t>(k)].cost = k < 3 ? cost[k] : NAN;
  }
  const learn::GenerationFitness g = learn::generationFitness(learn::FitnessKind::ViableCost, res, 4, 1);
  // Keys: return ranks 0, 1, 2 + cost ranks (cheaper higher) 1, 2, 0 = 1, 3, 2; the walker below all.
  CHECK(g.utility(1, 0) == 0.5);
  CHECK(g.utility(2, 0) == Approx(1.0 / 6));
  CHECK(g.utility(0, 0) == Approx(-1.0 / 6));
  CHECK(g.utility(3, 0) == -0.5);
  // viable-ranks orders the viable ones by return alone.
  const learn::GenerationFitness v = learn::generationFitness(learn::FitnessKind::ViableRanks, res, 4, 1);
  CHECK(v.utility(2, 0) == 0.5);
  // A viable gait without its cost is refused.
  res[1].cost = NAN;
  CHECK_THROWS_WITH(learn::generationFitness(learn::FitnessKind::ViableCost, res, 4, 1), Catch::Contains("cost"));
  CHECK_NOTHROW(learn::generationFitness(learn::FitnessKind::ViableRanks, res, 4, 1));
}

TEST_CASE("parseFitnessKind names all four and refuses others", "[learn][fitness]") {
  CHECK(learn::parseFitnessKind("mean-return") == learn::FitnessKind::MeanReturn);
  CHECK(learn::parseFitnessKind("task-ranks") == learn::FitnessKind::TaskRanks);
  CHECK(learn::parseFitnessKind("viable-ranks") == learn::FitnessKind::ViableRanks);
  CHECK_FALSE(learn::parseFitnessKind("ranks").has_value());
  for (auto k : {learn::FitnessKind::MeanReturn, learn::FitnessKind::TaskRanks, learn::FitnessKind::ViableRanks,
                 learn::FitnessKind::ViableCost})
    CHECK(learn::parseFitnessKind(learn::toString(k)) == k);
}

namespace {
struct Point {
  double x = 0.0, y = 0.0, z = 0.0;
};
inline Point withCoordinates(Point, double s, double t, double i) noexcept { return {s, t, i}; }

// A smooth trend shared by every task (the distance of θ from a point) plus a task-specific
// offset and, on some tasks, a fall for the candidates farthest away.
struct TrendEvaluator {
  int workers() const { return 1; }
  template <class Progress>
  void evaluate(const Eigen::MatrixXd& thetas, const std::vector<Point>& tasks, std::vector<RolloutResult>& out,
                Progress&& progress) {
    out.assign(static_cast<std::size_t>(thetas.cols()) * tasks.size(), RolloutResult{});
    std::size_t j = 0;
    for (Eigen::Index k = 0; k < thetas.cols(); ++k)
      for (const Point& t : tasks) {
        const double d = (thetas.col(k) - Eigen::Vector3d(0.3, -0.2, 0.1)).squaredNorm();
        auto& r = out[j++];
        r.ret = 70.0 + 10.0 * t.x - d;
        r.outcome = d > 0.2 + t.x ? EpisodeOutcome::Fallen : EpisodeOutcome::Success;
        r.steps = 1;
        progress(j, out.size());
      }
  }
  void evaluate(const Eigen::MatrixXd& thetas, const std::vector<Point>& tasks, std::vector<RolloutResult>& out) {
    evaluate(thetas, tasks, out, [](std::size_t, std::size_t) {});
  }
};
using PointTrainer = learn::Trainer<optim::CmaEs<>, testing::NullEnv<Point>, testing::NullPolicy<Point>>;

PointTrainer pointTrainer(const std::string& dir, learn::FitnessKind kind, long generations) {
  optim::CmaEsOptions eo;
  eo.populationSize = 8;
  eo.seed = 4;
  eo.termination = optim::TerminationOptions::none();
  PointTrainer::Settings ts;
  ts.outDir = dir;
  ts.generations = generations;
  ts.fitness = kind;
  learn::CurriculumOptions co;
  co.minTasks = 4;
  return PointTrainer(optim::CmaEs<>(Eigen::VectorXd::Zero(3), 0.1, eo, optim::Box<>::uniform(3, -2.0, 2.0)),
                      learn::Curriculum(learn::TaskGrid{}, co), ts);
}

std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> c;
  std::stringstream ss(line);
  std::string x;
  while (std::getline(ss, x, ',')) c.push_back(x);
  if (!line.empty() && line.back() == ',') c.push_back("");
  return c;
}
}  // namespace

TEST_CASE("Trainer with task-ranks: learns the shared trend and logs the signal of every generation",
          "[learn][fitness][trainer]") {
  namespace fs = std::filesystem;
  const fs::path root = fs::temp_directory_path() / ("romrl_fitness_" + std::to_string(::getpid()));
  fs::remove_all(root);
  TrendEvaluator ev;
  PointTrainer t = pointTrainer((root / "ranks").string(), learn::FitnessKind::TaskRanks, 40);
  REQUIRE_FALSE(t.resume());
  const learn::TrainResult r = t.train(ev);
  REQUIRE(r.generations == 40);
  CHECK((r.learnedTheta - Eigen::Vector3d(0.3, -0.2, 0.1)).norm() < 0.05);

  std::ifstream in((root / "ranks" / "generations.csv").string());
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = cells(line);
  const auto col = std::find(header.begin(), header.end(), "signal") - header.begin();
  REQUIRE(col < static_cast<long>(header.size()));
  CHECK(header[static_cast<std::size_t>(col) + 1] == "seconds");  // the reproducible columns first
  int rows = 0, early = 0;
  double earlySum = 0.0;
  while (std::getline(in, line)) {
    const std::vector<std::string> c = cells(line);
    REQUIRE(c.size() == header.size());
    if (rows < 5 && !c[static_cast<std::size_t>(col)].empty()) {
      earlySum += std::stod(c[static_cast<std::size_t>(col)]);
      ++early;
    }
    ++rows;
  }
  CHECK(rows == 40);
  // Far from the optimum every task ranks the candidates by the shared trend.
  REQUIRE(early > 0);
  CHECK(earlySum / early > 0.8);

  // Resuming a task-ranks run gives the same logs as the run in one piece.
  {
    PointTrainer a = pointTrainer((root / "parts").string(), learn::FitnessKind::TaskRanks, 20);
    REQUIRE_FALSE(a.resume());
    TrendEvaluator e;
    a.train(e);
  }
  PointTrainer b = pointTrainer((root / "parts").string(), learn::FitnessKind::TaskRanks, 40);
  REQUIRE(b.resume());
  TrendEvaluator e;
  b.train(e);
  auto slurp = [](const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
  };
  CHECK(slurp(root / "parts" / "rollouts.csv") == slurp(root / "ranks" / "rollouts.csv"));
  CHECK(slurp(root / "parts" / "theta" / "mean.csv") == slurp(root / "ranks" / "theta" / "mean.csv"));
  fs::remove_all(root);
}

TEST_CASE("Trainer: settings.maxRollouts stops after the generation that reaches it", "[learn][trainer]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("romrl_budget_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  TrendEvaluator ev;
  PointTrainer t = pointTrainer(dir.string(), learn::FitnessKind::MeanReturn, 50);
  PointTrainer budget(t.optimizer(), t.curriculum(), [&] {
    PointTrainer::Settings s = t.settings();
    s.maxRollouts = 100;  // λ = 8 × 4 tasks = 32 a generation
    return s;
  }());
  REQUIRE_FALSE(budget.resume());
  const learn::TrainResult r = budget.train(ev);
  CHECK(r.generations == 4);
  CHECK(budget.rollouts() == 128);
  fs::remove_all(dir);
}
