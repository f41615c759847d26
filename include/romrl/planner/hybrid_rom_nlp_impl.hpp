#pragma once
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

#include "romrl/core/timer.hpp"

namespace romrl {

template <class A>
HybridRomNlp<A>::HybridRomNlp(const Rom& rom, const PlannerOptions& options) : rom_(&rom), opt_(options) {
  const int n = std::max(1, opt_.n_step);
  const int K = std::max(2, opt_.knots_per_mode);
  max_knots_ = n * K;
  max_intervals_ = n * (K - 1);
  max_var_ = 1 + 6 * n * (K - 1) + 2 * n;
  mode_knots_.assign(n, 0);
  mode_first_.assign(n, 0);
  mode_T_.assign(n, 0.0);
  mode_dt_.assign(n, 0.0);
  mode_yaw_.assign(n + 1, 0.0);
  mode_stance_.assign(n + 1, Stance::Left);
  M_.assign(n, Eigen::Matrix3d::Identity());
  knots_.assign(max_knots_ + 1, KnotInfo{});
  intervals_.assign(max_intervals_, IntervalInfo{});
  reset_knots_.assign(n, 0);
  lb_.reserve(max_var_);
  ub_.reserve(max_var_);
  z_reg_.assign(max_knots_ + 1, Vector6d::Zero());
  x_cached_.assign(max_var_, 0.0);
  z_.assign(max_knots_ + 1, Vector6d::Zero());
  f_.assign(max_knots_ + 1, Vector6d::Zero());
  Adyn_.assign(max_knots_ + 1, Matrix6d::Zero());
  zc_.assign(max_intervals_, Vector6d::Zero());
  fc_.assign(max_intervals_, Vector6d::Zero());
  Ac_.assign(max_intervals_, Matrix6d::Zero());
  scratch_.assign(6 * max_intervals_ + 4 * n, 0.0);
}

template <class A>
bool HybridRomNlp<A>::inRange(const PlannerState& s, const PlannerTask& t) const noexcept {
  auto finite = [](double v) { return std::isfinite(v); };
  const auto& b = opt_.bounds;
  if (opt_.n_step < 1 || opt_.knots_per_mode < 2) return false;
  if (!(opt_.double_support >= 0.0) || !finite(opt_.double_support)) return false;
  if (!finite(s.time) || !(s.phase >= 0.0 && s.phase < 1.0) || !s.y.allFinite() || !s.ydot.allFinite() ||
      !s.stance_foot_world.allFinite() || !finite(s.pelvis_yaw))
    return false;
  if (!finite(t.stride_length) || !finite(t.turning_rate) || !finite(t.ground_incline) || !finite(t.yaw_offset))
    return false;
  if (!(t.step_duration > 0.0) || !finite(t.step_duration)) return false;
  if (!(t.com_height >= b.z_min && t.com_height <= b.z_max)) return false;
  if (!(std::abs(t.ground_incline) < 1.5)) return false;
  return true;
}

template <class A>
bool HybridRomNlp<A>::configure(const PlannerState& s, const PlannerTask& task, const Theta& theta) {
  cache_valid_ = false;
  evaluations_ = 0;
  callback_seconds_ = 0.0;
  n_var_ = n_eq_ = n_ineq_ = 0;
  if (!inRange(s, task)) return false;
  theta_ = theta;
  const int n = opt_.n_step, K = opt_.knots_per_mode;
  const double Tss = task.step_duration, Tds = opt_.double_support, T = Tss + Tds;
  const bool ds = opt_.constant_rom_vel_during_double_support && Tds > 0.0;
  const double ds_factor = opt_.double_support_accel_factor;
  auto scaleAt = [&](double tau) { return (ds && tau >= Tss - 1e-9) ? ds_factor : 1.0; };
  const auto& b = opt_.bounds;
  const auto& w = opt_.weights;

  n_modes_ = n;
  const int n0 = std::clamp(K - static_cast<int>(std::floor((K - 1) * s.phase)), 2, K);
  int free_count = 0;
  for (int i = 0; i < n; ++i) {
    mode_knots_[i] = i == 0 ? n0 : K;
    mode_T_[i] = i == 0 ? T * (1.0 - s.phase) : T;
    mode_dt_[i] = mode_T_[i] / (mode_knots_[i] - 1);
    free_count += mode_knots_[i] - 1;
  }
  foot_var_ = 1 + 6 * free_count;
  n_var_ = foot_var_ + 2 * n;

  // Frames: yaw and stance of every mode, and the reset matrices between them.
  mode_yaw_[0] = s.pelvis_yaw;
  mode_stance_[0] = s.stance;
  for (int i = 0; i < n; ++i) {
    const double dpsi = task.turning_rate * mode_T_[i] + (i == 0 ? task.yaw_offset : 0.0);
    mode_yaw_[i + 1] = mode_yaw_[i] + dpsi;
    mode_stance_[i + 1] = otherStance(mode_stance_[i]);
    const Eigen::Matrix3d Si = Eigen::Vector3d(1.0, stanceSign(mode_stance_[i]), 1.0).asDiagonal();
    const Eigen::Matrix3d Sj = Eigen::Vector3d(1.0, stanceSign(mode_stance_[i + 1]), 1.0).asDiagonal();
    M_[i] = Sj * Eigen::AngleAxisd(-dpsi, Eigen::Vector3d::UnitZ()).toRotationMatrix() * Si;
  }

  // Knots.
  int k = 0, var = 1, nr = 0;
  for (int i = 0; i < n; ++i) {
    mode_first_[i] = k;
    const double tau_start = i == 0 ? s.phase * T : 0.0;
    for (int j = 0; j < mode_knots_[i]; ++j, ++k) {
      KnotInfo& kn = knots_[k];
      kn = KnotInfo{};
      kn.mode = i;
      kn.tau = tau_start + j * mode_dt_[i];
      kn.scale = scaleAt(kn.tau);
      if (j == 0 && i == 0) {
        kn.kind = KnotKind::Initial;
        kn.var = 0;
      } else if (j == 0) {
        kn.kind = KnotKind::Reset;
        kn.src = k - 1;
        kn.foot = foot_var_ + 2 * (i - 1);
        reset_knots_[nr++] = k;
      } else {
        kn.kind = KnotKind::Free;
        kn.var = var;
        var += 6;
      }
    }
  }
  n_knots_ = k;
  {
    KnotInfo& kv = knots_[k];
    kv = KnotInfo{};
    kv.kind = KnotKind::Reset;
    kv.mode = n;
    kv.src = k - 1;
    kv.foot = foot_var_ + 2 * (n - 1);
    reset_knots_[nr++] = k;
  }

  // Intervals.
  n_intervals_ = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j + 1 < mode_knots_[i]; ++j) {
      IntervalInfo& iv = intervals_[n_intervals_++];
      iv.k0 = mode_first_[i] + j;
      iv.k1 = iv.k0 + 1;
      iv.h = mode_dt_[i];
      iv.scale_mid = scaleAt(knots_[iv.k0].tau + 0.5 * iv.h);
    }
  n_eq_ = 6 * n_intervals_;
  n_ineq_ = 4 * nr;

