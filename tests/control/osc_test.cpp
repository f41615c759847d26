// Operational space controller: QP residuals, friction and torque limits, no allocation
// per tick, and an OSC stand of the springed Cassie in the simulator.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>

#include "romrl/control.hpp"
#include "romrl/sim.hpp"
#include "support/cassie_models.hpp"
#include "support/alloc_counter.hpp"
#include "support/finite_differences.hpp"

using namespace romrl;
using namespace romrl::control;

namespace {

using Model = Cassie;
using Osc = OperationalSpaceController<Model>;

using romrl::testing::toeContacts;
using romrl::testing::springed;

// Stand gains.
struct StandTune {
  double comW = 10, comKp = 60, comKd = 12, pelW = 2, pelKp = 200, pelKd = 10, yawW = 0.5, yawKp = 80, yawKd = 4;
  double wSoft = 80, wAccel = 1e-2, wInput = 1e-6;
  OscSettings settings() const {
    OscSettings s;
    s.wSoftContact = wSoft;
    s.wAccel = wAccel;
    s.wInput = wInput;
    return s;
  }
};

OscSettings withIncline(OscSettings s, double incline) {
  s.groundNormal = Eigen::Vector3d(std::sin(incline), 0.0, std::cos(incline));
  return s;
}

struct StandOsc {
  Osc osc;
  ComTracking<Model>* com;
  OrientationTracking<Model>* pelvis;
  StandOsc(const Model& m, const Eigen::Vector3d& comTarget, const StandTune& t = {}, double incline = 0.0)
      : StandOsc(m, comTarget, withIncline(t.settings(), incline), t) {}
  StandOsc(const Model& m, const Eigen::Vector3d& comTarget, const OscSettings& settings, const StandTune& t)
      : osc(m, toeContacts(m), settings) {
    com = &osc.add<ComTracking<Model>>(m, TrackingGains{Eigen::Vector3d::Constant(t.comW), Eigen::Vector3d::Constant(t.comKp),
                                                        Eigen::Vector3d::Constant(t.comKd)});
    com->setDesired(comTarget);
    pelvis = &osc.add<OrientationTracking<Model>>(
        m, "pelvis", m.pelvisBody(),
        TrackingGains{{t.pelW, 2 * t.pelW, 0.5 * t.pelW}, Eigen::Vector3d::Constant(t.pelKp), Eigen::Vector3d::Constant(t.pelKd)});
    for (const char* s : {"left", "right"}) {
      const std::string j = std::string("hip_yaw_") + s;
      osc.add<JointTracking<Model>>(m, j, m.positionIndex(j), m.velocityIndex(j),
                                    TrackingGains{{t.yawW, 0, 0}, {t.yawKp, 0, 0}, {t.yawKd, 0, 0}});
    }
  }
};

// ‖M v̇ + h − B u − Σ Jcᵀ λ − Jhᵀ λh‖∞ and the loop-closure acceleration residual.
std::pair<double, double> residuals(const Model& m, Model::Data& d, const Osc& osc) {
  const int nv = m.nv();
  Eigen::MatrixXd M(nv, nv), B(nv, m.nu()), Jh(2, nv), Jc(3, nv);
  Eigen::VectorXd h(nv), jh(2);
  m.massMatrix(d, M);
  m.biasForces(d, h);
  m.actuationMatrix(B);
  m.loopConstraintJacobian(d, Jh);
  m.loopConstraintJdotV(d, jh);
  Eigen::VectorXd r = M * osc.vdot() + h - B * osc.u() - Jh.transpose() * osc.loopForces();
  const auto contacts = toeContacts(m);
  for (int i = 0; i < 4; ++i) {
    m.pointJacobian(d, contacts[static_cast<std::size_t>(i)].body, contacts[static_cast<std::size_t>(i)].offset, Jc);
    r -= Jc.transpose() * osc.contactForce(i);
  }
  const Eigen::VectorXd rl = Jh * osc.vdot() + jh;
  return {r.cwiseAbs().maxCoeff(), rl.cwiseAbs().maxCoeff()};
}

}  // namespace

