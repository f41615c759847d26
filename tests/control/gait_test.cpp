#include <catch2/catch.hpp>

#include <array>
#include <random>
#include <stdexcept>

#include "romrl/control.hpp"
#include "support/alloc_counter.hpp"
#include "support/finite_differences.hpp"

using romrl::control::CubicSpline3d;
using romrl::control::GaitFsm;
using romrl::control::GaitState;
using romrl::control::GaitTiming;
using romrl::control::SplineStatus;
using romrl::Side;
using Eigen::Vector3d;

TEST_CASE("FSM: springed timing cycles L, DS, R, DS with phases and switch times", "[control][fsm]") {
  const GaitFsm fsm(GaitTiming::springed(), 1.0);
  struct Expect {
    double t;
    GaitState s;
    double phase, lastSwitch;
    Side stance;
    bool doubleSupport;
    long long step;
  };
  const Expect cases[] = {
      {0.5, GaitState::LeftSupport, 0.0, 1.0, Side::Left, false, 0}, // before t0: the initial state
      {1.0, GaitState::LeftSupport, 0.0, 1.0, Side::Left, false, 0},
      {1.15, GaitState::LeftSupport, 0.5, 1.0, Side::Left, false, 0},
      {1.30, GaitState::DoubleSupportLeftToRight, 0.0, 1.30, Side::Left, true, 1},
      {1.35, GaitState::DoubleSupportLeftToRight, 0.5, 1.30, Side::Left, true, 1},
      {1.40, GaitState::RightSupport, 0.0, 1.40, Side::Right, false, 2},
      {1.64, GaitState::RightSupport, 0.8, 1.40, Side::Right, false, 2},
      {1.75, GaitState::DoubleSupportRightToLeft, 0.5, 1.70, Side::Right, true, 3},
      {1.85, GaitState::LeftSupport, 1.0 / 6.0, 1.80, Side::Left, false, 4},
      {1.0 + 10 * 0.8 + 0.45, GaitState::RightSupport, 1.0 / 6.0, 1.0 + 10 * 0.8 + 0.4, Side::Right, false, 42},
  };
  for (const auto& c : cases) {
    INFO("t = " << c.t);
    const auto p = fsm.at(c.t);
    REQUIRE(p.state == c.s);
    REQUIRE(p.phase == Approx(c.phase).margin(1e-9));
    REQUIRE(p.lastSwitchTime == Approx(c.lastSwitch).margin(1e-9));
    REQUIRE(p.stance == c.stance);
    REQUIRE(p.doubleSupport == c.doubleSupport);
    REQUIRE(p.inContact(Side::Left) == (c.doubleSupport || c.stance == Side::Left));
    REQUIRE(p.inContact(Side::Right) == (c.doubleSupport || c.stance == Side::Right));
    REQUIRE(p.step == c.step);
    REQUIRE(p.phase >= 0.0);
    REQUIRE(p.phase < 1.0);
  }
  REQUIRE(fsm.at(1.30).nextStance == Side::Right);
  REQUIRE(fsm.at(1.15).nextStance == Side::Right);  // single support: the swing foot
  REQUIRE(fsm.at(1.75).nextStance == Side::Left);
  REQUIRE(fsm.at(1.2).stateDuration == Approx(0.30));
}

TEST_CASE("FSM: fixed-spring timing has no double support", "[control][fsm]") {
  const GaitFsm fsm(GaitTiming::fixedSpring(), 0.0, GaitState::RightSupport);
  REQUIRE(fsm.at(0.1).state == GaitState::RightSupport);
  REQUIRE(fsm.at(0.35).state == GaitState::LeftSupport);
  REQUIRE(fsm.at(0.35).lastSwitchTime == Approx(0.35));
  REQUIRE(fsm.at(0.69).state == GaitState::LeftSupport);
  REQUIRE(fsm.at(0.70).state == GaitState::RightSupport);
  REQUIRE(fsm.at(0.70).step == 2);
  // Scanning at 1 kHz: states strictly alternate, each lasting 350 ticks.
  int switches = 0;
  GaitState prev = fsm.at(0.0).state;
  for (int k = 1; k <= 7000; ++k) {
    const auto p = fsm.at(k * 1e-3);
    REQUIRE((p.state == GaitState::LeftSupport || p.state == GaitState::RightSupport));
    if (p.state != prev) ++switches, prev = p.state;
  }
  REQUIRE(switches == 20);
  // A double-support initial state is mapped to the single support that follows it.
  REQUIRE(GaitFsm(GaitTiming::fixedSpring(), 0.0, GaitState::DoubleSupportLeftToRight).at(0.0).state ==
          GaitState::RightSupport);
}