  // Bounds.
  lb_.assign(n_var_, 0.0);
  ub_.assign(n_var_, 0.0);
  lb_[0] = -b.velocity;
  ub_[0] = b.velocity;
  for (int kk = 0; kk < n_knots_; ++kk) {
    const KnotInfo& kn = knots_[kk];
    if (kn.kind != KnotKind::Free) continue;
    const bool pre_impact = kn.mode >= 1 && kk == mode_first_[kn.mode] + mode_knots_[kn.mode] - 1;
    double* l = &lb_[kn.var];
    double* u = &ub_[kn.var];
    l[0] = pre_impact ? -b.region_x : -b.xy;
    u[0] = pre_impact ? b.region_x : b.xy;
    l[1] = pre_impact ? b.region_y_min : -b.xy;
    u[1] = pre_impact ? b.region_y_max : b.xy;
    l[2] = b.z_min;
    u[2] = b.z_max;
    for (int c = 3; c < 6; ++c) {
      l[c] = -b.velocity;
      u[c] = b.velocity;
    }
  }
  for (int i = 0; i < n; ++i) {
    lb_[foot_var_ + 2 * i] = -b.footstep_x;
    ub_[foot_var_ + 2 * i] = b.footstep_x;
    lb_[foot_var_ + 2 * i + 1] = b.footstep_y_min;
    ub_[foot_var_ + 2 * i + 1] = b.footstep_y_max;
  }
  if (s.first_footstep_fixed) {
    // The first touchdown already happened (double support): its footstep is the
    // measured foot, in mode 0's frame, held within the footstep bounds.
    const double c = std::cos(mode_yaw_[0]), sn = std::sin(mode_yaw_[0]);
    const Eigen::Vector3d d = s.first_footstep_world - s.stance_foot_world;
    const double lx = c * d.x() + sn * d.y();
    const double ly = stanceSign(s.stance) * (-sn * d.x() + c * d.y());
    for (int k = 0; k < 2; ++k) {
      double& l = lb_[foot_var_ + k];
      double& u = ub_[foot_var_ + k];
      const double v = std::clamp(k == 0 ? lx : ly, l, u);
      l = u = v;
    }
  }

