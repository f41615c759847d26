// OSC benchmarks on the springed Cassie in the simulator, MuJoCo-MPC-testspeed style.
// Argument `reduced`: 1 = the default reduced QP (u, λc, λh; v̇ and the contact slack
// eliminated), 0 = the full QP (v̇, u, λc, λh, ε with the dynamics as equalities).
//  - BM_OscStandTick: one control tick (model setState + QP build + QP solve) per
//    iteration along a closed-loop OSC stand; counters report the QP solve time alone
//    (median, p99) and the build/solve split.
//  - BM_OscStandClosedLoop: 1 s of closed-loop stand (1000 ticks of simulation + OSC) per
//    iteration; counters: real-time factor and the per-stage share (simulation step,
//    model queries + QP assembly, QP solve).
//  - BM_OscFormulations: both formulations solve the same state every tick (interleaved,
//    so machine load hits both alike); counters: each one's QP and whole-tick median, the
//    medians of the per-tick ratios full / reduced (QP, whole tick), and the largest relative torque
//    difference between the two along the stand.
// The planner stage appears once the walking loop exists (docs/control.md).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <string>
#include <vector>

#include "romrl/core/timer.hpp"
#include "romrl/control.hpp"
#include "romrl/sim.hpp"
#include "support/cassie_models.hpp"
#include "support/statistics.hpp"

using namespace romrl;
using namespace romrl::control;

namespace {

using Model = Cassie;
using Osc = OperationalSpaceController<Model>;

using romrl::testing::toeContacts;
using romrl::testing::springed;

OscSettings withFormulation(OscFormulation f) {
  OscSettings s;
  s.formulation = f;
  return s;
}

void addStandObjectives(const Model& m, Model::Data& d, Osc& osc) {
  osc.add<ComTracking<Model>>(m, TrackingGains{{10, 10, 10}, {60, 60, 100}, {12, 12, 15}}).setDesired(m.comPosition(d));
  osc.add<OrientationTracking<Model>>(m, "pelvis", m.pelvisBody(), TrackingGains{{2, 4, 1}, {200, 200, 100}, {10, 10, 10}});
  for (const char* s : {"left", "right"}) {
    const std::string j = std::string("hip_yaw_") + s;
    osc.add<JointTracking<Model>>(m, j, m.positionIndex(j), m.velocityIndex(j), TrackingGains{{0.5, 0, 0}, {80, 0, 0}, {4, 0, 0}});
  }
}

struct Stand {
  const Model& m = springed();
  StandingPose pose = standingPose(m, 0.0);
  Simulator<Springed> sim{m, {}};
  Model::Data d = m.makeData();
  Osc osc;
  explicit Stand(OscFormulation f) : osc(m, toeContacts(m), withFormulation(f)) {
    sim.setState(pose.q, pose.v);
    m.setState(d, sim.q(), sim.v());
    addStandObjectives(m, d, osc);
  }
};

OscFormulation formulationArg(const benchmark::State& state) {
  return state.range(0) != 0 ? OscFormulation::Reduced : OscFormulation::Full;
}

using romrl::testing::percentile;

void BM_OscStandTick(benchmark::State& state) {
  Stand s(formulationArg(state));
  std::vector<double> qp;
  qp.reserve(1 << 20);
  double build = 0, solve = 0;
  long ticks = 0;
  for (auto _ : state) {
    Stopwatch sw;
    s.m.setState(s.d, s.sim.q(), s.sim.v());
    s.osc.solve(s.d);
    const double total = sw.seconds();
    qp.push_back(s.osc.lastSolveSeconds());
    solve += s.osc.lastSolveSeconds();
    build += total - s.osc.lastSolveSeconds();
    ++ticks;
    state.PauseTiming();
    s.sim.setControl(s.osc.u());
    s.sim.step();
    if (s.sim.outcome() != Outcome::Running) s.sim.setState(s.pose.q, s.pose.v);
    state.ResumeTiming();
  }
  state.counters["qp_median_us"] = 1e6 * percentile(qp, 0.5);
  state.counters["qp_p99_us"] = 1e6 * percentile(qp, 0.99);
  state.counters["qp_max_us"] = 1e6 * percentile(qp, 1.0);
  state.counters["build_mean_us"] = 1e6 * build / static_cast<double>(ticks);
  state.counters["qp_mean_us"] = 1e6 * solve / static_cast<double>(ticks);
  state.counters["qp_variables"] = s.osc.nVariables();
}
BENCHMARK(BM_OscStandTick)->ArgName("reduced")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond)->MinTime(2.0);

