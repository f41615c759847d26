// sep-CMA-ES (CmaEsOptions::separable, Ros & Hansen 2008): its rates, a covariance that
// stays diagonal, its speed where the coordinates carry their own scales, and checkpoints
// (version 2 for it; a full CMA-ES still writes version 1).
#include <catch2/catch.hpp>

#include <Eigen/Core>

#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "optim/functions.hpp"
#include "romrl/optim.hpp"
#include "support/statistics.hpp"

using romrl::optim::CmaEs;
using romrl::optim::CmaEsOptions;
using romrl::optim::CmaEsParameters;
using romrl::test::Fn;
using romrl::test::TestFunction;

namespace {

// Evaluations to f < 1e-8 from x0 = 1, σ0 = 1 (as the pycma bands of convergence_test.cpp).
std::uint64_t evaluationsTo1e8(const TestFunction& f, bool separable, std::uint64_t seed) {
  CmaEsOptions o;
  o.seed = seed;
  o.separable = separable;
  CmaEs<> es(Eigen::VectorXd::Ones(f.n()), 1.0, o);
  Eigen::VectorXd fit(es.populationSize());
  while (!es.done()) {
    const auto& b = es.ask();
    for (int k = 0; k < b.x.cols(); ++k) fit[k] = f(b.x.col(k));
    es.tell(b, fit);
    if (es.lastBestFitness() < 1e-8) return es.evaluations();
    if (es.evaluations() > 2'000'000) break;
  }
  return 0;
}

std::filesystem::path scratch(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("romrl_sep_" + std::to_string(::getpid()) + "_" + name);
}

std::uint32_t formatVersionOf(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char head[16] = {};
  in.read(head, sizeof head);
  std::uint32_t v = 0;
  std::memcpy(&v, head + 8, sizeof v);  // formatVersion follows the 8-byte magic
  return v;
}

}  // namespace

TEST_CASE("sep-CMA-ES rates: c1 and cmu times (n+2)/3, the negative-weight limits with them", "[optim][separable]") {
  for (int n : {2, 10, 40, 90}) {
    const auto full = CmaEsParameters<>::compute(n);
    const auto sep = CmaEsParameters<>::compute(n, 0, true);
    const double f = (n + 2) / 3.0;
    CHECK(sep.c1 == Approx(full.c1 * f).epsilon(1e-14));
    CHECK(sep.cMu == Approx(std::min(1 - sep.c1, full.cMu * f)).epsilon(1e-14));
    CHECK(sep.alphaMuMinus == Approx(1 + sep.c1 / sep.cMu).epsilon(1e-14));
    CHECK(sep.alphaPosDefMinus == Approx((1 - sep.c1 - sep.cMu) / (n * sep.cMu)).epsilon(1e-14));
    CHECK(sep.cSigma == full.cSigma);  // the step size is adapted as before
    CHECK(sep.muEff == full.muEff);
    CHECK(sep.weights.head(sep.mu) == full.weights.head(full.mu));  // positive weights unchanged
  }
  // n = 90, λ = 17 (the ROM's θ): the diagonal learns in ≈ 1/(c1 + cμ) ≈ 32 generations.
  const auto p = CmaEsParameters<>::compute(90, 17, true);
  CHECK(p.c1 == Approx(2.0 / (91.3 * 91.3 + p.muEff) * 92.0 / 3.0).epsilon(1e-12));
  CHECK(1.0 / (p.c1 + p.cMu) == Approx(32.0).margin(2.0));
}

TEST_CASE("sep-CMA-ES: the covariance stays diagonal, D is its square root, B the identity", "[optim][separable]") {
  const TestFunction f(Fn::Ellipsoid, 12);
  CmaEsOptions o;
  o.seed = 3;
  o.separable = true;
  CmaEs<> es(Eigen::VectorXd::Ones(12), 0.5, o);
  Eigen::VectorXd fit(es.populationSize());
  for (int g = 0; g < 200; ++g) {
    const auto& b = es.ask();
    for (int k = 0; k < b.x.cols(); ++k) fit[k] = f(b.x.col(k));
    es.tell(b, fit);
  }
  const Eigen::MatrixXd& C = es.covariance();
  CHECK((C - Eigen::MatrixXd(C.diagonal().asDiagonal())).isZero(0.0));
  CHECK(es.eigenvectors().isIdentity(0.0));
  CHECK(es.eigenvalueRoots().isApprox(C.diagonal().cwiseSqrt(), 1e-15));
  CHECK(es.eigendecompositions() == 0);
  // The ellipsoid's scales are 1 … 1e3 per coordinate: the learned std follows them.
  CHECK(C(0, 0) / C(11, 11) > 1e4);
}

TEST_CASE("sep-CMA-ES beats full CMA-ES where the coordinates carry their own scales (40-D ellipsoid)",
          "[optim][separable]") {
  const TestFunction f(Fn::Ellipsoid, 40);
  std::vector<double> sep, full;
  for (std::uint64_t s = 1; s <= 3; ++s) {
    sep.push_back(static_cast<double>(evaluationsTo1e8(f, true, s)));
    full.push_back(static_cast<double>(evaluationsTo1e8(f, false, s)));
  }
  for (double e : sep) REQUIRE(e > 0);
  const double ms = romrl::testing::median(sep), mf = romrl::testing::median(full);
  INFO("median evaluations: sep " << ms << ", full " << mf << " (pycma full: 48255)");
  // Full CMA-ES must learn 820 covariance entries, sep-CMA-ES 40 (Ros & Hansen 2008, Fig. 2:
  // about 5× fewer evaluations at n = 40 on the separable ellipsoid).
  CHECK(ms < 0.4 * mf);
  // The sphere: no scales to learn, both take about as long.
  const TestFunction sphere(Fn::Sphere, 40);
  const double s1 = static_cast<double>(evaluationsTo1e8(sphere, true, 1));
  const double f1 = static_cast<double>(evaluationsTo1e8(sphere, false, 1));
  CHECK(s1 == Approx(f1).epsilon(0.25));
}

TEST_CASE("sep-CMA-ES checkpoints are version 2 and resume bit for bit; full CMA-ES still writes version 1",
          "[optim][separable][checkpoint]") {
  const TestFunction f(Fn::Rosenbrock, 8);
  CmaEsOptions o;
  o.seed = 5;
  o.separable = true;
  CmaEs<> a(Eigen::VectorXd::Zero(8), 0.3, o), b = a;
  Eigen::VectorXd fit(a.populationSize());
  auto step = [&](CmaEs<>& es, int gens) {
    for (int g = 0; g < gens; ++g) {
      const auto& x = es.ask();
      for (int k = 0; k < x.x.cols(); ++k) fit[k] = f(x.x.col(k));
      es.tell(x, fit);
    }
  };
  step(a, 30);
  step(b, 30);
  const std::string path = scratch("sep.ckpt").string();
  b.save(path);
  CHECK(formatVersionOf(path) == 2);
  CmaEs<> c = CmaEs<>::fromFile(path);
  CHECK(c.options().separable);
  step(a, 40);
  step(c, 40);
  CHECK(c.internalMean() == a.internalMean());
  CHECK(c.covariance() == a.covariance());
  CHECK(c.sigma() == a.sigma());

  o.separable = false;
  CmaEs<> full(Eigen::VectorXd::Zero(8), 0.3, o);
  step(full, 3);
  full.save(path);
  CHECK(formatVersionOf(path) == 1);
  CHECK_FALSE(CmaEs<>::fromFile(path).options().separable);
  std::filesystem::remove(path);
}
