#pragma once
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

#include "romrl/core/timer.hpp"
#include "romrl/planner/detail/hermite_simpson.hpp"

namespace romrl {

template <class A>
HybridRomNlp<A>::HybridRomNlp(const Rom& rom, const PlannerOptions& options) : rom_(&rom), opt_(options) {
  const int n = std::max(1, opt_.nStep);
  const int K = std::max(2, opt_.knotsPerMode);
  maxKnots_ = n * K;
  maxIntervals_ = n * (K - 1);
  maxVar_ = 1 + 6 * n * (K - 1) + 2 * n;
  modeKnots_.assign(n, 0);
  modeFirst_.assign(n, 0);
  modeT_.assign(n, 0.0);
  modeDt_.assign(n, 0.0);
  modeYaw_.assign(n + 1, 0.0);
  modeStance_.assign(n + 1, Side::Left);
  M_.assign(n, Eigen::Matrix3d::Identity());
  knots_.assign(maxKnots_ + 1, KnotInfo{});
  intervals_.assign(maxIntervals_, IntervalInfo{});
  resetKnots_.assign(n, 0);
  lb_.reserve(maxVar_);
  ub_.reserve(maxVar_);
  zReg_.assign(maxKnots_ + 1, Vector6d::Zero());
  xCached_.assign(maxVar_, 0.0);
  z_.assign(maxKnots_ + 1, Vector6d::Zero());
  f_.assign(maxKnots_ + 1, Vector6d::Zero());
  Adyn_.assign(maxKnots_ + 1, Matrix6d::Zero());
  zc_.assign(maxIntervals_, Vector6d::Zero());
  fc_.assign(maxIntervals_, Vector6d::Zero());
  Ac_.assign(maxIntervals_, Matrix6d::Zero());
  dJdz_.assign(maxKnots_ + 1, Vector6d::Zero());
  scratch_.assign(6 * maxIntervals_ + 4 * n, 0.0);
}

template <class A>
bool HybridRomNlp<A>::inRange(const PlannerState& s, const PlannerTask& t) const noexcept {
  auto finite = [](double v) { return std::isfinite(v); };
  const auto& b = opt_.bounds;
  if (opt_.nStep < 1 || opt_.knotsPerMode < 2) return false;
  if (!(opt_.doubleSupport >= 0.0) || !finite(opt_.doubleSupport)) return false;
  if (!finite(s.time) || !(s.phase >= 0.0 && s.phase < 1.0) || !s.y.allFinite() || !s.ydot.allFinite() ||
      !s.stanceFootWorld.allFinite() || !finite(s.pelvisYaw))
    return false;
  if (!finite(t.strideLength) || !finite(t.turningRate) || !finite(t.groundIncline) || !finite(t.yawOffset))
    return false;
  if (!(t.stepDuration > 0.0) || !finite(t.stepDuration)) return false;
  if (!(t.comHeight >= b.zMin && t.comHeight <= b.zMax)) return false;
  if (!(std::abs(t.groundIncline) < 1.5)) return false;
  return true;
}

template <class A>
bool HybridRomNlp<A>::configure(const PlannerState& s, const PlannerTask& task, const Theta& theta) {
  cacheValid_ = false;
  evaluations_ = 0;
  callbackSeconds_ = 0.0;
  nVar_ = nEq_ = nIneq_ = 0;
  if (!inRange(s, task)) return false;
  theta_ = theta;
  layoutModes(s, task);
  layoutFrames(s, task);
  layoutKnots(s, task);
  setBounds(s);
  setTargets(s, task);
  return true;
}

// The accelerations' scale at time τ of a mode: double-support knots (τ past the single
// support) scale ẍ, ÿ by doubleSupportAccelFactor when the ROM velocity is held there.
template <class A>
double HybridRomNlp<A>::accelScaleAt(double tau, double singleSupport) const noexcept {
  const bool ds = opt_.constantRomVelDuringDoubleSupport && opt_.doubleSupport > 0.0;
  return (ds && tau >= singleSupport - 1e-9) ? opt_.doubleSupportAccelFactor : 1.0;
}

// Modes: knots per mode (the first keeps K − ⌊(K−1)·phase⌋), durations, variable counts.
template <class A>
void HybridRomNlp<A>::layoutModes(const PlannerState& s, const PlannerTask& task) noexcept {
  const int n = opt_.nStep, K = opt_.knotsPerMode;
  const double T = task.stepDuration + opt_.doubleSupport;
  nModes_ = n;
  const int n0 = std::clamp(K - static_cast<int>(std::floor((K - 1) * s.phase)), 2, K);
  int freeCount = 0;
  for (int i = 0; i < n; ++i) {
    modeKnots_[i] = i == 0 ? n0 : K;
    modeT_[i] = i == 0 ? T * (1.0 - s.phase) : T;
    modeDt_[i] = modeT_[i] / (modeKnots_[i] - 1);
    freeCount += modeKnots_[i] - 1;
  }
  footVar_ = 1 + 6 * freeCount;
  nVar_ = footVar_ + 2 * n;
}

// Frames: yaw and stance of every mode, and the reset matrices between them.
template <class A>
void HybridRomNlp<A>::layoutFrames(const PlannerState& s, const PlannerTask& task) noexcept {
  const int n = nModes_;
  modeYaw_[0] = s.pelvisYaw;
  modeStance_[0] = s.stance;
  for (int i = 0; i < n; ++i) {
    const double dpsi = task.turningRate * modeT_[i] + (i == 0 ? task.yawOffset : 0.0);
    modeYaw_[i + 1] = modeYaw_[i] + dpsi;
    modeStance_[i + 1] = opposite(modeStance_[i]);
    const Eigen::Matrix3d Si = Eigen::Vector3d(1.0, lateralSign(modeStance_[i]), 1.0).asDiagonal();
    const Eigen::Matrix3d Sj = Eigen::Vector3d(1.0, lateralSign(modeStance_[i + 1]), 1.0).asDiagonal();
    M_[i] = Sj * Eigen::AngleAxisd(-dpsi, Eigen::Vector3d::UnitZ()).toRotationMatrix() * Si;
  }
}

// Knots (initial, free, reset; the virtual reset knot after the last mode) and the
// collocation intervals between consecutive knots of a mode; the constraint counts.
template <class A>
void HybridRomNlp<A>::layoutKnots(const PlannerState& s, const PlannerTask& task) noexcept {
  const int n = nModes_;
  const double Tss = task.stepDuration, T = Tss + opt_.doubleSupport;
  int k = 0, var = 1, nr = 0;
  for (int i = 0; i < n; ++i) {
    modeFirst_[i] = k;
    const double tauStart = i == 0 ? s.phase * T : 0.0;
    for (int j = 0; j < modeKnots_[i]; ++j, ++k) {
      KnotInfo& kn = knots_[k];
      kn = KnotInfo{};
      kn.mode = i;
      kn.tau = tauStart + j * modeDt_[i];
      kn.scale = accelScaleAt(kn.tau, Tss);
      if (j == 0 && i == 0) {
        kn.kind = KnotKind::Initial;
        kn.var = 0;
      } else if (j == 0) {
        kn.kind = KnotKind::Reset;
        kn.src = k - 1;
        kn.foot = footVar_ + 2 * (i - 1);
        resetKnots_[nr++] = k;
      } else {
        kn.kind = KnotKind::Free;
        kn.var = var;
        var += 6;
      }
    }
  }
  nKnots_ = k;
  {
    KnotInfo& kv = knots_[k];
    kv = KnotInfo{};
    kv.kind = KnotKind::Reset;
    kv.mode = n;
    kv.src = k - 1;
    kv.foot = footVar_ + 2 * (n - 1);
    resetKnots_[nr++] = k;
  }

  nIntervals_ = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j + 1 < modeKnots_[i]; ++j) {
      IntervalInfo& iv = intervals_[nIntervals_++];
      iv.k0 = modeFirst_[i] + j;
      iv.k1 = iv.k0 + 1;
      iv.h = modeDt_[i];
      iv.scaleMid = accelScaleAt(knots_[iv.k0].tau + 0.5 * iv.h, Tss);
    }
  nEq_ = 6 * nIntervals_;
  nIneq_ = 4 * nr;
}

