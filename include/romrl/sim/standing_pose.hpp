#pragma once
// A standing initial state: inverse kinematics for a level pelvis at a given height
// above the (possibly inclined) ground with both feet flat on it, the rods closed, and
// the leaf springs at their static deflection under the robot's weight (static balance
// of gravity, spring torques, motor torques, rod and contact forces).
#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "romrl/robot/cassie_model.hpp"

namespace romrl {

struct StandingPose {
  Eigen::VectorXd q, v;        // v = 0
  Eigen::VectorXd u;           // static motor torques (joint side)
  Eigen::Matrix<double, 3, 4> contactForces;  // world frame: left front, left rear, right front, right rear
  Eigen::Vector2d rodForces;   // multipliers of the rod constraints
  double ikResidual = 0;       // m
  double balanceResidual = 0;  // N or N·m
  bool converged = false;
};

namespace detail {

// The standing pose's unknowns and scratch: the configuration, the four leg joints of each
// side that the feet's IK moves, and the spring joints that the static balance sets.
template <class Variant>
struct StandingSolve {
  using Model = CassieModel<Variant>;
  const Model& model;
  typename Model::Data data;
  Eigen::Vector3d n;  // ground normal
  Eigen::VectorXd q, zero;
  int idx[2][4];      // per side: hip pitch, knee, ankle, toe
  std::vector<int> springQ;

  StandingSolve(const Model& m, double incline, double pelvisHeight)
      : model(m), data(m.makeData()), n(std::sin(incline), 0.0, std::cos(incline)),
        q(m.neutralConfiguration()), zero(Eigen::VectorXd::Zero(m.nv())) {
    q[6] = pelvisHeight;  // ground height below the pelvis (x = 0) is 0
    const char* side[2] = {"left", "right"};
    for (int s = 0; s < 2; ++s) {
      const std::string sf = side[s];
      idx[s][0] = model.positionIndex("hip_pitch_" + sf);
      idx[s][1] = model.positionIndex("knee_" + sf);
      idx[s][2] = model.positionIndex("ankle_joint_" + sf);
      idx[s][3] = model.positionIndex("toe_" + sf);
      q[idx[s][0]] = 0.5;
      q[idx[s][1]] = -1.25;
      q[idx[s][2]] = 1.45;
      q[idx[s][3]] = -1.5;
    }
    for (auto name : cassie::kSpringJoints)
      if (model.positionIndex(name) >= 0) springQ.push_back(model.positionIndex(name));
  }

  // Side s's residual: both toe points on the ground, its rod closed, the toe midpoint at x.
  Eigen::Vector4d legResidual(const Eigen::VectorXd& qq, int s, double xTarget) {
    model.setState(data, qq, zero);
    const int toe = model.toeBody(sideAt(s));
    const Eigen::Vector3d pf = model.pointPosition(data, toe, Model::toeFront());
    const Eigen::Vector3d pr = model.pointPosition(data, toe, Model::toeRear());
    Eigen::Vector4d r;
    r << n.dot(pf), n.dot(pr), model.loopConstraintError(data)[s], 0.5 * (pf.x() + pr.x()) - xTarget;
    return r;
  }

  // Newton on side s's four leg joints (finite-difference Jacobian, steps clipped to 0.2).
  void solveLeg(int s, double xTarget) {
    for (int it = 0; it < 30; ++it) {
      const Eigen::Vector4d r = legResidual(q, s, xTarget);
      if (r.cwiseAbs().maxCoeff() < 1e-12) break;
      Eigen::Matrix4d J;
      for (int k = 0; k < 4; ++k) {
        Eigen::VectorXd qp = q;
        qp[idx[s][k]] += 1e-7;
        J.col(k) = (legResidual(qp, s, xTarget) - r) / 1e-7;
      }
      Eigen::Vector4d dx = J.fullPivLu().solve(-r);
      const double mx = dx.cwiseAbs().maxCoeff();
      if (mx > 0.2) dx *= 0.2 / mx;
      for (int k = 0; k < 4; ++k) q[idx[s][k]] += dx[k];
    }
  }

  // Both feet flat, centred under the CoM (its vertical projection, so the static balance
  // needs no ankle torque beyond what the support allows); the worst residual left.
  double solveIk() {
    double worst = 0;
    for (int outer = 0; outer < 8; ++outer) {
      model.setState(data, q, zero);
      const double xTarget = model.comPosition(data).x();
      worst = 0;
      for (int s = 0; s < 2; ++s) {
        solveLeg(s, xTarget);
        worst = std::max(worst, legResidual(q, s, xTarget).cwiseAbs().maxCoeff());
      }
      model.setState(data, q, zero);
      if (std::abs(model.comPosition(data).x() - xTarget) < 1e-9) break;
    }
    return worst;
  }

