// MujocoSimulator: the MJCF generated from romrl's Cassie against the model it came from
// (kinematics, M, bias forces, v̇, one tick), the q/v ↔ qpos/qvel map, and standing.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>

#include "romrl/sim.hpp"
#include "romrl/sim/mujoco.hpp"
#include "romrl/sim/simulator_kind.hpp"
#include "support/alloc_counter.hpp"
#include "support/cassie_models.hpp"
#include "support/simulator_contract.hpp"

using namespace romrl;
using romrl::testing::checkBadInputContract;
using romrl::testing::springed;
using romrl::testing::StandingStart;

namespace {

// v̇ of CassieModel's equations of motion, M v̇ + h = B u, with the rods (G v̇ + J̇v = 0,
// KKT) or without them.
Eigen::VectorXd modelAcceleration(const Cassie& m, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                  const Eigen::VectorXd& u, bool rods) {
  auto d = m.makeData();
  m.setState(d, q, v);
  const Eigen::MatrixXd M = m.massMatrix(d);
  Eigen::VectorXd h(m.nv());
  m.biasForces(d, h);
  Eigen::MatrixXd B(m.nv(), m.nu()), G(2, m.nv());
  m.actuationMatrix(B);
  if (!rods) return M.ldlt().solve(B * u - h);
  m.loopConstraintJacobian(d, G);
  Eigen::VectorXd jd(2);
  m.loopConstraintJdotV(d, jd);
  const int n = m.nv();
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + 2, n + 2);
  K.topLeftCorner(n, n) = M;
  K.topRightCorner(n, 2) = G.transpose();
  K.bottomLeftCorner(2, n) = G;
  Eigen::VectorXd r(n + 2);
  r << B * u - h, -jd;
  return K.partialPivLu().solve(r).head(n);
}

// The standing pose lifted by `lift`, turned and moving (every joint, the base too), on
// the rods (projected by romrl::Simulator).
void movingState(const Cassie& m, double lift, Eigen::VectorXd& q, Eigen::VectorXd& v) {
  const StandingPose pose = standingPose(m, 0.0);
  q = pose.q;
  const Eigen::Quaterniond turn(Eigen::AngleAxisd(0.4, Eigen::Vector3d(0.3, -0.5, 0.8).normalized()));
  q.head<4>() << turn.w(), turn.x(), turn.y(), turn.z();
  q[m.positionIndex("base_z")] += lift;
  v = Eigen::VectorXd::Zero(m.nv());
  for (int i = 0; i < m.nv(); ++i) v[i] = 0.15 * std::sin(1.7 * i + 0.3);
  SimulatorOptions so;
  so.contactEnabled = false;
  so.stopOnFall = false;
  Simulator<> ps(m, so);
  REQUIRE(ps.setState(q, v) == Outcome::Running);
  q = ps.q();
  v = ps.v();
}

MujocoOptions inTheAir() {
  MujocoOptions o;
  o.contactEnabled = false;
  o.stopOnFall = false;
  return o;
}

double relErr(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

}  // namespace