// Variable bounds: the initial velocity, the free knots' states (the pre-impact knots
// inside the step region), the footsteps (the first one pinned when already down).
template <class A>
void HybridRomNlp<A>::setBounds(const PlannerState& s) {
  const auto& b = opt_.bounds;
  const int n = nModes_;
  lb_.assign(nVar_, 0.0);
  ub_.assign(nVar_, 0.0);
  lb_[0] = -b.velocity;
  ub_[0] = b.velocity;
  for (int kk = 0; kk < nKnots_; ++kk) {
    const KnotInfo& kn = knots_[kk];
    if (kn.kind != KnotKind::Free) continue;
    const bool preImpact = kn.mode >= 1 && kk == modeFirst_[kn.mode] + modeKnots_[kn.mode] - 1;
    double* l = &lb_[kn.var];
    double* u = &ub_[kn.var];
    l[0] = preImpact ? -b.regionX : -b.xy;
    u[0] = preImpact ? b.regionX : b.xy;
    l[1] = preImpact ? b.regionYMin : -b.xy;
    u[1] = preImpact ? b.regionYMax : b.xy;
    l[2] = b.zMin;
    u[2] = b.zMax;
    for (int c = 3; c < 6; ++c) {
      l[c] = -b.velocity;
      u[c] = b.velocity;
    }
  }
  for (int i = 0; i < n; ++i) {
    lb_[footVar_ + 2 * i] = -b.footstepX;
    ub_[footVar_ + 2 * i] = b.footstepX;
    lb_[footVar_ + 2 * i + 1] = b.footstepYMin;
    ub_[footVar_ + 2 * i + 1] = b.footstepYMax;
  }
  if (s.firstFootstepFixed) {
    // The first touchdown already happened (double support): its footstep is the
    // measured foot, in mode 0's frame, held within the footstep bounds.
    const double c = std::cos(modeYaw_[0]), sn = std::sin(modeYaw_[0]);
    const Eigen::Vector3d d = s.firstFootstepWorld - s.stanceFootWorld;
    const double lx = c * d.x() + sn * d.y();
    const double ly = lateralSign(s.stance) * (-sn * d.x() + c * d.y());
    for (int k = 0; k < 2; ++k) {
      double& l = lb_[footVar_ + k];
      double& u = ub_[footVar_ + k];
      const double v = std::clamp(k == 0 ? lx : ly, l, u);
      l = u = v;
    }
  }
}

