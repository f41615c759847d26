#pragma once
// Definitions of Simulator (Eigen over the CassieModel API; no Simbody header here).
#include <algorithm>
#include <exception>

#include "romrl/core/preallocated.hpp"
#include "romrl/sim/detail/control_tick.hpp"
#include "romrl/sim/simulator.hpp"

namespace romrl {

namespace sim_detail {
// X ← A⁻¹X from A's Cholesky factor, one column at a time: for the two rod columns Eigen's
// vector triangular solves cost less than its blocked matrix path (solve(Gᵀ)).
inline void solveColumns(const Eigen::LLT<Eigen::MatrixXd>& llt, Eigen::MatrixXd& X) {
  for (Eigen::Index c = 0; c < X.cols(); ++c) {
    auto x = X.col(c);
    llt.matrixL().solveInPlace(x);
    llt.matrixU().solveInPlace(x);
  }
}
}  // namespace sim_detail

template <class V>
Simulator<V>::Simulator(const Model& model, const SimulatorOptions& options)
    : model_(model), opt_(options), data_(model.makeData()) {
  mu_ = opt_.contact.friction >= 0 ? opt_.contact.friction
                                   : (opt_.incline == 0.0 ? cassie::kFrictionFlat : cassie::kFrictionIncline);
  n_ = Eigen::Vector3d(std::sin(opt_.incline), 0.0, std::cos(opt_.incline));
  for (int s = 0; s < 2; ++s) {
    const int toe = model.toeBody(sideAt(s));
    contactBody_[2 * s] = contactBody_[2 * s + 1] = toe;
    contactPoint_[2 * s] = Model::toeFront();
    contactPoint_[2 * s + 1] = Model::toeRear();
  }
  const char* bodies[] = {"pelvis", "yaw_left", "yaw_right", "hip_left", "hip_right", "thigh_left", "thigh_right",
                          "knee_left", "knee_right", "shin_left", "shin_right", "tarsus_left", "tarsus_right"};
  for (const char* b : bodies)
    if (model.bodyIndex(b) >= 0) checkBodies_.push_back(model.bodyIndex(b));
  q_ = model.neutralConfiguration();
  v_ = Eigen::VectorXd::Zero(kNv);
  u_ = uCmd_ = uTick_ = Eigen::VectorXd::Zero(kNu);
  qNext_ = q_;
  f_ = rhs_ = dv_ = h_ = tau_ = tmpV_ = Eigen::VectorXd::Zero(kNv);
  M_ = A_ = Eigen::MatrixXd::Zero(kNv, kNv);
  B_ = Eigen::MatrixXd::Zero(kNv, kNu);
  model.actuationMatrix(B_);
  G_ = Eigen::MatrixXd::Zero(2, kNv);
  AinvGt_ = Eigen::MatrixXd::Zero(kNv, 2);
  for (auto& J : Jc_) J = Eigen::MatrixXd::Zero(3, kNv);
  JcStack_ = WJcStack_ = Eigen::MatrixXd::Zero(3 * kNc, kNv);
  fcStack_ = Eigen::VectorXd::Zero(3 * kNc);
  llt_ = preallocated<Eigen::LLT<Eigen::MatrixXd>>(kNv);
  fc_.setZero();
  fc0_.setZero();
  kJoint_ = cJoint_ = Eigen::VectorXd::Zero(kNv);
  k1q_ = k2q_ = k3q_ = k4q_ = k1v_ = k2v_ = k3v_ = k4v_ = vs_ = vSave_ = Eigen::VectorXd::Zero(kNv);
  gdv_ = Eigen::VectorXd::Zero(2);
  qs_ = q_;
  model_.setState(data_, q_, v_);
}

template <class V>
Outcome Simulator<V>::fail(Outcome o, const std::string& why) {
  outcome_ = o;
  message_ = why;
  return o;
}

template <class V>
Outcome Simulator<V>::setState(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v,
                               double time) {
  outcome_ = Outcome::Running;
  message_.clear();
  t_ = time;
  steps_ = 0;
  maxRodErr_ = maxPen_ = 0;
  if (const std::string why = opt_.validate(); !why.empty()) return fail(Outcome::Diverged, "invalid options: " + why);
  if (q.size() != kNq || v.size() != kNv) return fail(Outcome::Diverged, "state has the wrong size");
  if (!q.allFinite() || !v.allFinite()) return fail(Outcome::Diverged, "state is not finite");
  q_ = q;
  const double qn = q_.head<4>().norm();
  if (!(qn > 1e-9)) return fail(Outcome::Diverged, "pelvis quaternion is zero");
  q_.head<4>() /= qn;
  v_ = v;
  try {
    model_.setState(data_, q_, v_);
    if (!project(true)) return fail(Outcome::Diverged, "cannot close the achilles rods from this state");
    maxRodErr_ = rodErr_;
  } catch (const std::exception& e) {
    return fail(Outcome::Diverged, std::string("exception: ") + e.what());
  }
  return checkOutcome();
}

template <class V>
void Simulator<V>::setControl(const Eigen::Ref<const Eigen::VectorXd>& u) {
  uCmd_ = u;
  u_ = u;
  if (opt_.saturate) u_ = u_.cwiseMax(-model_.torqueLimits()).cwiseMin(model_.torqueLimits());
  for (int i = 0; i < kNu; ++i)
    if (!std::isfinite(u_[i])) u_[i] = 0.0;  // a NaN command is treated as no torque
}

template <class V>
bool Simulator<V>::project(bool velocity) {
  // Newton steps on φ(q) = 0 (minimum-norm in the joint speeds; the rods do not depend
  // on the base), then remove the velocity component along the rod Jacobian.
  // The rod Jacobian only where it is used: for a Newton step, and for the velocity
  // projection (a step's own rows already handle the velocity).
  for (int it = 0; it < 6; ++it) {
    const Eigen::Vector2d phi = model_.loopConstraintError(data_);
    rodErr_ = phi.cwiseAbs().maxCoeff();
    if (!std::isfinite(rodErr_)) return false;
    if (rodErr_ < (velocity ? 1e-12 : opt_.rodProjectionThreshold)) break;
    model_.loopConstraintJacobian(data_, G_);
    S_ = G_.lazyProduct(G_.transpose());  // 2 × 2: coefficient-wise, not a blocked product
    const Eigen::Vector2d y = S_.ldlt().solve(phi);
    tmpV_.noalias() = -G_.transpose() * y;
    for (int i = 6; i < kNv; ++i) q_[i + 1] += tmpV_[i];
    model_.setStateLazy(data_, q_, v_);  // positions first: the loop reads only φ and G
  }
  const Eigen::Vector2d phi = model_.loopConstraintError(data_);
  rodErr_ = phi.cwiseAbs().maxCoeff();
  // In a step the KKT rows already enforce G v⁺ = −φ/h; only setState re-projects v.
  if (velocity) {
    model_.loopConstraintJacobian(data_, G_);
    S_ = G_.lazyProduct(G_.transpose());  // 2 × 2: coefficient-wise, not a blocked product
    const Eigen::Vector2d gv = G_ * v_;
    if (gv.cwiseAbs().maxCoeff() > 1e-12) {
      const Eigen::Vector2d y = S_.ldlt().solve(gv);
      v_.noalias() -= G_.transpose() * y;
      model_.setState(data_, q_, v_);
    }
  }
  return std::isfinite(rodErr_) && rodErr_ < opt_.rodTolerance;
}

template <class V>
void Simulator<V>::contactTerms(bool implicit) {
  // Contact forces at the current state; for the implicit step also their stiffness
  // K and damping C in point coordinates, added to A = M + h·C + h²·K via the Jacobians.
  const double vt = opt_.contact.transitionVelocity;
  for (int i = 0; i < kNc; ++i) {
    Kc_[i].setZero();
    Cc_[i].setZero();
    fc0_.col(i).setZero();
    if (!opt_.contactEnabled) continue;
    const Eigen::Vector3d p = model_.pointPosition(data_, contactBody_[i], contactPoint_[i]);
    const double delta = -n_.dot(p);
    if (delta <= 0) continue;
    maxPen_ = std::max(maxPen_, delta);
    model_.pointJacobian(data_, contactBody_[i], contactPoint_[i], Jc_[i]);
    const Eigen::Vector3d vel = Jc_[i] * v_;
    const double vn = n_.dot(vel);  // > 0 separating
    const double deltaDot = -vn;
    double fn, kn, cn;
    if (opt_.contact.law == ContactLaw::KelvinVoigt) {
      fn = opt_.contact.stiffness * delta + opt_.contact.damping * deltaDot;
      kn = opt_.contact.stiffness;
      cn = opt_.contact.damping;
    } else {
      const double d15 = delta * std::sqrt(delta);
      fn = opt_.contact.stiffness * d15 * (1.0 + opt_.contact.damping * deltaDot);
      kn = 1.5 * opt_.contact.stiffness * std::sqrt(delta) * (1.0 + opt_.contact.damping * deltaDot);
      cn = opt_.contact.stiffness * d15 * opt_.contact.damping;
    }
    if (fn <= 0) continue;
    const Eigen::Vector3d vtan = vel - vn * n_;
    const double ct = mu_ * fn / std::max(vtan.norm(), vt);  // regularized Coulomb as a damper
    fc0_.col(i) = fn * n_ - ct * vtan;
    if (implicit) {
      const Eigen::Matrix3d nn = n_ * n_.transpose();
      Kc_[i] = std::max(kn, 0.0) * nn;
      Cc_[i] = std::max(cn, 0.0) * nn + ct * (Eigen::Matrix3d::Identity() - nn);
    }
  }
}

template <class V>
void Simulator<V>::stepRungeKutta4(double dt) {
  accelerationRK(q_, v_, k1v_);
  model_.integrate(q_, v_, 0.5 * dt, qs_);
  vs_ = v_ + 0.5 * dt * k1v_;
  k2q_ = vs_;
  accelerationRK(qs_, vs_, k2v_);
  model_.integrate(q_, vs_, 0.5 * dt, qs_);
  vs_ = v_ + 0.5 * dt * k2v_;
  k3q_ = vs_;
  accelerationRK(qs_, vs_, k3v_);
  model_.integrate(q_, vs_, dt, qs_);
  vs_ = v_ + dt * k3v_;
  k4q_ = vs_;
  accelerationRK(qs_, vs_, k4v_);
  tmpV_ = (v_ + 2.0 * k2q_ + 2.0 * k3q_ + k4q_) / 6.0;
  model_.integrate(q_, tmpV_, dt, qNext_);
  v_ += (dt / 6.0) * (k1v_ + 2.0 * k2v_ + 2.0 * k3v_ + k4v_);
  q_ = qNext_;
  model_.setState(data_, q_, v_);
  contactTerms(false);
  fc_ = fc0_;
}

template <class V>
void Simulator<V>::assembleLinearlyImplicitStep(double dt) {
  // Forces at (q, v): f = B u − h (+ damping back if disabled) + limits + contact.
  M_ = model_.massMatrix(data_);
  smoothForces(v_);
  A_ = M_;
  // Implicit joint springs and dampers (diagonal).
  kJoint_ = opt_.springImplicitness * model_.jointStiffness();
  // (Not a ?: of the two: its common type is a temporary VectorXd, one allocation a step.)
  if (opt_.jointDamping)
    cJoint_ = model_.jointDamping();
  else
    cJoint_.setZero();
  if (opt_.jointLimits) {
    const auto& lo = model_.lowerLimits();
    const auto& hi = model_.upperLimits();
    for (int j = 6; j < kNv; ++j) {
      const double qj = q_[j + 1];
      if (qj < lo[j]) {
        f_[j] += opt_.limitStiffness * (lo[j] - qj) - opt_.limitDamping * std::min(v_[j], 0.0);
        kJoint_[j] += opt_.limitStiffness;
        cJoint_[j] += v_[j] < 0 ? opt_.limitDamping : 0.0;
      } else if (qj > hi[j]) {
        f_[j] += opt_.limitStiffness * (hi[j] - qj) - opt_.limitDamping * std::max(v_[j], 0.0);
        kJoint_[j] += opt_.limitStiffness;
        cJoint_[j] += v_[j] > 0 ? opt_.limitDamping : 0.0;
      }
    }
  }
  A_.diagonal() += dt * cJoint_ + dt * dt * kJoint_;
  rhs_ = f_ - dt * kJoint_.cwiseProduct(v_);
  contactTerms(true);
  // A += Σ Jcᵢᵀ Wᵢ Jcᵢ (Wᵢ = h·Cᵢ + h²·Kᵢ) and rhs += Σ Jcᵢᵀ (fᵢ − h·Kᵢ Jcᵢ v) over the
  // touching points, their rows stacked so that each is one product.
  int rows = 0;
  for (int i = 0; i < kNc; ++i) {
    if (fc0_.col(i).isZero(0.0)) continue;
    const Eigen::Matrix3d W = dt * Cc_[i] + dt * dt * Kc_[i];
    JcStack_.middleRows<3>(rows) = Jc_[i];
    WJcStack_.middleRows<3>(rows).noalias() = W * Jc_[i];
    const Eigen::Vector3d pv = Jc_[i] * v_;
    fcStack_.segment<3>(rows) = fc0_.col(i) - dt * (Kc_[i] * pv);
    rows += 3;
  }
  if (rows > 0) {
    // Only the lower triangle: the Cholesky factorization (solveLinearlyImplicitStep) reads nothing else, and
    // as dot products it costs less than the blocked matrix product at these sizes.
    A_.triangularView<Eigen::Lower>() += JcStack_.topRows(rows).transpose().lazyProduct(WJcStack_.topRows(rows));
    rhs_.noalias() += JcStack_.topRows(rows).transpose() * fcStack_.head(rows);
  }
  rhs_ *= dt;
}

template <class V>
bool Simulator<V>::solveLinearlyImplicitStep(double dt) {
  llt_.compute(A_);
  if (llt_.info() != Eigen::Success) return false;
  // Rod rows: G (v + Δv) = −φ/h.
  model_.loopConstraintJacobian(data_, G_);
  const Eigen::Vector2d phi = model_.loopConstraintError(data_);
  // A dynamic-size product inside a larger expression is evaluated into a heap
  // temporary: each is evaluated into fixed-size storage first.
  gb_.noalias() = G_ * v_;
  gb_ = -phi / dt - gb_;
  rodConstrainedSolve(rhs_, gb_, dv_);
  return true;
}

template <class V>
void Simulator<V>::smoothForces(const Eigen::VectorXd& v) {
  model_.biasForces(data_, h_);
  f_.noalias() = B_ * u_;
  f_ -= h_;
  if (!opt_.jointDamping) f_ += model_.jointDamping().cwiseProduct(v);
  if (!opt_.gravity) {
    model_.gravityForces(data_, tmpV_);
    f_ += tmpV_;
  }
}

template <class V>
void Simulator<V>::rodConstrainedSolve(const Eigen::VectorXd& rhs, const Eigen::Vector2d& target, Eigen::VectorXd& x) {
  AinvGt_ = G_.transpose();
  sim_detail::solveColumns(llt_, AinvGt_);
  x = llt_.solve(rhs);
  S_ = G_.lazyProduct(AinvGt_);
  Eigen::Vector2d rodRhs;
  rodRhs.noalias() = G_ * x;
  rodRhs -= target;
  lam_ = S_.ldlt().solve(rodRhs);
  x.noalias() -= AinvGt_ * lam_;
}

template <class V>
void Simulator<V>::advanceLinearlyImplicitStep(double dt) {
  // Applied contact forces at v⁺ (for reporting).
  tmpV_ = v_ + dv_;
  for (int i = 0; i < kNc; ++i) {
    if (fc0_.col(i).isZero(0.0)) {
      fc_.col(i).setZero();
      continue;
    }
    const Eigen::Vector3d pvNew = Jc_[i] * tmpV_, pvOld = Jc_[i] * v_;
    fc_.col(i) = fc0_.col(i) - Kc_[i] * (dt * pvNew) - Cc_[i] * (pvNew - pvOld);
  }
  v_ = tmpV_;
  model_.integrate(q_, v_, dt, qNext_);
  q_ = qNext_;
  // The projection reads positions only and usually moves q: Simbody's velocity stage
  // waits for the first query that needs it (the next step's bias forces).
  model_.setStateLazy(data_, q_, v_);
}

template <class V>
Outcome Simulator<V>::step() {
  if (outcome_ != Outcome::Running) return outcome_;
  try {
    const double dt = opt_.timeStep;
    if (opt_.integrator == Integrator::RungeKutta4) {
      stepRungeKutta4(dt);
    } else {
      assembleLinearlyImplicitStep(dt);
      if (!solveLinearlyImplicitStep(dt)) return fail(Outcome::Diverged, "step matrix is not positive definite");
      advanceLinearlyImplicitStep(dt);
    }
    t_ += dt;
    ++steps_;
    if (!q_.allFinite() || !v_.allFinite()) return fail(Outcome::Diverged, "state became NaN");
    if (!project(false)) return fail(Outcome::Diverged, "rod error beyond the bound");
    maxRodErr_ = std::max(maxRodErr_, rodErr_);
  } catch (const std::exception& e) {
    return fail(Outcome::Diverged, std::string("exception: ") + e.what());
  } catch (...) {
    return fail(Outcome::Diverged, "unknown exception");
  }
  return checkOutcome();
}

template <class V>
void Simulator<V>::accelerationRK(const Eigen::VectorXd& q, const Eigen::VectorXd& v, Eigen::VectorXd& a) {
  // Explicit: [M Gᵀ; G 0] [a; −λ] = [f; −J̇v] with every force explicit.
  model_.setState(data_, q, v);
  const auto& M = model_.massMatrix(data_);
  smoothForces(v);
  vSave_ = v_;
  v_ = v;
  contactTerms(false);
  v_ = vSave_;
  for (int i = 0; i < kNc; ++i)
    if (!fc0_.col(i).isZero(0.0)) f_.noalias() += Jc_[i].transpose() * fc0_.col(i);
  llt_.compute(M);
  model_.loopConstraintJacobian(data_, G_);
  model_.loopConstraintJdotV(data_, gdv_);
  const Eigen::Vector2d target = -gdv_;  // G a = −J̇v; x − (−y) is x + y, bit for bit
  rodConstrainedSolve(f_, target, a);
}

template <class V>
Outcome Simulator<V>::checkOutcome() {
  if (v_.cwiseAbs().maxCoeff() > opt_.maxSpeed) return fail(Outcome::Diverged, "speed beyond the bound");
  const double zp = model_.pointPosition(data_, model_.pelvisBody(), Eigen::Vector3d::Zero()).z();
  for (int s = 0; s < 2; ++s) {
    const double zt = model_.pointPosition(data_, model_.toeBody(sideAt(s)),
                                           Eigen::Vector3d::Zero()).z();
    if (opt_.stopOnFall && zp - zt < opt_.fallHeight) return fail(Outcome::Fallen, "pelvis too close to a toe");
  }
  if (opt_.contactEnabled && opt_.stopOnFall)
    for (int b : checkBodies_)
      if (heightAboveGround(model_.pointPosition(data_, b, Eigen::Vector3d::Zero())) < 0)
        return fail(Outcome::Fallen, "body " + model_.bodyName(b) + " touches the ground");
  return Outcome::Running;
}

template <class V>
template <class Controller>
Outcome Simulator<V>::stepTo(double tEnd, Controller&& controller, RolloutLog* log, bool recordEnd) {
  if (outcome_ != Outcome::Running) return outcome_;
  if (!std::isfinite(tEnd)) return fail(Outcome::Diverged, "end time is not finite");
  if (log && log->columns().empty()) {
    std::vector<std::string> names{"t"};
    for (int i = 0; i < kNq; ++i) names.push_back("q_" + model_.positionName(i));
    for (int i = 0; i < kNv; ++i) names.push_back("v_" + model_.velocityName(i));
    for (int i = 0; i < kNu; ++i) names.push_back("u_" + model_.actuatorName(i));
    const char* pts[] = {"left_front", "left_rear", "right_front", "right_rear"};
    for (const char* p : pts)
      for (const char* c : {"x", "y", "z"}) names.push_back(std::string("f_") + p + "_" + c);
    log->setColumns(std::move(names));
  }
  const double period = opt_.controlPeriod;
  const int stepsPerTick = std::max(1, static_cast<int>(std::lround(period / opt_.timeStep)));
  const long ticks = std::max(0L, static_cast<long>(std::floor((tEnd - t_) / period + 1e-9)));
  Eigen::VectorXd& u = uTick_;  // storage of its own: a copy here would allocate per call
  for (long k = 0; k < ticks; ++k) {
    u = uCmd_;
    if (std::string why; !detail::runControlTick(controller, t_, q_, v_, u, why)) return fail(Outcome::Diverged, why);
    setControl(u);
    if (log && log->due(t_)) log->record(t_, q_, v_, u_, fc_);
    for (int s = 0; s < stepsPerTick; ++s)
      if (step() != Outcome::Running) return outcome_;
  }
  if (recordEnd && log && log->due(t_)) log->record(t_, q_, v_, u_, fc_);
  return outcome_;
}

template <class V>
double Simulator<V>::totalEnergy() {
  return model_.kineticEnergy(data_) + model_.potentialEnergy(data_);
}

}  // namespace romrl