  // Targets.
  z_des_ = task.com_height;
  const double stride = std::clamp(task.stride_length, -b.max_desired_step_length, b.max_desired_step_length);
  v_des_ = Eigen::Vector2d(stride / T, w.lateral_velocity_offset);
  const double lateral = std::clamp(std::abs(s.y.y()), -b.region_y_max, -b.region_y_min);
  p_des_ = Eigen::Vector2d(-0.5 * stride, -lateral);
  for (int kk = 0; kk < n_knots_; ++kk) {
    const double tau = knots_[kk].tau;
    z_reg_[kk] << p_des_.x() + v_des_.x() * tau, p_des_.y(), z_des_, v_des_.x(), 0.0, 0.0;
  }
  const double omega = std::sqrt(opt_.prediction_gravity / z_des_);
  // The LIP prediction spans the part of a mode the planner models as a pendulum: with
  // constant ROM velocity in double support that is the single support alone (measured:
  // predicting over the whole mode leaves walking in place drifting forward by 2 cm per
  // step and backward strides 4 cm short).
  const double Tpred = opt_.constant_rom_vel_during_double_support ? Tss : T;
  pred_a_ = omega * std::sinh(omega * Tpred);
  pred_b_ = std::cosh(omega * Tpred);
  z_init_ << s.y.x(), s.y.y(), z_des_, s.ydot.x(), s.ydot.y(), 0.0;
  return true;
}

