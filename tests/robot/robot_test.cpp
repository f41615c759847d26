#include <catch2/catch.hpp>

#include <fstream>
#include <map>
#include <random>
#include <regex>
#include <sstream>

#include "romrl/sim.hpp"
#include "romrl/robot/testing/cassie_reference.hpp"
#include "support/alloc_counter.hpp"
#include "support/cassie_models.hpp"
#include "support/finite_differences.hpp"

using namespace romrl;

namespace {

using romrl::testing::springed;

// An independent reading of the URDF (plain text, no urdfdom): per link mass and CoM,
// per joint parent, child and origin, for the forward kinematics of the zero pose.
struct RawUrdf {
  struct Link { double m = 0; Eigen::Vector3d c = Eigen::Vector3d::Zero(); };
  struct Joint { std::string parent, child; Eigen::Vector3d xyz, rpy; };
  std::map<std::string, Link> links;
  std::vector<Joint> joints;
};
Eigen::Vector3d vec3(const std::string& s) {
  std::istringstream in(s);
  Eigen::Vector3d v;
  in >> v.x() >> v.y() >> v.z();
  return v;
}
RawUrdf readRaw(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string t = ss.str();
  RawUrdf r;
  const std::regex link(R"re(<link name="([^"]+)">\s*<inertial>\s*<origin xyz="([^"]+)"[^>]*/>\s*<mass value="([^"]+)")re");
  for (auto it = std::sregex_iterator(t.begin(), t.end(), link); it != std::sregex_iterator(); ++it)
    r.links[(*it)[1]] = {std::stod((*it)[3]), vec3((*it)[2])};
  const std::regex joint(
      R"re(<joint name="[^"]+" type="[^"]+">\s*<origin xyz="([^"]+)" rpy="([^"]+)"/>\s*<parent link="([^"]+)"/>\s*<child link="([^"]+)"/>)re");
  for (auto it = std::sregex_iterator(t.begin(), t.end(), joint); it != std::sregex_iterator(); ++it)
    r.joints.push_back({(*it)[3], (*it)[4], vec3((*it)[1]), vec3((*it)[2])});
  return r;
}
Eigen::Matrix3d rpy(const Eigen::Vector3d& a) {
  return (Eigen::AngleAxisd(a.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(a.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(a.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

}  // namespace

TEST_CASE("mass and CoM of the zero pose match an independent sum over the URDF links", "[robot]") {
  const auto& m = springed();
  const RawUrdf raw = readRaw(Cassie::defaultUrdfPath());
  REQUIRE(raw.links.size() == 23);
  double mass = 0;
  for (auto& [n, l] : raw.links) mass += l.m;
  CHECK(mass == Approx(33.0052).margin(1e-9));
  CHECK(m.totalMass() == Approx(33.0).margin(0.1));
  CHECK(m.totalMass() == Approx(mass).epsilon(1e-12));
  // Forward kinematics at q = 0 from the raw joint origins.
  std::map<std::string, Eigen::Isometry3d> X{{"pelvis", Eigen::Isometry3d::Identity()}};
  for (int pass = 0; pass < 10; ++pass)
    for (const auto& j : raw.joints)
      if (X.count(j.parent) && !X.count(j.child)) {
        Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
        T.linear() = rpy(j.rpy);
        T.translation() = j.xyz;
        X[j.child] = X[j.parent] * T;
      }
  REQUIRE(X.size() == 23);
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (auto& [n, l] : raw.links) c += l.m * (X[n] * l.c);
  c /= mass;
  auto d = m.makeData();
  Eigen::VectorXd q = m.neutralConfiguration(), v = Eigen::VectorXd::Zero(m.nv());
  m.setState(d, q, v);
  CHECK((m.comPosition(d) - c).norm() < 1e-12);
  for (auto& [n, l] : raw.links) {
    const int b = m.bodyIndex(n);
    REQUIRE(b >= 0);
    CHECK((m.pointPosition(d, b, Eigen::Vector3d::Zero()) - X[n].translation()).norm() < 1e-12);
  }
}

TEST_CASE("names, sizes and both variants", "[robot]") {
  const auto& m = springed();
  STATIC_REQUIRE(DynamicModel<Cassie>);
  CHECK(m.nq() == 23);
  CHECK(m.nv() == 22);
  CHECK(m.nu() == 10);
  CHECK(m.positionIndex("base_qw") == 0);
  CHECK(m.positionIndex("base_z") == 6);
  CHECK(m.velocityIndex("base_vz") == 5);
  for (int i = 0; i < m.nq(); ++i) CHECK(m.positionIndex(m.positionName(i)) == i);
  CHECK(m.actuatorIndex("knee_right") == 7);
  CHECK(m.velocityName(m.actuatorVelocityIndex(7)) == "knee_right");
  CHECK(m.bodyIndex("no_such_link") == -1);
  const CassieFixedSpring f;
  CHECK(f.nq() == 19);
  CHECK(f.nv() == 18);
  CHECK(f.totalMass() == Approx(m.totalMass()));
  CHECK(f.positionIndex("knee_joint_left") == -1);
  // The pelvis position coordinates move the pelvis.
  auto d = m.makeData();
  Eigen::VectorXd q = m.neutralConfiguration();
  q.segment<3>(4) << 0.1, -0.2, 0.85;
  m.setState(d, q, Eigen::VectorXd::Zero(m.nv()));
  CHECK((m.pointPosition(d, m.pelvisBody(), Eigen::Vector3d::Zero()) - Eigen::Vector3d(0.1, -0.2, 0.85)).norm() < 1e-14);
}

namespace {

// A standing-like configuration with every joint away from zero and a moving state.
void randomState(const Cassie& m, Eigen::VectorXd& q, Eigen::VectorXd& v, unsigned seed) {
  std::srand(seed);
  q = m.neutralConfiguration();
  Eigen::Quaterniond r(Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, 1.0, -0.4).normalized()));
  q.head<4>() << r.w(), r.x(), r.y(), r.z();
  q.segment<3>(4) << 0.1, -0.05, 0.9;
  for (int i = 7; i < m.nq(); ++i) q[i] = 0.3 * Eigen::VectorXd::Random(1)[0];
  q[m.positionIndex("knee_left")] = q[m.positionIndex("knee_right")] = -1.2;
  q[m.positionIndex("ankle_joint_left")] = q[m.positionIndex("ankle_joint_right")] = 1.4;
  v = Eigen::VectorXd::Random(m.nv());
}

template <class F>
Eigen::MatrixXd fdVelocity(const Cassie& m, const Eigen::VectorXd& q, const Eigen::VectorXd& dir, F f) {
  // d/dε f(q ⊕ ε·dir) at ε = 0 by central differences.
  Eigen::VectorXd qe(m.nq());
  return romrl::testing::centralDerivative(
      [&](double e) -> Eigen::MatrixXd {
        m.integrate(q, dir, e, qe);
        return f(qe);
      },
      0.0);
}

}  // namespace

TEST_CASE("Jacobians and JdotV match finite differences", "[robot]") {
  const auto& m = springed();
  auto d = m.makeData();
  auto d2 = m.makeData();
  Eigen::VectorXd q, v;
  randomState(m, q, v, 3);
  m.setState(d, q, v);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(m.nv());
  const Eigen::Vector3d p(0.03, -0.02, 0.05);
  Eigen::MatrixXd J(3, m.nv()), J6(6, m.nv());
  for (const char* link : {"pelvis", "toe_left", "toe_right", "heel_spring_left", "knee_spring_right", "plantar_rod_mass_left"}) {
    INFO(link);
    const int b = m.bodyIndex(link);
    m.pointJacobian(d, b, p, J);
    // J·e_k equals the FD derivative of the point position along each speed.
    for (int k = 0; k < m.nv(); ++k) {
      const Eigen::VectorXd e = Eigen::VectorXd::Unit(m.nv(), k);
      const Eigen::MatrixXd fd = fdVelocity(m, q, e, [&](const Eigen::VectorXd& qq) {
        m.setState(d2, qq, zero);
        return Eigen::MatrixXd(m.pointPosition(d2, b, p));
      });
      CHECK((fd - J.col(k)).norm() < 1e-7);
    }
    CHECK((m.pointVelocity(d, b, p) - J * v).norm() < 1e-12);
    // J̇v = d/dt (J) v along the motion q ⊕ t·v.
    const Eigen::MatrixXd Jdot = fdVelocity(m, q, v, [&](const Eigen::VectorXd& qq) {
      m.setState(d2, qq, zero);
      Eigen::MatrixXd Jq(3, m.nv());
      m.pointJacobian(d2, b, p, Jq);
      return Jq;
    });
    CHECK((Jdot * v - m.pointJdotV(d, b, p)).norm() < 1e-6 * (1 + (Jdot * v).norm()));
    // Angular: Jω v = ω, and its J̇v.
    m.bodyAngularJacobian(d, b, J);
    CHECK((J * v - m.bodyAngularVelocity(d, b)).norm() < 1e-12);
    const Eigen::MatrixXd Jwdot = fdVelocity(m, q, v, [&](const Eigen::VectorXd& qq) {
      m.setState(d2, qq, zero);
      Eigen::MatrixXd Jq(3, m.nv());
      m.bodyAngularJacobian(d2, b, Jq);
      return Jq;
    });
    CHECK((Jwdot * v - m.bodyAngularJdotV(d, b)).norm() < 1e-6 * (1 + (Jwdot * v).norm()));
    // Rotation derivative: Ṙ = [ω]× R.
    const Eigen::MatrixXd Rdot = fdVelocity(m, q, v, [&](const Eigen::VectorXd& qq) {
      m.setState(d2, qq, zero);
      return Eigen::MatrixXd(m.bodyRotation(d2, b));
    });
    const Eigen::Vector3d w = m.bodyAngularVelocity(d, b);
    Eigen::Matrix3d W;
    W << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
    CHECK((Rdot - W * m.bodyRotation(d, b)).norm() < 1e-7);
    m.frameJacobian(d, b, p, J6);
    CHECK((J6.bottomRows(3) * v - m.pointVelocity(d, b, p)).norm() < 1e-12);
  }
  // CoM.
  m.comJacobian(d, J);
  for (int k = 0; k < m.nv(); ++k) {
    const Eigen::VectorXd e = Eigen::VectorXd::Unit(m.nv(), k);
    const Eigen::MatrixXd fd = fdVelocity(m, q, e, [&](const Eigen::VectorXd& qq) {
      m.setState(d2, qq, zero);
      return Eigen::MatrixXd(m.comPosition(d2));
    });
    CHECK((fd - J.col(k)).norm() < 1e-7);
  }
  CHECK((m.comVelocity(d) - J * v).norm() < 1e-12);
  const Eigen::MatrixXd Jcdot = fdVelocity(m, q, v, [&](const Eigen::VectorXd& qq) {
    m.setState(d2, qq, zero);
    Eigen::MatrixXd Jq(3, m.nv());
    m.comJacobian(d2, Jq);
    return Jq;
  });
  CHECK((Jcdot * v - m.comJdotV(d)).norm() < 1e-6 * (1 + (Jcdot * v).norm()));
  // Loop closure.
  Eigen::MatrixXd G(2, m.nv());
  m.loopConstraintJacobian(d, G);
  for (int k = 0; k < m.nv(); ++k) {
    const Eigen::VectorXd e = Eigen::VectorXd::Unit(m.nv(), k);
    const Eigen::MatrixXd fd = fdVelocity(m, q, e, [&](const Eigen::VectorXd& qq) {
      m.setState(d2, qq, zero);
      return Eigen::MatrixXd(m.loopConstraintError(d2));
    });
    CHECK((fd - G.col(k)).norm() < 1e-7);
  }
  // The base does not change a rod's length.
  CHECK(G.leftCols(6).isZero(0.0));  // exactly: the shared joints are skipped, not summed to round-off
  const Eigen::MatrixXd Gdot = fdVelocity(m, q, v, [&](const Eigen::VectorXd& qq) {
    m.setState(d2, qq, v);
    Eigen::MatrixXd Gq(2, m.nv());
    m.loopConstraintJacobian(d2, Gq);
    return Gq;
  });
  Eigen::VectorXd gdv(2);
  m.loopConstraintJdotV(d, gdv);
  CHECK((Gdot * v - gdv).norm() < 1e-6 * (1 + (Gdot * v).norm()));
}

TEST_CASE("mass matrix: Simbody's plus exactly the reflected inertia, symmetric positive definite", "[robot]") {
  const auto& m = springed();
  auto d = m.makeData();
  Eigen::VectorXd q, v;
  randomState(m, q, v, 5);
  m.setState(d, q, v);
  Eigen::MatrixXd M(m.nv(), m.nv()), Ms(m.nv(), m.nv());
  m.massMatrix(d, M);
  romrl::testing::CassieReference::massMatrix(m, d, Ms);
  const Eigen::MatrixXd diff = M - Ms;
  // The difference is diagonal and equals the reflected inertia at the 10 motor joints.
  CHECK((Eigen::MatrixXd(diff.diagonal().asDiagonal()) - diff).norm() < 1e-10);
  CHECK((diff.diagonal() - m.reflectedInertia()).norm() < 1e-10);
  CHECK(m.reflectedInertia().sum() == Approx(2 * (0.038125 * 2 + 0.09344 * 2 + 0.01225)));
  CHECK(m.reflectedInertia()[m.velocityIndex("toe_left")] == 0.01225);
  CHECK((M - M.transpose()).norm() < 1e-12);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(M);
  CHECK(es.eigenvalues().minCoeff() > 0);
  // Kinetic energy from M matches Σ ½ m v² + ½ ωᵀIω computed by Simbody (+ rotor term).
  CHECK(m.kineticEnergy(d) == Approx(0.5 * v.dot(Ms * v) + 0.5 * v.dot(m.reflectedInertia().cwiseProduct(v))));
}

TEST_CASE("bias forces: inverse dynamics consistency and passive parts", "[robot]") {
  const auto& m = springed();
  auto d = m.makeData();
  auto d2 = m.makeData();
  Eigen::VectorXd q, v;
  randomState(m, q, v, 7);
  m.setState(d, q, v);
  Eigen::VectorXd h(m.nv()), g(m.nv()), f(m.nv());
  m.biasForces(d, h);
  m.gravityForces(d, g);
  m.passiveForces(d, f);
  Eigen::VectorXd hsim(m.nv());
  romrl::testing::CassieReference::biasForces(m, d, hsim);
  CHECK((h - hsim).norm() < 1e-9 * (1 + hsim.norm()));
  // g(q) = ∂V_gravity/∂q along each speed (FD of the potential without springs).
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(m.nv());
  for (int k = 0; k < m.nv(); ++k) {
    const Eigen::VectorXd e = Eigen::VectorXd::Unit(m.nv(), k);
    const Eigen::MatrixXd fd = fdVelocity(m, q, e, [&](const Eigen::VectorXd& qq) {
      m.setState(d2, qq, zero);
      Eigen::MatrixXd r(1, 1);
      r(0, 0) = m.totalMass() * 9.81 * m.comPosition(d2).z();
      return r;
    });
    CHECK(std::abs(fd(0, 0) - g[k]) < 1e-6);
  }
  // Spring torque sign: a positive knee-spring deflection gives a negative torque.
  const int ks = m.velocityIndex("knee_joint_left");
  CHECK(f[ks] == Approx(-1500.0 * q[ks + 1] - 0.1 * v[ks]));
  const int hs = m.velocityIndex("ankle_spring_joint_right");
  CHECK(f[hs] == Approx(-1250.0 * q[hs + 1] - 10.0 * v[hs]));
  // Energy balance: d/dt(T + V) = vᵀ(f_passive) for the unforced system, i.e.
  // the bias contains exactly the velocity-product terms: vᵀ(h − g + f) = ½ vᵀ Ṁ v.
  const Eigen::MatrixXd Mdot = fdVelocity(m, q, v, [&](const Eigen::VectorXd& qq) {
    m.setState(d2, qq, zero);
    Eigen::MatrixXd Mq(m.nv(), m.nv());
    m.massMatrix(d2, Mq);
    return Mq;
  });
  const Eigen::VectorXd kq = -f - m.jointDamping().cwiseProduct(v);  // spring part k·q
  CHECK(v.dot(h - g - kq - m.jointDamping().cwiseProduct(v)) == Approx(0.5 * v.dot(Mdot * v)).epsilon(1e-6));
}

namespace {
// Every query of the model at the state set in `d`, in one vector (exact comparisons).
template <class Model>
Eigen::VectorXd allQueries(const Model& m, typename Model::Data& d, bool positionsFirst) {
  std::vector<double> out;
  auto put = [&](const auto& x) {
    for (Eigen::Index j = 0; j < x.cols(); ++j)
      for (Eigen::Index i = 0; i < x.rows(); ++i) out.push_back(x(i, j));
  };
  Eigen::MatrixXd J(3, m.nv()), J6(6, m.nv()), G(2, m.nv()), M(m.nv(), m.nv());
  Eigen::VectorXd h(m.nv()), g(m.nv()), gdv(2);
  const Eigen::Vector3d p(0.03, -0.02, 0.05);
  auto positions = [&] {
    m.loopConstraintJacobian(d, G);
    put(G);
    put(m.loopConstraintError(d));
    m.massMatrix(d, M);
    put(M);
    m.comJacobian(d, J);
    put(J);
    put(m.comPosition(d));
    for (int b = 0; b < m.nBodies(); ++b) {
      put(m.pointPosition(d, b, p));
      m.pointJacobian(d, b, p, J);
      put(J);
      put(m.bodyRotation(d, b));
      m.frameJacobian(d, b, p, J6);
      put(J6);
    }
    m.gravityForces(d, g);
    put(g);
  };
  auto velocities = [&] {
    m.biasForces(d, h);
    put(h);
    m.loopConstraintJdotV(d, gdv);
    put(gdv);
    put(m.comVelocity(d));
    put(m.comJdotV(d));
    for (int b = 0; b < m.nBodies(); ++b) {
      put(m.pointVelocity(d, b, p));
      put(m.pointJdotV(d, b, p));
      put(m.bodyAngularVelocity(d, b));
      put(m.bodyAngularJdotV(d, b));
      put(m.frameJdotV(d, b, p));
    }
    put(Eigen::Vector2d(m.kineticEnergy(d), m.potentialEnergy(d)));
  };
  if (positionsFirst) {
    positions();
    velocities();
  } else {
    velocities();
    positions();
  }
  return Eigen::Map<Eigen::VectorXd>(out.data(), static_cast<Eigen::Index>(out.size()));
}
}  // namespace

TEST_CASE("setState's cache reading and setStateLazy give exactly the reference numbers", "[robot]") {
  // With Simbody's kinematics: setStateReference reads Simbody's caches one accessor call
  // per body and realizes both stages at once; setState reads the cache arrays directly,
  // setStateLazy defers the velocity stage to the first query that needs it. All three
  // must agree bit for bit.
  const auto& m = romrl::testing::springedSimbodyKinematics();
  REQUIRE(m.kinematicsSource() == KinematicsSource::Simbody);
  auto dRef = m.makeData();
  auto dFast = m.makeData();
  auto dLazy = m.makeData();
  Eigen::VectorXd q, v, q2, v2;
  for (unsigned seed : {3u, 11u, 29u}) {
    randomState(m, q, v, seed);
    randomState(m, q2, v2, seed + 100);
    romrl::testing::CassieReference::setState(m, dRef, q, v);
    const Eigen::VectorXd ref = allQueries(m, dRef, true);
    m.setState(dFast, q, v);
    CHECK((allQueries(m, dFast, true).array() == ref.array()).all());
    // A lazy state replaced before its velocity level was read, then position queries
    // first (as the rod projection does), or velocity queries first.
    m.setStateLazy(dLazy, q2, v2);
    m.pointPosition(dLazy, m.toeBody(Side::Left), Cassie::toeFront());
    m.setStateLazy(dLazy, q, v);
    CHECK((allQueries(m, dLazy, true).array() == ref.array()).all());
    m.setStateLazy(dLazy, q, v);
    const Eigen::VectorXd velFirst = allQueries(m, dLazy, false);
    romrl::testing::CassieReference::setState(m, dRef, q, v);
    CHECK((velFirst.array() == allQueries(m, dRef, false).array()).all());
    CHECK(m.q(dLazy) == q);
    CHECK(m.v(dLazy) == v);
  }
}

namespace {
// |a − b| ≤ tol·(1 + |b|) entry by entry (the queries mix metres, rad/s and N·m).
bool closeEntrywise(const Eigen::VectorXd& a, const Eigen::VectorXd& b, double tol) {
  return a.size() == b.size() && ((a - b).array().abs() <= tol * (1.0 + b.array().abs())).all();
}

template <class Model>
void checkRecursiveKinematics(const Model& m) {
  REQUIRE(m.kinematicsSource() == KinematicsSource::Recursive);
  auto dRef = m.makeData();
  auto dRec = m.makeData();
  auto dLazy = m.makeData();
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd q = m.neutralConfiguration(), v(m.nv());
    // A random orientation (unnormalized: Simbody normalizes it, so must the model),
    // position, joint angles over ±1.5 rad and speeds over ±3 (rad or m)/s.
    Eigen::Vector4d quat(u(rng), u(rng), u(rng), u(rng));
    q.template head<4>() = (1.0 + 0.2 * u(rng)) * quat.normalized();
    for (int i = 4; i < 7; ++i) q[i] = u(rng);
    for (int i = 7; i < m.nq(); ++i) q[i] = 1.5 * u(rng);
    for (int i = 0; i < m.nv(); ++i) v[i] = 3.0 * u(rng);
    romrl::testing::CassieReference::setState(m, dRef, q, v);
    const Eigen::VectorXd ref = allQueries(m, dRef, true);
    m.setState(dRec, q, v);
    const Eigen::VectorXd rec = allQueries(m, dRec, true);
    INFO("trial " << trial << ", largest difference " << (rec - ref).cwiseAbs().maxCoeff());
    CHECK(closeEntrywise(rec, ref, 1e-10));
    m.setStateLazy(dLazy, q, v);
    CHECK(closeEntrywise(allQueries(m, dLazy, false), allQueries(m, dRef, false), 1e-10));
  }
}
}  // namespace

TEST_CASE("recursive kinematics agree with Simbody's on random states", "[robot]") {
  // Every query (poses, velocities, Jacobians, J̇v, M, h, energies) of both variants,
  // with the model's own forward kinematics against Simbody's realized stages.
  checkRecursiveKinematics(springed());
  checkRecursiveKinematics(romrl::testing::fixedSpring());
}

TEST_CASE("queries do not allocate after makeData", "[robot]") {
  const auto& m = springed();
  auto d = m.makeData();
  Eigen::VectorXd q, v;
  randomState(m, q, v, 9);
  Eigen::MatrixXd M(m.nv(), m.nv()), B(m.nv(), m.nu()), Jc(3, m.nv()), Jp(3, m.nv()), G(2, m.nv()), J6(6, m.nv());
  Eigen::VectorXd h(m.nv()), gdv(2);
  m.setState(d, q, v);  // warm-up (first realization may size Simbody caches)
  m.biasForces(d, h);
  {
    romrl::test::AllocationScope s1;
    m.setState(d, q, v);
    CHECK(s1.count() == 0);
    m.massMatrix(d, M);
    CHECK(s1.count() == 0);
    m.biasForces(d, h);
    CHECK(s1.count() == 0);
    m.setStateLazy(d, q, v);
    m.loopConstraintJacobian(d, G);
    m.biasForces(d, h);
    romrl::testing::CassieReference::setState(m, d, q, v);
    CHECK(s1.count() == 0);
  }
  romrl::test::AllocationScope scope;
  for (int rep = 0; rep < 3; ++rep) {
    m.setState(d, q, v);
    m.massMatrix(d, M);
    m.biasForces(d, h);
    m.actuationMatrix(B);
    m.comJacobian(d, Jc);
    Eigen::Vector3d a = m.comJdotV(d) + m.comPosition(d) + m.comVelocity(d);
    for (int s = 0; s < 2; ++s)
      for (const Eigen::Vector3d& p : {Cassie::toeFront(), Cassie::toeRear()}) {
        const int b = m.toeBody(sideAt(s));
        m.pointJacobian(d, b, p, Jp);
        a += m.pointJdotV(d, b, p) + m.pointPosition(d, b, p);
      }
    m.frameJacobian(d, m.pelvisBody(), Eigen::Vector3d::Zero(), J6);
    a += m.frameJdotV(d, m.pelvisBody(), Eigen::Vector3d::Zero()).head<3>();
    m.loopConstraintJacobian(d, G);
    m.loopConstraintJdotV(d, gdv);
    CHECK(std::isfinite(a.sum()));
  }
  CHECK(scope.count() == 0);
}

namespace {
std::string writeVariant(const std::string& name, const std::string& from, const std::string& to) {
  std::ifstream f(Cassie::defaultUrdfPath());
  std::stringstream ss;
  ss << f.rdbuf();
  std::string t = ss.str();
  const auto pos = t.find(from);
  REQUIRE(pos != std::string::npos);
  t.replace(pos, from.size(), to);
  const std::string path = "malformed_" + name + ".urdf";
  std::ofstream(path) << t;
  return path;
}
std::string errorOf(const std::string& path) {
  try {
    Cassie m(path);
  } catch (const UrdfError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("malformed URDF files give errors naming the element and the file", "[robot]") {
  SECTION("missing link") {
    const auto path = writeVariant("missing", "<child link=\"toe_left\"/>", "<child link=\"toe_lft\"/>");
    const std::string msg = errorOf(path);
    INFO(msg);
    CHECK(msg.find(path) != std::string::npos);
    CHECK(msg.find("toe_lft") != std::string::npos);
    CHECK(msg.find("joint [toe_left]") != std::string::npos);
    std::remove(path.c_str());
  }
  SECTION("bad number in a mass") {
    const auto path = writeVariant("badmass", "<mass value=\"5.52\"/>", "<mass value=\"5.5x2\"/>");
    const std::string msg = errorOf(path);
    INFO(msg);
    CHECK(msg.find(path) != std::string::npos);
    CHECK(msg.find("link [thigh_left]") != std::string::npos);
    CHECK(msg.find("5.5x2") != std::string::npos);
    std::remove(path.c_str());
  }
  SECTION("bad number in an origin (urdfdom alone accepts it)") {
    const auto path = writeVariant("badxyz", "xyz=\".12 0 0.0045\"", "xyz=\".12 0 0.0.045\"");
    const std::string msg = errorOf(path);
    INFO(msg);
    CHECK(msg.find(path) != std::string::npos);
    CHECK(msg.find("joint [knee_left]") != std::string::npos);
    CHECK(msg.find("line") != std::string::npos);
    std::remove(path.c_str());
  }
  SECTION("kinematic loop through a second parent (urdfdom alone accepts it)") {
    const auto path = writeVariant("loop", "</robot>",
                                   "  <joint name=\"closing_joint\" type=\"fixed\">\n    <parent link=\"toe_left\"/>\n"
                                   "    <child link=\"thigh_right\"/>\n  </joint>\n</robot>");
    const std::string msg = errorOf(path);
    INFO(msg);
    CHECK(msg.find(path) != std::string::npos);
    CHECK(msg.find("joint [closing_joint]") != std::string::npos);
    CHECK(msg.find("loop") != std::string::npos);
    std::remove(path.c_str());
  }
  SECTION("kinematic loop through the root") {
    const auto path = writeVariant("rootloop", "</robot>",
                                   "  <joint name=\"closing_joint\" type=\"fixed\">\n    <parent link=\"toe_left\"/>\n"
                                   "    <child link=\"pelvis\"/>\n  </joint>\n</robot>");
    const std::string msg = errorOf(path);
    INFO(msg);
    CHECK(msg.find(path) != std::string::npos);
    CHECK(msg.find("root") != std::string::npos);
    std::remove(path.c_str());
  }
  SECTION("missing file and a URDF that is not a Cassie") {
    CHECK(errorOf("no_such_file.urdf").find("no_such_file.urdf: cannot open") != std::string::npos);
    const auto path = writeVariant("notcassie", "<joint name=\"toe_right\" type=\"revolute\">", "<joint name=\"toe_right\" type=\"fixed\">");
    const std::string msg = errorOf(path);
    INFO(msg);
    CHECK(msg.find(path) != std::string::npos);
    CHECK(msg.find("not a Cassie") != std::string::npos);
    std::remove(path.c_str());
  }
}
