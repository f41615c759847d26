// solve() performs no heap allocation once the solver is sized. Two guards: the test's
// allocation counter (operator new and the malloc family), and Eigen's own malloc guard,
// with its assertion turned into a counter here.
namespace {
int gEigenAssertFailures = 0;
}
#define eigen_assert(x)                       \
  do {                                        \
    if (!(x)) ++gEigenAssertFailures;      \
  } while (false)
#define EIGEN_RUNTIME_NO_MALLOC

#include <catch2/catch.hpp>

#include <random>

#include "control/osc_qp_fixture.hpp"
#include "control/qp_test_support.hpp"
#include "romrl/control.hpp"
#include "support/alloc_counter.hpp"

using romrl::control::QpSolver;
using romrl::control::QpStatus;

namespace {
// Counts heap allocations of both kinds over a region.
class NoMallocRegion {
 public:
  NoMallocRegion() : eigenBefore_(gEigenAssertFailures) { Eigen::internal::set_is_malloc_allowed(false); }
  ~NoMallocRegion() { Eigen::internal::set_is_malloc_allowed(true); }
  std::size_t heapCalls() const { return scope_.count(); }
  int eigenMallocs() const { return gEigenAssertFailures - eigenBefore_; }

 private:
  romrl::test::AllocationScope scope_;
  int eigenBefore_;
};
}  // namespace

TEST_CASE("QP alloc: the guards see Eigen and operator-new allocations", "[control][qp][alloc]") {
  NoMallocRegion region;
  Eigen::VectorXd v(64);  // Eigen's std::malloc: both guards
  v.setZero();
  auto* p = new int(3);   // operator new: the counter
  delete p;
  REQUIRE(region.eigenMallocs() >= 1);
  REQUIRE(region.heapCalls() == 2);
}

TEST_CASE("QP alloc: no heap allocation in solve() after setup", "[control][qp][alloc]") {
  romrl::test::OscQpShape single, dual;
  single.contactPoints = 2;
  dual.contactPoints = 4;
  romrl::test::OscQpGenerator gs(single, 1u), gd(dual, 2u);
  std::mt19937 rng(3);
  const auto infeasible = [&] {
    auto q = romrl::test::randomFeasibleQp(rng, 20, 3, 30, true);
    q.lo[0] = 1.0, q.hi[0] = 2.0;
    q.C.row(0).setZero();
    q.C(0, 0) = 1.0;
    q.cl[0] = -romrl::test::kQpInf, q.cu[0] = 0.0;
    return q;
  }();
  auto invalid = romrl::test::randomFeasibleQp(rng, 20, 3, 30, true);
  invalid.g[4] = std::numeric_limits<double>::quiet_NaN();
  auto notConvex = romrl::test::randomFeasibleQp(rng, 20, 3, 30, true);
  notConvex.H(0, 0) = -5.0;
  // One solver for all shapes: the contact set changes between single and double support.
  QpSolver solver(dual.n(), dual.neq(), std::max(dual.nin(), 30));

  int optimal = 0;
  NoMallocRegion region;
  for (int tick = 0; tick < 40; ++tick) {
    auto& gen = (tick / 10) % 2 == 0 ? gs : gd;
    const bool firstOfPhase = tick % 10 == 0;
    const auto p = gen.problem();
    const auto info = solver.solve(p, {.warmStart = !firstOfPhase});
    optimal += info.status == QpStatus::Optimal;
    // The same problem again: warm start with the factorization kept.
    const auto again = solver.solve(p, {.warmStart = true, .reuseFactorization = true});
    optimal += again.status == QpStatus::Optimal && again.factorizationReused && again.iterations == 0;
    (void)solver.x();
    (void)solver.activeSet();
  }
  const auto a = solver.solve(infeasible.view());
  const auto b = solver.solve(invalid.view());
  const auto c = solver.solve(notConvex.view());
  REQUIRE(region.heapCalls() == 0);
  REQUIRE(region.eigenMallocs() == 0);
  REQUIRE(optimal == 80);
  REQUIRE(a.status == QpStatus::Infeasible);
  REQUIRE(b.status == QpStatus::InvalidInput);
  REQUIRE(c.status == QpStatus::NotConvex);
}
