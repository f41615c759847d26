#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "romrl/core/rng.hpp"
#include "support/alloc_counter.hpp"

using romrl::Rng;

TEST_CASE("the same seed and stream give the same sequence; others differ", "[core][rng]") {
  Rng a(42), b(42), c(43), d(42, 1);
  for (int i = 0; i < 1000; ++i) {
    const auto x = a();
    REQUIRE(x == b());
    (void)c();
    (void)d();
  }
  Rng a2(42), c2(43), d2(42, 1);
  int sameC = 0, sameD = 0;
  for (int i = 0; i < 1000; ++i) {
    const auto x = a2();
    sameC += x == c2();
    sameD += x == d2();
  }
  REQUIRE(sameC == 0);
  REQUIRE(sameD == 0);
}

TEST_CASE("xoshiro256** output is pinned (reference vector of the algorithm)", "[core][rng]") {
  // State {1, 2, 3, 4}: the first outputs of the published reference implementation.
  Rng r;
  romrl::RngState s;
  s.words = {1, 2, 3, 4};
  r.setState(s);
  REQUIRE(r() == 11520ULL);
  REQUIRE(r() == 0ULL);
  REQUIRE(r() == 1509978240ULL);
  REQUIRE(r() == 1215971899390074240ULL);
}

TEST_CASE("uniform and normal draws have the right moments", "[core][rng]") {
  Rng r(7);
  const int N = 200000;
  double su = 0, sn = 0, sn2 = 0, sn4 = 0;
  double umin = 1, umax = 0;
  for (int i = 0; i < N; ++i) {
    const double u = r.uniform();
    umin = std::min(umin, u);
    umax = std::max(umax, u);
    su += u;
    const double z = r.normal();
    sn += z;
    sn2 += z * z;
    sn4 += z * z * z * z;
  }
  REQUIRE(umin >= 0.0);
  REQUIRE(umax < 1.0);
  REQUIRE(su / N == Approx(0.5).margin(0.005));
  REQUIRE(sn / N == Approx(0.0).margin(0.01));
  REQUIRE(sn2 / N == Approx(1.0).margin(0.015));
  REQUIRE(sn4 / N == Approx(3.0).margin(0.08));
  for (int i = 0; i < 1000; ++i) REQUIRE(r.below(7) < 7);
  REQUIRE(r.uniformOpen() > 0.0);
}

TEST_CASE("the state round-trips, spare normal included", "[core][rng]") {
  Rng r(9);
  (void)r.normal();  // leaves a spare
  const auto saved = r.state();
  REQUIRE(saved.hasSpare);
  std::vector<double> first;
  for (int i = 0; i < 11; ++i) first.push_back(r.normal());
  Rng q;
  q.setState(saved);
  for (int i = 0; i < 11; ++i) REQUIRE(q.normal() == first[static_cast<std::size_t>(i)]);
  REQUIRE(q == r);
}

TEST_CASE("jump gives a distinct stream and drawing allocates nothing", "[core][rng]") {
  Rng a(5), b(5);
  b.jump();
  REQUIRE(a() != b());
  romrl::test::AllocationScope scope;
  double s = 0;
  for (int i = 0; i < 1000; ++i) s += a.normal();
  REQUIRE(std::isfinite(s));
  REQUIRE(scope.count() == 0);
}
