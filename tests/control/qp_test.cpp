#include <catch2/catch.hpp>

#include <nlopt.hpp>

#include <random>
#include <vector>

#include "control/osc_qp_fixture.hpp"
#include "control/qp_test_support.hpp"
#include "romrl/control.hpp"

using romrl::control::QpActiveConstraint;
using romrl::control::QpProblem;
using romrl::control::QpSettings;
using romrl::control::QpSolveOptions;
using romrl::control::QpSolver;
using romrl::control::QpStatus;
using romrl::test::kQpInf;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

constexpr double kKktTol = 1e-8;

const Eigen::MatrixXd kNone(0, 0);
const Eigen::VectorXd kEmpty(0);

std::string describe(const romrl::test::KktReport& k) {
  return "stationarity " + std::to_string(k.stationarity) + " primal " + std::to_string(k.primal) + " dual " +
         std::to_string(k.dual) + " complementarity " + std::to_string(k.complementarity);
}

}  // namespace

TEST_CASE("QP: KKT conditions hold on random feasible QPs", "[control][qp]") {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> dn(1, 40);
  QpSolver solver(40, 20, 80);
  int totalActive = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = dn(rng);
    const int neq = std::uniform_int_distribution<int>(0, n / 2)(rng);
    const int nin = std::uniform_int_distribution<int>(0, 2 * n)(rng);
    const bool bounds = trial % 3 != 0;
    const auto q = romrl::test::randomFeasibleQp(rng, n, neq, nin, bounds);
    const QpProblem p = q.view();
    const auto info = solver.solve(p);
    INFO("trial " << trial << " n " << n << " neq " << neq << " nin " << nin);
    REQUIRE(info.status == QpStatus::Optimal);
    const auto k = romrl::test::kktResiduals(p, solver);
    INFO(describe(k));
    REQUIRE(k.ok(kKktTol));
    REQUIRE(info.equalityRank == neq);
    REQUIRE(info.maxViolation < 1e-8);
    const VectorXd x = solver.x();
    REQUIRE(info.objective == Approx(0.5 * x.dot(q.H * x) + q.g.dot(x)).epsilon(1e-12));
    REQUIRE(static_cast<int>(solver.activeSet().size()) == info.activeCount);
    totalActive += info.activeCount;
  }
  REQUIRE(totalActive > 300);   // the generator really exercises the active-set logic
}

TEST_CASE("QP: KKT conditions hold on OSC-shaped QPs (single and double support)", "[control][qp]") {
  for (int contacts : {2, 4}) {
    romrl::test::OscQpShape shape;
    shape.contactPoints = contacts;
    romrl::test::OscQpGenerator gen(shape, 100u + static_cast<unsigned>(contacts));
    QpSolver solver(shape.n(), shape.neq(), shape.nin());
    int withActive = 0;
    for (int tick = 0; tick < 60; ++tick) {
      gen.step(0.2);
      const QpProblem p = gen.problem();
      const auto info = solver.solve(p);
      INFO("contacts " << contacts << " tick " << tick);
      REQUIRE(info.status == QpStatus::Optimal);
      REQUIRE(info.equalityRank == shape.neq());
      const auto k = romrl::test::kktResiduals(p, solver);
      INFO(describe(k));
      REQUIRE(k.ok(kKktTol));
      withActive += info.activeCount > 0;
    }
    REQUIRE(withActive > 10);
  }
}

