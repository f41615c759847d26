// Training throughput: rollouts per second per core for the default episode (1 s warm-up
// + 100 scored steps of the LIP policy on the initial tasks), the parallel efficiency of
// 1 and 2 worker threads, seconds per generation at N_γ = 3 and 17 (λ = 17), and the
// projected wall time of the paper's experiment (1857 generations, curriculum grown to
// the 176-task grid as fast as Algorithm 2 allows) on this machine.
//
//   build/bench/bench_train --benchmark_format=json
//   (2 MPI ranks: mpirun -np 2 --oversubscribe build/bin/train … and compare its rollouts/s)
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <thread>

#include "romrl/env.hpp"
#include "romrl/learn/curriculum.hpp"
#include "romrl/learn/rollout_evaluator.hpp"
#include "romrl/learn/rollout_workers.hpp"
#include "romrl/rom.hpp"
#include "support/cassie_models.hpp"

using namespace romrl;

namespace {

using romrl::testing::springed;
using romrl::testing::fixedSpring;

using Env = CassieWalkingEnv<>;
using Pol = RomPolicy<LipMonomial2>;
using Rom = ReducedOrderModel<LipMonomial2>;

WalkOptions defaultEpisode() {
  WalkOptions o;
  o.warmup = 1.0;  // train's default (docs/learning.md, the warm-up study)
  o.duration = o.warmup + 100 * o.plannerPeriod;
  return o;
}

std::vector<WalkingTask> initialTasks(int n) {
  // The initial curriculum's strides, cycled to n tasks.
  const double strides[] = {-0.1, 0.0, 0.1, 0.2};
  std::vector<WalkingTask> t(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    t[static_cast<std::size_t>(i)].strideLength = strides[i % 4];
    t[static_cast<std::size_t>(i)].comHeight = romrl::testing::referenceHeight();
  }
  return t;
}

// Perturbed θ around the LIP, as in the first generations of a run.
Eigen::MatrixXd candidates(int lambda) {
  Rng rng(3);
  Eigen::MatrixXd th(Rom::kParameters, lambda);
  for (int k = 0; k < lambda; ++k)
    for (int i = 0; i < Rom::kParameters; ++i) th(i, k) = Rom::lipTheta()[i] + 1e-3 * rng.normal();
  return th;
}

// Rollouts of `lambda` candidates on `tasks` tasks with `workers` threads.
void runBatch(benchmark::State& state, int workers, int lambda, int tasks) {
  auto pool = learn::RolloutWorkers<Env, Pol>(
      workers, [] { return std::make_unique<Env>(springed(), fixedSpring(), defaultEpisode()); },
      [] { return std::make_unique<Pol>(walkingPlannerOptions()); });
  learn::ThreadedEvaluator evaluator(workers, std::ref(pool));
  const Eigen::MatrixXd th = candidates(lambda);
  const std::vector<WalkingTask> ts = initialTasks(tasks);
  std::vector<learn::RolloutResult> res(static_cast<std::size_t>(lambda * tasks));
  double simulated = 0.0;
  int success = 0;
  for (auto _ : state) {
    evaluator.evaluate(th, ts, res);
    for (const auto& r : res) {
      simulated += r.simulated;
      success += r.outcome == EpisodeOutcome::Success;
    }
  }
  const double n = static_cast<double>(state.iterations()) * static_cast<double>(res.size());
  state.counters["rollouts"] = n;
  state.counters["rollouts_per_s"] = benchmark::Counter(n, benchmark::Counter::kIsRate);
  state.counters["simulated_s_per_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  state.counters["success_rate"] = success / n;
}

// Rollouts per second of one worker (= per core).
void BM_RolloutsPerCore(benchmark::State& state) {
  runBatch(state, 1, 4, 4);
}

// The same 68 rollouts (λ = 17 on 4 tasks) with 1 and 2 worker threads: efficiency =
// rate(2) / (2 · rate(1)), computed from the two rows.
void BM_Workers(benchmark::State& state) { runBatch(state, static_cast<int>(state.range(0)), 17, 4); }

// One generation of the paper's settings (λ = 17) at N_γ tasks, all cores.
void BM_Generation(benchmark::State& state) {
  const int workers = romrl::availableCores();
  runBatch(state, workers, 17, static_cast<int>(state.range(0)));
}

// The paper's experiment on this machine: Σ over 1857 generations of λ·N_γ(g) rollouts,
// with the curriculum growing every 30 generations by the neighbours of every active task
// (the fastest growth Algorithm 2 allows: every rollout succeeds), at the rate measured
// here for the default episode on all cores.
void BM_ProjectedPaperExperiment(benchmark::State& state) {
  const int workers = romrl::availableCores();
  double rate = 0.0;
  for (auto _ : state) {
    auto pool = learn::RolloutWorkers<Env, Pol>(
        workers, [] { return std::make_unique<Env>(springed(), fixedSpring(), defaultEpisode()); },
        [] { return std::make_unique<Pol>(walkingPlannerOptions()); });
    learn::ThreadedEvaluator evaluator(workers, std::ref(pool));
    const Eigen::MatrixXd th = candidates(17);
    const std::vector<WalkingTask> ts = initialTasks(2);
    std::vector<learn::RolloutResult> res(34);
    const auto t0 = std::chrono::steady_clock::now();
    evaluator.evaluate(th, ts, res);
    rate = 34.0 / std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  learn::Curriculum c(learn::TaskGrid{}, {});
  Rng rng(1);
  double rollouts = 0.0;
  for (int g = 0; g < 1857; ++g) {
    const std::vector<int> ids = c.sample(rng);
    rollouts += 17.0 * static_cast<double>(ids.size());
    for (int id : ids) c.record(id, true);
    c.endGeneration();
  }
  state.counters["rollouts_per_s_all_cores"] = rate;
  state.counters["paper_rollouts"] = rollouts;
  state.counters["paper_hours"] = rollouts / rate / 3600.0;
  std::fprintf(stderr, "projected paper experiment: %.0f rollouts at %.2f rollouts/s (%d workers) = %.1f h\n", rollouts,
               rate, workers, rollouts / rate / 3600.0);
}

}  // namespace

BENCHMARK(BM_RolloutsPerCore)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK(BM_Workers)->Arg(1)->Arg(2)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK(BM_Generation)->Arg(3)->Arg(17)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK(BM_ProjectedPaperExperiment)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK_MAIN();
