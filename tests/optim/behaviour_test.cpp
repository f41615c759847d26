// Invariances, determinism, bounds, NaN handling, the ask/tell contract, termination
// criteria, callbacks, restarts and allocation-free generations.
#include <catch2/catch.hpp>

#include <Eigen/QR>
#include <algorithm>
#include <cstring>
#include <mutex>
#include <utility>
#include <vector>

#include "optim/functions.hpp"
#include "romrl/optim.hpp"
#include "support/statistics.hpp"
#include "support/alloc_counter.hpp"

using namespace romrl::optim;
using romrl::Rng;
using romrl::WorkerPool;
using romrl::test::Fn;
using romrl::test::TestFunction;
using Catch::Matchers::Contains;

namespace {

// Evaluations until the best f of a generation is < target (or the run stops).
template <class F>
std::uint64_t evalsToTarget(CmaEs<>& es, const F& f, double target = 1e-8) {
  Eigen::VectorXd fit(es.populationSize());
  while (!es.done()) {
    const auto& b = es.ask();
    for (int k = 0; k < b.x.cols(); ++k) fit[k] = f(Eigen::VectorXd(b.x.col(k)));
    es.tell(b, fit);
    if (es.lastBestFitness() < target) return es.evaluations();
  }
  return 0;
}

using romrl::testing::median;

// A deterministic function of x, used to inject failures reproducibly.
std::uint64_t hashOf(const Eigen::VectorXd& x) {
  std::uint64_t h = 0x12345;
  for (int i = 0; i < x.size(); ++i) {
    std::uint64_t bits;
    std::memcpy(&bits, &x[i], sizeof bits);
    h ^= bits + 0x9E3779B97F4A7C15ULL + (h << 6) + (h >> 2);
  }
  return romrl::splitMix64(h);
}

}  // namespace

TEST_CASE("rotating the ellipsoid does not change the evaluations (statistically)", "[optim][invariance]") {
  const int n = 10;
  const TestFunction elli(Fn::Ellipsoid, n);
  Rng rng(2024);
  Eigen::MatrixXd G(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) G(i, j) = rng.normal();
  const Eigen::MatrixXd R = Eigen::HouseholderQR<Eigen::MatrixXd>(G).householderQ();
  REQUIRE((R.transpose() * R - Eigen::MatrixXd::Identity(n, n)).norm() < 1e-12);
  std::vector<double> plain, rotated;
  for (std::uint64_t seed = 1; seed <= 7; ++seed) {
    CmaEsOptions o;
    o.seed = seed;
    CmaEs<> a(Eigen::VectorXd::Ones(n), 1.0, o), b(Eigen::VectorXd::Ones(n), 1.0, o);
    plain.push_back(static_cast<double>(evalsToTarget(a, elli)));
    rotated.push_back(static_cast<double>(evalsToTarget(b, [&](const Eigen::VectorXd& x) { return elli(R * x); })));
    REQUIRE(plain.back() > 0);
    REQUIRE(rotated.back() > 0);
  }
  const double ratio = median(rotated) / median(plain);
  INFO("median evaluations plain " << median(plain) << " rotated " << median(rotated));
  REQUIRE(ratio > 0.85);
  REQUIRE(ratio < 1.18);
}

TEST_CASE("a monotone transformation of f gives the identical trajectory", "[optim][invariance]") {
  const TestFunction elli(Fn::Ellipsoid, 8);
  CmaEsOptions o;
  o.seed = 5;
  CmaEs<> a(Eigen::VectorXd::Ones(8), 1.0, o), b(Eigen::VectorXd::Ones(8), 1.0, o);
  Eigen::VectorXd fa(a.populationSize()), fb(b.populationSize());
  for (int g = 0; g < 150; ++g) {
    const auto& ba = a.ask();
    const auto& bb = b.ask();
    REQUIRE(ba.x == bb.x);
    for (int k = 0; k < ba.x.cols(); ++k) {
      const double v = elli(ba.x.col(k));
      fa[k] = v;
      fb[k] = v * v * v + 7.0;  // strictly increasing: only ranks enter the update
    }
    a.tell(ba, fa);
    b.tell(bb, fb);
  }
  REQUIRE(a.internalMean() == b.internalMean());
  REQUIRE(a.sigma() == b.sigma());
  REQUIRE(a.covariance() == b.covariance());
}

