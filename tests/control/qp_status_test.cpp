// Degenerate, infeasible, non-convex and invalid problems: each gets its defined status.
#include <catch2/catch.hpp>

#include <random>

#include "control/qp_test_support.hpp"
#include "romrl/control.hpp"

using romrl::control::QpProblem;
using romrl::control::QpSettings;
using romrl::control::QpSolver;
using romrl::control::QpStatus;
using romrl::test::kQpInf;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {
const MatrixXd kNone(0, 0);
const VectorXd kEmpty(0);
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

VectorXd vec(std::initializer_list<double> v) {
  VectorXd out(static_cast<Eigen::Index>(v.size()));
  std::copy(v.begin(), v.end(), out.data());
  return out;
}
MatrixXd rows(int r, int c, std::initializer_list<double> v) {
  MatrixXd m(r, c);
  auto it = v.begin();
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < c; ++j) m(i, j) = *it++;
  return m;
}
}  // namespace

TEST_CASE("QP degenerate: duplicate and redundant inequalities", "[control][qp]") {
  std::mt19937 rng(21);
  QpSolver solver(12, 4, 61);
  for (int trial = 0; trial < 40; ++trial) {
    auto q = romrl::test::randomFeasibleQp(rng, 12, trial % 5, 20, trial % 2 == 0);
    // Each row three times (exact copies and a scaled copy), plus a redundant combination.
    MatrixXd C(q.C.rows() * 3 + 1, 12);
    VectorXd cl(C.rows()), cu(C.rows());
    C << q.C, q.C, 2.0 * q.C, q.C.row(0) + q.C.row(1);
    cl << q.cl, q.cl, 2.0 * q.cl, VectorXd::Constant(1, -kQpInf);
    cu << q.cu, q.cu, 2.0 * q.cu, VectorXd::Constant(1, kQpInf);
    q.C = C, q.cl = cl, q.cu = cu;
    const auto info = solver.solve(q.view());
    REQUIRE(info.status == QpStatus::Optimal);
    REQUIRE(romrl::test::kktResiduals(q.view(), solver).ok(1e-8));
  }
}

TEST_CASE("QP degenerate: linearly dependent and zero equality rows", "[control][qp]") {
  std::mt19937 rng(22);
  QpSolver solver(10, 12, 20);
  for (int trial = 0; trial < 40; ++trial) {
    auto q = romrl::test::randomFeasibleQp(rng, 10, 4, 15, true);
    MatrixXd A(8, 10);
    VectorXd b(8);
    // Rows 4..7: a copy, a combination, a zero row and a copy scaled by −3.
    A << q.A, q.A.row(1), q.A.row(0) - 2.0 * q.A.row(2), MatrixXd::Zero(1, 10), -3.0 * q.A.row(3);
    b << q.b, q.b[1], q.b[0] - 2.0 * q.b[2], 0.0, -3.0 * q.b[3];
    q.A = A, q.b = b;
    const auto info = solver.solve(q.view());
    REQUIRE(info.status == QpStatus::Optimal);
    REQUIRE(info.equalityRank == 4);
    REQUIRE(romrl::test::kktResiduals(q.view(), solver).ok(1e-8));
  }
}