TEST_CASE("OSC QP: the solution satisfies the dynamics, loop closures, friction and torque limits", "[osc]") {
  const Model& m = springed();
  const StandingPose pose = standingPose(m, 0.0);
  REQUIRE(pose.converged);
  auto d = m.makeData();
  Eigen::VectorXd v = Eigen::VectorXd::Zero(m.nv());
  v[3] = 0.1;  // some pelvis motion, so J̇v terms are non-zero
  v[1] = 0.2;
  m.setState(d, pose.q, v);
  StandOsc s(m, m.comPosition(d) + Eigen::Vector3d(0.01, 0.0, -0.02));
  for (int support = 0; support < 2; ++support) {
    // support 0: both feet; 1: left foot only.
    s.osc.setContactActive(2, support == 0);
    s.osc.setContactActive(3, support == 0);
    REQUIRE(s.osc.solve(d) == QpStatus::Optimal);
    const auto [rd, rl] = residuals(m, d, s.osc);
    CHECK(rd < 1e-6);
    CHECK(rl < 1e-8);
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d f = s.osc.contactForce(i);
      CHECK(f.z() >= -1e-8);
      CHECK(std::abs(f.x()) <= 0.8 * f.z() + 1e-8);
      CHECK(std::abs(f.y()) <= 0.8 * f.z() + 1e-8);
      if (support == 1 && i >= 2) CHECK(f.norm() == 0.0);
    }
    CHECK((s.osc.u().cwiseAbs() - m.torqueLimits()).maxCoeff() <= 1e-9);
    // In double support the feet carry the weight: Σ f_z ≈ m g (the CoM is asked to
    // accelerate only slightly). On one foot from this pose the robot starts to fall.
    double fz = 0;
    for (int i = 0; i < 4; ++i) fz += s.osc.contactForce(i).z();
    if (support == 0) CHECK(fz == Approx(m.totalMass() * 9.81).epsilon(0.2));
    CHECK(fz > 0.0);
    // Contact slack is small: the soft constraint is nearly met.
    CHECK(s.osc.contactSlack().cwiseAbs().maxCoeff() < 0.5);
  }
}

TEST_CASE("OSC QP: torque limits bind when the task asks for too much", "[osc]") {
  const Model& m = springed();
  const StandingPose pose = standingPose(m, 0.0);
  auto d = m.makeData();
  m.setState(d, pose.q, Eigen::VectorXd::Zero(m.nv()));
  // 5 N·m motors cannot hold the robot's weight.
  OscSettings set;
  set.torqueLimits = Eigen::VectorXd::Constant(m.nu(), 5.0);
  Osc osc(m, toeContacts(m), set);
  osc.add<ComTracking<Model>>(m, TrackingGains{{10, 10, 10}, {60, 60, 100}, {12, 12, 15}}).setDesired(m.comPosition(d));
  REQUIRE(osc.solve(d) == QpStatus::Optimal);
  CHECK((osc.u().cwiseAbs().array() - 5.0).maxCoeff() <= 1e-9);
  CHECK((osc.u().cwiseAbs().array() - 5.0).maxCoeff() > -1e-9);  // at least one at its limit
  const auto [rd, rl] = residuals(m, d, osc);
  CHECK(rd < 1e-6);
  CHECK(rl < 1e-8);
}

TEST_CASE("OSC QP: a normal-force limit moves the weight to the other foot, in both formulations", "[osc]") {
  const Model& m = springed();
  const StandingPose pose = standingPose(m, 0.0);
  auto d = m.makeData();
  m.setState(d, pose.q, Eigen::VectorXd::Zero(m.nv()));
  const double weight = m.totalMass() * 9.81;
  for (const OscFormulation form : {OscFormulation::Reduced, OscFormulation::Full}) {
    OscSettings set = StandTune{}.settings();
    set.formulation = form;
    StandOsc s(m, m.comPosition(d), set, StandTune{});
    REQUIRE(s.osc.solve(d) == QpStatus::Optimal);
    const double leftFree = s.osc.contactForce(0).z() + s.osc.contactForce(1).z();
    REQUIRE(leftFree > 0.3 * weight);  // standing: the left foot carries a good share
    const double limit = 20.0;  // N per point
    s.osc.setNormalForceLimit(0, limit);
    s.osc.setNormalForceLimit(1, limit);
    REQUIRE(s.osc.solve(d) == QpStatus::Optimal);
    CHECK(s.osc.contactForce(0).z() <= limit + 1e-8);
    CHECK(s.osc.contactForce(1).z() <= limit + 1e-8);
    // The right foot takes more of the weight than it did.
    CHECK(s.osc.contactForce(2).z() + s.osc.contactForce(3).z() > weight - leftFree + 10.0);
    const auto [rd, rl] = residuals(m, d, s.osc);
    CHECK(rd < 1e-6);
    CHECK(rl < 1e-8);
    // Lifting the limit restores the unconstrained solution.
    s.osc.setNormalForceLimit(0, std::numeric_limits<double>::infinity());
    s.osc.setNormalForceLimit(1, std::numeric_limits<double>::infinity());
    REQUIRE(s.osc.solve(d) == QpStatus::Optimal);
    CHECK(s.osc.contactForce(0).z() + s.osc.contactForce(1).z() == Approx(leftFree).epsilon(1e-6));
  }
}