// Targets: the desired height, velocity and footstep, the regularization trajectory of
// every knot, the LIP prediction's coefficients and the initial state.
template <class A>
void HybridRomNlp<A>::setTargets(const PlannerState& s, const PlannerTask& task) noexcept {
  const auto& b = opt_.bounds;
  const auto& w = opt_.weights;
  const double Tss = task.stepDuration, T = Tss + opt_.doubleSupport;
  zDes_ = task.comHeight;
  const double stride = std::clamp(task.strideLength, -b.maxDesiredStepLength, b.maxDesiredStepLength);
  vDes_ = Eigen::Vector2d(stride / T, w.lateralVelocityOffset);
  const double lateral = std::clamp(std::abs(s.y.y()), -b.regionYMax, -b.regionYMin);
  pDes_ = Eigen::Vector2d(-0.5 * stride, -lateral);
  for (int kk = 0; kk < nKnots_; ++kk) {
    const double tau = knots_[kk].tau;
    zReg_[kk] << pDes_.x() + vDes_.x() * tau, pDes_.y(), zDes_, vDes_.x(), 0.0, 0.0;
  }
  const double omega = std::sqrt(opt_.predictionGravity / zDes_);
  // The LIP prediction spans the part of a mode the planner models as a pendulum: with
  // constant ROM velocity in double support that is the single support alone (measured:
  // predicting over the whole mode leaves walking in place drifting forward by 2 cm per
  // step and backward strides 4 cm short).
  const double Tpred = opt_.constantRomVelDuringDoubleSupport ? Tss : T;
  predA_ = omega * std::sinh(omega * Tpred);
  predB_ = std::cosh(omega * Tpred);
  zInit_ << s.y.x(), s.y.y(), zDes_, s.ydot.x(), s.ydot.y(), 0.0;
}