TEST_CASE("QP degenerate: zero inequality rows and active-set degeneracy", "[control][qp]") {
  // A vertex where more constraints are active than there are variables: x = (1, 1)
  // is cut by x1 ≤ 1, x2 ≤ 1 and x1 + x2 ≤ 2, and the unconstrained minimum (3, 3) lies
  // beyond all three. A zero row with 0 in its range is harmless.
  const MatrixXd H = MatrixXd::Identity(2, 2);
  const VectorXd g = vec({-3, -3});
  const MatrixXd C = rows(4, 2, {1, 0, 0, 1, 1, 1, 0, 0});
  const VectorXd cl = vec({-kQpInf, -kQpInf, -kQpInf, -1}), cu = vec({1, 1, 2, 1});
  QpSolver solver(2, 0, 4);
  const QpProblem p{H, g, kNone, kEmpty, C, cl, cu, kEmpty, kEmpty};
  REQUIRE(solver.solve(p).status == QpStatus::Optimal);
  REQUIRE((solver.x() - vec({1, 1})).norm() < 1e-12);
  REQUIRE(romrl::test::kktResiduals(p, solver).ok(1e-10));
  REQUIRE(solver.info().activeCount >= 1);   // one or two of the three, never dependent ones

  // The same with the vertex constraints also given as bounds.
  const VectorXd lo = vec({-5, -5}), hi = vec({1, 1});
  const QpProblem pb{H, g, kNone, kEmpty, C, cl, cu, lo, hi};
  REQUIRE(solver.solve(pb).status == QpStatus::Optimal);
  REQUIRE((solver.x() - vec({1, 1})).norm() < 1e-12);
  REQUIRE(romrl::test::kktResiduals(pb, solver).ok(1e-10));

  // A zero row whose range excludes 0 can never hold.
  const VectorXd clBad = vec({-kQpInf, -kQpInf, -kQpInf, 0.5});
  const QpProblem pz{H, g, kNone, kEmpty, C, clBad, cu, kEmpty, kEmpty};
  REQUIRE(solver.solve(pz).status == QpStatus::Infeasible);
}

TEST_CASE("QP degenerate: an equality given as a two-sided inequality, and fixed variables", "[control][qp]") {
  std::mt19937 rng(23);
  QpSolver solver(8, 8, 10);
  for (int trial = 0; trial < 20; ++trial) {
    auto q = romrl::test::randomFeasibleQp(rng, 8, 2, 6, true);
    q.lo[0] = q.hi[0] = q.xFeasible[0];   // a fixed variable
    q.cl[0] = q.cu[0] = q.C.row(0).dot(q.xFeasible);
    REQUIRE(solver.solve(q.view()).status == QpStatus::Optimal);
    REQUIRE(romrl::test::kktResiduals(q.view(), solver).ok(1e-8));
    REQUIRE(solver.x()[0] == Approx(q.xFeasible[0]).margin(1e-9));
  }
}

TEST_CASE("QP infeasible: contradictions are reported by status", "[control][qp]") {
  const MatrixXd H = MatrixXd::Identity(2, 2);
  const VectorXd g = vec({0.5, -1});
  QpSolver solver(2, 3, 4);

  SECTION("a bound against a general inequality") {
    const VectorXd lo = vec({1, -kQpInf}), hi = vec({kQpInf, kQpInf});
    const MatrixXd C = rows(1, 2, {1, 0});
    const VectorXd cl = vec({-kQpInf}), cu = vec({0});
    REQUIRE(solver.solve({H, g, kNone, kEmpty, C, cl, cu, lo, hi}).status == QpStatus::Infeasible);
  }
  SECTION("inconsistent equalities") {
    const MatrixXd A = rows(2, 2, {1, 1, 2, 2});
    const VectorXd b = vec({1, 3});
    REQUIRE(solver.solve({H, g, A, b, kNone, kEmpty, kEmpty, kEmpty, kEmpty}).status == QpStatus::Infeasible);
  }
  SECTION("equalities against inequalities") {
    const MatrixXd A = rows(1, 2, {1, 1});
    const VectorXd b = vec({1});
    const MatrixXd C = rows(2, 2, {1, 0, 0, 1});
    const VectorXd cl = vec({-kQpInf, -kQpInf}), cu = vec({0.2, 0.3});
    REQUIRE(solver.solve({H, g, A, b, C, cl, cu, kEmpty, kEmpty}).status == QpStatus::Infeasible);
  }
  SECTION("equalities against bounds, the point fixed by the equalities") {
    const MatrixXd A = rows(2, 2, {1, 1, 1, -1});
    const VectorXd b = vec({1, 0});  // x = (0.5, 0.5)
    const VectorXd lo = vec({-1, 0.6}), hi = vec({1, 1});
    REQUIRE(solver.solve({H, g, A, b, kNone, kEmpty, kEmpty, lo, hi}).status == QpStatus::Infeasible);
  }
  SECTION("a cycle of inequalities with an empty intersection") {
    // x1 ≥ 1, x2 ≥ 1, x1 + x2 ≤ 1.5
    const MatrixXd C = rows(3, 2, {1, 0, 0, 1, 1, 1});
    const VectorXd cl = vec({1, 1, -kQpInf}), cu = vec({kQpInf, kQpInf, 1.5});
    REQUIRE(solver.solve({H, g, kNone, kEmpty, C, cl, cu, kEmpty, kEmpty}).status == QpStatus::Infeasible);
  }
}

