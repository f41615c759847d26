// Simbody's own integrators on the project's Cassie, beside the project's Simulator.
//   build/bench/bench_sim_simbody --benchmark_format=json
// Stand/<simulator>/<setting>: the stand controller at 1 kHz zero-order hold from the
// standing pose, one run each, with CPU- and wall-time real-time factors and accuracy
// counters (rod error, penetration, foot creep along the ground from 0.5 s to the end,
// pelvis height, stayed up). Sim time is 5 s unless the name says otherwise.
#include <benchmark/benchmark.h>

#include <ctime>

#include "romrl/core/timer.hpp"
#include "romrl/sim.hpp"
#include "romrl/sim/simbody_native.hpp"
#include "support/cassie_models.hpp"

using namespace romrl;

namespace {

using romrl::testing::springed;

double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct NativeSetting {
  const char* name;
  SimbodyIntegrator integ;
  double accuracy, fixedStep, vt, incline, T;
  bool likeForLike = false;  // SimbodyNativeOptions::likeForLike(): the project's physics, vt ignored
};
const NativeSetting kSettings[] = {
    {"RKM_acc1e-3_vt0.05", SimbodyIntegrator::RungeKuttaMerson, 1e-3, 0, 0.05, 0.0, 5.0},
    {"RKM_acc1e-4_vt0.05", SimbodyIntegrator::RungeKuttaMerson, 1e-4, 0, 0.05, 0.0, 5.0},
    {"SEE2_acc1e-3_vt0.05", SimbodyIntegrator::SemiExplicitEuler2, 1e-3, 0, 0.05, 0.0, 5.0},
    {"RK3_acc1e-3_vt0.05", SimbodyIntegrator::RungeKutta3, 1e-3, 0, 0.05, 0.0, 5.0},
    {"SEEfixed_0.5ms_vt0.05", SimbodyIntegrator::SemiExplicitEulerFixed, 1e-3, 5e-4, 0.05, 0.0, 5.0},
    {"SEEfixed_0.25ms_vt0.05", SimbodyIntegrator::SemiExplicitEulerFixed, 1e-3, 2.5e-4, 0.05, 0.0, 5.0},
    {"RKM_acc1e-3_vt0.2", SimbodyIntegrator::RungeKuttaMerson, 1e-3, 0, 0.2, 0.0, 5.0},
    {"SEE2_acc1e-2_vt0.2", SimbodyIntegrator::SemiExplicitEuler2, 1e-2, 0, 0.2, 0.0, 5.0},
    {"SEEfixed_0.5ms_vt0.2", SimbodyIntegrator::SemiExplicitEulerFixed, 1e-3, 5e-4, 0.2, 0.0, 5.0},
    {"RKMfixed_1ms_vt0.2", SimbodyIntegrator::RungeKuttaMersonFixed, 1e-3, 1e-3, 0.2, 0.0, 5.0},
    {"RKM_acc1e-3_vt0.05_incline0.1", SimbodyIntegrator::RungeKuttaMerson, 1e-3, 0, 0.05, 0.1, 5.0},
    {"RKM_acc1e-3_vt0.2_incline0.1", SimbodyIntegrator::RungeKuttaMerson, 1e-3, 0, 0.2, 0.1, 5.0},
    {"RKM_acc1e-3_vt1e-3_1s", SimbodyIntegrator::RungeKuttaMerson, 1e-3, 0, 1e-3, 0.0, 1.0},
    {"RKM_acc1e-3_1s", SimbodyIntegrator::RungeKuttaMerson, 1e-3, 0, 0.0, 0.0, 1.0, true},
};

constexpr double kSettle = 0.5;  // s: creep is measured after the feet have settled into the contact

// Left toe-mid point projected onto the ground plane (creep is sliding, not sinking).
Eigen::Vector3d leftToeMid(const Cassie& m, Cassie::Data& d, const Eigen::VectorXd& q, double incline) {
  m.setState(d, q, Eigen::VectorXd::Zero(m.nv()));
  const Eigen::Vector3d p = m.pointPosition(d, m.toeBody(Side::Left), Cassie::toeMid());
  const Eigen::Vector3d n(std::sin(incline), 0.0, std::cos(incline));
  return p - n * n.dot(p);
}

template <class Sim>
void report(benchmark::State& st, Sim& sim, Outcome o, double T, double cpu, double wall, double creep) {
  st.counters["rtf_cpu"] = sim.time() / cpu;
  st.counters["rtf_wall"] = sim.time() / wall;
  st.counters["sim_s"] = sim.time();
  st.counters["T_s"] = T;
  st.counters["max_rod_err_m"] = sim.maxRodError();
  st.counters["max_penetration_mm"] = 1e3 * sim.maxPenetration();
  st.counters["creep_mm"] = 1e3 * creep;  // from kSettle to the end, along the ground
  st.counters["pelvis_z_end"] = sim.q()[6];
  st.counters["stayed_up"] = o == Outcome::Running ? 1 : 0;
  st.counters["steps"] = static_cast<double>(sim.steps());
  st.counters["us_cpu_per_step"] = 1e6 * cpu / std::max(1.0, static_cast<double>(sim.steps()));
  if (o != Outcome::Running) st.SetLabel(std::string(toString(o)) + ": " + sim.message());
}

void native(benchmark::State& st, const NativeSetting& c) {
  const auto& m = springed();
  SimulatorOptions project;
  project.incline = c.incline;
  SimbodyNativeOptions opt = c.likeForLike ? SimbodyNativeOptions::likeForLike(project, c.accuracy) : SimbodyNativeOptions{};
  opt.integrator = c.integ;
  opt.accuracy = c.accuracy;
  opt.fixedStep = c.fixedStep;
  if (!c.likeForLike) opt.contact.transitionVelocity = c.vt;
  opt.incline = c.incline;
  SimbodyNativeSimulator<> sim(m, opt);
  romrl::testing::StandingStart<> standing(m, c.incline);
  auto& [pose, ctrl] = standing;
  auto d = m.makeData();
  for (auto _ : st) {
    if (sim.setState(pose.q, pose.v) != Outcome::Running) {
      st.SkipWithError(sim.message().c_str());
      return;
    }
    const double cpu0 = threadCpuSeconds();
    Stopwatch sw;
    sim.stepTo(kSettle, ctrl);
    const Eigen::Vector3d p0 = leftToeMid(m, d, sim.q(), c.incline);
    const Outcome o = sim.stepTo(c.T, ctrl);
    const double wall = sw.seconds(), cpu = threadCpuSeconds() - cpu0;
    const double creep = (leftToeMid(m, d, sim.q(), c.incline) - p0).norm();
    report(st, sim, o, c.T, cpu, wall, creep);
    st.counters["realizations"] = static_cast<double>(sim.realizations());
    st.counters["us_cpu_per_realization"] = 1e6 * cpu / std::max(1.0, static_cast<double>(sim.realizations()));
  }
}

// The project's default Simulator (linearly implicit Euler, 1 ms, Kelvin-Voigt,
// v_t0 = 1 mm/s), as the baseline of the same binary and run.
void baseline(benchmark::State& st, double incline) {
  const auto& m = springed();
  SimulatorOptions opt;
  opt.incline = incline;
  Simulator<> sim(m, opt);
  romrl::testing::StandingStart<> standing(m, incline);
  auto& [pose, ctrl] = standing;
  auto d = m.makeData();
  for (auto _ : st) {
    sim.setState(pose.q, pose.v);
    const double cpu0 = threadCpuSeconds();
    Stopwatch sw;
    sim.stepTo(kSettle, ctrl);
    const Eigen::Vector3d p0 = leftToeMid(m, d, sim.q(), incline);
    const Outcome o = sim.stepTo(5.0, ctrl);
    const double wall = sw.seconds(), cpu = threadCpuSeconds() - cpu0;
    const double creep = (leftToeMid(m, d, sim.q(), incline) - p0).norm();
    report(st, sim, o, 5.0, cpu, wall, creep);
  }
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::RegisterBenchmark("Stand/project/LinearlyImplicitEuler_1ms_KV_vt1e-3", [](benchmark::State& st) {
    baseline(st, 0.0);
  })->Unit(benchmark::kMillisecond)->Iterations(1);
  benchmark::RegisterBenchmark("Stand/project/LinearlyImplicitEuler_1ms_KV_vt1e-3_incline0.1",
                               [](benchmark::State& st) { baseline(st, 0.1); })
      ->Unit(benchmark::kMillisecond)->Iterations(1);
  for (const auto& c : kSettings)
    benchmark::RegisterBenchmark((std::string(c.likeForLike ? "Stand/simbody/LikeForLike_" : "Stand/simbody/Smooth_E1e7_") + c.name).c_str(),
                                 [&c](benchmark::State& st) { native(st, c); })
        ->Unit(benchmark::kMillisecond)->Iterations(1);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
