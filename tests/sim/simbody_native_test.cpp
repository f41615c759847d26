// Simbody-native Cassie (SimbodyNativeSimulator): same model, Simbody's own integrator.
#include <catch2/catch.hpp>

#include "romrl/sim.hpp"
#include "romrl/sim/simbody_native.hpp"

using namespace romrl;

TEST_CASE("Simbody-native Cassie: mass matrix is CassieModel's without reflected inertia", "[sim][simbody_native]") {
  const Cassie m;
  SimbodyNativeSimulator<> sim(m);
  const StandingPose pose = standingPose(m, 0.0);
  auto d = m.makeData();
  m.setState(d, pose.q, pose.v);
  Eigen::MatrixXd Mnative(m.nv(), m.nv());
  sim.massMatrix(pose.q, Mnative);
  const Eigen::MatrixXd Mrigid = m.massMatrix(d) - Eigen::MatrixXd(m.reflectedInertia().asDiagonal());
  CHECK((Mnative - Mrigid).cwiseAbs().maxCoeff() < 1e-10 * Mrigid.cwiseAbs().maxCoeff());
  // The difference Simbody cannot express: 0.038-0.093 kg·m² on the 10 motor joints.
  CHECK((m.massMatrix(d) - Mnative).diagonal().sum() == Approx(m.reflectedInertia().sum()));
  CHECK(m.reflectedInertia().maxCoeff() > 0.09);
}

TEST_CASE("Simbody-native Cassie stands 1 s on flat ground with RungeKuttaMerson", "[sim][simbody_native]") {
  const Cassie m;
  SimbodyNativeOptions opt;
  opt.integrator = SimbodyIntegrator::RungeKuttaMerson;
  opt.accuracy = 1e-3;
  opt.contact.transitionVelocity = 0.2;  // the fast setting: keeps the test short
  SimbodyNativeSimulator<> sim(m, opt);
  const StandingPose pose = standingPose(m, 0.0);
  StandController<> ctrl(m, pose.q, pose.u);
  REQUIRE(sim.setState(pose.q, pose.v) == Outcome::Running);
  const Outcome o = sim.stepTo(1.0, ctrl);
  INFO(sim.message());
  CHECK(o == Outcome::Running);
  CHECK(sim.time() == Approx(1.0));
  CHECK(sim.maxRodError() < opt.accuracy);
  CHECK(sim.maxRodError() < 1e-4);
  CHECK(sim.maxPenetration() > 2e-4);  // carries the weight on the compliant contact
  CHECK(sim.maxPenetration() < 5e-3);
  CHECK(std::abs(sim.q()[6] - 0.85) < 0.03);
  CHECK(sim.steps() >= 1000);
}

TEST_CASE("Simbody-native Cassie: bad input and a throwing controller give defined outcomes", "[sim][simbody_native]") {
  const Cassie m;
  SimbodyNativeSimulator<> sim(m);
  const StandingPose pose = standingPose(m, 0.0);
  Eigen::VectorXd q = pose.q;
  q[7] = std::nan("");
  CHECK(sim.setState(q, pose.v) == Outcome::Diverged);
  REQUIRE(sim.setState(pose.q, pose.v) == Outcome::Running);
  auto thrower = [](double, const Eigen::VectorXd&, const Eigen::VectorXd&, Eigen::Ref<Eigen::VectorXd>) {
    throw std::runtime_error("boom");
  };
  CHECK(sim.stepTo(0.01, thrower) == Outcome::Diverged);
  // No torques at all: the robot collapses and the rollout ends as Fallen, not a hang.
  REQUIRE(sim.setState(pose.q, pose.v) == Outcome::Running);
  auto limp = [](double, const Eigen::VectorXd&, const Eigen::VectorXd&, Eigen::Ref<Eigen::VectorXd> u) { u.setZero(); };
  const Outcome o = sim.stepTo(3.0, limp);
  CHECK(o != Outcome::Running);
  CHECK(sim.time() < 3.0);
}
