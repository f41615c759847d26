// OSC-shaped QP solve times: the Goldfarb–Idnani solver cold and warm-started over a
// sequence of slowly varying QPs (consecutive control ticks), and NLopt SLSQP on a few of
// the same QPs for the ratio. Per-solve samples are timed here and exported as counters
// (median, p99, max in µs; mean iterations).
#include <benchmark/benchmark.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <nlopt.hpp>

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <map>
#include <type_traits>
#include <vector>

#include "control/osc_qp_fixture.hpp"
#include "control/qp_test_support.hpp"
#include "romrl/control.hpp"

namespace {

using romrl::control::QpSolveOptions;
using romrl::control::QpSolver;
using romrl::control::QpStatus;
using romrl::test::RandomQp;
using Clock = std::chrono::steady_clock;

constexpr int kTicks = 1000;

// kTicks consecutive OSC QPs of one shape (cached per contact count).
const std::vector<RandomQp>& tickSequence(int contacts) {
  static std::map<int, std::vector<RandomQp>> cache;
  auto& seq = cache[contacts];
  if (seq.empty()) {
    romrl::test::OscQpShape shape;
    shape.contactPoints = contacts;
    romrl::test::OscQpGenerator gen(shape, 2026u + static_cast<unsigned>(contacts));
    for (int t = 0; t < kTicks; ++t) {
      gen.step(0.005);
      RandomQp q;
      q.H = gen.H, q.g = gen.g, q.A = gen.Aeq, q.b = gen.beq, q.C = gen.C;
      q.cl = gen.cLower, q.cu = gen.cUpper, q.lo = gen.xLower, q.hi = gen.xUpper;
      seq.push_back(std::move(q));
    }
  }
  return seq;
}

// This thread's CPU time: on the shared 2-core machine wall-clock samples include
// preemption by other processes, CPU-time samples do not.
double threadCpuMicros() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const auto k = static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5);
  return v[std::min(k, v.size() - 1)];
}

void exportSamples(benchmark::State& st, const std::vector<double>& us, const std::vector<double>& cpu,
                   double iterations, int failures) {
  st.counters["median_us"] = percentile(us, 0.5);
  st.counters["p99_us"] = percentile(us, 0.99);
  st.counters["max_us"] = percentile(us, 1.0);
  st.counters["cpu_median_us"] = percentile(cpu, 0.5);
  st.counters["cpu_p99_us"] = percentile(cpu, 0.99);
  st.counters["mean_iterations"] = iterations / static_cast<double>(us.size());
  st.counters["not_optimal"] = failures;
}

// range(0): contact points (2 = single support, 4 = double support); range(1): warm start.
void BM_QpOsc(benchmark::State& st) {
  const int contacts = static_cast<int>(st.range(0));
  const bool warm = st.range(1) != 0;
  const auto& seq = tickSequence(contacts);
  const auto& shape0 = seq.front();
  QpSolver solver(static_cast<int>(shape0.H.rows()), static_cast<int>(shape0.A.rows()),
                  static_cast<int>(shape0.C.rows()));
  std::vector<double> us, cpu;
  us.reserve(1 << 20);
  cpu.reserve(1 << 20);
  double iterations = 0;
  int failures = 0;
  std::size_t k = 0;
  for (auto _ : st) {
    const auto& q = seq[k % seq.size()];
    if (k % seq.size() == 0) solver.clearActiveSet();  // the sequence restarts: no stale warm set
    const auto view = q.view();
    const double c0 = threadCpuMicros();
    const auto t0 = Clock::now();
    const auto info = solver.solve(view, {.warmStart = warm});
    const auto t1 = Clock::now();
    cpu.push_back(threadCpuMicros() - c0);
    benchmark::DoNotOptimize(info);
    us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    iterations += info.iterations;
    failures += info.status != QpStatus::Optimal;
    ++k;
  }
  st.counters["n"] = static_cast<double>(shape0.H.rows());
  st.counters["n_eq"] = static_cast<double>(shape0.A.rows());
  exportSamples(st, us, cpu, iterations, failures);
}
BENCHMARK(BM_QpOsc)->ArgNames({"contacts", "warm"})->Args({2, 0})->Args({2, 1})->Args({4, 0})->Args({4, 1})
    ->Unit(benchmark::kMicrosecond);