// Regression (the asan preset, UBSan): the optimizer used to preallocate its eigensolver by
// assigning Eigen's size-constructed SelfAdjointEigenSolver, whose info() Eigen 3.4 leaves
// uninitialized, so constructing, copying or loading an optimizer read an invalid enum.
TEST_CASE("a fresh optimizer copies and moves; the copies run identically", "[optim][determinism]") {
  const TestFunction elli(Fn::Ellipsoid, 6);
  CmaEsOptions o;
  o.seed = 11;
  const CmaEs<> fresh(Eigen::VectorXd::Ones(6), 0.5, o);
  CmaEs<> a = fresh;  // copy
  CmaEs<> tmp = fresh;
  CmaEs<> b = std::move(tmp);  // move
  Eigen::VectorXd fa(a.populationSize()), fb(b.populationSize());
  for (int g = 0; g < 40; ++g) {
    const auto& ba = a.ask();
    const auto& bb = b.ask();
    REQUIRE(ba.x == bb.x);
    for (int k = 0; k < ba.x.cols(); ++k) fa[k] = fb[k] = elli(ba.x.col(k));
    a.tell(ba, fa);
    b.tell(bb, fb);
  }
  REQUIRE(a.eigendecompositions() > 0);
  REQUIRE(a.internalMean() == b.internalMean());
  REQUIRE(a.covariance() == b.covariance());
}

TEST_CASE("translating or scaling x0, sigma0 and the optimum together gives the same run", "[optim][invariance]") {
  const TestFunction elli(Fn::Ellipsoid, 8);
  auto trajectory = [&](double scale, double shift) {
    CmaEsOptions o;
    o.seed = 17;
    CmaEs<> es(Eigen::VectorXd::Constant(8, scale * 1.0 + shift), scale * 1.0, o);
    Eigen::VectorXd fit(es.populationSize());
    std::vector<double> best;
    for (int g = 0; g < 60; ++g) {
      const auto& b = es.ask();
      for (int k = 0; k < b.x.cols(); ++k)
        fit[k] = elli(Eigen::VectorXd((b.x.col(k).array() - shift) / scale));
      es.tell(b, fit);
      best.push_back(es.lastBestFitness());
    }
    return best;
  };
  const auto reference = trajectory(1.0, 0.0);
  // Powers of two scale every number exactly, so the runs are bit-identical.
  REQUIRE(trajectory(8.0, 0.0) == reference);
  REQUIRE(trajectory(0.25, 0.0) == reference);
  // A shift changes the rounding of x only: equal to ~1e-12 over 60 generations.
  const auto shifted = trajectory(1.0, 0.5);
  for (std::size_t g = 0; g < reference.size(); ++g) REQUIRE(shifted[g] == Approx(reference[g]).epsilon(1e-9));
}

TEST_CASE("the driver gives bit-identical runs on 1, 2 and 3 threads", "[optim][determinism]") {
  const TestFunction elli(Fn::Ellipsoid, 12);
  // Failures depend only on x, so resampling is exercised and must stay deterministic.
  auto f = [&](const Eigen::VectorXd& x) {
    return hashOf(x) % 10 == 0 ? std::numeric_limits<double>::quiet_NaN() : elli(x);
  };
  auto run = [&](std::size_t threads) {
    WorkerPool pool(threads);
    CmaEsOptions o;
    o.seed = 99;
    o.termination.maxIter = 300;
    CmaEs<> es(Eigen::VectorXd::Ones(12), 1.0, o);
    auto r = minimize(es, f, pool);
    REQUIRE(r.stop.has(StopReason::MaxIter));
    return std::tuple{r.x, r.f, r.evaluations, Eigen::VectorXd(es.internalMean()), es.sigma(), Eigen::MatrixXd(es.covariance())};
  };
  const auto one = run(1);
  REQUIRE(run(2) == one);
  REQUIRE(run(3) == one);
  REQUIRE(std::get<2>(one) > 300u * 12u);  // some resamples happened
}