TEST_CASE("MuJoCo Cassie: the generated model has the model's bodies, mass, joints and motors", "[mujoco]") {
  const Cassie& m = springed();
  MujocoSimulator<> sim(m);
  const mjModel* mm = sim.mujocoModel();
  CHECK(mm->nq == m.nq());
  CHECK(mm->nv == m.nv());
  CHECK(mm->nu == m.nu());
  CHECK(mm->neq == 2);
  double mass = 0;
  for (int b = 0; b < mm->nbody; ++b) mass += mm->body_mass[b];
  CHECK(mass == Approx(m.totalMass()).epsilon(1e-12));
  for (int i = 0; i < m.nu(); ++i) {
    INFO(m.actuatorName(i));
    CHECK(mm->actuator_ctrlrange[2 * i + 1] == m.torqueLimits()[i]);
    const int dof = mm->jnt_dofadr[mm->actuator_trnid[2 * i]];
    CHECK(mm->dof_armature[dof] == m.reflectedInertia()[m.actuatorVelocityIndex(i)]);
  }
  for (const char* spring : {"knee_joint_left", "ankle_spring_joint_right"}) {
    const int j = mj_name2id(mm, mjOBJ_JOINT, spring);
    REQUIRE(j >= 0);
    CHECK(mm->jnt_stiffness[j] == m.jointStiffness()[m.velocityIndex(spring)]);
    CHECK(mm->dof_damping[mm->jnt_dofadr[j]] == m.jointDamping()[m.velocityIndex(spring)]);
    CHECK(mm->jnt_range[2 * j] == m.lowerLimits()[m.velocityIndex(spring)]);
  }
  CHECK(sim.mjcf().find("<freejoint") != std::string::npos);
  // MuJoCo stores each body's inertia in principal axes: its compiler diagonalizes the
  // fullinertia it is given (an iterative eigensolver). Rebuilt, it is the model's lumped
  // inertia to 4.5e-7 of its largest entry (measured): MuJoCo's accuracy for M below.
  double worst = 0;
  std::size_t at = 0;  // the b-th fullinertia of the MJCF is MuJoCo's body b (the XML's body order)
  for (int b = 1; b < mm->nbody; ++b) {
    at = sim.mjcf().find("fullinertia=\"", at);
    REQUIRE(at != std::string::npos);
    at += 13;
    double f[6];
    REQUIRE(std::sscanf(sim.mjcf().c_str() + at, "%lf %lf %lf %lf %lf %lf", f, f + 1, f + 2, f + 3, f + 4, f + 5) == 6);
    Eigen::Matrix3d Im;
    Im << f[0], f[3], f[4], f[3], f[1], f[5], f[4], f[5], f[2];
    const Eigen::Quaterniond iq(mm->body_iquat[4 * b], mm->body_iquat[4 * b + 1], mm->body_iquat[4 * b + 2],
                                mm->body_iquat[4 * b + 3]);
    const Eigen::Matrix3d R = iq.toRotationMatrix();
    const Eigen::Matrix3d I = R * Eigen::Vector3d(mm->body_inertia[3 * b], mm->body_inertia[3 * b + 1],
                                                  mm->body_inertia[3 * b + 2]).asDiagonal() * R.transpose();
    worst = std::max(worst, (I - Im).cwiseAbs().maxCoeff() / Im.cwiseAbs().maxCoeff());
  }
  INFO("worst relative inertia difference " << worst);
  CHECK(worst < 1e-6);
  // The fixed-spring variant welds the four springs, as CassieModel<FixedSpring> does.
  MujocoSimulator<FixedSpring> fixed(romrl::testing::fixedSpring());
  CHECK(fixed.mujocoModel()->nv == romrl::testing::fixedSpring().nv());
}

TEST_CASE("MuJoCo Cassie: q/v ↔ qpos/qvel round trip, quaternion and body-frame ω", "[mujoco]") {
  const Cassie& m = springed();
  MujocoSimulator<> sim(m, inTheAir());
  Eigen::VectorXd q, v;
  movingState(m, 1.0, q, v);
  const detail::MujocoStateMap map(sim.mujocoModel(), m);
  std::vector<double> qpos(static_cast<std::size_t>(m.nq())), qvel(static_cast<std::size_t>(m.nv()));
  map.toMujoco(q, v, qpos.data(), qvel.data());
  Eigen::VectorXd q2(m.nq()), v2(m.nv());
  map.fromMujoco(qpos.data(), qvel.data(), q2, v2);
  CHECK((q2 - q).cwiseAbs().maxCoeff() < 1e-15);
  CHECK((v2 - v).cwiseAbs().maxCoeff() < 1e-14);
  // MuJoCo's kinematics at the mapped state are the model's: pelvis pose and twist, every
  // toe point, the rod ends (so frames, axes, the quaternion order and ω's frame agree).
  REQUIRE(sim.setState(q, v) == Outcome::Running);
  const mjData* d = sim.mujocoData();
  const mjModel* mm = sim.mujocoModel();
  auto md = m.makeData();
  m.setState(md, sim.q(), sim.v());
  const int pelvis = mj_name2id(mm, mjOBJ_BODY, "pelvis");
  for (int k = 0; k < 4; ++k) CHECK(d->xquat[4 * pelvis + k] == Approx(sim.q()[k]).margin(1e-15));
  for (int k = 0; k < 3; ++k) CHECK(d->xpos[3 * pelvis + k] == Approx(sim.q()[4 + k]).margin(1e-15));
  mjtNum vel[6];
  mj_objectVelocity(mm, d, mjOBJ_BODY, pelvis, vel, 0);  // world frame: [ω; v]
  for (int k = 0; k < 3; ++k) CHECK(vel[k] == Approx(sim.v()[k]).margin(1e-12));
  const char* geoms[] = {"toe_front_left", "toe_rear_left", "toe_front_right", "toe_rear_right"};
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d p =
        m.pointPosition(md, m.toeBody(sideAt(k / 2)), k % 2 == 0 ? Cassie::toeFront() : Cassie::toeRear());
    const int g = mj_name2id(mm, mjOBJ_GEOM, geoms[k]);
    INFO(geoms[k]);
    CHECK((Eigen::Map<const Eigen::Vector3d>(d->geom_xpos + 3 * g) - p).norm() < 1e-12);
  }
  // The rods are closed in MuJoCo's tendons too (length 0.5012 m).
  CHECK(sim.rodError() < 1e-9);
}