template <class A>
void HybridRomNlp<A>::knotState(const double* x, int k, Vector6d& z) const noexcept {
  const KnotInfo& kn = knots_[k];
  switch (kn.kind) {
    case KnotKind::Initial:
      z = zInit_;
      z[5] = x[kn.var];
      break;
    case KnotKind::Free:
      z = Eigen::Map<const Vector6d>(x + kn.var);
      break;
    case KnotKind::Reset: {
      const Eigen::Map<const Vector6d> zs(x + knots_[kn.src].var);
      const Eigen::Matrix3d& M = M_[kn.mode - 1];
      const Eigen::Vector3d p(x[kn.foot], x[kn.foot + 1], 0.0);
      z.template head<3>() = M * (zs.template head<3>() - p);
      z.template tail<3>() = M * zs.template tail<3>();
      break;
    }
  }
}

template <class A>
void HybridRomNlp<A>::dynamics(const Vector6d& z, double scale, Vector6d& f, Matrix6d* Adyn) const noexcept {
  const RomVector y = z.template head<3>(), yd = z.template tail<3>();
  if (Adyn) {
    RomVector a;
    Eigen::Matrix3d Jy, Jyd;
    rom_->accelerationWithJacobians(theta_, y, yd, a, Jy, Jyd);
    f << yd, a;
    Adyn->setZero();
    Adyn->template topRightCorner<3, 3>().setIdentity();
    Adyn->template bottomLeftCorner<3, 3>() = Jy;
    Adyn->template bottomRightCorner<3, 3>() = Jyd;
    Adyn->row(3) *= scale;
    Adyn->row(4) *= scale;
  } else {
    f << yd, rom_->acceleration(theta_, y, yd);
  }
  f[3] *= scale;
  f[4] *= scale;
}

template <class A>
Eigen::Vector3d HybridRomNlp<A>::knotAcceleration(int k, const Vector6d& z) const noexcept {
  Vector6d f;
  dynamics(z, k < nKnots_ ? knots_[k].scale : 1.0, f, nullptr);
  return f.template tail<3>();
}

template <class A>
void HybridRomNlp<A>::evaluate(const double* x) {
  if (cacheValid_ && std::memcmp(x, xCached_.data(), sizeof(double) * nVar_) == 0) return;
  std::memcpy(xCached_.data(), x, sizeof(double) * nVar_);
  for (int k = 0; k <= nKnots_; ++k) knotState(x, k, z_[k]);
  for (int k = 0; k < nKnots_; ++k) dynamics(z_[k], knots_[k].scale, f_[k], &Adyn_[k]);
  for (int j = 0; j < nIntervals_; ++j) {
    const IntervalInfo& iv = intervals_[j];
    zc_[j] = detail::hsMidpoint(z_[iv.k0], z_[iv.k1], f_[iv.k0], f_[iv.k1], iv.h);
    dynamics(zc_[j], iv.scaleMid, fc_[j], &Ac_[j]);
  }
  cacheValid_ = true;
}

template <class A>
void HybridRomNlp<A>::scatter(int k, const double* G, int rows, double* grad) const noexcept {
  const KnotInfo& kn = knots_[k];
  const int n = nVar_;
  switch (kn.kind) {
    case KnotKind::Free:
      for (int r = 0; r < rows; ++r)
        for (int c = 0; c < 6; ++c) grad[r * n + kn.var + c] += G[r * 6 + c];
      break;
    case KnotKind::Initial:
      for (int r = 0; r < rows; ++r) grad[r * n + kn.var] += G[r * 6 + 5];
      break;
    case KnotKind::Reset: {
      const Eigen::Matrix3d& M = M_[kn.mode - 1];
      const int sv = knots_[kn.src].var;
      for (int r = 0; r < rows; ++r) {
        const Eigen::Map<const Eigen::RowVector3d> gp(G + r * 6), gv(G + r * 6 + 3);
        const Eigen::RowVector3d gpM = gp * M, gvM = gv * M;
        double* row = grad + r * n;
        for (int c = 0; c < 3; ++c) {
          row[sv + c] += gpM[c];
          row[sv + 3 + c] += gvM[c];
        }
        row[kn.foot] -= gpM[0];
        row[kn.foot + 1] -= gpM[1];
      }
      break;
    }
  }
}