// Where the time goes: the same QP again with the factorization and the active set kept
// (only the reduced constraints, the warm active set and the checks remain) against a
// problem with the inequalities removed (factorization, elimination and checks only).
void BM_QpOscParts(benchmark::State& st) {
  const int contacts = static_cast<int>(st.range(0));
  const int part = static_cast<int>(st.range(1));  // 0: reuse everything, 1: equalities only
  RandomQp q = tickSequence(contacts)[kTicks / 2];
  if (part == 1) {
    q.C.resize(0, q.H.cols());
    q.cl.resize(0), q.cu.resize(0), q.lo.resize(0), q.hi.resize(0);
  }
  QpSolver solver(static_cast<int>(q.H.rows()), static_cast<int>(q.A.rows()), std::max<int>(1, q.C.rows()));
  const auto view = q.view();
  solver.solve(view);
  std::vector<double> us, cpu;
  us.reserve(1 << 20);
  cpu.reserve(1 << 20);
  double iterations = 0;
  int failures = 0;
  for (auto _ : st) {
    const double c0 = threadCpuMicros();
    const auto t0 = Clock::now();
    const auto info = solver.solve(view, {.warmStart = true, .reuseFactorization = part == 0});
    const auto t1 = Clock::now();
    cpu.push_back(threadCpuMicros() - c0);
    benchmark::DoNotOptimize(info);
    us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    iterations += info.iterations;
    failures += info.status != QpStatus::Optimal;
  }
  exportSamples(st, us, cpu, iterations, failures);
}
BENCHMARK(BM_QpOscParts)->ArgNames({"contacts", "eq_only"})->Args({2, 0})->Args({2, 1})->Args({4, 0})->Args({4, 1})
    ->Unit(benchmark::kMicrosecond);

// NLopt SLSQP on the same QP (exact gradients and constraint Jacobians; bounds as NLopt
// bounds), with the Goldfarb–Idnani solver timed on the same QPs for the ratio.
struct SlsqpData {
  const RandomQp* q;
  std::vector<int> row;
  std::vector<double> sign;
};

double slsqpObjective(unsigned n, const double* x, double* grad, void* data) {
  const auto& q = *static_cast<const SlsqpData*>(data)->q;
  Eigen::Map<const Eigen::VectorXd> xv(x, n);
  const Eigen::VectorXd hx = q.H * xv;
  if (grad) Eigen::Map<Eigen::VectorXd>(grad, n) = hx + q.g;
  return 0.5 * xv.dot(hx) + q.g.dot(xv);
}
void slsqpInequalities(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
  const auto& d = *static_cast<const SlsqpData*>(data);
  Eigen::Map<const Eigen::VectorXd> xv(x, n);
  for (unsigned k = 0; k < m; ++k) {
    const int i = d.row[k];
    const double cx = d.q->C.row(i).dot(xv);
    result[k] = d.sign[k] > 0 ? cx - d.q->cu[i] : d.q->cl[i] - cx;
    if (grad)
      for (unsigned j = 0; j < n; ++j) grad[k * n + j] = d.sign[k] * d.q->C(i, j);
  }
}
void slsqpEqualities(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
  const auto& q = *static_cast<const SlsqpData*>(data)->q;
  Eigen::Map<const Eigen::VectorXd> xv(x, n);
  for (unsigned k = 0; k < m; ++k) {
    result[k] = q.A.row(k).dot(xv) - q.b[k];
    if (grad)
      for (unsigned j = 0; j < n; ++j) grad[k * n + j] = q.A(k, j);
  }
}

