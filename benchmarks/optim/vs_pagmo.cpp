// romrl's CMA-ES and pagmo2's cmaes side by side, in one run, on the same functions, seeds
// and budgets: evaluations to f < 1e-8 from start A (x0 = 1, Rosenbrock x0 = 0, sigma0 = 1,
// default lambda, no restarts) and the per-generation overhead at n = 10, 40, 90.
//   bench_optim_vs_pagmo --benchmark_format=json
// Set ROMRL_BENCH_SLOW=1 to add the 90-D ellipsoid and Rosenbrock (minutes for pagmo).
//
// pagmo setup: bounds [-5, 5] (not enforced: force_bounds = false), the whole initial
// population set to x0 so the first mean is x0, and sigma0 = 0.1 because pagmo scales
// the initial C by (ub - lb)^2: 0.1 * 10 = 1. ftol = xtol = 0 so that only the target ends a run.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <cstdlib>
#include <map>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <string>
#include <vector>

#include "common.hpp"

namespace {

using romrl::test::Fn;
using romrl::test::TestFunction;

// Filled by the benchmarks, printed as a side-by-side summary on stderr at the end
// (stdout stays pure JSON with --benchmark_format=json).
std::map<std::pair<std::string, int>, std::pair<double, double>> gEvals;  // (fn, n) -> (romrl, pagmo)
std::map<int, std::pair<double, double>> gOverheadUs;                    // n -> (romrl, pagmo) CPU us/gen

struct CpuTimer {
  std::clock_t start = std::clock();
  double seconds() const { return double(std::clock() - start) / CLOCKS_PER_SEC; }
};

struct PagmoProblem {
  TestFunction f{Fn::Sphere, 2};
  PagmoProblem() = default;
  explicit PagmoProblem(TestFunction fn) : f(std::move(fn)) {}
  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    return {f(Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(x.size())))};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {pagmo::vector_double(static_cast<std::size_t>(f.n()), -5.0),
            pagmo::vector_double(static_cast<std::size_t>(f.n()), 5.0)};
  }
};

struct PagmoRun {
  pagmo::cmaes algo;
  pagmo::population pop;
  unsigned long long setupEvals = 0;
};

PagmoRun pagmoStart(const TestFunction& f, unsigned seed, unsigned generationsPerCall) {
  const int n = f.n();
  const unsigned lambda = static_cast<unsigned>(romrl::optim::CmaEsParameters<>::defaultPopulation(n));
  PagmoRun r{pagmo::cmaes(generationsPerCall, -1, -1, -1, -1, 0.1, 0.0, 0.0, true, false, seed),
             pagmo::population(pagmo::problem(PagmoProblem(f)), lambda, seed)};
  const pagmo::vector_double x0(static_cast<std::size_t>(n), f.fn() == Fn::Rosenbrock ? 0.0 : 1.0);
  for (unsigned i = 0; i < lambda; ++i) r.pop.set_x(i, x0);
  r.setupEvals = r.pop.get_problem().get_fevals();
  return r;
}

