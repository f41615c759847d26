#pragma once
// The bad-input part of the RobotSimulator contract, checked the same way for every
// simulator (romrl::Simulator, SimbodyNativeSimulator, MujocoSimulator): a NaN in the
// state, a controller that throws and a robot without torques each end in a defined
// outcome, never a crash, a hang or an exception, and the simulator stays usable after
// each. A simulator's own cases (its options, its numbers) stay in its test.
//
//   romrl::testing::checkBadInputContract(sim, pose.q, pose.v, /*nanIndex=*/10);
#include <catch2/catch.hpp>

#include <Eigen/Core>

#include <cmath>
#include <stdexcept>

#include "romrl/sim/simulator_concept.hpp"

namespace romrl::testing {

template <RobotSimulator S>
void checkBadInputContract(S& sim, const Eigen::VectorXd& q, const Eigen::VectorXd& v, Eigen::Index nanIndex) {
  INFO("the RobotSimulator contract's bad inputs");
  // A state with a NaN: Diverged at once, with a reason.
  Eigen::VectorXd bad = q;
  bad[nanIndex] = std::nan("");
  CHECK(sim.setState(bad, v) == Outcome::Diverged);
  CHECK(sim.outcome() == Outcome::Diverged);
  CHECK_FALSE(sim.message().empty());

  // A good state afterwards starts over.
  REQUIRE(sim.setState(q, v) == Outcome::Running);

  // A controller that throws ends the rollout as Diverged; nothing propagates.
  auto thrower = [](double, const Eigen::VectorXd&, const Eigen::VectorXd&, Eigen::Ref<Eigen::VectorXd>) {
    throw std::runtime_error("boom");
  };
  Outcome thrown = Outcome::Running;
  CHECK_NOTHROW(thrown = sim.stepTo(sim.time() + 0.01, thrower));
  CHECK(thrown == Outcome::Diverged);

  // No torques at all: the robot collapses and the rollout ends before its time, not a hang.
  REQUIRE(sim.setState(q, v) == Outcome::Running);
  auto limp = [](double, const Eigen::VectorXd&, const Eigen::VectorXd&, Eigen::Ref<Eigen::VectorXd> u) { u.setZero(); };
  const double t0 = sim.time();
  CHECK(sim.stepTo(t0 + 3.0, limp) != Outcome::Running);
  CHECK(sim.time() < t0 + 3.0);
  CHECK(sim.u().isZero());
}

}  // namespace romrl::testing
