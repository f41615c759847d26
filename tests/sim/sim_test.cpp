#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "romrl/sim.hpp"
#include "support/alloc_counter.hpp"
#include "support/cassie_models.hpp"
#include "support/simulator_contract.hpp"

using namespace romrl;

namespace {
using romrl::testing::checkBadInputContract;
using romrl::testing::springed;
using romrl::testing::StandingStart;
}  // namespace

TEST_CASE("standing pose: IK, closed rods, static balance", "[sim]") {
  const auto& m = springed();
  for (double incline : {0.0, 0.1}) {
    INFO("incline " << incline);
    const StandingPose pose = standingPose(m, incline);
    CHECK(pose.converged);
    auto d = m.makeData();
    m.setState(d, pose.q, pose.v);
    CHECK(m.loopConstraintError(d).cwiseAbs().maxCoeff() < 1e-9);
    CHECK(m.pointPosition(d, m.pelvisBody(), Eigen::Vector3d::Zero()).z() == Approx(0.85));
    const double fz = pose.contactForces.row(2).sum();
    CHECK(fz == Approx(m.totalMass() * 9.81).epsilon(1e-6));
    CHECK(pose.u.cwiseAbs().maxCoeff() < 100);  // static torques well inside the motor limits
  }
}

namespace {
struct StandRun {
  Outcome outcome;
  double creep;       // m, max toe-origin displacement
  double maxPen;
  double maxRod;
  Eigen::VectorXd q;
};
template <class V = Springed>
StandRun stand(const CassieModel<V>& m, double incline, double T, SimulatorOptions opt = {}) {
  opt.incline = incline;
  Simulator<V> sim(m, opt);
  StandingStart<V> standing(m, incline);
  auto& [pose, ctrl] = standing;
  REQUIRE(standing.start(sim) == Outcome::Running);
  auto d = m.makeData();
  auto toes = [&] {
    m.setState(d, sim.q(), sim.v());
    Eigen::Matrix<double, 3, 2> p;
    for (int s = 0; s < 2; ++s) p.col(s) = m.pointPosition(d, m.toeBody(sideAt(s)), Cassie::toeMid());
    return p;
  };
  sim.stepTo(0.5, ctrl);  // settle onto the contact compliance
  const auto p0 = toes();
  const Outcome o = sim.stepTo(T, ctrl);
  return {o, (toes() - p0).colwise().norm().maxCoeff(), sim.maxPenetration(), sim.maxRodError(), sim.q()};
}
}  // namespace

TEST_CASE("the stand controller keeps Cassie up 5 s on flat ground and on a 0.1 rad incline", "[sim]") {
  const auto& m = springed();
  for (double incline : {0.0, 0.1}) {
    INFO("incline " << incline);
    const StandRun r = stand(m, incline, 5.5);
    CHECK(r.outcome == Outcome::Running);
    CHECK(r.creep < 5e-3);       // foot creep over 5 s
    CHECK(r.maxPen > 2e-4);      // millimetre-range penetration
    CHECK(r.maxPen < 3e-3);
    CHECK(r.maxRod < 1e-6);
    CHECK(std::abs(r.q[6] - 0.85) < 0.02);
  }
  const CassieFixedSpring f;
  CHECK(stand(f, 0.0, 2.0).outcome == Outcome::Running);
}

TEST_CASE("spring deflections under the robot's weight: sign and size", "[sim]") {
  const auto& m = springed();
  const StandingPose pose = standingPose(m, 0.0);
  const StandRun r = stand(m, 0.0, 1.5);
  REQUIRE(r.outcome == Outcome::Running);
  for (const char* j : {"knee_joint_left", "knee_joint_right", "ankle_spring_joint_left", "ankle_spring_joint_right"}) {
    INFO(j);
    const int i = m.positionIndex(j);
    // Compressed (negative) by tens of milliradians: spring torque −k·q balances the load.
    CHECK(pose.q[i] < -0.02);
    CHECK(pose.q[i] > -0.08);
    // The simulated standing robot settles at the static-balance deflection.
    CHECK(std::abs(r.q[i] - pose.q[i]) < 0.01);
  }
  // Knee spring torque ≈ 1500·0.046 N·m, heel ≈ 1250·0.038 N·m.
  CHECK(1500 * -pose.q[m.positionIndex("knee_joint_left")] == Approx(69).margin(15));
  CHECK(1250 * -pose.q[m.positionIndex("ankle_spring_joint_left")] == Approx(48).margin(15));
}

TEST_CASE("rods hold through a 2 s passive drop", "[sim]") {
  const auto& m = springed();
  SimulatorOptions opt;
  opt.stopOnFall = false;
  Simulator<> sim(m, opt);
  StandingPose pose = standingPose(m, 0.0);
  pose.q[6] += 0.1;  // 10 cm above the ground, no torque
  REQUIRE(sim.setState(pose.q, pose.v) == Outcome::Running);
  const Outcome o = sim.stepTo(2.0, [](double, const Eigen::VectorXd&, const Eigen::VectorXd&, Eigen::Ref<Eigen::VectorXd> u) { u.setZero(); });
  CHECK(o == Outcome::Running);
  CHECK(sim.time() == Approx(2.0));
  CHECK(sim.maxRodError() < 1e-6);
  CHECK(sim.q()[6] < 0.6);  // it did collapse
}