TEST_CASE("maximize finds the maximum and reports in the user's sense", "[optim][driver]") {
  WorkerPool pool(2);
  CmaEs<> es(Eigen::VectorXd::Zero(5), 0.5);
  auto r = maximize(es, [](const Eigen::VectorXd& x, std::size_t worker) {
    REQUIRE(worker < 2);
    return 3.0 - (x.array() - 0.5).square().sum();
  }, pool);
  REQUIRE(r.found);
  REQUIRE(r.f == Approx(3.0).margin(1e-9));
  REQUIRE((r.x.array() - 0.5).abs().maxCoeff() < 1e-4);
}

TEST_CASE("box bounds: f is never evaluated outside, the bound optimum is found", "[optim][bounds]") {
  const int n = 6;
  Box<> box = Box<>::uniform(n, -2.0, 2.0);
  std::mutex m;
  double worstViolation = 0;
  std::size_t calls = 0;
  auto f = [&](const Eigen::VectorXd& x) {
    std::lock_guard<std::mutex> lock(m);
    ++calls;
    worstViolation = std::max({worstViolation, (x - box.upper).maxCoeff(), (box.lower - x).maxCoeff()});
    return (x.array() - 3.0).square().sum();  // optimum outside: x = 2 on the bound
  };
  WorkerPool pool(2);
  for (bool normalized : {false, true}) {
    CmaEsOptions o;
    o.normalizeToBox = normalized;
    o.termination.maxIter = 400;
    CmaEs<> es(Eigen::VectorXd::Zero(n), normalized ? 0.3 : 1.5, o, box);
    auto r = minimize(es, f, pool);
    REQUIRE(worstViolation <= 0.0);
    REQUIRE((r.x.array() - 2.0).abs().maxCoeff() < 1e-6);
    REQUIRE(((es.mean() - box.lower).array() >= 0).all());
  }
  REQUIRE(calls > 1000);
}

TEST_CASE("the bound transform is the identity inside, continuous and in the box everywhere", "[optim][bounds]") {
  const auto seg = BoundSegment<double>::make(-2.0, 2.0);
  REQUIRE(seg.al == Approx(0.15));
  REQUIRE(seg.apply(0.3) == 0.3);
  REQUIRE(seg.apply(-1.8) == -1.8);
  double prev = seg.apply(-50.0);
  for (double x = -50.0; x <= 50.0; x += 1e-3) {
    const double y = seg.apply(x);
    REQUIRE(y >= -2.0);
    REQUIRE(y <= 2.0);
    REQUIRE(std::abs(y - prev) <= 1.01e-3);  // Lipschitz 1: no jumps
    prev = y;
  }
  for (double y : {-2.0, -1.95, -1.9, 0.0, 1.88, 2.0}) REQUIRE(seg.apply(seg.inverse(y)) == Approx(y).margin(1e-12));
  REQUIRE(seg.apply(1e300) >= -2.0);
  REQUIRE(seg.apply(std::numeric_limits<double>::infinity()) == 0.0);  // non-finite: the centre
  REQUIRE(seg.apply(std::numeric_limits<double>::quiet_NaN()) == 0.0);
  REQUIRE_THROWS_AS(BoundSegment<double>::make(1.0, 1.0), std::invalid_argument);
  REQUIRE_THROWS_AS(seg.inverse(2.5), std::invalid_argument);
}

TEST_CASE("sigma0 is in box units when normalised (the paper's 1e-3 on [-2, 2])", "[optim][bounds]") {
  const int n = 90;
  const Box<> box = Box<>::uniform(n, -2.0, 2.0);
  CmaEsOptions o;
  o.normalizeToBox = true;
  CmaEs<> normalized(Eigen::VectorXd::Zero(n), 1e-3, o, box);
  CmaEs<> raw(Eigen::VectorXd::Zero(n), 1e-3, CmaEsOptions{}, box);
  REQUIRE(normalized.populationSize() == 17);
  const auto& a = normalized.ask();
  const auto& b = raw.ask();
  // Same seed, same z: normalised steps are 4x the raw ones (box width 4).
  REQUIRE(a.x.isApprox(4.0 * b.x, 1e-9));
  REQUIRE(a.x.cwiseAbs().maxCoeff() < 6 * 4e-3);
}