TEST_CASE("QP infeasible: random problems made infeasible are all detected", "[control][qp]") {
  std::mt19937 rng(24);
  QpSolver solver(15, 5, 31);
  for (int trial = 0; trial < 60; ++trial) {
    auto q = romrl::test::randomFeasibleQp(rng, 15, trial % 5, 30, trial % 2 == 0);
    // A row that contradicts a positive combination of two others: with a = C0 + C1,
    // C0 x ≥ l0 and C1 x ≥ l1 give a x ≥ l0 + l1; demand a x ≤ l0 + l1 − 1.
    q.cl[0] = std::isfinite(q.cl[0]) ? q.cl[0] : q.cu[0] - 1.0;
    q.cl[1] = std::isfinite(q.cl[1]) ? q.cl[1] : q.cu[1] - 1.0;
    MatrixXd C(31, 15);
    VectorXd cl(31), cu(31);
    C << q.C, q.C.row(0) + q.C.row(1);
    cl << q.cl, -kQpInf;
    cu << q.cu, q.cl[0] + q.cl[1] - 1.0;
    q.C = C, q.cl = cl, q.cu = cu;
    INFO("trial " << trial);
    REQUIRE(solver.solve(q.view()).status == QpStatus::Infeasible);
  }
}

TEST_CASE("QP not convex: indefinite or singular reduced Hessian", "[control][qp]") {
  QpSolver solver(3, 1, 0);
  const VectorXd g = vec({1, 1, 1});
  const MatrixXd indefinite = vec({1, -1, 2}).asDiagonal();
  REQUIRE(solver.solve({indefinite, g, kNone, kEmpty, kNone, kEmpty, kEmpty, kEmpty, kEmpty}).status ==
          QpStatus::NotConvex);
  // Semidefinite: x3 appears in no cost. Not convex alone, fine once the equality fixes x3
  // ... or once a regularization is added.
  const MatrixXd psd = vec({1, 2, 0}).asDiagonal();
  REQUIRE(solver.solve({psd, g, kNone, kEmpty, kNone, kEmpty, kEmpty, kEmpty, kEmpty}).status ==
          QpStatus::NotConvex);
  const MatrixXd A = rows(1, 3, {0, 0, 1});
  const VectorXd b = vec({2});
  REQUIRE(solver.solve({psd, g, A, b, kNone, kEmpty, kEmpty, kEmpty, kEmpty}).status == QpStatus::Optimal);
  REQUIRE((solver.x() - vec({-1, -0.5, 2})).norm() < 1e-12);
  // The regularized problem (δ = 1e-6) has x3 = −1/δ·1 clipped by its bound.
  QpSettings s;
  s.regularization = 1e-6;
  solver.setSettings(s);
  const VectorXd lo = vec({-10, -10, -10}), hi = vec({10, 10, 10});
  REQUIRE(solver.solve({psd, g, kNone, kEmpty, kNone, kEmpty, kEmpty, lo, hi}).status == QpStatus::Optimal);
  REQUIRE(solver.x()[2] == Approx(-10.0));
  REQUIRE(romrl::test::kktResiduals({psd, g, kNone, kEmpty, kNone, kEmpty, kEmpty, lo, hi}, solver, 1e-6).ok(1e-10));
}