TEST_CASE("OSC: no heap allocation per tick; NaN state gives a status, not a crash", "[osc]") {
  const Model& m = springed();
  const StandingPose pose = standingPose(m, 0.0);
  auto d = m.makeData();
  m.setState(d, pose.q, pose.v);
  StandOsc s(m, m.comPosition(d));
  REQUIRE(s.osc.solve(d) == QpStatus::Optimal);
  Eigen::VectorXd v = Eigen::VectorXd::Zero(m.nv());
  {
    test::AllocationScope scope;
    for (int k = 0; k < 20; ++k) {
      v[3] = 0.01 * k;
      s.osc.setContactActive(2, k % 10 < 5);  // switch support: a cold solve
      s.osc.setContactActive(3, k % 10 < 5);
      m.setState(d, pose.q, v);
      s.osc.solve(d);
    }
    CHECK(scope.count() == 0);
  }
  const Eigen::VectorXd uGood = s.osc.u();
  v[0] = std::numeric_limits<double>::quiet_NaN();
  m.setState(d, pose.q, v);
  CHECK(s.osc.solve(d) != QpStatus::Optimal);
  CHECK(s.osc.u() == uGood);  // the last good torque is kept
}

TEST_CASE("OSC stand: the springed Cassie stays up 3 s in double support, flat and on a 0.1 rad incline", "[osc][sim]") {
  const Model& m = springed();
  for (double incline : {0.0, 0.1}) {
    INFO("incline " << incline);
    const StandingPose pose = standingPose(m, incline);
    SimulatorOptions opt;
    opt.incline = incline;
    Simulator<Springed> sim(m, opt);
    REQUIRE(sim.setState(pose.q, pose.v) == Outcome::Running);
    auto d = m.makeData();
    m.setState(d, sim.q(), sim.v());
    const Eigen::Vector3d com0 = m.comPosition(d);
    StandOsc s(m, com0, {}, incline);
    int failures = 0;
    auto ctrl = [&](double, const Eigen::VectorXd& q, const Eigen::VectorXd& v, Eigen::Ref<Eigen::VectorXd> u) {
      m.setState(d, q, v);
      if (s.osc.solve(d) != QpStatus::Optimal) ++failures;
      u = s.osc.u();
    };
    const Outcome o = sim.stepTo(3.0, ctrl);
    CHECK(toString(o) == std::string("running"));
    CHECK(failures == 0);
    m.setState(d, sim.q(), sim.v());
    const Eigen::Vector3d com = m.comPosition(d);
    CHECK(std::abs(com.z() - com0.z()) < 0.02);
    CHECK((com - com0).head<2>().norm() < 0.02);
    const Eigen::Matrix3d R = m.bodyRotation(d, m.pelvisBody());
    CHECK(std::abs(std::atan2(R(2, 1), R(2, 2))) < 0.02);  // roll
    CHECK(std::abs(std::asin(-R(2, 0))) < 0.02);            // pitch
    for (int c = 0; c < 4; ++c) CHECK(sim.contactForces().col(c).z() > 1.0);  // all four points loaded
  }
}