TEST_CASE("the paper's setting: n = 90, lambda = 17, sigma0 = 1e-3 of the box [-2, 2]", "[optim][bounds]") {
  // [paper-setting-begin]
  constexpr int n = 90;  // theta in R^90
  romrl::optim::CmaEsOptions options;
  options.seed = 2024;
  options.normalizeToBox = true;                                  // Optuna >= 3.2: search in [0, 1]^90
  options.termination = romrl::optim::TerminationOptions::none();  // fixed budget, no early stop
  options.termination.maxFevals = 17 * 20;                         // 20 generations here
  const auto box = romrl::optim::Box<double, n>::uniform(n, -2.0, 2.0);
  romrl::optim::CmaEs<n> es(Eigen::Matrix<double, n, 1>::Zero(), 1e-3, options, box);  // lambda = 17 by default
  romrl::WorkerPool pool(2);
  const auto result = romrl::optim::minimize(
      es, [](const Eigen::Matrix<double, n, 1>& theta) { return (theta.array() - 0.01).square().sum(); }, pool);
  // [paper-setting-end]
  REQUIRE(es.populationSize() == 17);
  REQUIRE(result.stop.only(StopReason::MaxFevals));
  REQUIRE(result.evaluations == 340);
  REQUIRE(result.f < 0.009);  // started at 0.009: the mean moves towards 0.01 in every coordinate
  REQUIRE((result.x.array().abs() <= 2.0).all());
}

TEST_CASE("NaN evaluations (~10%) are resampled or ranked worst and the run still converges", "[optim][nan]") {
  const TestFunction elli(Fn::Ellipsoid, 10);
  auto f = [&](const Eigen::VectorXd& x) {
    return hashOf(x) % 10 == 0 ? std::numeric_limits<double>::quiet_NaN() : elli(x);
  };
  WorkerPool pool(2);
  for (int maxResamples : {10, 0}) {
    CmaEsOptions o;
    o.seed = 3;
    o.maxResamplesPerCandidate = maxResamples;
    o.termination.fTarget = 1e-8;
    CmaEs<> es(Eigen::VectorXd::Ones(10), 1.0, o);
    int failedTold = 0, resampled = 0;
    auto r = minimize(es, f, pool, StopWhen{[&](const GenerationReport<double>& rep) {
                        failedTold += rep.failed;
                        resampled += rep.resampled;
                        return false;
                      }});
    INFO("max resamples " << maxResamples << " evaluations " << r.evaluations);
    REQUIRE(r.stop.has(StopReason::FTarget));
    REQUIRE(r.f < 1e-8);
    REQUIRE(r.evaluations < 8000);  // ~4 000 without failures (pycma's somenan test: < 9 000)
    REQUIRE(std::isfinite(es.sigma()));
    REQUIRE(es.covariance().allFinite());
    if (maxResamples > 0) {
      REQUIRE(resampled > 0);
      REQUIRE(failedTold == 0);
    } else {
      REQUIRE(resampled == 0);
      REQUIRE(failedTold > 0);
    }
  }
}

TEST_CASE("+inf and -inf are ranked consistently, all-NaN generations do not poison the state", "[optim][nan]") {
  CmaEs<> es(Eigen::VectorXd::Ones(4), 1.0);
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd fit(es.populationSize());
  // All NaN: the update still happens (ranked by index) and everything stays finite.
  const auto& b0 = es.ask();
  fit.setConstant(nan);
  es.tell(b0, fit);
  REQUIRE(es.internalMean().allFinite());
  REQUIRE(std::isfinite(es.sigma()));
  REQUIRE(!es.hasBest());
  // +inf for points far from the optimum: converges anyway.
  while (!es.done() && !(es.lastBestFitness() < 1e-10)) {
    const auto& b = es.ask();
    for (int k = 0; k < b.x.cols(); ++k) {
      const double v = b.x.col(k).squaredNorm();
      fit[k] = v > 10.0 ? inf : v;
    }
    if (es.generation() == 5) fit[2] = nan;
    es.tell(b, fit);
  }
  REQUIRE(es.bestFitness() < 1e-10);
  // -inf ranks best and becomes the best value.
  const auto& b = es.ask();
  fit.setConstant(1.0);
  fit[3] = -inf;
  es.tell(b, fit);
  REQUIRE(es.bestFitness() == -inf);
  REQUIRE(es.bestX() == b.x.col(3));
}

