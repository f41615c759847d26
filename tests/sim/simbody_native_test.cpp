// Simbody-native Cassie (SimbodyNativeSimulator): same model, Simbody's own integrator.
#include <catch2/catch.hpp>

#include "romrl/sim.hpp"
#include "romrl/sim/simbody_native.hpp"
#include "support/cassie_models.hpp"
#include "support/simulator_contract.hpp"

using namespace romrl;
using romrl::testing::checkBadInputContract;
using romrl::testing::springed;
using romrl::testing::StandingStart;

TEST_CASE("Simbody-native Cassie: mass matrix is CassieModel's without reflected inertia", "[sim][simbody_native]") {
  const Cassie& m = springed();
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
  const Cassie& m = springed();
  SimbodyNativeOptions opt;
  opt.integrator = SimbodyIntegrator::RungeKuttaMerson;
  opt.accuracy = 1e-3;
  opt.contact.transitionVelocity = 0.2;  // the fast setting: keeps the test short
  SimbodyNativeSimulator<> sim(m, opt);
  StandingStart<> standing(m, 0.0);
  auto& [pose, ctrl] = standing;
  REQUIRE(standing.start(sim) == Outcome::Running);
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
  const Cassie& m = springed();
  SimbodyNativeSimulator<> sim(m);
  const StandingPose pose = standingPose(m, 0.0);
  checkBadInputContract(sim, pose.q, pose.v, 7);  // NaN state, throwing controller, no torques
  // A control period below the minimum step is refused, not an assertion in Simbody.
  SimbodyNativeOptions tiny;
  tiny.controlPeriod = 1e-12;
  SimbodyNativeSimulator<> bad(m, tiny);
  CHECK(bad.setState(pose.q, pose.v) == Outcome::Diverged);
  CHECK(bad.message().find("controlPeriod") != std::string::npos);
}

// ---- Like for like: SimbodyNativeOptions::likeForLike() against the project's model ----

namespace {

// v̇ of CassieModel's equations of motion, M v̇ + h = B u + f, G v̇ + J̇v = 0 (KKT), with M
// optionally without the reflected inertia and h optionally without gravity.
Eigen::VectorXd modelAcceleration(const Cassie& m, Cassie::Data& d, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                  const Eigen::VectorXd& u, const Eigen::VectorXd& f, bool armature = true,
                                  bool gravity = true) {
  m.setState(d, q, v);
  Eigen::MatrixXd M = m.massMatrix(d);
  if (!armature) M -= Eigen::MatrixXd(m.reflectedInertia().asDiagonal());
  Eigen::VectorXd h(m.nv()), g(m.nv());
  m.biasForces(d, h);
  if (!gravity) {
    m.gravityForces(d, g);
    h -= g;
  }
  Eigen::MatrixXd B(m.nv(), m.nu()), G(2, m.nv());
  m.actuationMatrix(B);
  m.loopConstraintJacobian(d, G);
  Eigen::VectorXd jd(2);
  m.loopConstraintJdotV(d, jd);
  const int n = m.nv();
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + 2, n + 2);
  K.topLeftCorner(n, n) = M;
  K.topRightCorner(n, 2) = G.transpose();
  K.bottomLeftCorner(2, n) = G;
  Eigen::VectorXd r(n + 2);
  r << B * u - h + f, -jd;
  return K.partialPivLu().solve(r).head(n);
}

// A state on the rods (projected by romrl::Simulator) with every joint moving.
void movingState(const Cassie& m, double lift, Eigen::VectorXd& q, Eigen::VectorXd& v) {
  const StandingPose pose = standingPose(m, 0.0);
  q = pose.q;
  q[6] += lift;
  v = Eigen::VectorXd::Zero(m.nv());
  for (int i = 0; i < m.nv(); ++i) v[i] = 0.15 * std::sin(1.7 * i + 0.3);
  SimulatorOptions so;
  so.contactEnabled = false;
  Simulator<> ps(m, so);
  REQUIRE(ps.setState(q, v) == Outcome::Running);
  q = ps.q();
  v = ps.v();
}

}  // namespace