// Hidden: prints a stand trace every 0.05 s with the gains of ROMRL_OSC_TUNE.
TEST_CASE("tracking objectives: J and J̇v against finite differences; the walking set solves", "[osc]") {
  const Model& m = springed();
  const StandingPose pose = standingPose(m, 0.0);
  Eigen::VectorXd q = pose.q;
  for (const char* j : {"hip_roll_left", "hip_pitch_right", "knee_left", "toe_right"}) q[m.positionIndex(j)] += 0.05;
  Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(m.nv(), -0.4, 0.5);
  v[2] = 0.0;  // no pelvis yaw rate: the pelvis-yaw frame is then exactly frozen to first order
  auto d = m.makeData();
  const int rt = m.toeBody(Side::Right);
  Osc osc(m, toeContacts(m));
  auto& com = osc.add<ComTracking<Model>>(m, TrackingGains{{1, 1, 1}, {1, 1, 1}, {1, 1, 1}}, TrackingFrame::PelvisYaw);
  auto& swing = osc.add<PointTracking<Model>>(m, "swing", rt, Model::toeMid(), TrackingGains{{4, 4, 4}, {150, 150, 200}, {1, 1, 1}},
                                              TrackingFrame::PelvisYaw, true);
  auto& pelvis = osc.add<OrientationTracking<Model>>(m, "pelvis", m.pelvisBody(), TrackingGains{{2, 4, 0.02}, {200, 200, 0}, {10, 10, 10}});
  auto& rom = osc.add<RomTracking<Model>>(m, TrackingGains{{0.01, 0, 1}, {1, 0, 50}, {0.02, 0, 1}});
  auto& hip = osc.add<JointTracking<Model>>(m, "hip_yaw_right", m.positionIndex("hip_yaw_right"), m.velocityIndex("hip_yaw_right"),
                                            TrackingGains{{0.5, 0, 0}, {80, 0, 0}, {0.5, 0, 0}});
  m.setState(d, q, v);
  pelvis.setDesiredRotation(m.bodyRotation(d, m.pelvisBody()));  // e ≈ 0 at q, so ė = −ω exactly
  TrackingObjective<Model>* objs[] = {&com, &swing, &pelvis, &rom, &hip};
  const double eps = 1e-6;
  Eigen::VectorXd qp(m.nq()), qm(m.nq());
  m.integrate(q, v, eps, qp);
  m.integrate(q, v, -eps, qm);
  for (auto* o : objs) {
    INFO(o->name());
    m.setState(d, qp, v);
    o->evaluate(m, d);
    const Eigen::Vector3d ep = o->error();
    const Eigen::VectorXd Jvp = o->J() * v;
    m.setState(d, qm, v);
    o->evaluate(m, d);
    const Eigen::Vector3d em = o->error();
    const Eigen::VectorXd Jvm = o->J() * v;
    m.setState(d, q, v);
    o->evaluate(m, d);
    const int k = o->dim();
    const Eigen::VectorXd Jv = o->J() * v;
    const Eigen::Vector3d de = romrl::testing::centralDifference(ep, em, eps);
    const Eigen::VectorXd dJv = romrl::testing::centralDifference(Jvp, Jvm, eps);
    double errRate = 0, errRateModel = 0, errJdot = 0;
    for (int i = 0; i < k; ++i) {
      // e = y_d ⊖ y with y_d fixed: ė = −J v; the error rate (ẏ_d = 0) is −J v too.
      errRate = std::max(errRate, std::abs(de[i] + Jv[i]));
      errRateModel = std::max(errRateModel, std::abs(o->errorRate()[i] + Jv[i]));
      // J̇v = d/dt (J v) at fixed v.
      errJdot = std::max(errJdot, std::abs(dJv[i] - o->JdotV()[i]));
    }
    CHECK(errRate < 1e-5);
    CHECK(errRateModel < 1e-9);
    CHECK(errJdot < 1e-4);
  }
  // Left single support with the walking objectives: an optimal, consistent QP.
  osc.setContactActive(2, false);
  osc.setContactActive(3, false);
  rom.setStance(Side::Left);
  rom.setDesired(rom.embedding().position(d, Side::Left));
  REQUIRE(osc.solve(d) == QpStatus::Optimal);
  const auto [rd, rl] = residuals(m, d, osc);
  CHECK(rd < 1e-6);
  CHECK(rl < 1e-8);
}

namespace {

double relativeDifference(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).norm() / std::max(b.norm(), 1e-300);
}

Eigen::VectorXd stackedForces(const Osc& osc) {
  Eigen::VectorXd f(3 * osc.nContacts());
  for (int i = 0; i < osc.nContacts(); ++i) f.segment<3>(3 * i) = osc.contactForce(i);
  return f;
}

}  // namespace