void BM_OscStandClosedLoop(benchmark::State& state) {
  Stand s(formulationArg(state));
  double tSim = 0, tBuild = 0, tQp = 0, simulated = 0, wall = 0;
  for (auto _ : state) {
    s.sim.setState(s.pose.q, s.pose.v);
    Stopwatch all;
    for (int k = 0; k < 1000; ++k) {
      Stopwatch sw;
      s.m.setState(s.d, s.sim.q(), s.sim.v());
      s.osc.solve(s.d);
      const double tc = sw.seconds();
      tQp += s.osc.lastSolveSeconds();
      tBuild += tc - s.osc.lastSolveSeconds();
      sw.restart();
      s.sim.setControl(s.osc.u());
      s.sim.step();
      tSim += sw.seconds();
    }
    wall += all.seconds();
    simulated += 1.0;
  }
  state.counters["real_time_factor"] = simulated / wall;
  const double sum = tSim + tBuild + tQp;
  state.counters["share_simulation"] = tSim / sum;
  state.counters["share_model_and_assembly"] = tBuild / sum;
  state.counters["share_qp_solve"] = tQp / sum;
  state.counters["outcome_running"] = s.sim.outcome() == Outcome::Running ? 1.0 : 0.0;
}
BENCHMARK(BM_OscStandClosedLoop)->ArgName("reduced")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_OscFormulations(benchmark::State& state) {
  Stand s(OscFormulation::Reduced);  // drives the simulation
  Osc full(s.m, toeContacts(s.m), withFormulation(OscFormulation::Full));
  addStandObjectives(s.m, s.d, full);
  std::vector<double> qpFull, qpReduced, tickFull, tickReduced, ratio, qpRatio;
  qpFull.reserve(1 << 18);
  qpReduced.reserve(1 << 18);
  tickFull.reserve(1 << 18);
  tickReduced.reserve(1 << 18);
  ratio.reserve(1 << 18);
  qpRatio.reserve(1 << 18);
  double maxTorqueDifference = 0.0;
  long notOptimal = 0;
  for (auto _ : state) {
    Stopwatch sw;
    s.m.setState(s.d, s.sim.q(), s.sim.v());
    const QpStatus sr = s.osc.solve(s.d);
    const double tr = sw.seconds();
    sw.restart();
    s.m.setState(s.d, s.sim.q(), s.sim.v());
    const QpStatus sf = full.solve(s.d);
    const double tf = sw.seconds();
    state.PauseTiming();
    if (sr != QpStatus::Optimal || sf != QpStatus::Optimal) ++notOptimal;
    tickReduced.push_back(tr);
    tickFull.push_back(tf);
    qpReduced.push_back(s.osc.lastSolveSeconds());
    qpFull.push_back(full.lastSolveSeconds());
    ratio.push_back(tf / tr);
    qpRatio.push_back(full.lastSolveSeconds() / s.osc.lastSolveSeconds());
    maxTorqueDifference = std::max(maxTorqueDifference, (s.osc.u() - full.u()).norm() / std::max(full.u().norm(), 1e-12));
    s.sim.setControl(s.osc.u());
    s.sim.step();
    if (s.sim.outcome() != Outcome::Running) s.sim.setState(s.pose.q, s.pose.v);
    state.ResumeTiming();
  }
  state.counters["full_qp_median_us"] = 1e6 * percentile(qpFull, 0.5);
  state.counters["full_qp_p99_us"] = 1e6 * percentile(qpFull, 0.99);
  state.counters["reduced_qp_median_us"] = 1e6 * percentile(qpReduced, 0.5);
  state.counters["reduced_qp_p99_us"] = 1e6 * percentile(qpReduced, 0.99);
  state.counters["full_tick_median_us"] = 1e6 * percentile(tickFull, 0.5);
  state.counters["reduced_tick_median_us"] = 1e6 * percentile(tickReduced, 0.5);
  state.counters["tick_ratio_median"] = percentile(ratio, 0.5);
  state.counters["qp_ratio_median"] = percentile(qpRatio, 0.5);
  state.counters["max_relative_u_difference"] = maxTorqueDifference;
  state.counters["not_optimal"] = static_cast<double>(notOptimal);
}
BENCHMARK(BM_OscFormulations)->Unit(benchmark::kMicrosecond)->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
