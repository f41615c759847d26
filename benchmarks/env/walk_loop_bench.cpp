// Closed-loop speed of a walking rollout, in the manner of MuJoCo MPC's testspeed: a
// 10 s LIP walk (simulator + walking controller at 1 kHz, ROM planner at 20 Hz) on one
// core, with the real-time factor and the share of each stage, and the OSC QP solve
// time per tick (median, p99). Second argument: the models' kinematics source (0: the
// recursive default, 1: Simbody's realizations), for the ratio in one run.
//
//   build/bench/bench_walk_loop --benchmark_format=json
#include <benchmark/benchmark.h>

#include <algorithm>
#include <vector>

#include "romrl/env.hpp"
#include "romrl/rom.hpp"
#include "support/cassie_models.hpp"
#include "support/statistics.hpp"

using namespace romrl;

namespace {

using Rom = LipMonomial2;

void BM_WalkLoop(benchmark::State& state) {
  const bool simbodyKinematics = state.range(1) != 0;
  const Cassie& simModel = simbodyKinematics ? romrl::testing::springedSimbodyKinematics() : romrl::testing::springed();
  const CassieFixedSpring& qpModel =
      simbodyKinematics ? romrl::testing::fixedSpringSimbodyKinematics() : romrl::testing::fixedSpring();
  const double stride = static_cast<double>(state.range(0)) / 100.0;
  WalkOptions o;
  o.duration = 10.0;
  o.recordQpTimes = true;
  RomPlanner<Rom> planner(ReducedOrderModel<Rom>{}, walkingPlannerOptions(o.controller));
  WalkingLoop<RomPlanner<Rom>> loop(simModel, qpModel, planner, o);
  WalkingTask task;
  task.strideLength = stride;
  task.comHeight = 0.80;  // m: the height of docs/benchmarks.md's timings
  WalkResult r;
  for (auto _ : state) {
    r = loop.run(task, ReducedOrderModel<Rom>::lipTheta());
    benchmark::DoNotOptimize(r.torqueCost);
  }
  const auto pct = [&](double p) { return r.qpSolveSeconds.empty() ? 0.0 : 1e6 * romrl::testing::percentile(r.qpSolveSeconds, p); };
  const StageTimes& t = r.times;
  state.counters["simulated_s"] = r.time;
  state.counters["walked"] = r.walked() ? 1.0 : 0.0;
  state.counters["real_time_factor"] = t.realTimeFactor(r.time);
  state.counters["simulation_pct"] = 100.0 * t.simulation / t.total;
  state.counters["model_osc_setup_pct"] = 100.0 * t.model / t.total;
  state.counters["qp_pct"] = 100.0 * t.qp / t.total;
  state.counters["planner_pct"] = 100.0 * t.planner / t.total;
  state.counters["qp_median_us"] = pct(0.5);
  state.counters["qp_p99_us"] = pct(0.99);
  state.counters["planner_ms_per_call"] = r.plannerCalls ? 1e3 * t.planner / r.plannerCalls : 0.0;
  state.counters["steps"] = static_cast<double>(r.steps.size());
}

}  // namespace

// Strides in cm (0.1 and 0.2 m), each with both kinematics sources.
BENCHMARK(BM_WalkLoop)
    ->ArgNames({"stride_cm", "simbody_kinematics"})
    ->Args({10, 0})
    ->Args({10, 1})
    ->Args({20, 0})
    ->Args({20, 1})
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

BENCHMARK_MAIN();
