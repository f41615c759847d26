// Swing-foot and regularization trajectories (Simbody-free).
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "romrl/control/trajectories/regularization.hpp"
#include "romrl/control/trajectories/swing_foot.hpp"
#include "support/alloc_counter.hpp"
#include "support/finite_differences.hpp"

using namespace romrl::control;

TEST_CASE("swing foot: through lift-off, apex and touchdown, at rest at both ends", "[trajectories]") {
  SwingFootTrajectory sw;
  const Eigen::Vector3d a(-0.1, 0.2, -0.8), b(0.15, 0.25, -0.8);
  REQUIRE(sw.fit(1.0, 0.3, a, b));
  CHECK((sw.sample(1.0).position - a).norm() < 1e-12);
  CHECK((sw.sample(1.3).position - b).norm() < 1e-12);
  CHECK(sw.sample(1.0).velocity.norm() < 1e-12);
  CHECK(sw.sample(1.3).velocity.norm() < 1e-12);
  CHECK(sw.sample(1.15).position.z() == Approx(-0.7).margin(1e-12));  // 0.1 m apex
  CHECK(sw.sample(1.15).position.x() == Approx(0.025).margin(1e-12));
  // Clamped outside the step.
  CHECK((sw.sample(5.0).position - b).norm() < 1e-12);
  // Velocity and acceleration are the derivatives of the position (central differences).
  using romrl::testing::centralDerivative;
  for (double t : {1.03, 1.1, 1.2, 1.27}) {
    const Eigen::Vector3d vfd = centralDerivative([&](double s) { return sw.sample(s).position; }, t);
    CHECK((vfd - sw.sample(t).velocity).norm() < 1e-6);
  }
  const Eigen::Vector3d afd = centralDerivative([&](double s) { return sw.sample(s).velocity; }, 1.1);
  CHECK((afd - sw.sample(1.1).acceleration).norm() < 1e-4);
  // Feed-forward z acceleration dropped after 3T/4; z gain 1 → 1 → 0.3.
  CHECK(sw.sample(1.25).acceleration.z() == 0.0);
  CHECK(sw.sample(1.2).acceleration.z() != 0.0);
  CHECK(sw.zGainScale(1.1) == 1.0);
  CHECK(sw.zGainScale(1.225) == Approx(0.65));
  CHECK(sw.zGainScale(1.3) == Approx(0.3));
}

TEST_CASE("swing foot: slope-adaptive apex, invalid input keeps the previous fit, no allocation", "[trajectories]") {
  SwingFootTrajectory sw;
  const Eigen::Vector3d a(0, 0, 0), b(0.2, 0, 0);
  REQUIRE(sw.fit(0.0, 0.3, a, b, 0.1, 0.5));
  CHECK(sw.sample(0.15).position.z() == Approx(0.15));  // 0.1 + 0.5·0.1
  REQUIRE(sw.fit(0.0, 0.3, a, b, 0.1, -0.5));
  CHECK(sw.sample(0.15).position.z() == Approx(0.05));
  REQUIRE(sw.fit(0.0, 0.3, a, b, 0.5, 0.5));
  CHECK(sw.sample(0.15).position.z() == Approx(0.25));  // clamped
  CHECK_FALSE(sw.fit(0.0, 0.0, a, b));
  CHECK_FALSE(sw.fit(0.0, 0.3, a, Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN())));
  CHECK(sw.sample(0.15).position.z() == Approx(0.25));
  romrl::test::AllocationScope scope;
  double sum = 0;
  for (int k = 0; k < 100; ++k) {
    sw.fit(0.01 * k, 0.3, a, b);
    sum += sw.sample(0.01 * k + 0.1).position.z();
  }
  CHECK(scope.count() == 0);
  CHECK(sum > 0);
}

TEST_CASE("regularization trajectories: ramps, heading, toe", "[trajectories]") {
  CHECK(phaseRamp(0.0, 0.0, 1.0) == 0.0);
  CHECK(phaseRamp(0.25, 0.0, 1.0) == Approx(0.5));
  CHECK(phaseRamp(0.7, 0.5, 1.0) == 1.0);
  CHECK(phaseRamp(-1.0, 0.5, 1.0) == 0.5);
  const HeadingTarget h = headingTarget(0.3, 0.45, 0.0);
  CHECK(h.yaw == Approx(0.345));
  CHECK(h.rate == 0.45);
  CHECK(headingTarget(0.0, 0.0, 0.2).yaw == Approx(0.2));
  CHECK(swingToeTarget(-1.5, 0.1) == Approx(-1.5 + std::atan(0.1)));
}