TEST_CASE("energy is conserved (< 1e-4 relative over 2 s) with damping, contact and limits off", "[sim]") {
  const auto& m = springed();
  SimulatorOptions opt;
  opt.integrator = Integrator::RungeKutta4;
  opt.timeStep = 2.5e-4;
  opt.controlPeriod = 2.5e-4;
  opt.contactEnabled = false;
  opt.jointDamping = false;
  opt.jointLimits = false;
  opt.stopOnFall = false;
  opt.saturate = false;
  opt.rodProjectionThreshold = 1e-12;
  Simulator<> sim(m, opt);
  const StandingPose pose = standingPose(m, 0.0);
  std::srand(11);
  Eigen::VectorXd v = 0.5 * Eigen::VectorXd::Random(m.nv());
  REQUIRE(sim.setState(pose.q, v) == Outcome::Running);
  const double e0 = sim.totalEnergy();
  double worst = 0;
  const auto zero = [](double, const Eigen::VectorXd&, const Eigen::VectorXd&, Eigen::Ref<Eigen::VectorXd> u) { u.setZero(); };
  for (int k = 1; k <= 20; ++k) {
    REQUIRE(sim.stepTo(0.1 * k, zero) == Outcome::Running);
    worst = std::max(worst, std::abs(sim.totalEnergy() - e0));
  }
  // Relative to the energy that moves: kinetic energy plus the potential range is
  // about the initial kinetic energy; use |E0| (gravity reference z = 0) as the scale.
  INFO("E0 " << e0 << " worst drift " << worst);
  CHECK(worst / std::abs(e0) < 1e-4);
}

TEST_CASE("on an incline the robot sticks or slides as mu predicts", "[sim]") {
  const auto& m = springed();
  const double gamma = 0.3;  // tan = 0.309
  for (double mu : {0.6, 0.15}) {
    INFO("mu " << mu);
    SimulatorOptions opt;
    opt.incline = gamma;
    opt.contact.friction = mu;
    Simulator<> sim(m, opt);
    StandingStart<> standing(m, gamma);
    auto& [pose, ctrl] = standing;
    REQUIRE(standing.start(sim) == Outcome::Running);
    const Eigen::Vector3d n(std::sin(gamma), 0, std::cos(gamma)), down(std::cos(gamma), 0, -std::sin(gamma));
    auto d = m.makeData();
    for (double t : {0.05, 0.1}) {
      REQUIRE(sim.stepTo(t, ctrl) == Outcome::Running);
      const Eigen::Vector3d F = sim.contactForces().rowwise().sum();
      const double ratio = -F.dot(down) / F.dot(n);  // friction / normal, over all feet
      m.setState(d, sim.q(), sim.v());
      const double slip = m.pointVelocity(d, m.toeBody(Side::Left), Cassie::toeMid()).dot(down);
      if (mu > std::tan(gamma)) {
        CHECK(ratio == Approx(std::tan(gamma)).epsilon(0.05));  // static: friction carries the slope
        CHECK(std::abs(slip) < 2e-3);                             // sticks
      } else {
        CHECK(ratio == Approx(mu).epsilon(0.03));  // kinetic: friction saturates at μ·N
        CHECK(slip > 0.05);                        // slides downhill
      }
    }
  }
}

TEST_CASE("simulator: no allocation per step, bad input gives a defined outcome", "[sim]") {
  const auto& m = springed();
  Simulator<> sim(m);
  StandingStart<> standing(m, 0.0);
  auto& [pose, ctrl] = standing;
  REQUIRE(standing.start(sim) == Outcome::Running);
  sim.stepTo(0.05, ctrl);
  {
    romrl::test::AllocationScope scope;
    sim.stepTo(0.1, ctrl);
    CHECK(scope.count() == 0);
  }
  checkBadInputContract(sim, pose.q, pose.v, 10);  // NaN state, throwing controller, no torques
  Eigen::VectorXd q = pose.q;
  q[10] = std::nan("");
  CHECK(sim.setState(q, pose.v) == Outcome::Diverged);
  CHECK(sim.step() == Outcome::Diverged);
  // Options that cannot be simulated: Diverged at setState, with the reason.
  for (auto bad : {+[](SimulatorOptions& o) { o.timeStep = 3e-4; }, +[](SimulatorOptions& o) { o.timeStep = -1e-3; },
                   +[](SimulatorOptions& o) { o.springImplicitness = 2.0; },
                   +[](SimulatorOptions& o) { o.contact.transitionVelocity = 0.0; },
                   +[](SimulatorOptions& o) { o.contact.stiffness = std::nan(""); }}) {
    SimulatorOptions o;
    bad(o);
    CHECK_FALSE(o.validate().empty());
    Simulator<> badSim(m, o);
    CHECK(badSim.setState(pose.q, pose.v) == Outcome::Diverged);
    CHECK(badSim.message().rfind("invalid options: ", 0) == 0);
    CHECK(badSim.step() == Outcome::Diverged);
  }
  CHECK(SimulatorOptions{}.validate().empty());
  // A wildly wrong configuration cannot be assembled or falls; never throws.
  q = pose.q;
  q[6] = 0.1;
  CHECK(sim.setState(q, pose.v) == Outcome::Fallen);
  // Huge torques are saturated to the motor limits.
  REQUIRE(sim.setState(pose.q, pose.v) == Outcome::Running);
  sim.setControl(Eigen::VectorXd::Constant(10, 1e6));
  CHECK(sim.u()[0] == 112.5);
  CHECK(sim.u()[4] == 195.2);
  CHECK(sim.u()[9] == 45.0);
}

