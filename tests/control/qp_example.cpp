// The example quoted in docs/qp.md, compiled and run as a test so that it stays true.
#include <catch2/catch.hpp>

#include <Eigen/Core>

#include <limits>

#include "romrl/control.hpp"

TEST_CASE("QP example from the documentation", "[control][qp][example]") {
  // [example]
  using namespace romrl::control;
  constexpr double inf = std::numeric_limits<double>::infinity();

  // minimize ½‖x − (1, 2, 3)‖²  s.t.  x0 + x1 + x2 = 3,  x0 − x1 ≥ 0.5,  |x2| ≤ 1
  Eigen::MatrixXd H = Eigen::MatrixXd::Identity(3, 3);
  Eigen::VectorXd g(3);
  g << -1, -2, -3;
  Eigen::MatrixXd A(1, 3);
  A << 1, 1, 1;
  Eigen::VectorXd b(1);
  b << 3;
  Eigen::MatrixXd C(1, 3);
  C << 1, -1, 0;
  Eigen::VectorXd cLower(1), cUpper(1);
  cLower << 0.5;
  cUpper << inf;
  Eigen::VectorXd xLower(3), xUpper(3);
  xLower << -inf, -inf, -1;
  xUpper << inf, inf, 1;

  QpSolver solver(/*nMax=*/3, /*nEqMax=*/1, /*nIneqMax=*/1);       // allocates once
  const QpProblem problem{H, g, A, b, C, cLower, cUpper, xLower, xUpper};
  QpInfo info = solver.solve(problem);
  if (info.status != QpStatus::Optimal) {
    // infeasible, not convex, invalid input, ...: never use x() then
  }
  // x = (1.25, 0.75, 1): the row and the upper bound on x2 are active.
  // Hx + g = A_eqᵀ y + Cᵀ z + z_bound with z ≥ 0 at lower sides, ≤ 0 at upper sides.

  // Next control tick: the data change a little; start from the last active set.
  g(0) = -1.1;
  info = solver.solve(problem, {.warmStart = true});
  // [example]

  REQUIRE(info.status == QpStatus::Optimal);
  REQUIRE(info.iterations == 0);  // the previous active set was still the optimal one
  REQUIRE(solver.x()(0) == Approx(1.25));  // the same vertex, other multipliers
  REQUIRE(solver.x()(1) == Approx(0.75));
  REQUIRE(solver.x()(2) == Approx(1.0));
  REQUIRE(solver.inequalityMultipliers()(0) > 0.0);
  REQUIRE(solver.boundMultipliers()(2) < 0.0);
  REQUIRE(solver.activeSet().size() == 2);
}