TEST_CASE("ask/tell contract violations give clear errors", "[optim][contract]") {
  CmaEs<> es(Eigen::VectorXd::Ones(3), 1.0);
  Eigen::VectorXd fit = Eigen::VectorXd::Ones(es.populationSize());
  REQUIRE_THROWS_WITH(es.tell(CmaEs<>::Candidates{}, fit), Contains("no pending ask"));
  const auto& batch = es.ask();
  const CmaEs<>::Candidates firstCopy = batch;
  REQUIRE_THROWS_WITH(es.ask(), Contains("asked but not told"));
  REQUIRE_THROWS_WITH(es.tell(batch, Eigen::VectorXd::Ones(2)), Contains("expected 7 fitness values, got 2"));
  CmaEs<>::Candidates permuted = batch;
  permuted.x.col(0).swap(permuted.x.col(1));
  REQUIRE_THROWS_WITH(es.tell(permuted, fit), Contains("differ from those returned by ask"));
  REQUIRE_THROWS_AS(es.resample(7), std::out_of_range);
  es.tell(firstCopy, fit);  // an unmodified copy is accepted
  REQUIRE_THROWS_WITH(es.tell(firstCopy, fit), Contains("told twice"));
  const auto& second = es.ask();
  REQUIRE(second.generation == 1);
  REQUIRE_THROWS_WITH(es.tell(firstCopy, fit), Contains("stale batch of generation 0"));
  es.tell(second, fit);
  REQUIRE_THROWS_AS(es.resample(0), std::logic_error);

  REQUIRE_THROWS_WITH(CmaEs<>(Eigen::VectorXd::Ones(3), 0.0), Contains("sigma0"));
  REQUIRE_THROWS_WITH(CmaEs<>(Eigen::VectorXd::Ones(3), 1.0, CmaEsOptions{}, Box<>::uniform(3, -0.5, 0.5)),
                      Contains("outside the box"));
  CmaEsOptions normalized;
  normalized.normalizeToBox = true;
  REQUIRE_THROWS_WITH(CmaEs<>(Eigen::VectorXd::Ones(3), 1.0, normalized), Contains("needs box bounds"));
  CmaEsOptions tiny;
  tiny.populationSize = 1;
  REQUIRE_THROWS_AS(CmaEs<>(Eigen::VectorXd::Ones(3), 1.0, tiny), std::invalid_argument);
  Eigen::VectorXd bad = Eigen::VectorXd::Ones(3);
  bad[1] = std::numeric_limits<double>::quiet_NaN();
  REQUIRE_THROWS_AS(CmaEs<>(bad, 1.0), std::invalid_argument);
}

namespace {
// Runs until done() with only `configure`'s criteria on; returns the stop flags.
template <class F>
StopFlags stopsWith(int n, double sigma0, const TerminationOptions& t, F&& f, std::uint64_t* gens = nullptr,
                    double x0 = 1.0) {
  CmaEsOptions o;
  o.termination = t;
  CmaEs<> es(Eigen::VectorXd::Constant(n, x0), sigma0, o);
  Eigen::VectorXd fit(es.populationSize());
  for (int g = 0; g < 20000 && !es.done(); ++g) {
    const auto& b = es.ask();
    for (int k = 0; k < b.x.cols(); ++k) fit[k] = f(Eigen::VectorXd(b.x.col(k)));
    es.tell(b, fit);
  }
  if (gens) *gens = es.generation();
  return es.stopFlags();
}
}  // namespace