TEST_CASE("OSC QP: the reduced formulation gives the full formulation's solution", "[osc]") {
  const Model& m = springed();
  const StandingPose pose = standingPose(m, 0.0);
  REQUIRE(pose.converged);
  auto d = m.makeData();
  Eigen::VectorXd v = 0.1 * Eigen::VectorXd::LinSpaced(m.nv(), -1.0, 1.0);
  v[1] = 0.2;
  v[3] = 0.1;
  m.setState(d, pose.q, v);
  const Eigen::Vector3d target = m.comPosition(d) + Eigen::Vector3d(0.01, -0.005, -0.02);
  struct Case {
    const char* name;
    bool doubleSupport;
    double torqueLimit;  // 0: the model's limits
    int alone = -1;      // a point of a pair left active without its partner (the QR basis)
  };
  for (const Case& c : {Case{"double support", true, 0.0}, Case{"left single support", false, 0.0},
                        Case{"double support, 5 N m limits", true, 5.0},
                        Case{"left single support, 20 N m limits", false, 20.0},
                        Case{"left foot and the right toe's front point", false, 0.0, 2}}) {
    INFO(c.name);
    const StandTune tune;
    OscSettings set = tune.settings();
    if (c.torqueLimit > 0) set.torqueLimits = Eigen::VectorXd::Constant(m.nu(), c.torqueLimit);
    set.formulation = OscFormulation::Full;
    StandOsc full(m, target, set, tune);
    set.formulation = OscFormulation::Reduced;
    StandOsc reduced(m, target, set, tune);
    for (StandOsc* s : {&full, &reduced}) {
      s->osc.setContactActive(2, c.doubleSupport);
      s->osc.setContactActive(3, c.doubleSupport);
      if (c.alone >= 0) s->osc.setContactActive(c.alone, true);
    }
    // A cold solve, then a warm one at a nearby state (the active set carried over).
    for (int tick = 0; tick < 2; ++tick) {
      INFO("tick " << tick);
      Eigen::VectorXd vt = v;
      vt[4] += 0.05 * tick;
      m.setState(d, pose.q, vt);
      REQUIRE(full.osc.solve(d) == QpStatus::Optimal);
      REQUIRE(reduced.osc.solve(d) == QpStatus::Optimal);
      CHECK(reduced.osc.qpInfo().warmStarted == (tick == 1));
      const int nc = c.doubleSupport ? 4 : (c.alone >= 0 ? 3 : 2);
      CHECK(full.osc.nVariables() == m.nv() + m.nu() + 6 * nc + m.nLoop());
      CHECK(reduced.osc.nVariables() == m.nu() + 3 * nc);  // λh eliminated with the loop closures
      const double du = relativeDifference(reduced.osc.u(), full.osc.u());
      const double df = relativeDifference(stackedForces(reduced.osc), stackedForces(full.osc));
      const double dv = relativeDifference(reduced.osc.vdot(), full.osc.vdot());
      const double dh = relativeDifference(reduced.osc.loopForces(), full.osc.loopForces());
      const double ds = relativeDifference(reduced.osc.contactSlack(), full.osc.contactSlack());
      INFO("relative differences: u " << du << ", contact forces " << df << ", vdot " << dv << ", loop forces " << dh
                                      << ", contact slack " << ds);
      CHECK(du < 1e-6);
      CHECK(df < 1e-6);
      CHECK(dv < 1e-6);
      CHECK(dh < 1e-6);
      CHECK(ds < 1e-6);
      CHECK(reduced.osc.contactSlack().size() == 3 * nc);
      // The objectives differ by the eliminated constant; the active sets must match.
      CHECK(reduced.osc.qpInfo().activeCount == full.osc.qpInfo().activeCount);
      const auto [rd, rl] = residuals(m, d, reduced.osc);
      CHECK(rd < 1e-6);
      CHECK(rl < 1e-8);
      if (c.torqueLimit > 0) {
        CHECK((reduced.osc.u().cwiseAbs().array() - c.torqueLimit).maxCoeff() <= 1e-9);
        CHECK((reduced.osc.u().cwiseAbs().array() - c.torqueLimit).maxCoeff() > -1e-9);  // binding
      }
    }
  }
}