TEST_CASE("MuJoCo Cassie: M and the bias forces are CassieModel's in the same state", "[mujoco]") {
  const Cassie& m = springed();
  MujocoSimulator<> sim(m, inTheAir());
  Eigen::VectorXd q, v;
  movingState(m, 0.5, q, v);
  v *= 10.0;  // Coriolis terms that matter
  auto d = m.makeData();
  m.setState(d, q, v);
  Eigen::MatrixXd M(m.nv(), m.nv());
  sim.massMatrix(q, M);
  const Eigen::MatrixXd& Mm = m.massMatrix(d);  // reflected inertia included: MuJoCo's armature
  // To the diagonalized body inertias (first test case): 1.4e-9 measured.
  CHECK(relErr(M, Mm) < 1e-8);
  Eigen::VectorXd h(m.nv()), hm(m.nv());
  sim.biasForces(q, v, h);
  m.biasForces(d, hm);  // Coriolis, gravity, springs, damping
  CHECK(relErr(h, hm) < 1e-8);  // 3e-10 measured
}

TEST_CASE("MuJoCo Cassie: v̇ in the air is the model's, the rods to MuJoCo's constraint softness", "[mujoco]") {
  const Cassie& m = springed();
  MujocoSimulator<> sim(m, inTheAir());
  Eigen::VectorXd q, v;
  movingState(m, 1.0, q, v);
  const StandingPose pose = standingPose(m, 0.0);
  Eigen::VectorXd u = pose.u;
  for (int i = 0; i < m.nu(); ++i) u[i] += 20.0 * ((i * 7) % 5 - 2);
  Eigen::VectorXd a(m.nv());
  sim.acceleration(q, v, u, a);
  const Eigen::VectorXd rods = modelAcceleration(m, q, v, u, true);
  const Eigen::VectorXd free = modelAcceleration(m, q, v, u, false);
  // MuJoCo's equality is soft: with impedance d it keeps (1 − d) of the unconstrained
  // acceleration along the rod (solimp d = 0.99), so v̇ lies that close to the KKT v̇.
  const double share = (a - rods).norm() / (free - rods).norm();
  INFO("|a - kkt| = " << (a - rods).norm() << ", |free - kkt| = " << (free - rods).norm() << ", share " << share);
  CHECK(share < 1.5 * (1.0 - sim.options().solimpRod[0]));
  // Without the rods (the same MJCF, equality constraints off) MuJoCo's v̇ is the model's
  // unconstrained v̇ to the accuracy of its inertias.
  mjModel* open = detail::compileMjcf(sim.mjcf());
  open->opt.disableflags |= mjDSBL_EQUALITY;
  mjData* od = mj_makeData(open);
  const detail::MujocoStateMap map(open, m);
  map.toMujoco(q, v, od->qpos, od->qvel);
  for (int i = 0; i < m.nu(); ++i) od->ctrl[i] = std::clamp(u[i], -m.torqueLimits()[i], m.torqueLimits()[i]);
  mj_forward(open, od);
  Eigen::VectorXd ao(m.nv());
  map.accelerationFromMujoco(q, od->qacc, ao);
  const Eigen::VectorXd uSat = u.cwiseMax(-m.torqueLimits()).cwiseMin(m.torqueLimits());
  CHECK(relErr(ao, modelAcceleration(m, q, v, uSat, false)) < 1e-8);  // 1.3e-9 measured
  mj_deleteData(od);
  mj_deleteModel(open);
}

TEST_CASE("MuJoCo Cassie: one 1 ms tick in the air against the project's RK4 reference", "[mujoco]") {
  const Cassie& m = springed();
  const StandingPose pose = standingPose(m, 0.0);
  Eigen::VectorXd q, v;
  movingState(m, 1.0, q, v);
  Eigen::VectorXd u = pose.u;
  for (int i = 0; i < m.nu(); ++i) u[i] += 20.0 * ((i * 7) % 5 - 2);
  auto hold = [&](double, const Eigen::VectorXd&, const Eigen::VectorXd&, Eigen::Ref<Eigen::VectorXd> uu) { uu = u; };
  SimulatorOptions sr;
  sr.contactEnabled = false;
  sr.integrator = Integrator::RungeKutta4;
  sr.timeStep = 1e-5;
  Simulator<> ref(m, sr);
  REQUIRE(ref.setState(q, v) == Outcome::Running);
  REQUIRE(ref.stepTo(1e-3, hold) == Outcome::Running);
  SimulatorOptions sp;
  sp.contactEnabled = false;
  Simulator<> project(m, sp);
  REQUIRE(project.setState(q, v) == Outcome::Running);
  REQUIRE(project.stepTo(1e-3, hold) == Outcome::Running);
  MujocoSimulator<> sim(m, inTheAir());
  REQUIRE(sim.setState(q, v) == Outcome::Running);
  REQUIRE(sim.stepTo(1e-3, hold) == Outcome::Running);
  CHECK(sim.steps() == 2);  // two 0.5 ms MuJoCo steps per tick
  CHECK(sim.time() == Approx(1e-3));
  const double eMj = (sim.v() - ref.v()).cwiseAbs().maxCoeff();
  const double eProject = (project.v() - ref.v()).cwiseAbs().maxCoeff();
  INFO("max |v - v_ref|: MuJoCo " << eMj << " rad/s, project " << eProject << " rad/s");
  // Both are first-order steps (MuJoCo's two of 0.5 ms); MuJoCo's soft rods add their own share.
  CHECK(eMj < 0.5);
  CHECK((sim.q() - ref.q()).cwiseAbs().maxCoeff() < 1e-3);
}