TEST_CASE("every termination criterion fires alone and is reported by name", "[optim][termination]") {
  auto sphere = [](const Eigen::VectorXd& x) { return x.squaredNorm(); };
  auto shifted = [](const Eigen::VectorXd& x) { return (x.array() - 1.0).square().sum(); };
  TerminationOptions t;
  std::uint64_t gens = 0;

  t = TerminationOptions::none();
  t.maxFevals = 100;
  REQUIRE(stopsWith(4, 1.0, t, sphere, &gens).only(StopReason::MaxFevals));
  REQUIRE(gens == 13);  // 8 per generation: 104 >= 100

  t = TerminationOptions::none();
  t.maxIter = 7;
  REQUIRE(stopsWith(4, 1.0, t, sphere, &gens).only(StopReason::MaxIter));
  REQUIRE(gens == 7);

  t = TerminationOptions::none();
  t.fTarget = 1e-3;
  REQUIRE(stopsWith(4, 1.0, t, sphere).only(StopReason::FTarget));

  t = TerminationOptions::none();
  t.tolFun = 1e-11;
  REQUIRE(stopsWith(4, 1.0, t, [](const Eigen::VectorXd&) { return 1.0; }, &gens).only(StopReason::TolFun));
  REQUIRE(gens == 10 + 15);  // the history of 10 + ceil(30 n / lambda) generations must fill

  t = TerminationOptions::none();
  t.tolX = 1e-6;
  REQUIRE(stopsWith(4, 1.0, t, sphere).only(StopReason::TolX));

  t = TerminationOptions::none();
  t.tolUpSigma = 1e20;
  REQUIRE(stopsWith(3, 1.0, t, [](const Eigen::VectorXd& x) { return -x.norm(); }).only(StopReason::TolUpSigma));

  t = TerminationOptions::none();
  t.tolConditionCov = 1e14;
  REQUIRE(stopsWith(3, 1.0, t, [](const Eigen::VectorXd& x) {
            return x[0] * x[0] + 1e8 * x[1] * x[1] + 1e16 * x[2] * x[2];
          }).only(StopReason::ConditionCov));

  t = TerminationOptions::none();
  t.noEffectAxis = true;
  REQUIRE(stopsWith(3, 1.0, t, shifted, nullptr, 0.0).only(StopReason::NoEffectAxis));

  t = TerminationOptions::none();
  t.noEffectCoord = true;
  REQUIRE(stopsWith(3, 1.0, t, shifted, nullptr, 0.0).only(StopReason::NoEffectCoord));

  t = TerminationOptions::none();
  t.tolStagnation = TerminationOptions::kAuto;
  auto noise = [](const Eigen::VectorXd& x) { return static_cast<double>(hashOf(x) % 1000003); };
  REQUIRE(stopsWith(2, 1.0, t, noise, &gens).only(StopReason::Stagnation));
  REQUIRE(gens > 100);

  // With pycma's defaults a converged sphere run ends by tolfun/tolx-type criteria, by name.
  const auto flags = stopsWith(5, 1.0, TerminationOptions{}, sphere);
  REQUIRE(flags.any());
  REQUIRE(!flags.has(StopReason::MaxIter));
  REQUIRE(!flags.toString().empty());
  REQUIRE(StopFlags(StopReason::TolFun).toString() == "tolfun");
  StopFlags two;
  two.set(StopReason::TolX);
  two.set(StopReason::MaxFevals);
  REQUIRE(two.toString() == "maxfevals,tolx");
}

namespace {
struct Counting {
  int begins = 0, generations = 0, checkpoints = 0, ends = 0;
  template <class O>
  void onBegin(const O&) { ++begins; }
  template <class O, class R>
  void onGeneration(const O&, const R&) { ++generations; }
  template <class O, class R>
  void onCheckpoint(const O&, const R&) { ++checkpoints; }
  template <class O, class R>
  void onEnd(const O&, const R&) { ++ends; }
};
struct OnlyEnd {
  std::string stop;
  template <class O, class R>
  void onEnd(const O&, const R& r) { stop = r.stopNames(); }
};
}  // namespace

TEST_CASE("callbacks are detected by their members; any number of them; early stop", "[optim][callbacks]") {
  WorkerPool pool(1);
  CmaEs<> es(Eigen::VectorXd::Ones(4), 1.0);
  Counting counting;
  OnlyEnd onlyEnd;
  std::uint64_t lastGeneration = 0;
  std::FILE* sink = std::tmpfile();
  auto r = minimize(es, [](const Eigen::VectorXd& x) { return x.squaredNorm(); }, pool, counting, onlyEnd,
                    PrintProgress{sink, 1},
                    StopWhen{[&](const GenerationReport<double>& rep) {
                      lastGeneration = rep.generation;
                      return rep.generation == 12;
                    }});
  REQUIRE(r.stop.only(StopReason::Callback));
  REQUIRE(r.generations == 12);
  REQUIRE(lastGeneration == 12);
  REQUIRE(counting.begins == 1);
  REQUIRE(counting.generations == 12);
  REQUIRE(counting.checkpoints == 12);
  REQUIRE(counting.ends == 1);
  REQUIRE(onlyEnd.stop == "callback");
  // One line per generation plus the final line.
  std::rewind(sink);
  int lines = 0;
  for (int c; (c = std::fgetc(sink)) != EOF;) lines += c == '\n';
  std::fclose(sink);
  REQUIRE(lines == 13);
  // The run can go on after an early stop.
  es.clearStop();
  auto more = minimize(es, [](const Eigen::VectorXd& x) { return x.squaredNorm(); }, pool,
                       StopWhen{[](const GenerationReport<double>& rep) { return rep.generation == 20; }});
  REQUIRE(more.generations == 20);
}

