#pragma once
// QPs with the shape of the operational space controller's (Cassie with springs: nv = 22,
// 10 motors), built from a random but plausibly scaled robot: used by the tests and the
// benchmarks. The variables are x = (v̇, u, λ_contact, λ_loop, ε):
//   M v̇ + h = B u + Jcᵀ λc + Jhᵀ λh        (nv rows)
//   Jh v̇ + J̇h v = 0                          (2 rows, the 4-bar loops)
//   Jc v̇ + J̇c v = ε                          (3 rows per contact point)
//   |fx|, |fy| ≤ μ fz (4 rows of C per point), fz ≥ 0 and |u| ≤ u_max as simple bounds,
// cost Σ ‖J_i v̇ + J̇_i v − ÿ_des,i‖²_W + w_soft ‖ε‖² with the weights of the reference OSC.
#include <Eigen/Core>

#include <random>
#include <vector>

#include "romrl/control/qp/qp_solver.hpp"

namespace romrl::test {

struct OscQpShape {
  int nv = 22;
  int nu = 10;
  int contactPoints = 4;   // 2: single support (one foot), 4: double support
  int nl = 2;
  int n() const { return nv + nu + 3 * contactPoints + nl + 3 * contactPoints; }
  int neq() const { return nv + nl + 3 * contactPoints; }
  int nin() const { return 4 * contactPoints; }
};

class OscQpGenerator {
 public:
  OscQpGenerator(OscQpShape shape, unsigned seed) : s_(shape), rng_(seed) {
    const int nv = s_.nv, nc3 = 3 * s_.contactPoints;
    // Mass matrix: a well-scaled SPD core plus a spread of diagonal inertias
    // (33 kg of floating base down to the small link inertias of the feet).
    Eigen::MatrixXd A = 0.3 * randn(nv, nv);
    Eigen::VectorXd diag(nv);
    for (int i = 0; i < nv; ++i) diag[i] = i < 3 ? 33.0 : (i < 6 ? 1.0 : std::pow(10.0, uni(-2.0, 0.0)));
    M0_ = A.transpose() * A + Eigen::MatrixXd(diag.asDiagonal());
    h0_ = 5.0 * randn(nv, 1);
    h0_[2] = 33.0 * 9.81;  // gravity on the vertical base coordinate
    B_ = Eigen::MatrixXd::Zero(nv, s_.nu);
    const int motorRows[10] = {6, 7, 8, 9, 12, 13, 14, 15, 16, 19};
    for (int k = 0; k < s_.nu; ++k) B_(motorRows[k % 10] % nv, k) = 1.0;
    Jc0_ = 0.5 * randn(nc3, nv);
    for (int p = 0; p < s_.contactPoints; ++p) Jc0_.block(3 * p, 3, 3, 3) += Eigen::Matrix3d::Identity();
    Jh0_ = 0.5 * randn(s_.nl, nv);
    // Tracking tasks (dimension, weights): CoM/ROM, swing foot (single support only),
    // pelvis roll/pitch, pelvis yaw, swing hip yaw, swing toe.
    addTask({0.01, 0.0, 1.0});
    if (s_.contactPoints == 2) addTask({4.0, 4.0, 4.0});
    addTask({2.0, 4.0});
    addTask({0.02});
    if (s_.contactPoints == 2) addTask({0.5});
    if (s_.contactPoints == 2) addTask({1.0});
    jcdot0_ = randn(nc3, 1);
    jhdot0_ = randn(s_.nl, 1);
    H.resize(s_.n(), s_.n());
    g.resize(s_.n());
    Aeq.resize(s_.neq(), s_.n());
    beq.resize(s_.neq());
    C.resize(s_.nin(), s_.n());
    cLower.resize(s_.nin());
    cUpper.resize(s_.nin());
    xLower.resize(s_.n());
    xUpper.resize(s_.n());
    phase_.setZero(nv);
    build();
  }

  /// Next control tick: the robot state drifts a little (size `rate`, relative), the
  /// desired accelerations with it.
  void step(double rate) {
    for (auto& t : tasks_) t.ydes += rate * 5.0 * randn(t.ydes.size(), 1);
    phase_ += rate * randn(s_.nv, 1);
    build();
  }

  const OscQpShape& shape() const { return s_; }
  control::QpProblem problem() const { return {H, g, Aeq, beq, C, cLower, cUpper, xLower, xUpper}; }

  Eigen::MatrixXd H, Aeq, C;
  Eigen::VectorXd g, beq, cLower, cUpper, xLower, xUpper;
  double regularization = 1e-6;  // the OSC's small input/force/acceleration regularization