TEST_CASE("QP invalid input: NaN, inf, sizes, capacity, crossed sides, asymmetry", "[control][qp]") {
  std::mt19937 rng(25);
  const auto base = romrl::test::randomFeasibleQp(rng, 6, 2, 5, true);
  QpSolver solver(6, 2, 5);
  REQUIRE(solver.solve(base.view()).status == QpStatus::Optimal);
  auto expectInvalid = [&](const romrl::test::RandomQp& q) {
    const auto info = solver.solve(q.view());
    REQUIRE(info.status == QpStatus::InvalidInput);
    REQUIRE(solver.x().size() == 0);
  };
  { auto q = base; q.H(1, 1) = kNan; expectInvalid(q); }
  { auto q = base; q.g[2] = kNan; expectInvalid(q); }
  { auto q = base; q.g[2] = kQpInf; expectInvalid(q); }
  { auto q = base; q.A(0, 3) = kNan; expectInvalid(q); }
  { auto q = base; q.b[1] = -kQpInf; expectInvalid(q); }
  { auto q = base; q.C(4, 0) = kNan; expectInvalid(q); }
  { auto q = base; q.cl[0] = kNan; expectInvalid(q); }
  { auto q = base; q.cl[0] = kQpInf; expectInvalid(q); }      // lower side +inf
  { auto q = base; q.hi[3] = -kQpInf; expectInvalid(q); }     // upper side −inf
  { auto q = base; q.cl[1] = 1.0, q.cu[1] = 0.0; expectInvalid(q); }   // lower > upper
  { auto q = base; q.lo[1] = 1.0, q.hi[1] = 0.0; expectInvalid(q); }
  { auto q = base; q.H(0, 1) += 1.0; expectInvalid(q); }     // asymmetric
  { auto q = base; q.g.resize(5); expectInvalid(q); }
  { auto q = base; q.b.resize(1); expectInvalid(q); }
  { auto q = base; q.cu.resize(4); expectInvalid(q); }
  { auto q = base; q.lo.resize(3); expectInvalid(q); }
  { auto q = base; q.A = MatrixXd::Ones(2, 5); expectInvalid(q); }
  // Over capacity.
  const auto big = romrl::test::randomFeasibleQp(rng, 7, 2, 5, true);
  REQUIRE(solver.solve(big.view()).status == QpStatus::InvalidInput);
  const auto many = romrl::test::randomFeasibleQp(rng, 6, 3, 5, true);
  REQUIRE(solver.solve(many.view()).status == QpStatus::InvalidInput);
  // A negative regularization is a settings error, reported the same way.
  QpSettings s;
  s.regularization = -1.0;
  solver.setSettings(s);
  REQUIRE(solver.solve(base.view()).status == QpStatus::InvalidInput);
  solver.setSettings({});
  REQUIRE(solver.solve(base.view()).status == QpStatus::Optimal);
}

TEST_CASE("QP iteration cap: stops with MaxIterations, never hangs", "[control][qp]") {
  std::mt19937 rng(26);
  const auto q = romrl::test::randomFeasibleQp(rng, 30, 5, 60, true);
  QpSolver solver(30, 5, 60);
  const auto full = solver.solve(q.view());
  REQUIRE(full.status == QpStatus::Optimal);
  REQUIRE(full.iterations > 3);
  QpSettings s;
  s.maxIterations = 2;
  solver.setSettings(s);
  const auto capped = solver.solve(q.view());
  REQUIRE(capped.status == QpStatus::MaxIterations);
  REQUIRE(capped.iterations <= 3);
  REQUIRE(capped.maxViolation > 0.0);   // the iterate is not yet feasible
}