TEST_CASE("IPOP solves Rastrigin in 10-D", "[optim][restarts]") {
  const TestFunction rastrigin(Fn::Rastrigin, 10);
  WorkerPool pool(2);
  std::vector<double> evals;
  for (std::uint64_t seed : {1, 2, 3}) {
    Rng init(seed, 77);
    Eigen::VectorXd x0(10);
    for (int i = 0; i < 10; ++i) x0[i] = init.uniform(-4.0, 4.0);
    CmaEsOptions o;
    o.seed = seed;
    o.termination.fTarget = 1e-8;
    RestartOptions ro;  // IPOP, 9 restarts, population x2
    auto r = minimizeWithRestarts(x0, 2.0, o, std::optional<Box<>>{}, ro, rastrigin, pool);
    INFO("seed " << seed << " runs " << r.runs.size() << " evaluations " << r.evaluations);
    REQUIRE(r.f < 1e-8);
    REQUIRE(r.stop.has(StopReason::FTarget));
    REQUIRE(r.runs.size() >= 2);  // a single run ends in a local minimum
    for (std::size_t i = 1; i < r.runs.size(); ++i) REQUIRE(r.runs[i].lambda == 2 * r.runs[i - 1].lambda);
    evals.push_back(static_cast<double>(r.evaluations));
  }
  // pycma IPOP (restarts=9, incpopsize=2), 11 seeds: median 52 629, range 28 006 - 88 159.
  REQUIRE(median(evals) < 150000);
}

TEST_CASE("BIPOP interleaves small and large populations and solves Rastrigin", "[optim][restarts]") {
  const TestFunction rastrigin(Fn::Rastrigin, 10);
  WorkerPool pool(2);
  Rng init(4, 77);
  Eigen::VectorXd x0(10);
  for (int i = 0; i < 10; ++i) x0[i] = init.uniform(-4.0, 4.0);
  CmaEsOptions o;
  o.seed = 4;
  o.termination.fTarget = 1e-8;
  RestartOptions ro;
  ro.strategy = RestartStrategy::BIPOP;
  ro.maxRestarts = 50;  // BIPOP spends many short small-population runs
  ro.maxTotalEvaluations = 400000;
  auto r = minimizeWithRestarts(x0, 2.0, o, std::optional<Box<>>{}, ro, rastrigin, pool);
  REQUIRE(r.f < 1e-8);
  REQUIRE(r.evaluations <= 400000u);
  bool sawSmall = false;
  for (const auto& run : r.runs) sawSmall = sawSmall || !run.largePopulation;
  INFO("runs " << r.runs.size());
  REQUIRE((sawSmall || r.runs.size() <= 2));
}

TEST_CASE("generations without an eigendecomposition allocate nothing (n = 90)", "[optim][alloc]") {
  const TestFunction elli(Fn::Ellipsoid, 90);
  CmaEs<> es(Eigen::VectorXd::Ones(90), 1.0);
  Eigen::VectorXd fit(es.populationSize());
  int checked = 0;
  for (int g = 0; g < 40; ++g) {
    const auto eigenBefore = es.eigendecompositions();
    romrl::test::AllocationScope scope;
    const auto& b = es.ask();
    for (int k = 0; k < b.x.cols(); ++k) fit[k] = elli(b.x.col(k));
    es.tell(b, fit);
    if (es.eigendecompositions() == eigenBefore) {
      REQUIRE(scope.count() == 0);
      ++checked;
    } else {
      REQUIRE(scope.count() <= 4);  // Eigen's eigensolver allocates its Householder workspace
    }
  }
  REQUIRE(checked >= 15);
}