  // Static balance at q: B u + Σ Jcᵀ λc + Gᵀ λh − K q_s = g(q), for x = (u, λc, λh, q_s),
  // minimum-norm over the internal contact forces. Returns |A x − g|∞.
  double solveBalance(Eigen::VectorXd& x) {
    const int nv = model.nv(), nu = model.nu();
    const int ns = static_cast<int>(springQ.size());
    Eigen::MatrixXd B(nv, nu), G(2, nv), Jp(3, nv);
    model.actuationMatrix(B);
    model.setState(data, q, zero);
    Eigen::VectorXd g(nv);
    model.gravityForces(data, g);
    model.loopConstraintJacobian(data, G);
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(nv, nu + 12 + 2 + ns);
    A.leftCols(nu) = B;
    for (int c = 0; c < 4; ++c) {
      const int toe = model.toeBody(sideAt(c / 2));
      model.pointJacobian(data, toe, c % 2 == 0 ? Model::toeFront() : Model::toeRear(), Jp);
      A.middleCols(nu + 3 * c, 3) = Jp.transpose();
    }
    A.middleCols(nu + 12, 2) = G.transpose();
    for (int k = 0; k < ns; ++k) A(springQ[static_cast<std::size_t>(k)] - 1, nu + 14 + k) = -model.jointStiffness()[springQ[static_cast<std::size_t>(k)] - 1];
    // Scale columns so the norm weighs forces (N) rather than the radian-sized spring deflections.
    Eigen::VectorXd scale = Eigen::VectorXd::Ones(A.cols());
    for (int k = 0; k < ns; ++k) scale[nu + 14 + k] = 1e-3;
    const Eigen::MatrixXd As = A * scale.asDiagonal();
    x = scale.asDiagonal() * As.completeOrthogonalDecomposition().solve(g);
    return (A * x - g).cwiseAbs().maxCoeff();
  }

  // The springs' deflections from x into q; the largest change.
  double takeSprings(const Eigen::VectorXd& x) {
    const int nu = model.nu();
    double change = 0;
    for (std::size_t k = 0; k < springQ.size(); ++k) {
      const auto qi = static_cast<Eigen::Index>(springQ[k]);
      change = std::max(change, std::abs(q[qi] - x[nu + 14 + static_cast<Eigen::Index>(k)]));
      q[qi] = x[nu + 14 + static_cast<Eigen::Index>(k)];
    }
    return change;
  }
};

}  // namespace detail

// `incline` as in SimulatorOptions (ground normal (sin γ, 0, cos γ), plane through the
// origin); `pelvisHeight` above the ground point below the pelvis; `stanceWidth` is the
// lateral toe-mid distance target (unused when the hips stay at zero roll and yaw: the
// width follows from the leg geometry).
template <class Variant>
StandingPose standingPose(const CassieModel<Variant>& model, double incline = 0.0,
                          double pelvisHeight = cassie::kNominalPelvisHeight) {
  StandingPose out;
  detail::StandingSolve<Variant> w(model, incline, pelvisHeight);
  // IK and static balance in turn: the balance moves the springs, which moves the feet.
  Eigen::VectorXd x;
  for (int outer = 0; outer < 6; ++outer) {
    out.ikResidual = w.solveIk();
    out.balanceResidual = w.solveBalance(x);
    if (w.takeSprings(x) < 1e-10) break;
  }
  out.ikResidual = w.solveIk();
  const int nu = model.nu();
  out.q = w.q;
  out.v = w.zero;
  out.u = x.head(nu);
  for (int c = 0; c < 4; ++c) out.contactForces.col(c) = x.segment<3>(nu + 3 * c);
  out.rodForces = x.segment<2>(nu + 12);
  out.converged = out.ikResidual < 1e-9 && out.balanceResidual < 1e-6 && out.q.allFinite();
  return out;
}

// The reference's default CoM-height task (PIPELINE.md §1.3, RunIkForCoMHeight): the
// height of the CoM above the stance contact point (toe midpoint) of the standing pose
// with the pelvis at `pelvisHeight` (0.85 m) on flat ground. NaN if no pose converges.
template <class Variant>
double referenceComHeight(const CassieModel<Variant>& model, double pelvisHeight = cassie::kNominalPelvisHeight) {
  const StandingPose pose = standingPose(model, 0.0, pelvisHeight);
  if (!pose.converged) return std::numeric_limits<double>::quiet_NaN();
  auto data = model.makeData();
  model.setState(data, pose.q, pose.v);
  return model.comPosition(data).z() -
         model.pointPosition(data, model.toeBody(Side::Left), CassieModel<Variant>::toeMid()).z();
}

}  // namespace romrl
