// ROM feature evaluation and ROM planner solve times (cold and warm).
//
// Solve benchmarks collect one sample per plan() and report the median and p99 of the
// whole plan() call (counters median_us, p99_us), the mean SLSQP evaluations, the share
// of time spent in romrl's callbacks vs inside NLopt's own code, the fraction of solves
// with status Solved, and memory (planner workspace bytes, process max RSS).
//   cold: a fresh problem every iteration (no previous plan)
//   warm: the policy replayed at 20 Hz along its own plans (state at t + 50 ms taken from
//         the previous plan, stance switches included), each solve warm-started.
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <cstdlib>
#include <random>
#include <vector>

#include "romrl/planner.hpp"
#include "romrl/rom.hpp"

using namespace romrl;

namespace {

// CPU time of this thread: what a solve costs on one core, without the time the
// scheduler gives to other processes (the benchmark machine is shared).
double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

template <class A>
void featureBench(benchmark::State& state, const A& approx) {
  FeatureVector<A::kFeatures> phi;
  FeatureJacobian<A::kFeatures> dy, dyd;
  RomVector y(0.05, -0.1, 0.82), yd(0.3, 0.1, 0.0);
  const bool jac = state.range(0) != 0;
  for (auto _ : state) {
    y.x() += 1e-9;  // defeat hoisting
    if (jac)
      approx.evaluateWithJacobians(y, yd, phi, dy, dyd);
    else
      approx.evaluate(y, yd, phi);
    benchmark::DoNotOptimize(phi.data());
    benchmark::DoNotOptimize(dy.data());
  }
  state.counters["features"] = A::kFeatures;
}

void BM_FeaturesLipMonomial2(benchmark::State& s) { featureBench(s, LipMonomial2{}); }
void BM_FeaturesFixedLipMonomial1(benchmark::State& s) { featureBench(s, FixedLipMonomial1{}); }
void BM_FeaturesRbf16(benchmark::State& s) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  GaussianRbf<16>::Centres c;
  for (int i = 0; i < 16; ++i)
    for (int j = 0; j < 6; ++j) c(i, j) = u(rng) + (j == 2 ? 0.8 : 0.0);
  featureBench(s, GaussianRbf<16>(c, GaussianRbf<16>::Scales::Constant(0.3)));
}
// ÿ and ∂ÿ/∂(y, ẏ) as the planner's collocation asks for them: direct (0, DirectJacobians:
// Θ·∂φ accumulated term by term) or dense (1: the N × 3 feature Jacobians, then Θ·∂φ).
void BM_RomJacobiansLipMonomial2(benchmark::State& state) {
  const ReducedOrderModel<LipMonomial2> rom;
  auto theta = rom.lipTheta();
  std::mt19937 rng(2);
  std::normal_distribution<double> n(0.0, 0.02);
  for (int j = 0; j < theta.size(); ++j) theta[j] += n(rng);
  RomVector y(0.05, -0.1, 0.82), yd(0.3, 0.1, 0.0), a;
  Eigen::Matrix3d Jy, Jyd;
  const bool dense = state.range(0) != 0;
  const auto T = ReducedOrderModel<LipMonomial2>::thetaMatrix(theta);
  FeatureVector<30> phi;
  FeatureJacobian<30> dy, dyd;
  for (auto _ : state) {
    y.x() += 1e-9;
    if (dense) {
      rom.approximator().evaluateWithJacobians(y, yd, phi, dy, dyd);
      a.noalias() = T * phi;
      Jy.noalias() = T * dy;
      Jyd.noalias() = T * dyd;
    } else {
      rom.accelerationWithJacobians(theta, y, yd, a, Jy, Jyd);
    }
    benchmark::DoNotOptimize(a.data());
    benchmark::DoNotOptimize(Jy.data());
    benchmark::DoNotOptimize(Jyd.data());
  }
}

BENCHMARK(BM_FeaturesLipMonomial2)->Arg(0)->Arg(1)->ArgName("jacobians");
BENCHMARK(BM_RomJacobiansLipMonomial2)->Arg(0)->Arg(1)->ArgName("dense");
BENCHMARK(BM_FeaturesFixedLipMonomial1)->Arg(0)->Arg(1)->ArgName("jacobians");
BENCHMARK(BM_FeaturesRbf16)->Arg(0)->Arg(1)->ArgName("jacobians");

PlannerState startState() {
  PlannerState s;
  s.time = 0.0;
  s.phase = 0.0;
  s.y = Eigen::Vector3d(-0.05, -0.1, 0.8);
  s.ydot = Eigen::Vector3d(0.3, 0.2, 0.0);
  return s;
}

Eigen::VectorXd benchTheta(bool perturbed) {
  Eigen::VectorXd theta = ReducedOrderModel<LipMonomial2>::lipTheta();
  if (perturbed) {
    std::mt19937 rng(42);
    std::normal_distribution<double> n(0.0, 0.02);
    for (int j = 0; j < theta.size(); ++j) theta[j] += n(rng);
  }
  return theta;
}