void BM_QpOscSlsqp(benchmark::State& st) {
  const int contacts = static_cast<int>(st.range(0));
  const auto& seq = tickSequence(contacts);
  QpSolver solver(static_cast<int>(seq[0].H.rows()), static_cast<int>(seq[0].A.rows()),
                  static_cast<int>(seq[0].C.rows()));
  std::vector<double> slsqpUs, giUs;
  double objectiveGap = 0;
  int k = 0, slsqpFailures = 0;
  for (auto _ : st) {
    const auto& q = seq[static_cast<std::size_t>(k++ * 97) % seq.size()];
    const int n = static_cast<int>(q.H.rows());
    SlsqpData data{&q, {}, {}};
    for (int i = 0; i < q.C.rows(); ++i) {
      if (std::isfinite(q.cl[i])) data.row.push_back(i), data.sign.push_back(-1.0);
      if (std::isfinite(q.cu[i])) data.row.push_back(i), data.sign.push_back(1.0);
    }
    nlopt::opt opt(nlopt::LD_SLSQP, static_cast<unsigned>(n));
    opt.set_min_objective(slsqpObjective, &data);
    opt.add_inequality_mconstraint(slsqpInequalities, &data, std::vector<double>(data.row.size(), 1e-8));
    opt.add_equality_mconstraint(slsqpEqualities, &data, std::vector<double>(static_cast<std::size_t>(q.A.rows()), 1e-8));
    std::vector<double> lo(q.lo.data(), q.lo.data() + n), hi(q.hi.data(), q.hi.data() + n);
    for (auto& v : lo) v = std::isfinite(v) ? v : -HUGE_VAL;
    for (auto& v : hi) v = std::isfinite(v) ? v : HUGE_VAL;
    opt.set_lower_bounds(lo);
    opt.set_upper_bounds(hi);
    opt.set_ftol_rel(1e-8);
    opt.set_xtol_rel(1e-8);
    opt.set_maxeval(2000);
    std::vector<double> x(static_cast<std::size_t>(n), 0.0);
    double f = 0;
    const auto t0 = Clock::now();
    try {
      opt.optimize(x, f);
    } catch (const std::exception&) {
      ++slsqpFailures;
    }
    const auto t1 = Clock::now();
    const auto info = solver.solve(q.view());
    const auto t2 = Clock::now();
    slsqpUs.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    giUs.push_back(std::chrono::duration<double, std::micro>(t2 - t1).count());
    objectiveGap = std::max(objectiveGap, (f - info.objective) / (1.0 + std::abs(info.objective)));
  }
  const double slsqpMedian = percentile(slsqpUs, 0.5), giMedian = percentile(giUs, 0.5);
  st.counters["slsqp_median_us"] = slsqpMedian;
  st.counters["gi_cold_median_us"] = giMedian;
  st.counters["ratio_slsqp_over_gi"] = slsqpMedian / giMedian;
  st.counters["slsqp_rel_objective_gap"] = objectiveGap;   // > 0: SLSQP's objective is worse
  st.counters["slsqp_failures"] = slsqpFailures;
}
BENCHMARK(BM_QpOscSlsqp)->ArgName("contacts")->Arg(2)->Arg(4)->Iterations(5)->Unit(benchmark::kMillisecond);

// The reduced posing's largest product (OperationalSpaceController::poseReduced): M⁻¹ applied
// to [B | Jcᵀ T | Jhᵀ], the QP model's nv = 18 rows by nu + 3·4 contact points + 2 rods = 24
// columns, through an LLT of M. Dynamic sizes as the controller does it (fixed:0) against
// Eigen's fixed-size types (fixed:1), to see whether compile-time sizes would buy anything.
template <int N, int K, bool Fixed>
void poseSolve(benchmark::State& st) {
  using Mat = std::conditional_t<Fixed, Eigen::Matrix<double, N, N>, Eigen::MatrixXd>;
  using Rhs = std::conditional_t<Fixed, Eigen::Matrix<double, N, K>, Eigen::MatrixXd>;
  std::srand(2026);
  const Eigen::MatrixXd X = Eigen::MatrixXd::Random(N, N);
  const Mat M = X * X.transpose() + N * Eigen::MatrixXd::Identity(N, N);  // SPD, like M
  const Rhs R = Eigen::MatrixXd::Random(N, K);
  Eigen::LLT<Mat> llt(M);
  Rhs A = R;
  for (auto _ : st) {
    llt.compute(M);
    A = R;
    llt.solveInPlace(A);
    benchmark::DoNotOptimize(A.data());
    benchmark::ClobberMemory();
  }
}
void BM_PoseSolve(benchmark::State& st) {
  if (st.range(0) != 0) poseSolve<18, 24, true>(st);
  else poseSolve<18, 24, false>(st);
}
BENCHMARK(BM_PoseSolve)->ArgName("fixed")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