TEST_CASE("Like for like: M with rotors equals CassieModel's M with reflected inertia", "[sim][simbody_native][like]") {
  const Cassie& m = springed();
  SimbodyNativeSimulator<> sim(m, SimbodyNativeOptions::likeForLike());
  CHECK(sim.rotors() == 10);
  Eigen::VectorXd q, v;
  movingState(m, 0.3, q, v);
  auto d = m.makeData();
  m.setState(d, q, v);
  Eigen::MatrixXd M(m.nv(), m.nv());
  sim.massMatrix(q, M);
  const Eigen::MatrixXd& Mm = m.massMatrix(d);
  CHECK((M - Mm).cwiseAbs().maxCoeff() < 1e-12 * Mm.cwiseAbs().maxCoeff());
  // q() and v() keep the model's layout (the rotors' coordinates come after it).
  REQUIRE(sim.setState(q, v) == Outcome::Running);
  CHECK(sim.q().size() == m.nq());
  CHECK((sim.q() - q).cwiseAbs().maxCoeff() < 1e-9);
  CHECK((sim.v() - v).cwiseAbs().maxCoeff() < 1e-9);
}

TEST_CASE("Like for like: accelerations in the air are the model's (gravity, springs, damping, rods, each motor)",
          "[sim][simbody_native][like]") {
  // The open-loop difference between the two simulators, reduced to one term: the default
  // native model is CassieModel's dynamics without the reflected inertia, to round-off,
  // and with the rotors it is CassieModel's dynamics.
  const Cassie& m = springed();
  auto d = m.makeData();
  Eigen::VectorXd q, v;
  movingState(m, 1.0, q, v);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(m.nv());
  for (bool gravity : {true, false}) {
    SimbodyNativeOptions plain;
    plain.gravity = gravity;
    SimbodyNativeSimulator<> native(m, plain);
    SimulatorOptions so;
    so.gravity = gravity;
    SimbodyNativeSimulator<> like(m, SimbodyNativeOptions::likeForLike(so));
    Eigen::VectorXd an0(m.nv()), al0(m.nv()), an(m.nv()), al(m.nv());
    const Eigen::VectorXd u0 = Eigen::VectorXd::Zero(m.nu());
    REQUIRE(native.acceleration(q, v, u0, an0));
    REQUIRE(like.acceleration(q, v, u0, al0));
    const Eigen::VectorXd m0 = modelAcceleration(m, d, q, v, u0, zero, true, gravity);
    const Eigen::VectorXd r0 = modelAcceleration(m, d, q, v, u0, zero, false, gravity);
    INFO("gravity " << gravity);
    CHECK((al0 - m0).cwiseAbs().maxCoeff() < 1e-9 * m0.cwiseAbs().maxCoeff());
    CHECK((an0 - r0).cwiseAbs().maxCoeff() < 1e-9 * r0.cwiseAbs().maxCoeff());
    CHECK((an0 - m0).cwiseAbs().maxCoeff() > 1e3);  // rad/s²: what the missing inertia does
    for (int k = 0; k < m.nu(); ++k) {
      Eigen::VectorXd u = u0;
      u[k] = 10.0;  // N·m on one motor: its column of B, with the sign and the order
      REQUIRE(native.acceleration(q, v, u, an));
      REQUIRE(like.acceleration(q, v, u, al));
      const Eigen::VectorXd dm = modelAcceleration(m, d, q, v, u, zero, true, gravity) - m0;
      const Eigen::VectorXd dr = modelAcceleration(m, d, q, v, u, zero, false, gravity) - r0;
      INFO("motor " << m.actuatorName(k));
      CHECK(((al - al0) - dm).cwiseAbs().maxCoeff() < 1e-8 * dm.cwiseAbs().maxCoeff());
      CHECK(((an - an0) - dr).cwiseAbs().maxCoeff() < 1e-8 * dr.cwiseAbs().maxCoeff());
    }
  }
}

