// Cassie simulation and model-query benchmarks.
//   build/bench/bench_sim --benchmark_format=json
// Stand5s/*: 5 s of the stand controller at 1 kHz per contact/integrator choice, with
// accuracy counters (rod error, penetration, creep, stayed up). Osc*: the model queries
// an OSC needs per tick; Step*: where a simulation step's time goes.
#include <benchmark/benchmark.h>

#include "romrl/core/timer.hpp"
#include "romrl/robot/testing/cassie_reference.hpp"
#include "romrl/sim.hpp"
#include "support/cassie_models.hpp"

using namespace romrl;

namespace {

using romrl::testing::springed;
using romrl::testing::fixedSpring;

struct Choice {
  const char* name;
  ContactLaw law;
  double stiffness, damping, vt, dt;
  Integrator integ;
  double incline;
};
const Choice kChoices[] = {
    {"KV_vt1e-3_dt1ms", ContactLaw::KelvinVoigt, 1e5, 2e3, 1e-3, 1e-3, Integrator::LinearlyImplicitEuler, 0.0},
    {"KV_vt1e-3_dt1ms_incline0.1", ContactLaw::KelvinVoigt, 1e5, 2e3, 1e-3, 1e-3, Integrator::LinearlyImplicitEuler, 0.1},
    {"KV_vt1e-2_dt1ms_incline0.1", ContactLaw::KelvinVoigt, 1e5, 2e3, 1e-2, 1e-3, Integrator::LinearlyImplicitEuler, 0.1},
    {"KV_vt1e-3_dt0.5ms", ContactLaw::KelvinVoigt, 1e5, 2e3, 1e-3, 5e-4, Integrator::LinearlyImplicitEuler, 0.0},
    {"KV_stiff1e6_dt1ms", ContactLaw::KelvinVoigt, 1e6, 6e3, 1e-3, 1e-3, Integrator::LinearlyImplicitEuler, 0.0},
    {"HC_2e6_d20_dt1ms", ContactLaw::HuntCrossley, 2e6, 20.0, 1e-3, 1e-3, Integrator::LinearlyImplicitEuler, 0.0},
    {"KV_RK4_explicit_dt0.1ms", ContactLaw::KelvinVoigt, 1e5, 2e3, 1e-3, 1e-4, Integrator::RungeKutta4, 0.0},
};

template <class V>
void standBench(benchmark::State& st, const CassieModel<V>& m, const Choice& c) {
  SimulatorOptions opt;
  opt.incline = c.incline;
  opt.timeStep = c.dt;
  opt.integrator = c.integ;
  opt.contact.law = c.law;
  opt.contact.stiffness = c.stiffness;
  opt.contact.damping = c.damping;
  opt.contact.transitionVelocity = c.vt;
  Simulator<V> sim(m, opt);
  romrl::testing::StandingStart<V> standing(m, c.incline);
  auto& [pose, ctrl] = standing;
  auto d = m.makeData();
  const double T = c.integ == Integrator::RungeKutta4 ? 1.0 : 5.0;
  double simTime = 0, wall = 0, creep = 0, up = 1;
  for (auto _ : st) {
    sim.setState(pose.q, pose.v);
    m.setState(d, sim.q(), sim.v());
    const Eigen::Vector3d p0 = m.pointPosition(d, m.toeBody(Side::Left), CassieModel<V>::toeMid());
    Stopwatch sw;
    const Outcome o = sim.stepTo(T, ctrl);
    wall += sw.seconds();
    simTime += sim.time();
    m.setState(d, sim.q(), sim.v());
    creep = (m.pointPosition(d, m.toeBody(Side::Left), CassieModel<V>::toeMid()) - p0).norm();
    up = o == Outcome::Running ? 1 : 0;
  }
  st.counters["rtf"] = simTime / wall;
  st.counters["us_per_step"] = 1e6 * wall / (static_cast<double>(st.iterations()) * static_cast<double>(sim.steps()));
  st.counters["max_rod_err_m"] = sim.maxRodError();
  st.counters["max_penetration_mm"] = 1e3 * sim.maxPenetration();
  st.counters["creep_mm_per_5s"] = 1e3 * creep * 5.0 / T;
  st.counters["stayed_up"] = up;
  st.counters["sim_s"] = T;
}

// One OSC tick's model inputs: state, M, h, B, CoM J and J̇v, 4 toe-point J and J̇v,
// pelvis frame J and J̇v, loop J and J̇v.
template <class V>
void oscInputs(benchmark::State& st, const CassieModel<V>& m) {
  auto d = m.makeData();
  const StandingPose pose = standingPose(m, 0.0);
  Eigen::VectorXd v = 0.1 * Eigen::VectorXd::Random(m.nv());
  Eigen::MatrixXd M(m.nv(), m.nv()), B(m.nv(), m.nu()), Jc(3, m.nv()), Jp(3, m.nv()), G(2, m.nv()), J6(6, m.nv());
  Eigen::VectorXd h(m.nv()), gdv(2);
  Eigen::Vector3d acc;
  for (auto _ : st) {
    v[0] += 1e-9;  // a new state every tick
    m.setState(d, pose.q, v);
    m.massMatrix(d, M);
    m.biasForces(d, h);
    m.actuationMatrix(B);
    m.comJacobian(d, Jc);
    acc = m.comJdotV(d) + m.comPosition(d) + m.comVelocity(d);
    for (int s = 0; s < 2; ++s)
      for (const Eigen::Vector3d& p : {CassieModel<V>::toeFront(), CassieModel<V>::toeRear()}) {
        const int b = m.toeBody(sideAt(s));
        m.pointJacobian(d, b, p, Jp);
        acc += m.pointJdotV(d, b, p);
      }
    m.frameJacobian(d, m.pelvisBody(), Eigen::Vector3d::Zero(), J6);
    acc += m.frameJdotV(d, m.pelvisBody(), Eigen::Vector3d::Zero()).template head<3>();
    m.loopConstraintJacobian(d, G);
    m.loopConstraintJdotV(d, gdv);
    benchmark::DoNotOptimize(acc);
    benchmark::DoNotOptimize(M.data());
  }
}

// Pieces: which part of a tick or step costs what.
// One way of setting the state (`set`), then the query that forces what it realized:
// setState (both Simbody stages), setStateReference (one cache accessor call per body),
// setStateLazy (the position stage only, what the simulator's rod projection reads).
template <class Set, class Read>
void setStatePiece(benchmark::State& st, Set set, Read read) {
  const auto& m = springed();
  auto d = m.makeData();
  const StandingPose pose = standingPose(m, 0.0);
  Eigen::VectorXd v = 0.1 * Eigen::VectorXd::Random(m.nv());
  for (auto _ : st) {
    v[0] += 1e-9;
    set(m, d, pose.q, v);
    benchmark::DoNotOptimize(read(m, d));
  }
}
void setStateOnly(benchmark::State& st) {
  setStatePiece(
      st, [](const auto& m, auto& d, const auto& q, const auto& v) { m.setState(d, q, v); },
      [](const auto& m, auto& d) { return m.comPosition(d); });
}
void setStateReference(benchmark::State& st) {
  setStatePiece(
      st, [](const auto& m, auto& d, const auto& q, const auto& v) { romrl::testing::CassieReference::setState(m, d, q, v); },
      [](const auto& m, auto& d) { return m.comPosition(d); });
}
void setStateLazyOnly(benchmark::State& st) {
  setStatePiece(
      st, [](const auto& m, auto& d, const auto& q, const auto& v) { m.setStateLazy(d, q, v); },
      [](const auto& m, auto& d) { return m.loopConstraintError(d); });
}
void massMatrixOwn(benchmark::State& st) {
  const auto& m = springed();
  auto d = m.makeData();
  const StandingPose pose = standingPose(m, 0.0);
  Eigen::MatrixXd M(m.nv(), m.nv());
  for (auto _ : st) {
    m.setState(d, pose.q, pose.v);  // invalidates the cache
    m.massMatrix(d, M);
  }
}
void massMatrixSimbody(benchmark::State& st) {
  const auto& m = springed();
  auto d = m.makeData();
  const StandingPose pose = standingPose(m, 0.0);
  Eigen::MatrixXd M(m.nv(), m.nv());
  for (auto _ : st) {
    m.setState(d, pose.q, pose.v);
    romrl::testing::CassieReference::massMatrix(m, d, M);
  }
}
void biasOwn(benchmark::State& st) {
  const auto& m = springed();
  auto d = m.makeData();
  const StandingPose pose = standingPose(m, 0.0);
  Eigen::VectorXd h(m.nv()), v = 0.1 * Eigen::VectorXd::Random(m.nv());
  for (auto _ : st) {
    m.setState(d, pose.q, v);
    m.biasForces(d, h);
  }
}
void biasSimbody(benchmark::State& st) {
  const auto& m = springed();
  auto d = m.makeData();
  const StandingPose pose = standingPose(m, 0.0);
  Eigen::VectorXd h(m.nv()), v = 0.1 * Eigen::VectorXd::Random(m.nv());
  for (auto _ : st) {
    m.setState(d, pose.q, v);
    romrl::testing::CassieReference::biasForces(m, d, h);
  }
}
void simStep(benchmark::State& st) {
  const auto& m = springed();
  Simulator<> sim(m);
  const StandingPose pose = standingPose(m, 0.0);
  sim.setState(pose.q, pose.v);
  sim.setControl(pose.u);
  for (auto _ : st) {
    if (sim.step() != Outcome::Running || sim.time() > 0.3) {
      sim.setState(pose.q, pose.v);
      sim.setControl(pose.u);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  for (const auto& c : kChoices)
    benchmark::RegisterBenchmark((std::string("Stand5s/springed/") + c.name).c_str(),
                                 [&c](benchmark::State& st) { standBench(st, springed(), c); })
        ->Unit(benchmark::kMillisecond)->Iterations(c.integ == Integrator::RungeKutta4 ? 1 : 3);
  benchmark::RegisterBenchmark("Stand5s/fixed-spring/KV_vt1e-3_dt1ms",
                               [](benchmark::State& st) { standBench(st, fixedSpring(), kChoices[0]); })
      ->Unit(benchmark::kMillisecond)->Iterations(3);
  benchmark::RegisterBenchmark("OscInputs/springed", [](benchmark::State& st) { oscInputs(st, springed()); })
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("OscInputs/fixed-spring", [](benchmark::State& st) { oscInputs(st, fixedSpring()); })
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("Piece/setState", setStateOnly)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("Piece/setStateReference", setStateReference)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("Piece/setStateLazy", setStateLazyOnly)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("Piece/massMatrix_CRBA", massMatrixOwn)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("Piece/massMatrix_SimbodyCalcM", massMatrixSimbody)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("Piece/bias_NewtonEuler", biasOwn)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("Piece/bias_SimbodyResidual", biasSimbody)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("Piece/simulatorStep", simStep)->Unit(benchmark::kMicrosecond);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