TEST_CASE("the simulator's deferred velocity stage gives the numbers of a full setState", "[sim]") {
  // step() sets the model state with setStateLazy (the rod projection reads positions
  // only); every query of sim.data() must equal one on a state set from scratch (with the
  // model's kinematics source; the sources agree to rounding, tests/robot).
  const auto& m = springed();
  Simulator<> sim(m);
  StandingStart<> standing(m, 0.0);
  auto& [pose, ctrl] = standing;
  REQUIRE(standing.start(sim) == Outcome::Running);
  auto ref = m.makeData();
  Eigen::VectorXd h(m.nv()), hRef(m.nv()), gdv(2), gdvRef(2);
  int checked = 0;
  for (int k = 0; k < 100; ++k) {
    REQUIRE(sim.stepTo(sim.time() + 1e-3, ctrl) == Outcome::Running);
    m.setState(ref, sim.q(), sim.v());
    auto& d = sim.data();
    m.biasForces(d, h);
    m.biasForces(ref, hRef);
    m.loopConstraintJdotV(d, gdv);
    m.loopConstraintJdotV(ref, gdvRef);
    CHECK(h == hRef);
    CHECK(gdv == gdvRef);
    CHECK(m.massMatrix(d) == m.massMatrix(ref));
    CHECK(m.comVelocity(d) == m.comVelocity(ref));
    const int toe = m.toeBody(Side::Right);
    CHECK(m.pointJdotV(d, toe, Cassie::toeRear()) == m.pointJdotV(ref, toe, Cassie::toeRear()));
    ++checked;
  }
  CHECK(checked == 100);
}

TEST_CASE("the leaf-spring modes are slow enough for the explicit spring step (ω·h < 2 at 1 ms)", "[sim]") {
  // SimulatorOptions::springImplicitness = 0 takes the springs explicit (symplectic Euler),
  // stable while ω·h < 2. The modes: K v = ω² M v on the rods' null space at the standing
  // pose, the whole robot free (floating base, motors with their reflected inertia).
  const Cassie& m = springed();
  const StandingPose pose = standingPose(m, 0.0);
  auto d = m.makeData();
  m.setState(d, pose.q, Eigen::VectorXd::Zero(m.nv()));
  const Eigen::MatrixXd M = m.massMatrix(d);
  Eigen::MatrixXd G(2, m.nv());
  m.loopConstraintJacobian(d, G);
  const Eigen::MatrixXd N = Eigen::FullPivLU<Eigen::MatrixXd>(G).kernel();
  const Eigen::MatrixXd K = m.jointStiffness().asDiagonal();
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> modes(N.transpose() * K * N, N.transpose() * M * N);
  REQUIRE(modes.info() == Eigen::Success);
  const double omega = std::sqrt(std::max(0.0, modes.eigenvalues().maxCoeff()));
  INFO("fastest spring mode " << omega << " rad/s");
  CHECK(omega > 50.0);                       // the springs are there
  CHECK(omega * SimulatorOptions{}.timeStep < 0.5);  // 241 rad/s: ω·h = 0.24, a margin of 8
}

TEST_CASE("rollout log writes a CSV with a header", "[sim]") {
  const auto& m = springed();
  Simulator<> sim(m);
  StandingStart<> standing(m, 0.0);
  auto& [pose, ctrl] = standing;
  REQUIRE(standing.start(sim) == Outcome::Running);
  RolloutLog log(100.0);
  sim.stepTo(0.2, ctrl, &log);
  CHECK(log.rows() == 21);
  CHECK(log.columns().size() == 1 + 23 + 22 + 10 + 12);
  CHECK(log.columns()[1] == "q_base_qw");
  CHECK(log.at(20, 0) == Approx(0.2));
  const std::string path = "test_sim_log.csv";
  REQUIRE(log.writeCsv(path));
  std::ifstream in(path);
  std::string header;
  std::getline(in, header);
  CHECK(header.rfind("t,q_base_qw,", 0) == 0);
  CHECK(header.find("f_right_rear_z") != std::string::npos);
  int lines = 0;
  for (std::string l; std::getline(in, l);) ++lines;
  CHECK(lines == 21);
  std::remove(path.c_str());
}
