#pragma once
// Definitions of OperationalSpaceController (included by osc.hpp).
#include <cmath>
#include <limits>

#include "romrl/core/timer.hpp"

namespace romrl::control {

template <DynamicModel Model>
OperationalSpaceController<Model>::OperationalSpaceController(const Model& model, std::vector<ContactPoint> contacts,
                                                              OscSettings settings)
    : model_(model),
      contacts_(std::move(contacts)),
      contactActive_(contacts_.size(), 1),
      activeIndex_(contacts_.size(), -1),
      settings_(std::move(settings)),
      nv_(model.nv()),
      nu_(model.nu()),
      nl_(model.nLoop()),
      nc_(static_cast<int>(contacts_.size())),
      solver_(model.nv() + model.nu() + 6 * static_cast<int>(contacts_.size()) + model.nLoop(),
              model.nv() + model.nLoop() + 3 * static_cast<int>(contacts_.size()), 5 * static_cast<int>(contacts_.size()),
              settings_.qp),
      lastActive_(contacts_.size(), 0) {
  const int nmax = nv_ + nu_ + 6 * nc_ + nl_;
  const int neqMax = nv_ + nl_ + 3 * nc_;
  const int ninMax = 5 * nc_;
  H_ = Eigen::MatrixXd::Zero(nmax, nmax);
  g_ = Eigen::VectorXd::Zero(nmax);
  Aeq_ = Eigen::MatrixXd::Zero(neqMax, nmax);
  beq_ = Eigen::VectorXd::Zero(neqMax);
  C_ = Eigen::MatrixXd::Zero(ninMax, nmax);
  cl_ = Eigen::VectorXd::Zero(ninMax);
  cu_ = Eigen::VectorXd::Zero(ninMax);
  xl_ = Eigen::VectorXd::Zero(nmax);
  xu_ = Eigen::VectorXd::Zero(nmax);
  M_ = Eigen::MatrixXd::Zero(nv_, nv_);
  B_ = Eigen::MatrixXd::Zero(nv_, nu_);
  model.actuationMatrix(B_);
  Jh_ = Eigen::MatrixXd::Zero(nl_, nv_);
  Jc_ = Eigen::MatrixXd::Zero(3, nv_);
  WJ_ = Eigen::MatrixXd::Zero(3, nv_);
  h_ = Eigen::VectorXd::Zero(nv_);
  Jhdv_ = Eigen::VectorXd::Zero(nl_);
  xSol_ = Eigen::VectorXd::Zero(nmax);
  uOut_ = Eigen::VectorXd::Zero(nu_);
  if (settings_.torqueLimits.size() == nu_) {
    tauMax_ = settings_.torqueLimits;
  } else if constexpr (requires { model.torqueLimits(); }) {
    tauMax_ = model.torqueLimits();
  } else {
    tauMax_ = Eigen::VectorXd::Constant(nu_, std::numeric_limits<double>::infinity());
  }
  nrm_ = settings_.groundNormal.normalized();
  // Two tangents orthogonal to the normal (x-ish first, so the flat-ground pyramid is the
  // usual one aligned with the world axes).
  t1_ = (Eigen::Vector3d::UnitX() - nrm_.x() * nrm_).normalized();
  t2_ = nrm_.cross(t1_);
}

template <DynamicModel Model>
int OperationalSpaceController<Model>::nActiveContacts() const {
  int k = 0;
  for (char a : contactActive_) k += a ? 1 : 0;
  return k;
}

template <DynamicModel Model>
Eigen::Vector3d OperationalSpaceController<Model>::contactForce(int i) const {
  const int slot = activeIndex_[static_cast<std::size_t>(i)];
  if (slot < 0 || status_ != QpStatus::kOptimal) return Eigen::Vector3d::Zero();
  return xSol_.segment<3>(il_ + 3 * slot);
}

template <DynamicModel Model>
QpStatus OperationalSpaceController<Model>::solve(typename Model::Data& data) noexcept {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  bool sameContacts = true;
  nac_ = 0;
  for (int i = 0; i < nc_; ++i) {
    const auto si = static_cast<std::size_t>(i);
    activeIndex_[si] = contactActive_[si] ? nac_++ : -1;
    sameContacts = sameContacts && (lastActive_[si] == contactActive_[si]);
    lastActive_[si] = contactActive_[si];
  }
  iu_ = nv_;
  il_ = iu_ + nu_;
  ih_ = il_ + 3 * nac_;
  ie_ = ih_ + nl_;
  n_ = ie_ + 3 * nac_;
  neq_ = nv_ + nl_ + 3 * nac_;
  nin_ = 5 * nac_;

  auto H = H_.topLeftCorner(n_, n_);
  auto g = g_.head(n_);
  auto A = Aeq_.topLeftCorner(neq_, n_);
  auto b = beq_.head(neq_);
  auto C = C_.topLeftCorner(nin_, n_);
  H.setZero();
  g.setZero();
  A.setZero();
  C.setZero();

  // Dynamics: M v̇ − B u − Jcᵀ λc − Jhᵀ λh = −h.
  model_.massMatrix(data, M_);
  model_.biasForces(data, h_);
  model_.loopConstraintJacobian(data, Jh_);
  model_.loopConstraintJdotV(data, Jhdv_);
  A.topLeftCorner(nv_, nv_) = M_;
  A.block(0, iu_, nv_, nu_) = -B_;
  A.block(0, ih_, nv_, nl_) = -Jh_.transpose();
  b.head(nv_) = -h_;
  // Loop closures: Jh v̇ = −J̇h v.
  A.block(nv_, 0, nl_, nv_) = Jh_;
  b.segment(nv_, nl_) = -Jhdv_;
  // Contacts: Jc v̇ − ε = −J̇c v, and their forces in the dynamics.
  for (int i = 0; i < nc_; ++i) {
    const int s = activeIndex_[static_cast<std::size_t>(i)];
    if (s < 0) continue;
    const ContactPoint& c = contacts_[static_cast<std::size_t>(i)];
    model_.pointJacobian(data, c.body, c.offset, Jc_);
    A.block(0, il_ + 3 * s, nv_, 3) = -Jc_.transpose();
    const int r = nv_ + nl_ + 3 * s;
    A.block(r, 0, 3, nv_) = Jc_;
    A.block(r, ie_ + 3 * s, 3, 3) = -Eigen::Matrix3d::Identity();
    b.segment<3>(r) = -model_.pointJdotV(data, c.body, c.offset);
    // Friction pyramid rows on λcᵢ.
    const double mu = settings_.mu;
    const int k = 5 * s;
    const int col = il_ + 3 * s;
    C.block<1, 3>(k + 0, col) = (t1_ - mu * nrm_).transpose();
    C.block<1, 3>(k + 1, col) = (t1_ + mu * nrm_).transpose();
    C.block<1, 3>(k + 2, col) = (t2_ - mu * nrm_).transpose();
    C.block<1, 3>(k + 3, col) = (t2_ + mu * nrm_).transpose();
    C.block<1, 3>(k + 4, col) = nrm_.transpose();
    cl_.segment<5>(k) << -kInf, 0.0, -kInf, 0.0, 0.0;
    cu_.segment<5>(k) << 0.0, kInf, 0.0, kInf, kInf;
  }

  // Tracking costs on v̇: ½xᵀHx + gᵀx with H = 2ΣJᵀWJ, g = 2ΣJᵀW(J̇v − ÿ_cmd).
  for (auto& obj : objectives_) {
    if (!obj->active()) continue;
    obj->evaluate(model_, data);
    const int k = obj->dim();
    const Eigen::Vector3d w = obj->weight();
    const Eigen::Vector3d r = obj->JdotV() - obj->commandedAcceleration();
    WJ_.topRows(k).noalias() = w.head(k).asDiagonal() * obj->J().topRows(k);
    H.topLeftCorner(nv_, nv_).noalias() += 2.0 * obj->J().topRows(k).transpose() * WJ_.topRows(k);
    for (int i = 0; i < k; ++i) g.head(nv_) += (2.0 * r[i]) * WJ_.row(i).transpose();
  }
  H.topLeftCorner(nv_, nv_).diagonal().array() += 2.0 * settings_.wAccel;
  H.diagonal().segment(iu_, nu_).array() += 2.0 * settings_.wInput;
  H.diagonal().segment(il_, 3 * nac_).array() += 2.0 * settings_.wForce;
  H.diagonal().segment(ie_, 3 * nac_).array() += 2.0 * settings_.wSoftContact;

  // Bounds: torque limits on u only.
  xl_.head(n_).setConstant(-kInf);
  xu_.head(n_).setConstant(kInf);
  xl_.segment(iu_, nu_) = -tauMax_;
  xu_.segment(iu_, nu_) = tauMax_;

  const QpProblem problem{H, g, A, b, C, cl_.head(nin_), cu_.head(nin_), xl_.head(n_), xu_.head(n_)};
  QpSolveOptions options;
  options.warm_start = haveWarm_ && sameContacts;
  Stopwatch sw;
  const QpInfo& info = solver_.solve(problem, options);
  solveSeconds_ = sw.seconds();
  status_ = info.status;
  if (status_ == QpStatus::kOptimal) {
    xSol_.head(n_) = solver_.x();
    uOut_ = xSol_.segment(iu_, nu_);
    haveWarm_ = true;
  } else {
    haveWarm_ = false;
    solver_.clearActiveSet();
  }
  return status_;
}

}  // namespace romrl::control