template <class A>
double HybridRomNlp<A>::knotCost(const Vector6d* z, double zdot0, Vector6d* dJdz) const noexcept {
  const auto& w = opt_.weights;
  double J = 0.0;
  Vector6d g;
  for (int k = 0; k < nKnots_; ++k) {
    const Vector6d r = z[k] - zReg_[k];
    J += w.regularization * r.squaredNorm();
    g = 2.0 * w.regularization * r;
    const KnotInfo& kn = knots_[k];
    if (kn.kind == KnotKind::Reset) {  // start of a mode after the first
      const Eigen::Vector2d rp = z[k].template head<2>() - pDes_;
      const Eigen::Vector2d rv = z[k].template segment<2>(3) - vDes_;
      J += w.position * rp.squaredNorm() + w.velocity * rv.squaredNorm();
      g.template head<2>() += 2.0 * w.position * rp;
      g.template segment<2>(3) += 2.0 * w.velocity * rv;
      if (w.intermediatePredictedVelocity > 0.0) {
        Eigen::Vector2d v = predA_ * z[k].template head<2>() + predB_ * z[k].template segment<2>(3);
        v.y() = -v.y();
        const Eigen::Vector2d r = v - vDes_;
        J += w.intermediatePredictedVelocity * r.squaredNorm();
        Eigen::Vector2d gr = 2.0 * w.intermediatePredictedVelocity * r;
        gr.y() = -gr.y();
        g.template head<2>() += predA_ * gr;
        g.template segment<2>(3) += predB_ * gr;
      }
    }
    if (dJdz) dJdz[k] = g;
  }
  J += w.slack * zdot0 * zdot0;
  {
    // LIP velocity one step past the horizon, mirrored into the next stance frame.
    const Vector6d& zv = z[nKnots_];
    Eigen::Vector2d v = predA_ * zv.template head<2>() + predB_ * zv.template segment<2>(3);
    v.y() = -v.y();
    const Eigen::Vector2d r = v - vDes_;
    J += w.predictedVelocity * r.squaredNorm();
    if (dJdz) {
      Eigen::Vector2d gr = 2.0 * w.predictedVelocity * r;
      gr.y() = -gr.y();
      g.setZero();
      g.template head<2>() = predA_ * gr;
      g.template segment<2>(3) = predB_ * gr;
      dJdz[nKnots_] = g;
    }
  }
  return J;
}

template <class A>
double HybridRomNlp<A>::objective(const double* x, double* grad) {
  const Stopwatch sw;
  ++evaluations_;
  evaluate(x);
  const double J = knotCost(z_.data(), x[0], grad ? dJdz_.data() : nullptr);
  if (grad) {
    std::fill(grad, grad + nVar_, 0.0);
    for (int k = 0; k <= nKnots_; ++k) scatter(k, dJdz_[k].data(), 1, grad);
    grad[0] += 2.0 * opt_.weights.slack * x[0];
  }
  callbackSeconds_ += sw.seconds();
  return J;
}

template <class A>
void HybridRomNlp<A>::equalities(double* c, const double* x, double* grad) {
  const Stopwatch sw;
  evaluate(x);
  if (grad) std::fill(grad, grad + static_cast<std::size_t>(nEq_) * nVar_, 0.0);
  Eigen::Matrix<double, 6, 6, Eigen::RowMajor> D;
  for (int j = 0; j < nIntervals_; ++j) {
    const IntervalInfo& iv = intervals_[j];
    const double h = iv.h;
    Eigen::Map<Vector6d>(c + 6 * j) = detail::hsResidual(z_[iv.k0], z_[iv.k1], f_[iv.k0], fc_[j], f_[iv.k1], h);
    if (!grad) continue;
    double* rows = grad + static_cast<std::size_t>(6 * j) * nVar_;
    D = detail::hsResidualDz0(Adyn_[iv.k0], Ac_[j], h);
    scatter(iv.k0, D.data(), 6, rows);
    D = detail::hsResidualDz1(Adyn_[iv.k1], Ac_[j], h);
    scatter(iv.k1, D.data(), 6, rows);
  }
  callbackSeconds_ += sw.seconds();
}