TEST_CASE("Like for like: contact forces and joint limits are romrl::Simulator's", "[sim][simbody_native][like]") {
  const Cassie& m = springed();
  auto d = m.makeData();
  Eigen::VectorXd q, v;
  movingState(m, -0.002, q, v);  // 2 mm into the ground, feet sliding
  v[m.velocityIndex("base_vz")] = -0.05;  // and sinking (the rods do not involve the base)
  SimulatorOptions so;
  so.integrator = Integrator::RungeKutta4;
  so.timeStep = 1e-300;  // one step that leaves (q, v) as they are and reports f(q, v)
  so.controlPeriod = 1e-300;
  so.jointLimits = false;
  Simulator<> ps(m, so);
  REQUIRE(ps.setState(q, v) == Outcome::Running);
  REQUIRE(ps.step() == Outcome::Running);
  REQUIRE((ps.q() - q).cwiseAbs().maxCoeff() < 1e-15);
  const Simulator<>::ContactForces fp = ps.contactForces();
  REQUIRE(fp.row(2).minCoeff() > 10.0);                        // every point pushes
  REQUIRE(fp.topRows(2).colwise().norm().minCoeff() > 1.0);  // and rubs
  SimulatorOptions sameLaw;
  sameLaw.jointLimits = false;
  SimbodyNativeSimulator<> like(m, SimbodyNativeOptions::likeForLike(sameLaw));
  REQUIRE(like.setState(q, v) == Outcome::Running);
  REQUIRE((like.q() - q).cwiseAbs().maxCoeff() < 1e-12);
  const Eigen::Matrix<double, 3, 4> fn = like.contactForces();
  CHECK((fn - fp).cwiseAbs().maxCoeff() < 1e-9 * fp.cwiseAbs().maxCoeff());
  // Accelerations with the contact forces applied through the model's point Jacobians.
  Eigen::VectorXd f = Eigen::VectorXd::Zero(m.nv());
  Eigen::MatrixXd J(3, m.nv());
  m.setState(d, q, v);
  for (int i = 0; i < 4; ++i) {
    m.pointJacobian(d, m.toeBody(sideAt(i / 2)), i % 2 == 0 ? Cassie::toeFront() : Cassie::toeRear(), J);
    f += J.transpose() * fp.col(i);
  }
  const Eigen::VectorXd u = Eigen::VectorXd::Zero(m.nu());
  Eigen::VectorXd a(m.nv());
  REQUIRE(like.acceleration(q, v, u, a));
  const Eigen::VectorXd am = modelAcceleration(m, d, q, v, u, f);
  CHECK((a - am).cwiseAbs().maxCoeff() < 1e-9 * am.cwiseAbs().maxCoeff());

  // Joint limits: a knee spring and a toe beyond their limits, one moving further in.
  SimulatorOptions sl;
  sl.contactEnabled = false;
  SimbodyNativeSimulator<> limited(m, SimbodyNativeOptions::likeForLike(sl));
  Eigen::VectorXd ql, vl;
  movingState(m, 1.0, ql, vl);
  const int ks = m.velocityIndex("knee_joint_left"), toe = m.velocityIndex("toe_right");
  ql[ks + 1] = m.lowerLimits()[ks] - 0.01;
  vl[ks] = -0.2;
  ql[toe + 1] = m.upperLimits()[toe] + 0.02;
  vl[toe] = -0.3;  // leaving the limit: spring only
  Eigen::VectorXd fl = Eigen::VectorXd::Zero(m.nv());
  fl[ks] = sl.limitStiffness * 0.01 + sl.limitDamping * 0.2;
  fl[toe] = -sl.limitStiffness * 0.02;
  REQUIRE(limited.acceleration(ql, vl, u, a));
  const Eigen::VectorXd aml = modelAcceleration(m, d, ql, vl, u, fl);
  CHECK((a - aml).cwiseAbs().maxCoeff() < 1e-9 * aml.cwiseAbs().maxCoeff());
  CHECK((a - modelAcceleration(m, d, ql, vl, u, Eigen::VectorXd::Zero(m.nv()))).cwiseAbs().maxCoeff() > 1e2);
}

