// OSC benchmarks on the springed Cassie in the simulator, MuJoCo-MPC-testspeed style:
//  - BM_OscStandTick: one control tick (model setState + QP build + QP solve) per
//    iteration along a closed-loop OSC stand; counters report the QP solve time alone
//    (median, p99) and the build/solve split.
//  - BM_OscStandClosedLoop: 1 s of closed-loop stand (1000 ticks of simulation + OSC) per
//    iteration; counters: real-time factor and the per-stage share (simulation step,
//    model queries + QP assembly, QP solve).
// The planner stage appears once the walking loop exists (docs/control.md).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <vector>

#include "romrl/core/timer.hpp"
#include "romrl/sim.hpp"

using namespace romrl;
using namespace romrl::control;

namespace {

using Model = Cassie;
using Osc = OperationalSpaceController<Model>;

const Model& cassieModel() {
  static const Model m;
  return m;
}

struct Stand {
  const Model& m = cassieModel();
  StandingPose pose = standingPose(m, 0.0);
  Simulator<Springed> sim{m, {}};
  Model::Data d = m.makeData();
  Osc osc{m,
          {{m.toeBody(Side::Left), Model::toeFront()},
           {m.toeBody(Side::Left), Model::toeRear()},
           {m.toeBody(Side::Right), Model::toeFront()},
           {m.toeBody(Side::Right), Model::toeRear()}}};
  Stand() {
    sim.setState(pose.q, pose.v);
    m.setState(d, sim.q(), sim.v());
    osc.add<ComTracking<Model>>(m, TrackingGains{{10, 10, 10}, {60, 60, 100}, {12, 12, 15}}).setDesired(m.comPosition(d));
    osc.add<OrientationTracking<Model>>(m, "pelvis", m.pelvisBody(), TrackingGains{{2, 4, 1}, {200, 200, 100}, {10, 10, 10}});
    for (const char* s : {"left", "right"}) {
      const std::string j = std::string("hip_yaw_") + s;
      osc.add<JointTracking<Model>>(m, j, m.positionIndex(j), m.velocityIndex(j), TrackingGains{{0.5, 0, 0}, {80, 0, 0}, {4, 0, 0}});
    }
  }
};

double percentile(std::vector<double> x, double p) {
  if (x.empty()) return 0.0;
  std::sort(x.begin(), x.end());
  return x[static_cast<std::size_t>(p * static_cast<double>(x.size() - 1))];
}

void BM_OscStandTick(benchmark::State& state) {
  Stand s;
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
BENCHMARK(BM_OscStandTick)->Unit(benchmark::kMicrosecond)->MinTime(2.0);

void BM_OscStandClosedLoop(benchmark::State& state) {
  Stand s;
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
BENCHMARK(BM_OscStandClosedLoop)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