 private:
  struct Task {
    Eigen::MatrixXd J;
    Eigen::VectorXd w, ydes, jdot;
  };

  void addTask(std::initializer_list<double> weights) {
    Task t;
    const int k = static_cast<int>(weights.size());
    t.w = Eigen::Map<const Eigen::VectorXd>(weights.begin(), k);
    t.J = randn(k, s_.nv);
    t.ydes = 5.0 * randn(k, 1);
    t.jdot = randn(k, 1);
    tasks_.push_back(t);
  }

  // A smooth configuration dependence: the matrices change as sin of a drifting phase.
  Eigen::MatrixXd vary(const Eigen::MatrixXd& base) const {
    Eigen::MatrixXd out = base;
    for (int j = 0; j < base.cols(); ++j) out.col(j) *= 1.0 + 0.1 * std::sin(phase_[j % s_.nv]);
    return out;
  }

  void build() {
    const int nv = s_.nv, nu = s_.nu, nc3 = 3 * s_.contactPoints, nl = s_.nl;
    const int iu = nv, ic = nv + nu, il = ic + nc3, ie = il + nl, n = s_.n();
    Eigen::MatrixXd Mv = vary(M0_);
    const Eigen::MatrixXd M = 0.5 * (Mv + Mv.transpose());
    const Eigen::MatrixXd Jc = vary(Jc0_), Jh = vary(Jh0_);
    H.setZero();
    g.setZero();
    for (const auto& t : tasks_) {
      const Eigen::MatrixXd Jt = vary(t.J);
      H.topLeftCorner(nv, nv) += Jt.transpose() * t.w.asDiagonal() * Jt;
      g.head(nv) -= Jt.transpose() * t.w.asDiagonal() * (t.ydes - t.jdot);
    }
    H.block(ie, ie, nc3, nc3).diagonal().setConstant(80.0);  // w_soft_constraint
    H.diagonal().array() += regularization;
    Aeq.setZero();
    Aeq.block(0, 0, nv, nv) = M;
    Aeq.block(0, iu, nv, nu) = -B_;
    Aeq.block(0, ic, nv, nc3) = -Jc.transpose();
    Aeq.block(0, il, nv, nl) = -Jh.transpose();
    beq.head(nv) = -h0_;
    Aeq.block(nv, 0, nl, nv) = Jh;
    beq.segment(nv, nl) = -jhdot0_;
    Aeq.block(nv + nl, 0, nc3, nv) = Jc;
    Aeq.block(nv + nl, ie, nc3, nc3) = -Eigen::MatrixXd::Identity(nc3, nc3);
    beq.tail(nc3) = -jcdot0_;
    const double mu = 0.8;
    C.setZero();
    for (int p = 0; p < s_.contactPoints; ++p) {
      for (int a = 0; a < 2; ++a) {  // −μ fz ≤ f_a ≤ μ fz as two one-sided rows
        C(4 * p + 2 * a, ic + 3 * p + a) = 1.0;
        C(4 * p + 2 * a, ic + 3 * p + 2) = -mu;
        cLower[4 * p + 2 * a] = -kInf;
        cUpper[4 * p + 2 * a] = 0.0;
        C(4 * p + 2 * a + 1, ic + 3 * p + a) = 1.0;
        C(4 * p + 2 * a + 1, ic + 3 * p + 2) = mu;
        cLower[4 * p + 2 * a + 1] = 0.0;
        cUpper[4 * p + 2 * a + 1] = kInf;
      }
    }
    xLower.setConstant(-kInf);
    xUpper.setConstant(kInf);
    const double umax[5] = {112.5, 112.5, 195.2, 195.2, 45.0};
    for (int k = 0; k < nu; ++k) xLower[iu + k] = -umax[k % 5], xUpper[iu + k] = umax[k % 5];
    for (int p = 0; p < s_.contactPoints; ++p) xLower[ic + 3 * p + 2] = 0.0;
    (void)n;
  }

  Eigen::MatrixXd randn(Eigen::Index r, Eigen::Index c) {
    std::normal_distribution<double> nd;
    Eigen::MatrixXd m(r, c);
    for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = nd(rng_);
    return m;
  }
  double uni(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng_); }

  static constexpr double kInf = std::numeric_limits<double>::infinity();
  OscQpShape s_;
  std::mt19937 rng_;
  Eigen::MatrixXd M0_, B_, Jc0_, Jh0_;
  Eigen::VectorXd h0_, jcdot0_, jhdot0_, phase_;
  std::vector<Task> tasks_;
};

}  // namespace romrl::test