template <class A>
void HybridRomNlp<A>::stepRegion(const Vector6d& z, double* c) const noexcept {
  const auto& b = opt_.bounds;
  c[0] = z[0] - b.regionX;
  c[1] = -b.regionX - z[0];
  c[2] = z[1] - b.regionYMax;
  c[3] = b.regionYMin - z[1];
}

template <class A>
void HybridRomNlp<A>::inequalities(double* c, const double* x, double* grad) {
  const Stopwatch sw;
  evaluate(x);
  if (grad) std::fill(grad, grad + static_cast<std::size_t>(nIneq_) * nVar_, 0.0);
  const int nr = nIneq_ / 4;
  // Rows: x − x_max, x_min − x, y − y_max, y_min − y.
  static constexpr double G[4 * 6] = {1, 0, 0, 0, 0, 0, -1, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, -1, 0, 0, 0, 0};
  for (int r = 0; r < nr; ++r) {
    const int k = resetKnots_[r];
    stepRegion(z_[k], c + 4 * r);
    if (grad) scatter(k, G, 4, grad + static_cast<std::size_t>(4 * r) * nVar_);
  }
  callbackSeconds_ += sw.seconds();
}

template <class A>
double HybridRomNlp<A>::maxViolation(const double* x) {
  double v = 0.0;
  double* c = scratch_.data();
  equalities(c, x, nullptr);
  for (int i = 0; i < nEq_; ++i) v = std::max(v, std::abs(c[i]));
  inequalities(c, x, nullptr);
  for (int i = 0; i < nIneq_; ++i) v = std::max(v, c[i]);
  for (int i = 0; i < nVar_; ++i) v = std::max({v, lb_[i] - x[i], x[i] - ub_[i]});
  if (!std::isfinite(v)) return std::numeric_limits<double>::infinity();
  return v;
}

template <class A>
void HybridRomNlp<A>::heuristicGuess(double* x) const noexcept {
  const double omega = std::sqrt(kStandardGravity / zDes_);
  x[0] = 0.0;
  Vector6d start = zInit_;
  auto clampVar = [&](int idx, double v) { return std::clamp(v, lb_[idx], ub_[idx]); };
  for (int i = 0; i < nModes_; ++i) {
    Vector6d last = start;
    for (int j = 1; j < modeKnots_[i]; ++j) {
      const int k = modeFirst_[i] + j;
      const double tau = j * modeDt_[i];
      const double ch = std::cosh(omega * tau), sh = std::sinh(omega * tau);
      Vector6d z;
      z << start[0] * ch + start[3] / omega * sh, start[1] * ch + start[4] / omega * sh, zDes_,
          start[0] * omega * sh + start[3] * ch, start[1] * omega * sh + start[4] * ch, 0.0;
      const int v = knots_[k].var;
      for (int c = 0; c < 6; ++c) x[v + c] = clampVar(v + c, z[c]);
      last = Eigen::Map<const Vector6d>(x + v);
    }
    // Footstep that puts the post-impact position on its target: y⁻ − p = M_xyᵀ p_des.
    const Eigen::Matrix2d M2 = M_[i].template topLeftCorner<2, 2>();
    const Eigen::Vector2d p = last.template head<2>() - M2.transpose() * pDes_;
    const int fv = footVar_ + 2 * i;
    x[fv] = clampVar(fv, p.x());
    x[fv + 1] = clampVar(fv + 1, p.y());
    knotState(x, i + 1 < nModes_ ? modeFirst_[i + 1] : nKnots_, start);
  }
}

template <class A>
std::size_t HybridRomNlp<A>::workspaceBytes() const noexcept {
  auto bytes = [](const auto& v) { return v.capacity() * sizeof(typename std::decay_t<decltype(v)>::value_type); };
  return sizeof(*this) + bytes(modeKnots_) + bytes(modeFirst_) + bytes(modeT_) + bytes(modeDt_) +
         bytes(modeYaw_) + bytes(modeStance_) + bytes(M_) + bytes(knots_) + bytes(intervals_) +
         bytes(resetKnots_) + bytes(lb_) + bytes(ub_) + bytes(zReg_) + bytes(xCached_) + bytes(z_) + bytes(f_) +
         bytes(Adyn_) + bytes(zc_) + bytes(fc_) + bytes(Ac_) + bytes(dJdz_) + bytes(scratch_);
}

}  // namespace romrl
