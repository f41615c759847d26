// The model's debug checks (core/assert.hpp), turned into exceptions the way a program
// may: ROMRL_ASSERT is defined before any romrl header. This file is built header-only
// (tests/robot/CMakeLists.txt links romrl_sim, not the compiled instances), so the model
// here is instantiated with the checks on, whatever the build type.
#include <stdexcept>

#define ROMRL_ASSERT(condition, message) \
  ((condition) ? static_cast<void>(0) : throw std::logic_error(message))

#include <catch2/catch.hpp>

#include "romrl/sim.hpp"

using namespace romrl;

static_assert(WalkingModel<CassieFixedSpring> && WalkingModel<Cassie>, "both Cassie models can be walked");
static_assert(JointIndexedModel<Cassie>);

TEST_CASE("CassieModel's entry points check sizes and body indices", "[robot][checks]") {
  const Cassie m;
  auto d = m.makeData();
  const Eigen::VectorXd q = m.neutralConfiguration(), v = Eigen::VectorXd::Zero(m.nv());

  // Right sizes and indices pass, and compute as usual.
  REQUIRE_NOTHROW(m.setState(d, q, v));
  const int toe = m.toeBody(Side::Left);
  Eigen::MatrixXd J(3, m.nv());
  REQUIRE_NOTHROW(m.pointJacobian(d, toe, Cassie::toeMid(), J));
  CHECK(J.allFinite());

  // Wrong sizes and indices are reported, with the model's message.
  CHECK_THROWS_WITH(m.setState(d, q.head(m.nq() - 1), v), Catch::Contains("setState needs q"));
  CHECK_THROWS_WITH(m.setStateLazy(d, q, Eigen::VectorXd::Zero(m.nv() + 1)), Catch::Contains("setState needs q"));
  CHECK_THROWS_WITH(m.pointPosition(d, -1, Cassie::toeMid()), Catch::Contains("body index out of range"));
  CHECK_THROWS_WITH(m.bodyRotation(d, m.nBodies()), Catch::Contains("body index out of range"));
  Eigen::MatrixXd Jshort(3, m.nv() - 1), J6(6, m.nv());
  CHECK_THROWS_WITH(m.pointJacobian(d, toe, Cassie::toeMid(), Jshort), Catch::Contains("J must be 3 × nv"));
  CHECK_THROWS_WITH(m.comJacobian(d, J6), Catch::Contains("J must be 3 × nv"));
  CHECK_NOTHROW(m.frameJacobian(d, toe, Cassie::toeMid(), J6));
  Eigen::MatrixXd M(m.nv(), m.nv() - 1);
  CHECK_THROWS_WITH(m.massMatrix(d, M), Catch::Contains("M must be nv × nv"));
  Eigen::VectorXd h(m.nv() - 1);
  CHECK_THROWS_WITH(m.biasForces(d, h), Catch::Contains("h needs nv entries"));
  Eigen::MatrixXd B(m.nv(), m.nu() + 1);
  CHECK_THROWS_WITH(m.actuationMatrix(B), Catch::Contains("B must be nv × nu"));
  Eigen::VectorXd qOut(m.nq());
  CHECK_THROWS_WITH(m.integrate(q, Eigen::VectorXd::Zero(m.nv() - 1), 1e-3, qOut), Catch::Contains("integrate"));
}