TEST_CASE("FSM: invalid timing is rejected, odd times give defined states", "[control][fsm]") {
  REQUIRE_THROWS_AS(GaitFsm(GaitTiming{0.0, 0.1}), std::invalid_argument);
  REQUIRE_THROWS_AS(GaitFsm(GaitTiming{0.3, -0.1}), std::invalid_argument);
  REQUIRE_THROWS_AS(GaitFsm(GaitTiming{std::nan(""), 0.1}), std::invalid_argument);
  const GaitFsm fsm;
  const auto p = fsm.at(std::nan(""));
  REQUIRE(p.state == GaitState::LeftSupport);
  REQUIRE(p.phase == 0.0);
  REQUIRE(fsm.at(1e6).phase < 1.0);
}

namespace {
// The swing-foot shape: lift-off, apex 0.1 m above the midpoint, touchdown; zero end velocities.
CubicSpline3d<> swingSpline() {
  CubicSpline3d<> s;
  const std::array<double, 3> t{0.0, 0.15, 0.30};
  const std::array<Vector3d, 3> p{Vector3d(0.0, 0.1, 0.0), Vector3d(0.15, 0.12, 0.1), Vector3d(0.3, 0.14, 0.0)};
  REQUIRE(s.fit(t, p, Vector3d::Zero(), Vector3d::Zero()) == SplineStatus::Ok);
  return s;
}
}  // namespace

TEST_CASE("Spline: interpolates, meets the end velocities, C2 at the knots", "[control][spline]") {
  const auto s = swingSpline();
  REQUIRE((s.evaluate(0.0).position - Vector3d(0.0, 0.1, 0.0)).norm() < 1e-14);
  REQUIRE((s.evaluate(0.15).position - Vector3d(0.15, 0.12, 0.1)).norm() < 1e-14);
  REQUIRE((s.evaluate(0.30).position - Vector3d(0.3, 0.14, 0.0)).norm() < 1e-14);
  REQUIRE(s.evaluate(0.0).velocity.norm() < 1e-14);
  REQUIRE(s.evaluate(0.30).velocity.norm() < 1e-14);
  REQUIRE(s.evaluate(0.15).velocity.z() == Approx(0.0).margin(1e-12));  // symmetric apex
  const double e = 1e-9;
  const auto left = s.evaluate(0.15 - e), right = s.evaluate(0.15 + e);
  REQUIRE((left.velocity - right.velocity).norm() < 1e-6);
  REQUIRE((left.acceleration - right.acceleration).norm() < 1e-5);
  // Beyond the ends the time is clamped.
  REQUIRE((s.evaluate(-1.0).position - s.evaluate(0.0).position).norm() == 0.0);
  REQUIRE((s.evaluate(5.0).position - s.evaluate(0.30).position).norm() == 0.0);
}