TEST_CASE("QP: bounds are enforced, with signed multipliers", "[control][qp]") {
  // min ½‖x − c‖², c outside the box: the solution is the projection onto the box.
  MatrixXd H = MatrixXd::Identity(4, 4);
  VectorXd c(4), g(4), lo(4), hi(4);
  c << 2.0, -3.0, 0.5, 10.0;
  g = -c;
  lo << -1, -1, -1, -kQpInf;
  hi << 1, 1, 1, 5;
  QpSolver solver(4, 0, 0);
  const QpProblem p{H, g, kNone, kEmpty, kNone, kEmpty, kEmpty, lo, hi};
  REQUIRE(solver.solve(p).status == QpStatus::Optimal);
  VectorXd expect(4);
  expect << 1.0, -1.0, 0.5, 5.0;
  REQUIRE((solver.x() - expect).norm() < 1e-12);
  // Hx + g = z_bound: pushing up against an upper bound gives z < 0, against a lower z > 0.
  REQUIRE(solver.boundMultipliers()[0] == Approx(-1.0));
  REQUIRE(solver.boundMultipliers()[1] == Approx(2.0));
  REQUIRE(solver.boundMultipliers()[2] == 0.0);
  REQUIRE(solver.boundMultipliers()[3] == Approx(-5.0));
  REQUIRE(solver.info().activeCount == 3);
  const auto active = solver.activeSet();
  REQUIRE(std::count(active.begin(), active.end(), QpActiveConstraint{QpActiveConstraint::Kind::Bound, true, 0}) == 1);
  REQUIRE(std::count(active.begin(), active.end(), QpActiveConstraint{QpActiveConstraint::Kind::Bound, false, 1}) == 1);
}

TEST_CASE("QP: warm start gives the same solution with fewer iterations", "[control][qp]") {
  for (int contacts : {2, 4}) {
    romrl::test::OscQpShape shape;
    shape.contactPoints = contacts;
    romrl::test::OscQpGenerator gen(shape, 7u);
    QpSolver cold(shape.n(), shape.neq(), shape.nin());
    QpSolver warm(shape.n(), shape.neq(), shape.nin());
    int coldIterations = 0, warmIterations = 0;
    for (int tick = 0; tick < 100; ++tick) {
      gen.step(0.01);
      const QpProblem p = gen.problem();
      const auto ic = cold.solve(p);
      const auto iw = warm.solve(p, {.warmStart = true});
      REQUIRE(ic.status == QpStatus::Optimal);
      REQUIRE(iw.status == QpStatus::Optimal);
      REQUIRE(iw.warmStarted == (tick > 0));
      const double scale = 1.0 + cold.x().cwiseAbs().maxCoeff();
      REQUIRE((cold.x() - warm.x()).cwiseAbs().maxCoeff() < 1e-8 * scale);
      REQUIRE(iw.objective == Approx(ic.objective).epsilon(1e-10));
      if (tick > 0) coldIterations += ic.iterations, warmIterations += iw.iterations;
    }
    INFO("contacts " << contacts << " cold " << coldIterations << " warm " << warmIterations);
    REQUIRE(coldIterations > 0);
    REQUIRE(warmIterations < coldIterations / 2);
  }
}

TEST_CASE("QP: reusing the factorization when H and A_eq are unchanged", "[control][qp]") {
  std::mt19937 rng(5);
  auto q = romrl::test::randomFeasibleQp(rng, 20, 6, 30, true);
  QpSolver a(20, 6, 30), b(20, 6, 30);
  REQUIRE(a.solve(q.view()).status == QpStatus::Optimal);
  for (int k = 0; k < 10; ++k) {
    q.g += 0.3 * romrl::test::randomMatrix(rng, 20, 1);
    q.b += 0.05 * romrl::test::randomMatrix(rng, 6, 1);
    const auto ia = a.solve(q.view(), {.warmStart = true, .reuseFactorization = true});
    const auto ib = b.solve(q.view());
    REQUIRE(ia.factorizationReused);
    REQUIRE(!ib.factorizationReused);
    REQUIRE(ia.status == ib.status);
    if (ia.status != QpStatus::Optimal) continue;  // a random shift of b can make it infeasible
    REQUIRE((a.x() - b.x()).norm() < 1e-9 * (1.0 + b.x().norm()));
    REQUIRE(romrl::test::kktResiduals(q.view(), a).ok(kKktTol));
  }
}