TEST_CASE("MuJoCo Cassie stands 2 s under the stand controller", "[mujoco]") {
  const Cassie& m = springed();
  for (double incline : {0.0, 0.1}) {
    INFO("incline " << incline);
    MujocoOptions o;
    o.incline = incline;
    MujocoSimulator<> sim(m, o);
    StandingStart<> start(m, incline);
    REQUIRE(start.start(sim) == Outcome::Running);
    REQUIRE(sim.stepTo(2.0, start.ctrl) == Outcome::Running);
    CHECK(sim.time() == Approx(2.0));
    CHECK(sim.maxRodError() < 1e-3);
    CHECK(sim.maxPenetration() < 5e-3);
    const Eigen::Matrix<double, 3, 4> f = sim.contactForces();
    INFO("contact forces\n" << f << "\nrod error " << sim.maxRodError() << ", penetration " << sim.maxPenetration());
    CHECK(f.row(2).sum() == Approx(9.81 * m.totalMass()).epsilon(0.05));
    CHECK(std::abs(sim.q()[m.positionIndex("base_z")] - start.pose.q[m.positionIndex("base_z")]) < 0.03);
  }
}

TEST_CASE("MuJoCo Cassie: no allocation per control tick", "[mujoco]") {
  const Cassie& m = springed();
  MujocoSimulator<> sim(m);
  StandingStart<> start(m);
  REQUIRE(start.start(sim) == Outcome::Running);
  REQUIRE(sim.stepTo(0.05, start.ctrl) == Outcome::Running);  // warm: first contacts made
  romrl::test::AllocationScope scope;
  REQUIRE(sim.stepTo(0.25, start.ctrl) == Outcome::Running);
  CHECK(scope.count() == 0);
}

TEST_CASE("MuJoCo Cassie: bad input and a throwing controller give defined outcomes", "[mujoco]") {
  const Cassie& m = springed();
  MujocoSimulator<> sim(m);
  StandingStart<> start(m);
  checkBadInputContract(sim, start.pose.q, start.pose.v, 3);  // NaN state, throwing controller, no torques
  MujocoOptions odd;
  odd.timeStep = 0.3e-3;  // does not divide the 1 ms control period
  MujocoSimulator<> sim2(m, odd);
  CHECK(sim2.setState(start.pose.q, start.pose.v) == Outcome::Diverged);
}

TEST_CASE("MuJoCo: mujocoOptionsFor carries the project's ground, period, switches and bounds", "[mujoco]") {
  SimulatorOptions p;
  p.incline = -0.15;
  p.controlPeriod = 2.0e-3;
  p.contact.friction = 0.9;
  p.contactEnabled = false;
  p.jointLimits = false;
  p.jointDamping = false;
  p.gravity = false;
  p.saturate = false;
  p.rodTolerance = 2.5e-3;
  p.stopOnFall = false;
  p.fallHeight = 0.3;
  p.maxSpeed = 500.0;
  const MujocoOptions m = mujocoOptionsFor(p);
  CHECK(m.incline == p.incline);
  CHECK(m.controlPeriod == p.controlPeriod);
  CHECK(m.friction == 0.9);
  CHECK_FALSE(m.contactEnabled);
  CHECK_FALSE(m.jointLimits);
  CHECK_FALSE(m.jointDamping);
  CHECK_FALSE(m.gravity);
  CHECK_FALSE(m.saturate);
  CHECK(m.rodTolerance == 2.5e-3);
  CHECK_FALSE(m.stopOnFall);
  CHECK(m.fallHeight == 0.3);
  CHECK(m.maxSpeed == 500.0);
  // MuJoCo's own step stays its own.
  CHECK(m.timeStep == MujocoOptions{}.timeStep);
}
