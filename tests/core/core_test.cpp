#include <catch2/catch.hpp>

#include <memory>
#include <random>
#include <thread>
#include <vector>

#include "romrl.hpp"
#include "support/alloc_counter.hpp"

#include "romrl/core/arrow_cholesky.hpp"
#include "romrl/core/assert.hpp"

TEST_CASE("version macros and constants agree", "[core]") {
  REQUIRE(romrl::kVersionMajor == ROMRL_VERSION_MAJOR);
  REQUIRE(romrl::kVersionMinor == ROMRL_VERSION_MINOR);
  REQUIRE(romrl::kVersionPatch == ROMRL_VERSION_PATCH);
}

TEST_CASE("the allocation counter sees heap allocations of this thread only", "[core]") {
  romrl::test::AllocationScope scope;
  {
    std::vector<double> v(100);
    auto p = std::make_unique<int>(3);
    REQUIRE(*p == 3);
  }
  REQUIRE(scope.count() == 2);

  // Eigen (and Simbody) allocate with std::malloc, not operator new: counted too.
  romrl::test::AllocationScope cHeap;
  {
    Eigen::MatrixXd m(20, 20);
    m.setZero();
    REQUIRE(m.sum() == 0.0);
  }
  REQUIRE(cHeap.count() == 1);

  romrl::test::AllocationScope quiet;
  std::thread t([] { std::vector<int> other(10); (void)other; });
  t.join();
  // std::thread allocates its state on this thread; the worker's vector is not counted.
  const auto afterThread = quiet.count();
  double x = 0;
  for (int i = 0; i < 10; ++i) x += i;
  REQUIRE(x == 45.0);
  REQUIRE(quiet.count() == afterThread);
}

TEST_CASE("stopwatch is monotonic", "[core]") {
  romrl::Stopwatch sw;
  const double a = sw.seconds();
  const double b = sw.seconds();
  REQUIRE(a >= 0.0);
  REQUIRE(b >= a);
}

TEST_CASE("ROMRL_ASSERT evaluates its condition only in checked builds", "[core]") {
  int evaluated = 0;
  ROMRL_ASSERT((++evaluated, true), "never fails");
#if defined(NDEBUG) && !defined(ROMRL_ENABLE_CHECKS)
  CHECK(evaluated == 0);  // Release: the check is gone, its condition is not evaluated
#else
  CHECK(evaluated == 1);
#endif
}

namespace {
// A random symmetric positive-definite matrix with the arrow structure (root block, then
// uncoupled branch blocks), and its upper triangle garbage (only the lower one is read).
template <int Root, int Branch, int Branches>
Eigen::MatrixXd arrowMatrix(std::mt19937& gen) {
  constexpr int n = Root + Branch * Branches;
  std::normal_distribution<double> nd;
  Eigen::MatrixXd J(n + 3, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n + 3; ++i) J(i, j) = nd(gen);
  // Rows that touch the root and one branch only, as a point Jacobian does.
  for (int i = 0; i < n + 3; ++i) {
    const int keep = i % Branches;
    for (int b = 0; b < Branches; ++b)
      if (b != keep) J.row(i).segment(Root + b * Branch, Branch).setZero();
  }
  Eigen::MatrixXd M = J.transpose() * J + 0.5 * Eigen::MatrixXd::Identity(n, n);
  M.triangularView<Eigen::StrictlyUpper>().setConstant(1e300);
  return M;
}
}  // namespace

TEST_CASE("ArrowCholesky solves as Eigen::LLT does, blockwise, without allocating", "[core]") {
  std::mt19937 gen(11);
  std::normal_distribution<double> nd;
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::MatrixXd M = arrowMatrix<6, 8, 2>(gen);
    const Eigen::LLT<Eigen::MatrixXd> ref(M);
    REQUIRE(ref.info() == Eigen::Success);
    Eigen::MatrixXd B(22, 7);
    for (int j = 0; j < 7; ++j)
      for (int i = 0; i < 22; ++i) B(i, j) = nd(gen);
    B.col(0).setZero();
    B(9, 0) = 1.0;                      // a unit column in the first branch
    B.col(1).head(14).setZero();        // only the second branch
    B.col(2).segment(6, 8).setZero();   // the root and the second branch
    romrl::ArrowCholesky<6, 8, 2> chol(22);
    Eigen::MatrixXd X = B;
    Eigen::VectorXd x = B.col(4);
    {
      romrl::test::AllocationScope scope;
      REQUIRE(chol.compute(M));
      chol.solveInPlace(X);
      chol.solveInPlace(x);
      REQUIRE(scope.count() == 0);
    }
    CHECK(chol.usedArrow());
    const Eigen::MatrixXd Xref = ref.solve(B);
    CHECK((X - Xref).cwiseAbs().maxCoeff() <= 1e-11 * Xref.cwiseAbs().maxCoeff());
    CHECK((x - Xref.col(4)).cwiseAbs().maxCoeff() <= 1e-11 * Xref.cwiseAbs().maxCoeff());
    const Eigen::MatrixXd Ms = M.selfadjointView<Eigen::Lower>();
    CHECK((Ms * X - B).cwiseAbs().maxCoeff() <= 1e-10 * (1.0 + B.cwiseAbs().maxCoeff()));
    // A column block of a wider matrix.
    Eigen::MatrixXd W = Eigen::MatrixXd::Zero(22, 10);
    W.middleCols(2, 7) = B;
    chol.solveInPlace(W.middleCols(2, 7));
    CHECK((W.middleCols(2, 7) - Xref).cwiseAbs().maxCoeff() <= 1e-11 * Xref.cwiseAbs().maxCoeff());
    CHECK(W.leftCols(2).isZero(0.0));
  }
  // Coupled branches: factored densely, same solutions.
  Eigen::MatrixXd M = arrowMatrix<6, 6, 2>(gen);
  M(15, 8) = 0.25;
  const Eigen::LLT<Eigen::MatrixXd> ref(M);
  REQUIRE(ref.info() == Eigen::Success);
  romrl::ArrowCholesky<6, 6, 2> chol;
  REQUIRE(chol.compute(M));
  CHECK_FALSE(chol.usedArrow());
  Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(18, -1.0, 2.0), x = b;
  chol.solveInPlace(x);
  CHECK((x - ref.solve(b)).cwiseAbs().maxCoeff() <= 1e-12 * x.cwiseAbs().maxCoeff());
  // Not positive definite, in a branch or in the root's Schur complement: false.
  Eigen::MatrixXd bad = arrowMatrix<6, 6, 2>(gen);
  bad(14, 14) = -1.0;
  CHECK_FALSE(chol.compute(bad));
  CHECK_FALSE(chol.ok());
  bad = arrowMatrix<6, 6, 2>(gen);
  bad(2, 2) = -1e3;
  CHECK_FALSE(chol.compute(bad));
  CHECK(chol.compute(Eigen::MatrixXd::Identity(18, 18)));
  CHECK(chol.usedArrow());
}