TEST_CASE("QP: a warm set from another problem, with stale or invalid entries, still solves", "[control][qp]") {
  std::mt19937 rng(9);
  QpSolver solver(15, 5, 40);
  for (int trial = 0; trial < 50; ++trial) {
    const auto q = romrl::test::randomFeasibleQp(rng, 15, trial % 6, 40, true);
    std::vector<QpActiveConstraint> junk;
    for (int i = 0; i < 20; ++i)
      junk.push_back({i % 2 ? QpActiveConstraint::Kind::Bound : QpActiveConstraint::Kind::Inequality, i % 3 == 0,
                      (i * 7) % 50 - 3});
    solver.setActiveSet(junk);
    const auto info = solver.solve(q.view(), {.warmStart = true});
    REQUIRE(info.status == QpStatus::Optimal);
    REQUIRE(romrl::test::kktResiduals(q.view(), solver).ok(kKktTol));
  }
}

TEST_CASE("QP: agrees with NLopt SLSQP on random small QPs", "[control][qp][nlopt]") {
  std::mt19937 rng(3);
  QpSolver solver(8, 3, 10);
  int compared = 0;
  std::vector<double> deviations;
  int stalled = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 2 + trial % 7, neq = trial % 3, nin = 2 + trial % 9;
    const auto q = romrl::test::randomFeasibleQp(rng, n, neq, nin, trial % 2 == 0, 1.0);
    const auto info = solver.solve(q.view());
    REQUIRE(info.status == QpStatus::Optimal);
    REQUIRE(romrl::test::kktResiduals(q.view(), solver).ok(kKktTol));

    nlopt::opt opt(nlopt::LD_SLSQP, static_cast<unsigned>(n));
    auto f = [](unsigned nn, const double* x, double* grad, void* data) {
      const auto& qq = *static_cast<const romrl::test::RandomQp*>(data);
      Eigen::Map<const VectorXd> xv(x, nn);
      const VectorXd hx = qq.H * xv;
      if (grad) Eigen::Map<VectorXd>(grad, nn) = hx + qq.g;
      return 0.5 * xv.dot(hx) + qq.g.dot(xv);
    };
    opt.set_min_objective(f, const_cast<romrl::test::RandomQp*>(&q));
    struct Rows {
      const romrl::test::RandomQp* q;
      std::vector<int> row;
      std::vector<double> sign;
    };
    // Bounds go to SLSQP as rows of C too: its own bound handling stalls on some of
    // these problems.
    romrl::test::RandomQp aug = q;
    if (q.lo.size() > 0) {
      aug.C.resize(nin + n, n);
      aug.C << q.C, MatrixXd::Identity(n, n);
      aug.cl.resize(nin + n);
      aug.cl << q.cl, q.lo;
      aug.cu.resize(nin + n);
      aug.cu << q.cu, q.hi;
    }
    const int naug = static_cast<int>(aug.C.rows());
    Rows rows{&aug, {}, {}};
    // SLSQP gets a row with cl = cu as an equality: two opposite inequalities at the same
    // value make its subproblems degenerate and stall it.
    romrl::test::RandomQp eqs = q;
    std::vector<int> eqRows;
    for (int i = 0; i < naug; ++i) {
      if (aug.cl[i] == aug.cu[i]) {
        eqRows.push_back(i);
        continue;
      }
      if (std::isfinite(aug.cl[i])) rows.row.push_back(i), rows.sign.push_back(-1.0);  // cl − Cx ≤ 0
      if (std::isfinite(aug.cu[i])) rows.row.push_back(i), rows.sign.push_back(1.0);   // Cx − cu ≤ 0
    }
    eqs.A.resize(neq + static_cast<int>(eqRows.size()), n);
    eqs.b.resize(eqs.A.rows());
    eqs.A.topRows(neq) = q.A;
    eqs.b.head(neq) = q.b;
    for (std::size_t k = 0; k < eqRows.size(); ++k) {
      eqs.A.row(neq + static_cast<int>(k)) = aug.C.row(eqRows[k]);
      eqs.b[neq + static_cast<int>(k)] = aug.cl[eqRows[k]];
    }
    auto ineq = [](unsigned m, double* result, unsigned nn, const double* x, double* grad, void* data) {
      const auto& r = *static_cast<const Rows*>(data);
      Eigen::Map<const VectorXd> xv(x, nn);
      for (unsigned k = 0; k < m; ++k) {
        const int i = r.row[k];
        const double s = r.sign[k];
        const double cx = r.q->C.row(i).dot(xv);
        result[k] = s > 0 ? cx - r.q->cu[i] : r.q->cl[i] - cx;
        if (grad)
          for (unsigned j = 0; j < nn; ++j) grad[k * nn + j] = s * r.q->C(i, j);
      }
    };
    auto eq = [](unsigned m, double* result, unsigned nn, const double* x, double* grad, void* data) {
      const auto& qq = *static_cast<const romrl::test::RandomQp*>(data);
      Eigen::Map<const VectorXd> xv(x, nn);
      for (unsigned k = 0; k < m; ++k) {
        result[k] = qq.A.row(k).dot(xv) - qq.b[k];
        if (grad)
          for (unsigned j = 0; j < nn; ++j) grad[k * nn + j] = qq.A(k, j);
      }
    };
    if (!rows.row.empty())
      opt.add_inequality_mconstraint(ineq, &rows, std::vector<double>(rows.row.size(), 1e-12));
    if (eqs.A.rows() > 0)
      opt.add_equality_mconstraint(eq, &eqs, std::vector<double>(static_cast<std::size_t>(eqs.A.rows()), 1e-12));
    // SLSQP can stop on a tiny step short of the optimum; only the function tolerance
    // stops it here, and it restarts from its own result a few times.
    opt.set_ftol_rel(1e-15);
    opt.set_maxeval(3000);
    std::vector<double> xs(q.xFeasible.data(), q.xFeasible.data() + n);    // a feasible start
    double fs = 0;
    std::string how = "ok";
    for (int restart = 0; restart < 10; ++restart) {
      const double before = fs;
      try {
        const auto res = opt.optimize(xs, fs);
        how = std::to_string(static_cast<int>(res));
      } catch (const nlopt::roundoff_limited&) {
        // SLSQP stops on round-off at its tightest tolerances; its iterate is still compared.
        how = "roundoff";
      }
      if (restart > 0 && std::abs(before - fs) <= 1e-14 * (1.0 + std::abs(fs))) break;
    }
    Eigen::Map<const VectorXd> xsv(xs.data(), n);
    double slsqpViolation = 0.0;
    {
      const VectorXd cx = aug.C * xsv;
      for (int i = 0; i < naug; ++i)
        slsqpViolation = std::max({slsqpViolation, aug.cl[i] - cx[i], cx[i] - aug.cu[i]});
      if (neq > 0) slsqpViolation = std::max(slsqpViolation, (q.A * xsv - q.b).cwiseAbs().maxCoeff());
    }
    INFO("slsqp violation " << slsqpViolation);
    INFO("trial " << trial << " n " << n << " slsqp exit " << how << " f " << fs << " gi f " << info.objective
                   << " evals " << opt.get_numevals() << " gi " << solver.x().transpose() << " slsqp " << xsv.transpose());
    // SLSQP's own round-off limits the agreement on a few ill-conditioned cases; the
    // typical agreement is checked separately below.
    const double dx = (solver.x() - xsv).cwiseAbs().maxCoeff() / (1.0 + xsv.cwiseAbs().maxCoeff());
    const double df = std::abs(info.objective - fs) / (1.0 + std::abs(fs));
    if (dx < 3e-5) {
      REQUIRE(df < 1e-8);
    } else {
      // SLSQP (a quasi-Newton SQP) stalled: its point must be feasible and worse.
      REQUIRE(slsqpViolation < 1e-9);
      REQUIRE(fs > info.objective);
      ++stalled;
    }
    deviations.push_back(dx);
    ++compared;
  }
  REQUIRE(compared == 40);
  std::sort(deviations.begin(), deviations.end());
  INFO("median " << deviations[20] << " max " << deviations.back());
  REQUIRE(deviations[20] < 1e-8);
  REQUIRE(stalled <= 4);
}