TEST_CASE("Like for like: one 1 ms tick in the air agrees with the project's RK4 to 1e-5 rad/s",
          "[sim][simbody_native][like]") {
  // The open-loop check: same state, same torques, one tick. The default native
  // model differs by several rad/s (the reflected inertia); like for like, by its error.
  const Cassie& m = springed();
  const StandingPose pose = standingPose(m, 0.0);
  Eigen::VectorXd q, v;
  movingState(m, 1.0, q, v);
  Eigen::VectorXd u = pose.u;
  for (int i = 0; i < m.nu(); ++i) u[i] += 20.0 * ((i * 7) % 5 - 2);
  auto hold = [&](double, const Eigen::VectorXd&, const Eigen::VectorXd&, Eigen::Ref<Eigen::VectorXd> uu) { uu = u; };
  SimulatorOptions so;
  so.contactEnabled = false;
  SimulatorOptions sr = so;
  sr.integrator = Integrator::RungeKutta4;
  sr.timeStep = 1e-5;
  Simulator<> ref(m, sr);
  REQUIRE(ref.setState(q, v) == Outcome::Running);
  REQUIRE(ref.stepTo(1e-3, hold) == Outcome::Running);
  SimbodyNativeSimulator<> like(m, SimbodyNativeOptions::likeForLike(so));
  REQUIRE(like.setState(q, v) == Outcome::Running);
  REQUIRE(like.stepTo(1e-3, hold) == Outcome::Running);
  SimbodyNativeOptions plain;
  plain.contactEnabled = false;
  SimbodyNativeSimulator<> native(m, plain);
  REQUIRE(native.setState(q, v) == Outcome::Running);
  REQUIRE(native.stepTo(1e-3, hold) == Outcome::Running);
  CHECK((like.v() - ref.v()).cwiseAbs().maxCoeff() < 1e-5);
  CHECK((like.q() - ref.q()).cwiseAbs().maxCoeff() < 1e-8);
  CHECK((native.v() - ref.v()).cwiseAbs().maxCoeff() > 1.0);
}

TEST_CASE("Leaf springs: the 1 ms step follows the springs' oscillation; taken implicit (θ = 1) it damps them",
          "[sim][simbody_native][like]") {
  // docs/sim.md: an implicit spring is damped by k·h (1.5 N·m·s/rad at the knee, 15× the
  // URDF's 0.1), which shortened the walk's strides by 2 cm. Falling freely with the motors
  // off (gravity moves no joint then), the knee springs set ringing at 1 rad/s, 100 ms
  // against RK4 at 10 µs: the default explicit springs (θ = 0) follow the oscillation;
  // θ = 1 loses part of it.
  const Cassie& m = springed();
  Eigen::VectorXd q, v;
  movingState(m, 1.0, q, v);
  for (const char* j : {"knee_joint_left", "knee_joint_right"}) v[m.velocityIndex(j)] = 1.0;  // rad/s
  auto off = [](double, const Eigen::VectorXd&, const Eigen::VectorXd&, Eigen::Ref<Eigen::VectorXd> uu) { uu.setZero(); };
  auto run = [&](SimulatorOptions so) {
    so.contactEnabled = false;
    Simulator<> sim(m, so);
    REQUIRE(sim.setState(q, v) == Outcome::Running);
    Eigen::VectorXd knee(101);
    const int k = m.velocityIndex("knee_joint_left");
    knee[0] = sim.v()[k];
    for (int i = 1; i <= 100; ++i) {
      REQUIRE(sim.stepTo(1e-3 * i, off) == Outcome::Running);
      knee[i] = sim.v()[k];
    }
    return knee;
  };
  SimulatorOptions ref;
  ref.integrator = Integrator::RungeKutta4;
  ref.timeStep = 1e-5;
  SimulatorOptions implicit;
  implicit.springImplicitness = 1.0;
  const Eigen::VectorXd r = run(ref), e = run(SimulatorOptions{}), i = run(implicit);
  const double errExplicit = (e - r).cwiseAbs().maxCoeff(), errImplicit = (i - r).cwiseAbs().maxCoeff();
  INFO("knee-spring velocity error over 100 ms: explicit " << errExplicit << ", implicit " << errImplicit
                                                           << " rad/s; reference peak " << r.cwiseAbs().maxCoeff());
  CHECK(errExplicit < 0.5 * errImplicit);
  // The oscillation's energy: the implicit step loses more of it than the reference.
  CHECK(i.tail(50).squaredNorm() < r.tail(50).squaredNorm());
}