namespace {

struct Conditioning {
  double minEig, maxEig, minRelativePivot;  // of the Hessian on the null space of the equalities
};

// Z = orthonormal basis of null(Aeq); spectrum and Cholesky pivots (relative to the
// largest diagonal entry, as QpSolver's convexity test) of ZᵀHZ.
Conditioning reducedHessianConditioning(const Eigen::MatrixXd& H, const Eigen::MatrixXd& Aeq) {
  const Eigen::Index n = H.rows(), r = Aeq.rows();
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(Aeq.transpose());
  const Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd Z = Q.rightCols(n - r);
  const Eigen::MatrixXd Hr = Z.transpose() * H * Z;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Hr);
  Eigen::LLT<Eigen::MatrixXd> llt(Hr);
  const Eigen::VectorXd piv = llt.matrixL().toDenseMatrix().diagonal().array().square();
  return {es.eigenvalues().minCoeff(), es.eigenvalues().maxCoeff(), piv.minCoeff() / Hr.diagonal().maxCoeff()};
}

}  // namespace

// Hidden: the spectrum of both formulations' reduced Hessians at the stand (docs/control.md).
TEST_CASE("OSC QP conditioning of both formulations", "[.conditioning]") {
  const Model& m = springed();
  const StandingPose pose = standingPose(m, 0.0);
  auto d = m.makeData();
  m.setState(d, pose.q, pose.v);
  const int nv = m.nv(), nu = m.nu(), nl = m.nLoop();
  const StandTune tune;
  const OscSettings set = tune.settings();
  StandOsc s(m, m.comPosition(d), set, tune);
  for (int nc : {4, 2}) {
    s.osc.setContactActive(2, nc == 4);
    s.osc.setContactActive(3, nc == 4);
    REQUIRE(s.osc.solve(d) == QpStatus::Optimal);  // evaluates the objectives
    Eigen::MatrixXd M(nv, nv), B(nv, nu), Jh(nl, nv), Jc(3 * nc, nv), Jp(3, nv);
    m.massMatrix(d, M);
    m.actuationMatrix(B);
    m.loopConstraintJacobian(d, Jh);
    const auto contacts = toeContacts(m);
    for (int i = 0; i < nc; ++i) {
      m.pointJacobian(d, contacts[static_cast<std::size_t>(i)].body, contacts[static_cast<std::size_t>(i)].offset, Jp);
      Jc.middleRows(3 * i, 3) = Jp;
    }
    Eigen::MatrixXd Hv = 2.0 * set.wAccel * Eigen::MatrixXd::Identity(nv, nv);
    for (int k = 0; k < s.osc.objectiveCount(); ++k) {
      auto& o = s.osc.objective(k);
      if (!o.active()) continue;
      const Eigen::MatrixXd J = o.J().topRows(o.dim());
      Hv += 2.0 * J.transpose() * o.weight().head(o.dim()).asDiagonal() * J;
    }
    // Full: x = [v̇ | u | λc | λh | ε].
    const int n = nv + nu + 6 * nc + nl, iu = nv, il = iu + nu, ih = il + 3 * nc, ie = ih + nl;
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n), A = Eigen::MatrixXd::Zero(nv + nl + 3 * nc, n);
    H.topLeftCorner(nv, nv) = Hv;
    H.diagonal().segment(iu, nu).setConstant(2.0 * set.wInput);
    H.diagonal().segment(il, 3 * nc).setConstant(2.0 * set.wForce);
    H.diagonal().segment(ie, 3 * nc).setConstant(2.0 * set.wSoftContact);
    A.topLeftCorner(nv, nv) = M;
    A.block(0, iu, nv, nu) = -B;
    A.block(0, il, nv, 3 * nc) = -Jc.transpose();
    A.block(0, ih, nv, nl) = -Jh.transpose();
    A.block(nv, 0, nl, nv) = Jh;
    A.block(nv + nl, 0, 3 * nc, nv) = Jc;
    A.block(nv + nl, ie, 3 * nc, 3 * nc) = -Eigen::MatrixXd::Identity(3 * nc, 3 * nc);
    const Conditioning cf = reducedHessianConditioning(H, A);
    // Reduced: z = [u | λc | λh], v̇ = M⁻¹S z + a₀.
    const int nz = nu + 3 * nc + nl;
    Eigen::MatrixXd S(nv, nz);
    S << B, Jc.transpose(), Jh.transpose();
    const Eigen::MatrixXd Az = M.llt().solve(S);
    Eigen::MatrixXd Hz = Az.transpose() * (Hv + 2.0 * set.wSoftContact * Jc.transpose() * Jc) * Az;
    Hz = 0.5 * (Hz + Hz.transpose()).eval();
    Hz.diagonal().head(nu).array() += 2.0 * set.wInput;
    Hz.diagonal().segment(nu, 3 * nc).array() += 2.0 * set.wForce;
    const Conditioning cr = reducedHessianConditioning(Hz, Jh * Az);
    const Eigen::VectorXd D = Hz.diagonal().cwiseSqrt().cwiseInverse();
    const Conditioning cs = reducedHessianConditioning(D.asDiagonal() * Hz * D.asDiagonal(), Jh * Az * D.asDiagonal());
    std::printf("  diag(Hz) u:");
    for (int j = 0; j < nu; ++j) std::printf(" %.3g", Hz(j, j));
    std::printf("\n  diag(Hz) lambda:");
    for (int j = nu; j < nz; ++j) std::printf(" %.3g", Hz(j, j));
    std::printf("\n  scaled  n %d: Z'HZ eig [%.3g, %.3g] cond %.3g, min relative Cholesky pivot %.3g\n", nz, cs.minEig,
                cs.maxEig, cs.maxEig / cs.minEig, cs.minRelativePivot);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> esM(M);
    std::printf("contacts %d: M eig [%.3g, %.3g]; |M^-1|max %.3g\n", nc, esM.eigenvalues().minCoeff(),
                esM.eigenvalues().maxCoeff(), M.inverse().cwiseAbs().maxCoeff());
    std::printf("  full    n %d: Z'HZ eig [%.3g, %.3g] cond %.3g, min relative Cholesky pivot %.3g\n", n, cf.minEig,
                cf.maxEig, cf.maxEig / cf.minEig, cf.minRelativePivot);
    std::printf("  reduced n %d: Z'HZ eig [%.3g, %.3g] cond %.3g, min relative Cholesky pivot %.3g\n", nz, cr.minEig,
                cr.maxEig, cr.maxEig / cr.minEig, cr.minRelativePivot);
    CHECK(cr.minEig > 0.0);
  }
}

