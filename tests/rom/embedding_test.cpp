#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <cmath>

#include "romrl/rom.hpp"
#include "support/alloc_counter.hpp"
#include "support/point_mass_robot.hpp"
#include "support/finite_differences.hpp"

using namespace romrl;
using Robot = romrl::test::PointMassBiped;

static_assert(KinematicModel<Robot>, "the test robot must satisfy romrl::KinematicModel");
static_assert(!DynamicModel<Robot> && !WalkingModel<Robot>, "the test robot has no dynamics, so no walking controller");

namespace {

// A smooth state trajectory q(t) = q0 + v0·t + ½·a·t² (q = v for this robot).
struct Trajectory {
  Eigen::VectorXd q0, v0, a;
  Eigen::VectorXd q(double t) const { return q0 + v0 * t + 0.5 * a * t * t; }
  Eigen::VectorXd v(double t) const { return v0 + a * t; }
};

Trajectory makeTrajectory(int nv) {
  Trajectory tr;
  tr.q0 = Eigen::VectorXd::Zero(nv);
  tr.v0 = Eigen::VectorXd::Zero(nv);
  tr.a = Eigen::VectorXd::Zero(nv);
  // base x y z yaw pitch roll | left roll pitch length | right roll pitch length
  tr.q0 << 0.1, -0.2, 0.85, 0.7, 0.15, -0.1, 0.05, 0.3, 0.35, -0.04, -0.2, 0.4;
  tr.v0 << 0.5, 0.1, -0.05, 0.9, -0.4, 0.6, 0.3, -0.7, 0.2, 0.5, 0.8, -0.3;
  tr.a << -0.3, 0.2, 0.1, 1.1, 0.7, -0.9, 0.4, 0.6, -0.5, -0.2, 0.3, 0.9;
  return tr;
}

// In YawFrame::Frozen, the reference quantity is d expressed in the frame frozen at t0.
Eigen::Vector3d frozenPosition(const Robot& robot, Robot::Data& data, const RomEmbedding<Robot>& emb, Side s,
                               double frozenYaw) {
  const Eigen::Vector3d d = robot.comPosition(data) - robot.pointPosition(data, emb.footBody(s), emb.contactPoint(s));
  const Eigen::Matrix3d R = Eigen::AngleAxisd(frozenYaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return RomEmbedding<Robot>::mirror(R.transpose() * d, s);
}

}  // namespace

TEST_CASE("the test robot's own Jacobians and JdotV match finite differences", "[rom][embedding]") {
  const Robot robot;
  auto data = robot.makeData();
  const auto tr = makeTrajectory(robot.nv());
  const double t0 = 0.2, h = 1e-5;
  robot.setState(data, tr.q(t0), tr.v(t0));
  const int toe = robot.bodyIndex("toe_left");
  const Eigen::Vector3d c(0.02115, 0.056, 0.0);
  Eigen::MatrixXd J(3, robot.nv()), Jc(3, robot.nv()), Jw(3, robot.nv());
  robot.pointJacobian(data, toe, c, J);
  robot.comJacobian(data, Jc);
  robot.bodyAngularJacobian(data, robot.bodyIndex("pelvis"), Jw);
  const Eigen::Vector3d vpt = robot.pointVelocity(data, toe, c), vcom = robot.comVelocity(data);
  const Eigen::VectorXd v = tr.v(t0), vdot = tr.a;
  const Eigen::Vector3d accPt = J * vdot + robot.pointJdotV(data, toe, c);
  const Eigen::Vector3d accCom = Jc * vdot + robot.comJdotV(data);
  const Eigen::Vector3d wdot = Jw * vdot + robot.bodyAngularJdotV(data, robot.bodyIndex("pelvis"));
  REQUIRE((J * v - vpt).norm() < 1e-12);
  REQUIRE((Jc * v - vcom).norm() < 1e-12);

  auto at = [&](double t) {
    robot.setState(data, tr.q(t), tr.v(t));
    return std::make_tuple(robot.pointPosition(data, toe, c), robot.pointVelocity(data, toe, c),
                           robot.comPosition(data), robot.comVelocity(data),
                           robot.bodyAngularVelocity(data, robot.bodyIndex("pelvis")));
  };
  const auto [pp, vp, cp, cvp, wp] = at(t0 + h);
  const auto [pm, vm, cm, cvm, wm] = at(t0 - h);
  using romrl::testing::centralDifference;
  REQUIRE((centralDifference(pp, pm, h) - vpt).norm() < 1e-8);
  REQUIRE((centralDifference(cp, cm, h) - vcom).norm() < 1e-8);
  REQUIRE((centralDifference(vp, vm, h) - accPt).norm() < 1e-7);
  REQUIRE((centralDifference(cvp, cvm, h) - accCom).norm() < 1e-7);
  REQUIRE((centralDifference(wp, wm, h) - wdot).norm() < 1e-7);
}

TEST_CASE("embedding y, ydot, J and JdotV match finite differences along a trajectory", "[rom][embedding]") {
  const Robot robot;
  auto data = robot.makeData();
  const auto tr = makeTrajectory(robot.nv());
  const double h = 1e-5;
  for (YawFrame mode : {YawFrame::Differentiated, YawFrame::Frozen}) {
    EmbeddingConfig cfg;
    cfg.yawFrame = mode;
    const RomEmbedding<Robot> emb(robot, cfg);
    REQUIRE(emb.status() == EmbeddingStatus::Ok);
    auto ed = emb.makeData();
    for (Side s : {Side::Left, Side::Right}) {
      for (double t0 : {0.0, 0.25}) {
        INFO("mode " << int(mode) << " stance " << int(s) << " t0 " << t0);
        robot.setState(data, tr.q(t0), tr.v(t0));
        emb.compute(data, s, ed);
        const Eigen::Vector3d y0 = ed.y, yd0 = ed.ydot, JdV = ed.JdotV;
        const Eigen::MatrixXd J = ed.J;
        const double yaw0 = ed.yaw;
        REQUIRE((emb.position(data, s) - y0).norm() < 1e-14);
        REQUIRE((J * tr.v(t0) - yd0).norm() < 1e-12);
        const Eigen::Vector3d ydd = J * tr.a + JdV;

        // Time derivatives along the trajectory.
        auto sample = [&](double t) {
          robot.setState(data, tr.q(t), tr.v(t));
          emb.compute(data, s, ed);
          Eigen::Vector3d pos = mode == YawFrame::Frozen ? frozenPosition(robot, data, emb, s, yaw0) : ed.y;
          Eigen::Vector3d vel = ed.ydot;
          if (mode == YawFrame::Frozen) {
            // velocity expressed in the frame frozen at t0
            const Eigen::Matrix3d Rt = Eigen::AngleAxisd(ed.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
            const Eigen::Matrix3d R0 = Eigen::AngleAxisd(yaw0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
            vel = RomEmbedding<Robot>::mirror(R0.transpose() * Rt * RomEmbedding<Robot>::mirror(ed.ydot, s), s);
          }
          return std::make_pair(pos, vel);
        };
        const auto [yp, vp] = sample(t0 + h);
        const auto [ym, vm] = sample(t0 - h);
        REQUIRE((romrl::testing::centralDifference(yp, ym, h) - yd0).norm() < 1e-8);
        REQUIRE((romrl::testing::centralDifference(vp, vm, h) - ydd).norm() < 1e-6);

        // Jacobian columns against perturbations of q (q = v here).
        if (mode == YawFrame::Differentiated) {
          const Eigen::VectorXd q = tr.q(t0);
          for (int j = 0; j < robot.nv(); ++j) {
            Eigen::VectorXd qp = q, qm = q;
            qp[j] += h;
            qm[j] -= h;
            robot.setState(data, qp, tr.v(t0));
            const Eigen::Vector3d rp = emb.position(data, s);
            robot.setState(data, qm, tr.v(t0));
            const Eigen::Vector3d rm = emb.position(data, s);
            REQUIRE(((rp - rm) / (2 * h) - J.col(j)).norm() < 1e-8);
          }
        }
      }
    }
  }
}

TEST_CASE("right stance is the mirror image of left stance", "[rom][embedding]") {
  const Robot robot;
  auto data = robot.makeData();
  const RomEmbedding<Robot> emb(robot);
  auto ed = emb.makeData();
  // Symmetric posture, zero yaw/roll, legs mirrored: left and right give the same ROM
  // state up to the y-flip of the contact-point offset and the asymmetric point masses;
  // check the defining relation instead: right = mirror(world-yaw vector to the right foot).
  Eigen::VectorXd q = Eigen::VectorXd::Zero(robot.nq()), v = Eigen::VectorXd::Zero(robot.nv());
  q << 0, 0, 0.9, 0.4, 0, 0, 0.1, 0.2, 0.3, -0.1, 0.2, 0.3;
  v << 0.3, 0.1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0;
  robot.setState(data, q, v);
  emb.compute(data, Side::Right, ed);
  const Eigen::Vector3d d = robot.comPosition(data) -
                            robot.pointPosition(data, emb.footBody(Side::Right), emb.contactPoint(Side::Right));
  const Eigen::Vector3d local = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix().transpose() * d;
  REQUIRE(ed.y.x() == Approx(local.x()));
  REQUIRE(ed.y.y() == Approx(-local.y()));
  REQUIRE(ed.y.z() == Approx(local.z()));
  REQUIRE((ed.y.y() > 0.0) == (local.y() < 0.0));
}

TEST_CASE("embedding queries do not allocate and missing bodies are reported", "[rom][embedding]") {
  const Robot robot;
  auto data = robot.makeData();
  const RomEmbedding<Robot> emb(robot);
  auto ed = emb.makeData();
  const auto tr = makeTrajectory(robot.nv());
  robot.setState(data, tr.q(0.1), tr.v(0.1));
  {
    romrl::test::AllocationScope scope;
    emb.compute(data, Side::Left, ed);
    emb.compute(data, Side::Right, ed);
    REQUIRE(scope.count() == 0);
  }
  EmbeddingConfig cfg;
  cfg.leftFootBody = "no_such_body";
  REQUIRE(RomEmbedding<Robot>(robot, cfg).status() == EmbeddingStatus::MissingBody);
}