TEST_CASE("Spline: velocity and acceleration match finite differences", "[control][spline]") {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1.0, 1.0), du(0.05, 0.4);
  for (int trial = 0; trial < 20; ++trial) {
    const int k = 2 + trial % 6;
    std::array<double, 8> t{};
    std::array<Vector3d, 8> p{};
    t[0] = u(rng);
    for (int i = 0; i < k; ++i) {
      if (i > 0) t[i] = t[i - 1] + du(rng);
      p[i] = Vector3d(u(rng), u(rng), u(rng));
    }
    CubicSpline3d<8> s;
    const Vector3d v0(u(rng), u(rng), u(rng)), v1(u(rng), u(rng), u(rng));
    REQUIRE(s.fit(std::span<const double>(t.data(), k), std::span<const Vector3d>(p.data(), k), v0, v1) ==
            SplineStatus::Ok);
    REQUIRE((s.evaluate(t[0]).velocity - v0).norm() < 1e-12);
    REQUIRE((s.evaluate(t[k - 1]).velocity - v1).norm() < 1e-12);
    const double h = 1e-6;
    for (int j = 0; j < 50; ++j) {
      const double tt = t[0] + (t[k - 1] - t[0]) * (0.01 + 0.98 * j / 49.0);
      const auto a = s.evaluate(tt), plus = s.evaluate(tt + h), minus = s.evaluate(tt - h);
      const Vector3d fdV = romrl::testing::centralDifference(plus.position, minus.position, h);
      const Vector3d fdA = romrl::testing::centralDifference(plus.velocity, minus.velocity, h);
      REQUIRE((fdV - a.velocity).norm() < 1e-6 * (1.0 + a.velocity.norm()));
      REQUIRE((fdA - a.acceleration).norm() < 1e-4 * (1.0 + a.acceleration.norm()));
    }
    // Second derivative continuous at every interior knot.
    for (int i = 1; i < k - 1; ++i)
      REQUIRE((s.evaluate(t[i] - 1e-10).acceleration - s.evaluate(t[i] + 1e-10).acceleration).norm() < 1e-4);
  }
}

TEST_CASE("Spline: reproduces a straight constant-speed line exactly", "[control][spline]") {
  const std::array<double, 4> t{0.0, 0.1, 0.25, 0.4};
  std::array<Vector3d, 4> p{};
  const Vector3d a(0.1, -0.2, 0.3), v(1.0, 2.0, -0.5);
  for (int i = 0; i < 4; ++i) p[i] = a + v * t[i];
  CubicSpline3d<4> s;
  REQUIRE(s.fit(t, p, v, v) == SplineStatus::Ok);
  for (double tt : {0.05, 0.17, 0.33}) {
    REQUIRE((s.evaluate(tt).position - (a + v * tt)).norm() < 1e-14);
    REQUIRE(s.evaluate(tt).acceleration.norm() < 1e-11);
  }
}

TEST_CASE("Spline: invalid input is rejected and fitting allocates nothing", "[control][spline]") {
  CubicSpline3d<3> s;
  const std::array<double, 3> t{0.0, 0.2, 0.1};
  const std::array<Vector3d, 3> p{Vector3d::Zero(), Vector3d::Ones(), Vector3d::Zero()};
  REQUIRE(s.fit(t, p, Vector3d::Zero(), Vector3d::Zero()) == SplineStatus::InvalidInput);  // not increasing
  const std::array<double, 4> t4{0.0, 0.1, 0.2, 0.3};
  const std::array<Vector3d, 4> p4{};
  REQUIRE(s.fit(t4, p4, Vector3d::Zero(), Vector3d::Zero()) == SplineStatus::InvalidInput);  // over capacity
  const std::array<double, 1> t1{0.0};
  const std::array<Vector3d, 1> p1{};
  REQUIRE(s.fit(t1, p1, Vector3d::Zero(), Vector3d::Zero()) == SplineStatus::InvalidInput);
  std::array<Vector3d, 3> pn = p;
  pn[1].x() = std::nan("");
  const std::array<double, 3> tok{0.0, 0.1, 0.2};
  REQUIRE(s.fit(tok, pn, Vector3d::Zero(), Vector3d::Zero()) == SplineStatus::InvalidInput);
  REQUIRE(s.knots() == 0);  // nothing fitted yet: evaluate gives zeros
  REQUIRE(s.evaluate(0.1).position.norm() == 0.0);

  romrl::test::AllocationScope scope;
  const auto status = s.fit(tok, p, Vector3d::Zero(), Vector3d::Zero());
  const auto sample = s.evaluate(0.05);
  REQUIRE(scope.count() == 0);
  REQUIRE(status == SplineStatus::Ok);
  REQUIRE(sample.position.allFinite());
}