// Hidden: how much each formulation's solution moves when the state moves by one ulp.
TEST_CASE("OSC QP sensitivity to rounding", "[.conditioning]") {
  const Model& m = springed();
  const StandingPose pose = standingPose(m, 0.0);
  auto d = m.makeData();
  Eigen::VectorXd v = 0.1 * Eigen::VectorXd::LinSpaced(m.nv(), -1.0, 1.0);
  v[1] = 0.2;
  v[3] = 0.1;
  m.setState(d, pose.q, v);
  const Eigen::Vector3d target = m.comPosition(d) + Eigen::Vector3d(0.01, -0.005, -0.02);
  Eigen::VectorXd q1 = pose.q, v1 = v;
  for (int i = 0; i < q1.size(); ++i) q1[i] = std::nextafter(q1[i], 10.0);
  for (int i = 0; i < v1.size(); ++i) v1[i] = std::nextafter(v1[i], 10.0);
  for (double lim : {0.0, 5.0}) {
    for (OscFormulation f : {OscFormulation::Full, OscFormulation::Reduced}) {
      const StandTune tune;
      OscSettings set = tune.settings();
      set.formulation = f;
      if (lim > 0) set.torqueLimits = Eigen::VectorXd::Constant(m.nu(), lim);
      StandOsc a(m, target, set, tune), b(m, target, set, tune);
      m.setState(d, pose.q, v);
      REQUIRE(a.osc.solve(d) == QpStatus::Optimal);
      m.setState(d, q1, v1);
      REQUIRE(b.osc.solve(d) == QpStatus::Optimal);
      std::printf("limit %g %s: one-ulp state change moves u %.3g, forces %.3g, vdot %.3g (relative)\n", lim,
                  f == OscFormulation::Full ? "full" : "reduced", relativeDifference(b.osc.u(), a.osc.u()),
                  relativeDifference(stackedForces(b.osc), stackedForces(a.osc)),
                  relativeDifference(b.osc.vdot(), a.osc.vdot()));
    }
  }
}