void report(benchmark::State& state, std::vector<double>& us, std::vector<double>& cpu, std::vector<double>& ev,
            double cb, double nl, int solved, int kept, std::size_t workspace) {
  std::sort(us.begin(), us.end());
  std::sort(cpu.begin(), cpu.end());
  std::sort(ev.begin(), ev.end());
  state.counters["cpu_median_us"] = cpu[cpu.size() / 2];
  state.counters["cpu_p99_us"] = cpu[std::min(cpu.size() - 1, static_cast<std::size_t>(0.99 * cpu.size()))];
  state.counters["cpu_us_per_eval"] = cpu[cpu.size() / 2] / std::max(1.0, ev[ev.size() / 2]);
  std::sort(ev.begin(), ev.end());
  const std::size_t n = us.size();
  double evals = 0;
  for (double e : ev) evals += e;
  state.counters["evals_p99"] = ev[std::min(n - 1, static_cast<std::size_t>(0.99 * n))];
  state.counters["us_per_eval"] = us[n / 2] / std::max(1.0, ev[n / 2]);
  state.counters["kept_frac"] = static_cast<double>(kept) / n;
  state.counters["median_us"] = us[n / 2];
  state.counters["p99_us"] = us[std::min(n - 1, static_cast<std::size_t>(0.99 * n))];
  state.counters["max_us"] = us.back();
  state.counters["evals"] = evals / n;
  state.counters["callback_share"] = nl > 0 ? cb / nl : 0.0;
  state.counters["solved_frac"] = static_cast<double>(solved) / n;
  state.counters["workspace_kB"] = workspace / 1024.0;
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  state.counters["maxrss_MB"] = ru.ru_maxrss / 1024.0;
}

// Arguments: nStep, knotsPerMode, perturbed θ (0/1), warm (0/1), dense (0: the condensed
// NLP, the default; 1: SLSQP over every knot).
void BM_Plan(benchmark::State& state) {
  PlannerOptions opt;
  opt.nStep = static_cast<int>(state.range(0));
  opt.knotsPerMode = static_cast<int>(state.range(1));
  opt.solver.timeLimit = 1.0;   // measure the solve, not the cap
  opt.solver.formulation = state.range(4) != 0 ? PlanFormulation::Dense : PlanFormulation::Condensed;
  const Eigen::VectorXd theta = benchTheta(state.range(2) != 0);
  const bool warm = state.range(3) != 0;
  RomPlanner<LipMonomial2> planner(ReducedOrderModel<LipMonomial2>{}, opt);
  const PlannerTask task{0.2, 0.0, 0.0, 0.30, 0.8, 0.0};
  const double T = task.stepDuration + opt.doubleSupport;
  std::vector<double> us;
  us.reserve(state.max_iterations);
  std::vector<double> ev, cpu;
  ev.reserve(state.max_iterations);
  cpu.reserve(state.max_iterations);
  double cb = 0, nl = 0;
  int solved = 0, kept = 0, retried = 0, variables = 0;
  PlannerState s = startState();
  // Cold problems: the states of a warm replay, so cold and warm see the same mix of phases.
  std::vector<PlannerState> states;
  {
    RomPlanner<LipMonomial2> replay(ReducedOrderModel<LipMonomial2>{}, opt);
    PlannerState r = s;
    for (int i = 0; i < 80; ++i) {
      states.push_back(r);
      const Plan& p = replay.plan(r, task, theta);
      r = stateAlongPlan(p, r.time + 0.05, T);
    }
  }
  std::size_t k = 0;
  for (auto _ : state) {
    const PlannerState& in = warm ? s : states[k++ % states.size()];
    if (!warm) planner.reset();
    const double c0 = threadCpuSeconds();
    const Plan& p = planner.plan(in, task, theta);
    cpu.push_back((threadCpuSeconds() - c0) * 1e6);
    us.push_back(p.stats.solveSeconds * 1e6);
    ev.push_back(p.stats.evaluations);
    kept += !p.fallback;
    cb += p.stats.callbackSeconds;
    nl += p.stats.nloptSeconds;
    solved += p.status == PlanStatus::Solved;
    retried += p.stats.condensedRetried;
    variables = p.stats.variables;
    if (warm) {
      s = stateAlongPlan(p, s.time + 0.05, T);
      if (p.fallback) {  // restart the replay rather than walk a fallback
        s = startState();
        planner.reset();
      }
    }
  }
  state.counters["variables"] = variables;   // of the NLP SLSQP solved (last call)
  state.counters["retried_frac"] = static_cast<double>(retried) / static_cast<double>(us.size());
  report(state, us, cpu, ev, cb, nl, solved, kept,
         planner.nlp().workspaceBytes() + (state.range(4) ? 0 : planner.condensedNlp().workspaceBytes()));
}

void planArgs(benchmark::internal::Benchmark* b) {
  b->ArgNames({"n_step", "knots", "perturbed", "warm", "dense"});
  for (int dense : {0, 1})
    for (int warm : {0, 1})
      for (int pert : {0, 1}) b->Args({2, 4, pert, warm, dense});
  b->Iterations(1000)->Unit(benchmark::kMicrosecond);
}
void largerArgs(benchmark::internal::Benchmark* b) {
  b->ArgNames({"n_step", "knots", "perturbed", "warm", "dense"});
  for (int dense : {0, 1})
    for (int warm : {0, 1})
      for (int n : {2, 3})
        for (int K : {4, 8})
          if (n != 2 || K != 4)
            for (int pert : {0, 1}) b->Args({n, K, pert, warm, dense});
  b->Iterations(160)->Unit(benchmark::kMicrosecond);
}
// 2 × 4 (the paper's horizon) with more samples; the larger horizons with fewer.
BENCHMARK(BM_Plan)->Apply(planArgs);
BENCHMARK(BM_Plan)->Apply(largerArgs);

}  // namespace

BENCHMARK_MAIN();