template <class A>
void HybridRomNlp<A>::knotState(const double* x, int k, Vector6d& z) const noexcept {
  const KnotInfo& kn = knots_[k];
  switch (kn.kind) {
    case KnotKind::Initial:
      z = z_init_;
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
  dynamics(z, k < n_knots_ ? knots_[k].scale : 1.0, f, nullptr);
  return f.template tail<3>();
}

template <class A>
void HybridRomNlp<A>::evaluate(const double* x) {
  if (cache_valid_ && std::memcmp(x, x_cached_.data(), sizeof(double) * n_var_) == 0) return;
  std::memcpy(x_cached_.data(), x, sizeof(double) * n_var_);
  for (int k = 0; k <= n_knots_; ++k) knotState(x, k, z_[k]);
  for (int k = 0; k < n_knots_; ++k) dynamics(z_[k], knots_[k].scale, f_[k], &Adyn_[k]);
  for (int j = 0; j < n_intervals_; ++j) {
    const IntervalInfo& iv = intervals_[j];
    zc_[j] = 0.5 * (z_[iv.k0] + z_[iv.k1]) + (iv.h / 8.0) * (f_[iv.k0] - f_[iv.k1]);
    dynamics(zc_[j], iv.scale_mid, fc_[j], &Ac_[j]);
  }
  cache_valid_ = true;
}

template <class A>
void HybridRomNlp<A>::scatter(int k, const double* G, int rows, double* grad) const noexcept {
  const KnotInfo& kn = knots_[k];
  const int n = n_var_;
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
double HybridRomNlp<A>::objective(const double* x, double* grad) {
  const Stopwatch sw;
  ++evaluations_;
  evaluate(x);
  const auto& w = opt_.weights;
  if (grad) std::fill(grad, grad + n_var_, 0.0);
  double J = 0.0;
  Eigen::Matrix<double, 1, 6> g;
  for (int k = 0; k < n_knots_; ++k) {
    const Vector6d r = z_[k] - z_reg_[k];
    J += w.regularization * r.squaredNorm();
    g = 2.0 * w.regularization * r.transpose();
    const KnotInfo& kn = knots_[k];
    if (kn.kind == KnotKind::Reset) {  // start of a mode after the first
      const Eigen::Vector2d rp = z_[k].template head<2>() - p_des_;
      const Eigen::Vector2d rv = z_[k].template segment<2>(3) - v_des_;
      J += w.position * rp.squaredNorm() + w.velocity * rv.squaredNorm();
      g.template head<2>() += 2.0 * w.position * rp.transpose();
      g.template segment<2>(3) += 2.0 * w.velocity * rv.transpose();
      if (w.intermediate_predicted_velocity > 0.0) {
        Eigen::Vector2d v = pred_a_ * z_[k].template head<2>() + pred_b_ * z_[k].template segment<2>(3);
        v.y() = -v.y();
        const Eigen::Vector2d r = v - v_des_;
        J += w.intermediate_predicted_velocity * r.squaredNorm();
        Eigen::Vector2d gr = 2.0 * w.intermediate_predicted_velocity * r;
        gr.y() = -gr.y();
        g.template head<2>() += pred_a_ * gr.transpose();
        g.template segment<2>(3) += pred_b_ * gr.transpose();
      }
    }
    if (grad) scatter(k, g.data(), 1, grad);
  }
  J += w.slack * x[0] * x[0];
  if (grad) grad[0] += 2.0 * w.slack * x[0];
  {
    // LIP velocity one step past the horizon, mirrored into the next stance frame.
    const Vector6d& zv = z_[n_knots_];
    Eigen::Vector2d v = pred_a_ * zv.template head<2>() + pred_b_ * zv.template segment<2>(3);
    v.y() = -v.y();
    const Eigen::Vector2d r = v - v_des_;
    J += w.predicted_velocity * r.squaredNorm();
    if (grad) {
      Eigen::Vector2d gr = 2.0 * w.predicted_velocity * r;
      gr.y() = -gr.y();
      g.setZero();
      g.template head<2>() = pred_a_ * gr.transpose();
      g.template segment<2>(3) = pred_b_ * gr.transpose();
      scatter(n_knots_, g.data(), 1, grad);
    }
  }
  callback_seconds_ += sw.seconds();
  return J;
}

template <class A>
void HybridRomNlp<A>::equalities(double* c, const double* x, double* grad) {
  const Stopwatch sw;
  evaluate(x);
  if (grad) std::fill(grad, grad + static_cast<std::size_t>(n_eq_) * n_var_, 0.0);
  const Matrix6d I = Matrix6d::Identity();
  Eigen::Matrix<double, 6, 6, Eigen::RowMajor> D;
  for (int j = 0; j < n_intervals_; ++j) {
    const IntervalInfo& iv = intervals_[j];
    const double h = iv.h;
    const Vector6d r = (z_[iv.k1] - z_[iv.k0]) / h - (f_[iv.k0] + 4.0 * fc_[j] + f_[iv.k1]) / 6.0;
    Eigen::Map<Vector6d>(c + 6 * j) = r;
    if (!grad) continue;
    double* rows = grad + static_cast<std::size_t>(6 * j) * n_var_;
    D = -I / h - (Adyn_[iv.k0] + 4.0 * Ac_[j] * (0.5 * I + (h / 8.0) * Adyn_[iv.k0])) / 6.0;
    scatter(iv.k0, D.data(), 6, rows);
    D = I / h - (Adyn_[iv.k1] + 4.0 * Ac_[j] * (0.5 * I - (h / 8.0) * Adyn_[iv.k1])) / 6.0;
    scatter(iv.k1, D.data(), 6, rows);
  }
  callback_seconds_ += sw.seconds();
}

template <class A>
void HybridRomNlp<A>::inequalities(double* c, const double* x, double* grad) {
  const Stopwatch sw;
  evaluate(x);
  const auto& b = opt_.bounds;
  if (grad) std::fill(grad, grad + static_cast<std::size_t>(n_ineq_) * n_var_, 0.0);
  const int nr = n_ineq_ / 4;
  // Rows: x − x_max, x_min − x, y − y_max, y_min − y.
  static constexpr double G[4 * 6] = {1, 0, 0, 0, 0, 0, -1, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, -1, 0, 0, 0, 0};
  for (int r = 0; r < nr; ++r) {
    const int k = reset_knots_[r];
    const Vector6d& z = z_[k];
    c[4 * r + 0] = z[0] - b.region_x;
    c[4 * r + 1] = -b.region_x - z[0];
    c[4 * r + 2] = z[1] - b.region_y_max;
    c[4 * r + 3] = b.region_y_min - z[1];
    if (grad) scatter(k, G, 4, grad + static_cast<std::size_t>(4 * r) * n_var_);
  }
  callback_seconds_ += sw.seconds();
}

template <class A>
double HybridRomNlp<A>::maxViolation(const double* x) {
  double v = 0.0;
  double* c = scratch_.data();
  equalities(c, x, nullptr);
  for (int i = 0; i < n_eq_; ++i) v = std::max(v, std::abs(c[i]));
  inequalities(c, x, nullptr);
  for (int i = 0; i < n_ineq_; ++i) v = std::max(v, c[i]);
  for (int i = 0; i < n_var_; ++i) v = std::max({v, lb_[i] - x[i], x[i] - ub_[i]});
  if (!std::isfinite(v)) return std::numeric_limits<double>::infinity();
  return v;
}

template <class A>
void HybridRomNlp<A>::heuristicGuess(double* x) const noexcept {
  const double omega = std::sqrt(kStandardGravity / z_des_);
  x[0] = 0.0;
  Vector6d start = z_init_;
  auto clampVar = [&](int idx, double v) { return std::clamp(v, lb_[idx], ub_[idx]); };
  for (int i = 0; i < n_modes_; ++i) {
    Vector6d last = start;
    for (int j = 1; j < mode_knots_[i]; ++j) {
      const int k = mode_first_[i] + j;
      const double tau = j * mode_dt_[i];
      const double ch = std::cosh(omega * tau), sh = std::sinh(omega * tau);
      Vector6d z;
      z << start[0] * ch + start[3] / omega * sh, start[1] * ch + start[4] / omega * sh, z_des_,
          start[0] * omega * sh + start[3] * ch, start[1] * omega * sh + start[4] * ch, 0.0;
      const int v = knots_[k].var;
      for (int c = 0; c < 6; ++c) x[v + c] = clampVar(v + c, z[c]);
      last = Eigen::Map<const Vector6d>(x + v);
    }
    // Footstep that puts the post-impact position on its target: y⁻ − p = M_xyᵀ p_des.
    const Eigen::Matrix2d M2 = M_[i].template topLeftCorner<2, 2>();
    const Eigen::Vector2d p = last.template head<2>() - M2.transpose() * p_des_;
    const int fv = foot_var_ + 2 * i;
    x[fv] = clampVar(fv, p.x());
    x[fv + 1] = clampVar(fv + 1, p.y());
    knotState(x, i + 1 < n_modes_ ? mode_first_[i + 1] : n_knots_, start);
  }
}

template <class A>
std::size_t HybridRomNlp<A>::workspaceBytes() const noexcept {
  auto bytes = [](const auto& v) { return v.capacity() * sizeof(typename std::decay_t<decltype(v)>::value_type); };
  return sizeof(*this) + bytes(mode_knots_) + bytes(mode_first_) + bytes(mode_T_) + bytes(mode_dt_) +
         bytes(mode_yaw_) + bytes(mode_stance_) + bytes(M_) + bytes(knots_) + bytes(intervals_) +
         bytes(reset_knots_) + bytes(lb_) + bytes(ub_) + bytes(z_reg_) + bytes(x_cached_) + bytes(z_) + bytes(f_) +
         bytes(Adyn_) + bytes(zc_) + bytes(fc_) + bytes(Ac_) + bytes(scratch_);
}

}  // namespace romrl
