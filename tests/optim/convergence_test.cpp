// Convergence speed: evaluations to f < 1e-8 from start A (x0 = 1, Rosenbrock x0 = 0,
// sigma0 = 1, default lambda, no restarts), median over a few seeds, within 15 % of pycma.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "optim/functions.hpp"
#include "romrl/optim.hpp"
#include "support/statistics.hpp"

using romrl::optim::CmaEs;
using romrl::optim::CmaEsOptions;
using romrl::test::Fn;
using romrl::test::TestFunction;

namespace {

// Median evaluations to f < 1e-8 of pycma 4.4.0 (aCMA, defaults), 11 seeds, start A:
// CMAES-NOTES.md §3.3 "Reference figures [measured]".
struct PycmaFigure {
  Fn fn;
  int n;
  double evals;
};
constexpr PycmaFigure kPycma[] = {
    {Fn::Sphere, 10, 1370},    {Fn::Sphere, 40, 4890},     {Fn::Sphere, 90, 10030},
    {Fn::Ellipsoid, 10, 4030}, {Fn::Ellipsoid, 40, 48255}, {Fn::Ellipsoid, 90, 241383},
    {Fn::Rosenbrock, 10, 5070}, {Fn::Rosenbrock, 40, 61552},
    {Fn::Cigar, 10, 3830},     {Fn::Cigar, 40, 15630},
    {Fn::Tablet, 10, 2990},    {Fn::Tablet, 40, 20130},
    {Fn::DiffPow, 10, 1570},   {Fn::DiffPow, 40, 13755},
};
constexpr double kBand = 0.15;

double pycmaFigure(Fn fn, int n) {
  for (const auto& f : kPycma)
    if (f.fn == fn && f.n == n) return f.evals;
  return 0;
}

struct Run {
  bool success = false;
  std::uint64_t evaluations = 0;
};

// Plain ask/tell loop: stops at the first generation whose best f < 1e-8 (the count
// includes that whole generation), or at the optimizer's own termination.
Run runToTarget(const TestFunction& f, std::uint64_t seed) {
  const int n = f.n();
  CmaEsOptions options;
  options.seed = seed;
  const Eigen::VectorXd x0 = Eigen::VectorXd::Constant(n, f.fn() == Fn::Rosenbrock ? 0.0 : 1.0);
  CmaEs<> es(x0, 1.0, options);
  Eigen::VectorXd fitness(es.populationSize());
  while (!es.done()) {
    const auto& batch = es.ask();
    for (int k = 0; k < batch.x.cols(); ++k) fitness[k] = f(batch.x.col(k));
    es.tell(batch, fitness);
    if (es.lastBestFitness() < 1e-8) return {true, es.evaluations()};
  }
  return {false, es.evaluations()};
}

void checkBand(Fn fn, int n, int seeds, int minSuccesses) {
  const TestFunction f(fn, n);
  std::vector<double> evals;
  for (int s = 0; s < seeds; ++s) {
    const Run r = runToTarget(f, 1000 + static_cast<std::uint64_t>(s));
    if (r.success) evals.push_back(static_cast<double>(r.evaluations));
  }
  INFO(romrl::test::fnName(fn) << " n = " << n << ": " << evals.size() << "/" << seeds << " reached 1e-8");
  REQUIRE(static_cast<int>(evals.size()) >= minSuccesses);
  const double median = romrl::testing::median(evals);
  const double reference = pycmaFigure(fn, n);
  std::printf("convergence %-7s n=%-3d median evals %9.0f  pycma %9.0f  ratio %.3f  (%zu/%d)\n", romrl::test::fnName(fn), n,
              median, reference, median / reference, evals.size(), seeds);
  INFO("median " << median << " vs pycma " << reference);
  REQUIRE(median >= (1 - kBand) * reference);
  REQUIRE(median <= (1 + kBand) * reference);
}

}  // namespace

TEST_CASE("evaluations to 1e-8 at n = 10 are within 15% of pycma", "[optim][convergence]") {
  for (Fn fn : {Fn::Sphere, Fn::Ellipsoid, Fn::Cigar, Fn::Tablet, Fn::DiffPow}) checkBand(fn, 10, 5, 5);
  checkBand(Fn::Rosenbrock, 10, 7, 5);  // the local minimum near (-1, 1, ..., 1) is legitimate
}

TEST_CASE("evaluations to 1e-8 at n = 40 are within 15% of pycma", "[optim][convergence]") {
  for (Fn fn : {Fn::Sphere, Fn::Ellipsoid, Fn::Cigar, Fn::Tablet, Fn::DiffPow}) checkBand(fn, 40, 3, 3);
  checkBand(Fn::Rosenbrock, 40, 5, 3);
}

TEST_CASE("evaluations to 1e-8 at n = 90, lambda = 17 are within 15% of pycma", "[optim][convergence][slow]") {
  checkBand(Fn::Sphere, 90, 3, 3);
  checkBand(Fn::Ellipsoid, 90, 3, 3);
}

TEST_CASE("a compile-time dimension gives the same run as Eigen::Dynamic", "[optim][convergence]") {
  const TestFunction f(Fn::Ellipsoid, 10);
  CmaEsOptions options;
  options.seed = 7;
  CmaEs<> dyn(Eigen::VectorXd::Ones(10), 1.0, options);
  CmaEs<10> fixed(Eigen::Matrix<double, 10, 1>::Ones(), 1.0, options);
  Eigen::VectorXd fd(dyn.populationSize()), ff(fixed.populationSize());
  for (int g = 0; g < 30; ++g) {
    const auto& a = dyn.ask();
    const auto& b = fixed.ask();
    for (int k = 0; k < a.x.cols(); ++k) fd[k] = f(a.x.col(k));
    for (int k = 0; k < b.x.cols(); ++k) ff[k] = f(b.x.col(k));
    dyn.tell(a, fd);
    fixed.tell(b, ff);
  }
  // Fixed-size products may vectorise differently, so equality is up to rounding.
  REQUIRE(fixed.sigma() == Approx(dyn.sigma()).epsilon(1e-6));
  REQUIRE((fixed.internalMean() - dyn.internalMean()).norm() <= 1e-6 * (1 + dyn.internalMean().norm()));
}

TEST_CASE("float scalar converges on the sphere", "[optim][convergence]") {
  romrl::optim::BasicCmaEs<float> es(Eigen::VectorXf::Ones(8), 1.0f);
  Eigen::VectorXf fitness(es.populationSize());
  while (!es.done() && !(es.lastBestFitness() < 1e-6f)) {
    const auto& b = es.ask();
    for (int k = 0; k < b.x.cols(); ++k) fitness[k] = b.x.col(k).squaredNorm();
    es.tell(b, fitness);
  }
  REQUIRE(es.bestFitness() < 1e-6f);
}
