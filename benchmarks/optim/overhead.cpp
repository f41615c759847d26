// Per-generation overhead of romrl's CMA-ES (ask + tell; the objective is the ellipsoid
// with precomputed coefficients, ~2n flops per candidate, i.e. < 1 % of the total), and an
// Eigen symmetric eigendecomposition of the same size as the in-run reference.
//   bench_optim_overhead --benchmark_format=json --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include <Eigen/Eigenvalues>
#include <chrono>
#include <algorithm>
#include <optional>

#include "common.hpp"

namespace {

using romrl::optim::CmaEs;

void BM_CmaEsGeneration(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const romrl::test::TestFunction elli(romrl::test::Fn::Ellipsoid, n);
  romrl::optim::CmaEsOptions o;
  o.termination = romrl::optim::TerminationOptions::none();
  std::optional<CmaEs<>> es;
  Eigen::VectorXd fit;
  auto fresh = [&] {
    es.emplace(Eigen::VectorXd::Ones(n), 1.0, o);
    fit.resize(es->populationSize());
    // Warm up so C is far from the identity, as in a real run.
    for (int g = 0; g < 50; ++g) {
      const auto& b = es->ask();
      for (int k = 0; k < b.x.cols(); ++k) fit[k] = elli(b.x.col(k));
      es->tell(b, fit);
    }
  };
  fresh();
  // A fresh run every `span` generations keeps the timed generations inside a normal run
  // (the ellipsoid converges after ~40 n generations at n = 10; sigma must not underflow).
  const std::uint64_t span = static_cast<std::uint64_t>(std::max(200, 30 * n));
  std::uint64_t eigenSum = 0, genSum = 0, eigenStart = es->eigendecompositions(), genStart = es->generation();
  for (auto _ : state) {
    const auto& b = es->ask();
    for (int k = 0; k < b.x.cols(); ++k) fit[k] = elli(b.x.col(k));
    es->tell(b, fit);
    benchmark::DoNotOptimize(es->sigma());
    if (es->generation() - genStart >= span) {
      state.PauseTiming();
      eigenSum += es->eigendecompositions() - eigenStart;
      genSum += es->generation() - genStart;
      fresh();
      eigenStart = es->eigendecompositions();
      genStart = es->generation();
      state.ResumeTiming();
    }
  }
  eigenSum += es->eigendecompositions() - eigenStart;
  genSum += es->generation() - genStart;
  state.counters["lambda"] = es->populationSize();
  state.counters["eigen_per_gen"] = double(eigenSum) / double(std::max<std::uint64_t>(1, genSum));
}
BENCHMARK(BM_CmaEsGeneration)->Arg(10)->Arg(90)->Arg(400)->Unit(benchmark::kMicrosecond);

// Sampling + update alone: the time of generations that did not run the eigensolver
// (manual timing; the eigendecomposition generations in between are not counted).
void BM_CmaEsGenerationWithoutEigen(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const romrl::test::TestFunction elli(romrl::test::Fn::Ellipsoid, n);
  romrl::optim::CmaEsOptions o;
  o.termination = romrl::optim::TerminationOptions::none();
  std::optional<CmaEs<>> holder;
  holder.emplace(Eigen::VectorXd::Ones(n), 1.0, o);
  Eigen::VectorXd fit(holder->populationSize());
  const std::uint64_t span = static_cast<std::uint64_t>(std::max(200, 30 * n));
  for (auto _ : state) {
    if (holder->generation() >= span) holder.emplace(Eigen::VectorXd::Ones(n), 1.0, o);  // untimed (manual time)
    CmaEs<>& es = *holder;
    for (;;) {
      const auto before = es.eigendecompositions();
      const auto t0 = std::chrono::steady_clock::now();
      const auto& b = es.ask();
      for (int k = 0; k < b.x.cols(); ++k) fit[k] = elli(b.x.col(k));
      es.tell(b, fit);
      const auto t1 = std::chrono::steady_clock::now();
      if (es.eigendecompositions() == before) {
        state.SetIterationTime(std::chrono::duration<double>(t1 - t0).count());
        break;
      }
    }
  }
}
BENCHMARK(BM_CmaEsGenerationWithoutEigen)->Arg(90)->Arg(400)->UseManualTime()->Unit(benchmark::kMicrosecond);

void BM_EigenSymmetricEigensolver(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  romrl::Rng rng(1);
  Eigen::MatrixXd A(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) A(i, j) = rng.normal();
  const Eigen::MatrixXd C = A * A.transpose() + Eigen::MatrixXd::Identity(n, n);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(n);
  for (auto _ : state) {
    solver.compute(C);
    benchmark::DoNotOptimize(solver.eigenvalues().data());
  }
}
BENCHMARK(BM_EigenSymmetricEigensolver)->Arg(10)->Arg(90)->Arg(400)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