std::uint64_t pagmoEvalsToTarget(const TestFunction& f, unsigned seed, std::uint64_t budget) {
  PagmoRun r = pagmoStart(f, seed, 1);
  for (;;) {
    r.pop = r.algo.evolve(r.pop);
    const auto evals = r.pop.get_problem().get_fevals() - r.setupEvals;
    if (r.pop.champion_f()[0] < 1e-8) return evals;
    if (evals >= budget) return 0;
  }
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// pycma 4.4.0 medians (CMAES-NOTES §3.3, start A, 11 seeds).
double pycma(Fn fn, int n) {
  struct R { Fn fn; int n; double e; };
  static const R rows[] = {{Fn::Sphere, 10, 1370},     {Fn::Sphere, 40, 4890},      {Fn::Sphere, 90, 10030},
                           {Fn::Ellipsoid, 10, 4030},  {Fn::Ellipsoid, 40, 48255},  {Fn::Ellipsoid, 90, 241383},
                           {Fn::Rosenbrock, 10, 5070}, {Fn::Rosenbrock, 40, 61552}, {Fn::Rosenbrock, 90, 315418},
                           {Fn::Cigar, 10, 3830},      {Fn::Cigar, 40, 15630},      {Fn::Cigar, 90, 32878},
                           {Fn::Tablet, 10, 2990},     {Fn::Tablet, 40, 20130},     {Fn::Tablet, 90, 71774},
                           {Fn::DiffPow, 10, 1570},    {Fn::DiffPow, 40, 13755},    {Fn::DiffPow, 90, 57851}};
  for (const auto& r : rows)
    if (r.fn == fn && r.n == n) return r.e;
  return 0;
}

// One benchmark = one (library, function, n): the median over the seeds, reported as counters.
void evalsCase(benchmark::State& state, bool usePagmo, Fn fn, int n, int seeds) {
  const TestFunction f(fn, n);
  std::vector<double> evals;
  int successes = 0;
  for (auto _ : state) {
    evals.clear();
    successes = 0;
    for (int s = 1; s <= seeds; ++s) {
      const auto e = usePagmo ? pagmoEvalsToTarget(f, static_cast<unsigned>(s), 3'000'000)
                              : romrl::bench::romrlEvalsToTarget(f, static_cast<std::uint64_t>(s));
      if (e > 0) {
        ++successes;
        evals.push_back(static_cast<double>(e));
      }
    }
  }
  const double med = median(evals);
  auto& slot = gEvals[{romrl::test::fnName(fn), n}];
  (usePagmo ? slot.second : slot.first) = med;
  state.counters["evals_median"] = med;
  state.counters["evals_min"] = evals.empty() ? 0 : *std::min_element(evals.begin(), evals.end());
  state.counters["evals_max"] = evals.empty() ? 0 : *std::max_element(evals.begin(), evals.end());
  state.counters["successes"] = successes;
  state.counters["seeds"] = seeds;
  state.counters["pycma_median"] = pycma(fn, n);
  state.counters["ratio_to_pycma"] = med / pycma(fn, n);
}

// Overhead per generation on the ellipsoid (cheap f), after 50 warm-up generations.
void overheadRomrl(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const TestFunction elli(Fn::Ellipsoid, n);
  romrl::optim::CmaEsOptions o;
  o.termination = romrl::optim::TerminationOptions::none();
  romrl::optim::CmaEs<> es(Eigen::VectorXd::Ones(n), 1.0, o);
  Eigen::VectorXd fit(es.populationSize());
  auto gen = [&] {
    const auto& b = es.ask();
    for (int k = 0; k < b.x.cols(); ++k) fit[k] = elli(b.x.col(k));
    es.tell(b, fit);
  };
  for (int g = 0; g < 50; ++g) gen();
  // A fresh run every `span` generations keeps the timing inside a normal run (both libraries).
  const std::uint64_t span = static_cast<std::uint64_t>(std::max(200, 30 * n));
  CpuTimer cpu;
  double excluded = 0;
  std::uint64_t timed = 0;
  for (auto _ : state) {
    gen();
    ++timed;
    if (es.generation() >= span) {
      CpuTimer pause;
      state.PauseTiming();
      es = romrl::optim::CmaEs<>(Eigen::VectorXd::Ones(n), 1.0, o);
      for (int g = 0; g < 50; ++g) gen();
      excluded += pause.seconds();
      state.ResumeTiming();
    }
  }
  gOverheadUs[n].first = 1e6 * (cpu.seconds() - excluded) / double(std::max<std::uint64_t>(1, timed));
}

void overheadPagmo(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const TestFunction elli(Fn::Ellipsoid, n);
  // 20 generations per evolve() call, so pagmo's per-call copies are amortised as in a real run.
  PagmoRun r = pagmoStart(elli, 1, 20);
  r.pop = r.algo.evolve(r.pop);  // warm-up (40 generations incl. the timed loop's first)
  r.pop = r.algo.evolve(r.pop);
  const int span = std::max(200, 30 * n) / 20;
  int calls = 0;
  CpuTimer cpu;
  double excluded = 0;
  std::uint64_t timed = 0;
  for (auto _ : state) {
    r.pop = r.algo.evolve(r.pop);
    timed += 20;
    if (++calls >= span) {
      CpuTimer pause;
      state.PauseTiming();
      r = pagmoStart(elli, 1, 20);
      r.pop = r.algo.evolve(r.pop);
      r.pop = r.algo.evolve(r.pop);
      calls = 0;
      excluded += pause.seconds();
      state.ResumeTiming();
    }
  }
  gOverheadUs[n].second = 1e6 * (cpu.seconds() - excluded) / double(std::max<std::uint64_t>(1, timed));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * 20);
  state.counters["us_per_generation"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * 20, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

}  // namespace

int main(int argc, char** argv) {
  const bool slow = std::getenv("ROMRL_BENCH_SLOW") != nullptr;
  const Fn fns[] = {Fn::Sphere, Fn::Ellipsoid, Fn::Rosenbrock, Fn::Cigar, Fn::Tablet, Fn::DiffPow};
  for (int n : {10, 40, 90}) {
    for (Fn fn : fns) {
      const bool heavy = n == 90 && fn != Fn::Sphere;
      for (bool usePagmo : {false, true}) {
        if (heavy && !slow && (usePagmo || (fn != Fn::Ellipsoid && fn != Fn::Rosenbrock))) continue;
        const int seeds = n == 90 ? 3 : 5;
        const std::string name = std::string("EvalsToTarget/") + (usePagmo ? "pagmo" : "romrl") + "/" +
                                 romrl::test::fnName(fn) + "/" + std::to_string(n);
        benchmark::RegisterBenchmark(name.c_str(), [=](benchmark::State& s) { evalsCase(s, usePagmo, fn, n, seeds); })
            ->Iterations(1)
            ->Unit(benchmark::kMillisecond);
      }
    }
  }
  benchmark::RegisterBenchmark("Overhead/romrl", overheadRomrl)->Arg(10)->Arg(40)->Arg(90)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("Overhead/pagmo", overheadPagmo)->Arg(10)->Arg(40)->Arg(90)->Unit(benchmark::kMicrosecond);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  if (!gEvals.empty()) {
    std::fprintf(stderr, "\nevaluations to f < 1e-8 (median)      romrl      pagmo2      pycma   romrl/pycma  pagmo/pycma\n");
    for (const auto& [key, v] : gEvals) {
      const double ref = pycma(key.first == "sphere" ? Fn::Sphere : key.first == "elli" ? Fn::Ellipsoid
                               : key.first == "rosen" ? Fn::Rosenbrock : key.first == "cigar" ? Fn::Cigar
                               : key.first == "tablet" ? Fn::Tablet : Fn::DiffPow, key.second);
      std::fprintf(stderr, "  %-8s n=%-3d %22.0f %11.0f %10.0f %12.3f %12.3f\n", key.first.c_str(), key.second, v.first,
                   v.second, ref, v.first / ref, v.second > 0 ? v.second / ref : 0.0);
    }
  }
  if (!gOverheadUs.empty()) {
    std::fprintf(stderr, "\noverhead per generation (CPU us)  romrl     pagmo2   pagmo/romrl\n");
    for (const auto& [n, v] : gOverheadUs)
      std::fprintf(stderr, "  n=%-3d %27.1f %10.1f %12.2f\n", n, v.first, v.second, v.first > 0 ? v.second / v.first : 0.0);
  }
  return 0;
}
