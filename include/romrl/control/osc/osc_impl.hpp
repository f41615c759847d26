#pragma once
// Definitions of OperationalSpaceController (included by osc.hpp).
#include <algorithm>
#include <cmath>
#include <limits>

#include "romrl/core/preallocated.hpp"
#include "romrl/core/timer.hpp"

namespace romrl::control {

namespace osc_detail {
// QP capacity (variables, equalities, general rows) of each formulation.
struct QpCapacity {
  int n, neq, nin;
};
inline QpCapacity qpCapacity(OscFormulation f, int nv, int nu, int nl, int nc) {
  if (f == OscFormulation::Full) return {nv + nu + 6 * nc + nl, nv + nl + 3 * nc, 5 * nc};
  return {nu + 3 * nc, 0, 5 * nc};  // λh eliminated with the loop closures (poseReduced)
}
// A symmetric matrix whose lower triangle alone was computed (a lazy triangular product):
// its upper triangle mirrored from it, so that it is exactly symmetric.
template <class Derived>
void mirrorLowerTriangle(Eigen::MatrixBase<Derived>& S) {
  for (Eigen::Index j = 0; j < S.cols(); ++j)
    for (Eigen::Index i = j + 1; i < S.rows(); ++i) S(j, i) = S(i, j);
}
}  // namespace osc_detail

template <DynamicModel Model>
OperationalSpaceController<Model>::OperationalSpaceController(const Model& model, std::vector<ContactPoint> contacts,
                                                              OscSettings settings)
    : model_(model),
      contacts_(std::move(contacts)),
      contactActive_(contacts_.size(), 1),
      normalLimit_(contacts_.size(), std::numeric_limits<double>::infinity()),
      activeIndex_(contacts_.size(), -1),
      partner_(contacts_.size(), -1),
      settings_(std::move(settings)),
      nv_(model.nv()),
      nu_(model.nu()),
      nl_(model.nLoop()),
      nc_(static_cast<int>(contacts_.size())),
      solver_(osc_detail::qpCapacity(settings_.formulation, nv_, nu_, nl_, nc_).n,
              osc_detail::qpCapacity(settings_.formulation, nv_, nu_, nl_, nc_).neq,
              osc_detail::qpCapacity(settings_.formulation, nv_, nu_, nl_, nc_).nin, settings_.qp),
      llt_(preallocated<Eigen::LLT<Eigen::MatrixXd>>(model.nv())),
      lastActive_(contacts_.size(), 0) {
  allocateWorkspace();
  // Here, not in allocateWorkspace: copied out of a function, the QR's unset threshold trips
  // GCC's -Wmaybe-uninitialized (it is never read: no threshold is prescribed).
  for (int k = 0; k <= nc_; ++k)
    basis_.push_back({Eigen::ColPivHouseholderQR<Eigen::MatrixXd>(3 * k, nv_), Eigen::MatrixXd::Identity(3 * k, 3 * k),
                      Eigen::VectorXd::Zero(3 * k)});
  if (settings_.torqueLimits.size() == nu_) {
    tauMax_ = settings_.torqueLimits;
  } else if constexpr (requires { model.torqueLimits(); }) {
    tauMax_ = model.torqueLimits();
  } else {
    tauMax_ = Eigen::VectorXd::Constant(nu_, std::numeric_limits<double>::infinity());
  }
  pairContacts();
  nrm_ = settings_.groundNormal.normalized();
  // Two tangents orthogonal to the normal (x-ish first, so the flat-ground pyramid is the
  // usual one aligned with the world axes).
  t1_ = (Eigen::Vector3d::UnitX() - nrm_.x() * nrm_).normalized();
  t2_ = nrm_.cross(t1_);
}

template <DynamicModel Model>
void OperationalSpaceController<Model>::allocateWorkspace() {
  const auto cap = osc_detail::qpCapacity(settings_.formulation, nv_, nu_, nl_, nc_);
  H_ = Eigen::MatrixXd::Zero(cap.n, cap.n);
  g_ = Eigen::VectorXd::Zero(cap.n);
  Aeq_ = Eigen::MatrixXd::Zero(cap.neq, cap.n);
  beq_ = Eigen::VectorXd::Zero(cap.neq);
  C_ = Eigen::MatrixXd::Zero(cap.nin, cap.n);
  cl_ = Eigen::VectorXd::Zero(cap.nin);
  cu_ = Eigen::VectorXd::Zero(cap.nin);
  xl_ = Eigen::VectorXd::Zero(cap.n);
  xu_ = Eigen::VectorXd::Zero(cap.n);
  xSol_ = Eigen::VectorXd::Zero(cap.n + (settings_.formulation == OscFormulation::Full ? 0 : nl_));
  M_ = Eigen::MatrixXd::Zero(nv_, nv_);
  B_ = Eigen::MatrixXd::Zero(nv_, nu_);
  model_.actuationMatrix(B_);
  Jh_ = Eigen::MatrixXd::Zero(nl_, nv_);
  Jc_ = Eigen::MatrixXd::Zero(3 * nc_, nv_);
  costJ_ = costWJ_ = Eigen::MatrixXd::Zero(3 * nc_, nv_);
  costR_ = Eigen::VectorXd::Zero(3 * nc_);
  Hv_ = Eigen::MatrixXd::Zero(nv_, nv_);
  h_ = Eigen::VectorXd::Zero(nv_);
  Jhdv_ = Eigen::VectorXd::Zero(nl_);
  Jcdv_ = Eigen::VectorXd::Zero(3 * nc_);
  gv_ = Eigen::VectorXd::Zero(nv_);
  // LLT::compute copies into its own nv × nv storage: sized here, so no allocation per tick.
  llt_.compute(Eigen::MatrixXd::Identity(nv_, nv_));
  const int nzMax = nu_ + 3 * nc_ + nl_;
  A_ = Eigen::MatrixXd::Zero(nv_, nzMax);
  Kh_ = Eigen::MatrixXd::Zero(nl_, nzMax);
  kh0_ = Eigen::VectorXd::Zero(nl_);
  Sh_ = Eigen::MatrixXd::Zero(nl_, nl_);
  lltS_ = preallocated<Eigen::LLT<Eigen::MatrixXd>>(nl_);
  lltS_.compute(Eigen::MatrixXd::Identity(nl_, nl_));  // sized here: no allocation per tick
  HvA_ = Eigen::MatrixXd::Zero(nv_, nzMax);
  scale_ = Eigen::VectorXd::Ones(nzMax);
  zw_ = Eigen::VectorXd::Zero(nzMax);
  CT_ = Eigen::MatrixXd::Zero(5 * nc_, 3 * nc_);
  a0_ = Eigen::VectorXd::Zero(nv_);
  tmp_ = Eigen::VectorXd::Zero(std::max(nv_, 3 * nc_));
  uOut_ = Eigen::VectorXd::Zero(nu_);
  vdot_ = Eigen::VectorXd::Zero(nv_);
  loopForces_ = Eigen::VectorXd::Zero(nl_);
  slack_ = Eigen::VectorXd::Zero(3 * nc_);
  forces_ = Eigen::Matrix3Xd::Zero(3, nc_);
}

template <DynamicModel Model>
void OperationalSpaceController<Model>::pairContacts() noexcept {
  for (std::size_t i = 0; i < contacts_.size(); ++i) {
    int others = 0, j = -1;
    for (std::size_t k = 0; k < contacts_.size(); ++k)
      if (k != i && contacts_[k].body == contacts_[i].body) ++others, j = static_cast<int>(k);
    if (others == 1 && contacts_[static_cast<std::size_t>(j)].offset != contacts_[i].offset) partner_[i] = j;
  }
}

template <DynamicModel Model>
int OperationalSpaceController<Model>::nActiveContacts() const {
  int k = 0;
  for (char a : contactActive_) k += a ? 1 : 0;
  return k;
}

template <DynamicModel Model>
Eigen::Vector3d OperationalSpaceController<Model>::contactForce(int i) const {
  if (activeIndex_[static_cast<std::size_t>(i)] < 0 || status_ != QpStatus::Optimal) return Eigen::Vector3d::Zero();
  return forces_.col(i);
}

template <DynamicModel Model>
bool OperationalSpaceController<Model>::layOutVariables() noexcept {
  const bool full = settings_.formulation == OscFormulation::Full;
  bool sameContacts = true;
  nac_ = 0;
  for (int i = 0; i < nc_; ++i) {
    const auto si = static_cast<std::size_t>(i);
    activeIndex_[si] = contactActive_[si] ? nac_++ : -1;
    sameContacts = sameContacts && (lastActive_[si] == contactActive_[si]);
    lastActive_[si] = contactActive_[si];
  }
  if (full) {
    iu_ = nv_;  // v̇ first
    il_ = iu_ + nu_;
    ih_ = il_ + 3 * nac_;
    ie_ = ih_ + nl_;
    n_ = ie_ + 3 * nac_;
    neq_ = nv_ + nl_ + 3 * nac_;
  } else {
    // z = [u | λc]; λh follows from z through the loop closures (poseReduced) and is kept
    // after z in xSol_.
    iu_ = 0;
    il_ = nu_;
    ih_ = il_ + 3 * nac_;
    ie_ = n_ = ih_;
    neq_ = 0;
  }
  nin_ = 5 * nac_;
  return sameContacts;
}

template <DynamicModel Model>
void OperationalSpaceController<Model>::evaluateModel(typename Model::Data& data) noexcept {
  model_.massMatrix(data, M_);
  model_.biasForces(data, h_);
  model_.loopConstraintJacobian(data, Jh_);
  model_.loopConstraintJdotV(data, Jhdv_);
  for (int i = 0; i < nc_; ++i) {
    const int s = activeIndex_[static_cast<std::size_t>(i)];
    if (s < 0) continue;
    const ContactPoint& c = contacts_[static_cast<std::size_t>(i)];
    auto Jci = Jc_.middleRows(3 * s, 3);
    model_.pointJacobian(data, c.body, c.offset, Jci);
    Jcdv_.segment<3>(3 * s) = model_.pointJdotV(data, c.body, c.offset);
  }
}

template <DynamicModel Model>
void OperationalSpaceController<Model>::poseAccelerationCost(typename Model::Data& data) noexcept {
  const bool full = settings_.formulation == OscFormulation::Full;
  // Cost on v̇, ½v̇ᵀHv v̇ + gvᵀv̇: Σ ‖J v̇ + J̇v − ÿ_cmd‖²_W over the tracking objectives and,
  // in the reduced form (its slack substituted), w_soft ‖Jc v̇ + J̇c v‖², plus w_accel ‖v̇‖².
  // With every row stacked, Hv = 2 JᵀWJ and gv = 2 (WJ)ᵀ(J̇v − ÿ_cmd): one product each
  // instead of a small one per objective.
  int rows = 0;
  for (auto& obj : objectives_) {
    if (!obj->active()) continue;
    obj->evaluate(model_, data);
    const int k = obj->dim();
    const Eigen::Vector3d w = obj->weight();
    costJ_.middleRows(rows, k) = obj->J().topRows(k);
    costWJ_.middleRows(rows, k).noalias() = w.head(k).asDiagonal() * obj->J().topRows(k);
    costR_.segment(rows, k) = (obj->JdotV() - obj->commandedAcceleration()).head(k);
    rows += k;
  }
  if (!full) {
    const int nlc = 3 * nac_;
    costJ_.middleRows(rows, nlc) = Jc_.topRows(nlc);
    costWJ_.middleRows(rows, nlc) = settings_.wSoftContact * Jc_.topRows(nlc);
    costR_.segment(rows, nlc) = Jcdv_.head(nlc);
    rows += nlc;
  }
  if (rows > 0) {
    // Hv is symmetric: its lower triangle as coefficient-wise (vectorized) dot products of
    // the stacked columns, then mirrored. At these sizes (18 × 18 from ≈ 30 rows) that is a
    // third faster than the blocked matrix product, which also fills the upper half.
    // (The factor 2 is applied after: inside the lazy product it makes Eigen evaluate a
    // temporary, on the heap.)
    Hv_.triangularView<Eigen::Lower>() = costJ_.topRows(rows).transpose().lazyProduct(costWJ_.topRows(rows));
    Hv_.triangularView<Eigen::Lower>() *= 2.0;
    osc_detail::mirrorLowerTriangle(Hv_);
    gv_.noalias() = 2.0 * costWJ_.topRows(rows).transpose() * costR_.head(rows);
  } else {
    Hv_.setZero();
    gv_.setZero();
  }
  Hv_.diagonal().array() += 2.0 * settings_.wAccel;
}

template <DynamicModel Model>
void OperationalSpaceController<Model>::poseFrictionAndTorqueBounds() noexcept {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // Friction pyramid rows on each λcᵢ, and the torque bounds on u (both formulations).
  auto C = C_.topLeftCorner(nin_, n_);
  C.setZero();
  const double mu = settings_.mu;
  for (int i = 0; i < nc_; ++i) {
    const int s = activeIndex_[static_cast<std::size_t>(i)];
    if (s < 0) continue;
    const int k = 5 * s;
    const int col = il_ + 3 * s;
    C.block<1, 3>(k + 0, col) = (t1_ - mu * nrm_).transpose();
    C.block<1, 3>(k + 1, col) = (t1_ + mu * nrm_).transpose();
    C.block<1, 3>(k + 2, col) = (t2_ - mu * nrm_).transpose();
    C.block<1, 3>(k + 3, col) = (t2_ + mu * nrm_).transpose();
    C.block<1, 3>(k + 4, col) = nrm_.transpose();
    cl_.segment<5>(k) << -kInf, 0.0, -kInf, 0.0, 0.0;
    cu_.segment<5>(k) << 0.0, kInf, 0.0, kInf, normalLimit_[static_cast<std::size_t>(i)];
  }
  xl_.head(n_).setConstant(-kInf);
  xu_.head(n_).setConstant(kInf);
  xl_.segment(iu_, nu_) = -tauMax_;
  xu_.segment(iu_, nu_) = tauMax_;
}

template <DynamicModel Model>
void OperationalSpaceController<Model>::recoverSolution() noexcept {
  const bool full = settings_.formulation == OscFormulation::Full;
  xSol_.head(n_) = solver_.x();
  if (!full) {
    // z = D z̃ (kept with w for v̇ = A z + a₀), then λc = T w.
    xSol_.head(n_).array() *= scale_.head(n_).array();
    zw_.head(n_) = xSol_.head(n_);
    xSol_.segment(ih_, nl_) = kh0_;  // λh = k_h0 − K_h z
    xSol_.segment(ih_, nl_).noalias() -= Kh_.leftCols(n_) * zw_.head(n_);
    const int nlc = 3 * nac_;
    tmp_.head(nlc).noalias() = basis_[static_cast<std::size_t>(nac_)].T * xSol_.segment(il_, nlc);
    xSol_.segment(il_, nlc) = tmp_.head(nlc);
  }
}

template <DynamicModel Model>
QpStatus OperationalSpaceController<Model>::solve(typename Model::Data& data) noexcept {
  const bool full = settings_.formulation == OscFormulation::Full;
  const bool sameContacts = layOutVariables();
  evaluateModel(data);
  poseAccelerationCost(data);
  poseFrictionAndTorqueBounds();
  if (full) {
    poseFull();
  } else if (!poseReduced(data)) {
    // M is not positive definite (or not finite): no dynamics to eliminate through.
    status_ = QpStatus::NumericalFailure;
    haveWarm_ = false;
    solver_.clearActiveSet();
    solveSeconds_ = 0.0;
    return status_;
  }

  const QpProblem problem{H_.topLeftCorner(n_, n_),     g_.head(n_),   Aeq_.topLeftCorner(neq_, n_),
                          beq_.head(neq_),              C_.topLeftCorner(nin_, n_), cl_.head(nin_),
                          cu_.head(nin_),               xl_.head(n_),  xu_.head(n_)};
  QpSolveOptions options;
  options.warmStart = haveWarm_ && sameContacts;
  Stopwatch sw;
  const QpInfo& info = solver_.solve(problem, options);
  solveSeconds_ = sw.seconds();
  status_ = info.status;
  if (status_ == QpStatus::Optimal) {
    recoverSolution();
    storeSolution();
    haveWarm_ = true;
  } else {
    haveWarm_ = false;
    solver_.clearActiveSet();
  }
  return status_;
}

// x = [v̇ | u | λc | λh | ε]; the dynamics, loop closures and soft contact rows are equalities.
template <DynamicModel Model>
void OperationalSpaceController<Model>::poseFull() {
  auto H = H_.topLeftCorner(n_, n_);
  auto g = g_.head(n_);
  auto A = Aeq_.topLeftCorner(neq_, n_);
  auto b = beq_.head(neq_);
  H.setZero();
  g.setZero();
  A.setZero();
  // Dynamics: M v̇ − B u − Jcᵀ λc − Jhᵀ λh = −h.
  A.topLeftCorner(nv_, nv_) = M_;
  A.block(0, iu_, nv_, nu_) = -B_;
  A.block(0, ih_, nv_, nl_) = -Jh_.transpose();
  b.head(nv_) = -h_;
  // Loop closures: Jh v̇ = −J̇h v.
  A.block(nv_, 0, nl_, nv_) = Jh_;
  b.segment(nv_, nl_) = -Jhdv_;
  // Contacts: Jc v̇ − ε = −J̇c v, and their forces in the dynamics.
  for (int s = 0; s < nac_; ++s) {
    A.block(0, il_ + 3 * s, nv_, 3) = -Jc_.middleRows(3 * s, 3).transpose();
    const int r = nv_ + nl_ + 3 * s;
    A.block(r, 0, 3, nv_) = Jc_.middleRows(3 * s, 3);
    A.block(r, ie_ + 3 * s, 3, 3) = -Eigen::Matrix3d::Identity();
    b.template segment<3>(r) = -Jcdv_.segment<3>(3 * s);
  }
  H.topLeftCorner(nv_, nv_) = Hv_;
  g.head(nv_) = gv_;
  H.diagonal().segment(iu_, nu_).array() += 2.0 * settings_.wInput;
  H.diagonal().segment(il_, 3 * nac_).array() += 2.0 * settings_.wForce;
  H.diagonal().segment(ie_, 3 * nac_).array() += 2.0 * settings_.wSoftContact;
}

// z = [u | λc]. With v̇ = A z + A_h λh + a₀ (A = M⁻¹[B Jcᵀ], A_h = M⁻¹Jhᵀ, a₀ = −M⁻¹h),
// the loop closures Jh v̇ = −J̇h v fix λh = k_h0 − K_h z (S = Jh A_h, K_h = S⁻¹ Jh A,
// k_h0 = S⁻¹(−J̇h v − Jh a₀)): λh has no bound and no cost, so substituting it is exact and
// leaves v̇ = Â z + â₀ with Â = A − A_h K_h, â₀ = a₀ + A_h k_h0. With ε = Jc v̇ + J̇c v in the
// cost, ½v̇ᵀHv v̇ + gvᵀv̇ becomes ½zᵀ(ÂᵀHvÂ)z + (Âᵀ(Hv â₀ + gv))ᵀz + const: the Full
// problem with its dynamics, loop-closure and contact rows solved exactly, so both have the
// same minimizer, and the QP has no equality left. The friction rows and torque bounds
// (posed by solve()) are scaled here with the variables.
template <DynamicModel Model>
bool OperationalSpaceController<Model>::poseReduced(typename Model::Data& data) {
  llt_.compute(M_);
  if (llt_.info() != Eigen::Success) return false;
  const int nlc = 3 * nac_;
  // Contact forces in an orthonormal basis λc = T w that separates the internal forces
  // (Jcᵀ T e ≈ 0, e.g. the front/rear pair along a rigid toe): built from the points'
  // geometry when they come in pairs on rigid bodies (pairBasis), else T = Q of the pivoted
  // QR of Jc. Only w_force sees those directions; in this basis their columns of A are tiny
  // (not a difference of large numbers), so forming AᵀHvA keeps their curvature 2·w_force
  // exact instead of burying it under rounding of the 2·10⁴-sized entries.
  ContactBasis& basis = basis_[static_cast<std::size_t>(nac_)];
  const Eigen::MatrixXd& T = basis.T;
  if (nlc > 0 && !pairBasis(data, basis.T)) {
    basis.qr.compute(Jc_.topRows(nlc));
    basis.qr.householderQ().evalTo(basis.T, basis.work);  // no allocation with a caller-given workspace
  }
  auto Az = A_.leftCols(n_ + nl_);  // [A | A_h]
  Az.leftCols(nu_) = B_;
  Az.middleCols(il_, nlc).noalias() = Jc_.topRows(nlc).transpose() * T;
  Az.middleCols(ih_, nl_) = Jh_.transpose();
  llt_.solveInPlace(Az);
  a0_ = -h_;
  llt_.solveInPlace(a0_);
  auto A = A_.leftCols(n_);
  if (nl_ > 0) {
    const auto Ah = A_.middleCols(ih_, nl_);
    Sh_.noalias() = Jh_ * Ah;  // nl × nl, S = Jh M⁻¹ Jhᵀ (into storage: compute(Jh_ * Ah) would allocate it)
    lltS_.compute(Sh_);
    if (lltS_.info() != Eigen::Success) return false;
    auto K = Kh_.leftCols(n_);
    K.noalias() = Jh_ * A;
    lltS_.solveInPlace(K);
    kh0_ = -Jhdv_;
    kh0_.noalias() -= Jh_ * a0_;
    lltS_.solveInPlace(kh0_);
    A.noalias() -= Ah * K;  // disjoint columns of A_
    a0_.noalias() += Ah * kh0_;
  }
  // (The soft contacts' w_soft ‖Jc v̇ + J̇c v‖² is already in Hv, gv: solve().)
  auto H = H_.topLeftCorner(n_, n_);
  auto HvA = HvA_.leftCols(n_);
  HvA.noalias() = Hv_ * A;
  // Symmetric: the lower triangle as dot products (as Hv in solve()), then mirrored, so H
  // is exactly symmetric.
  H.template triangularView<Eigen::Lower>() = A.transpose().lazyProduct(HvA);
  osc_detail::mirrorLowerTriangle(H);
  H.diagonal().segment(iu_, nu_).array() += 2.0 * settings_.wInput;
  H.diagonal().segment(il_, nlc).array() += 2.0 * settings_.wForce;
  tmp_ = gv_;
  tmp_.noalias() += Hv_ * a0_;
  g_.head(n_).noalias() = A.transpose() * tmp_;

  // Friction rows on w: C_λ T (T orthogonal, so w_force ‖λc‖² = w_force ‖w‖² above).
  auto Cl = C_.block(0, il_, nin_, nlc);
  CT_.topLeftCorner(nin_, nlc).noalias() = Cl * T;
  Cl = CT_.topLeftCorner(nin_, nlc);

  // Solve for z̃ = D⁻¹z with D ≈ diag(H)^−½ rounded to powers of two (so scaling and
  // unscaling are exact): M⁻¹ makes diag(H) span 6 … 2·10⁴ at the stand (light toe
  // links); the solver's Cholesky pivot test is relative to the largest diagonal entry.
  auto D = scale_.head(n_);
  for (int j = 0; j < n_; ++j) {
    D[j] = 1.0;
    const double hjj = H(j, j);
    if (!(std::isfinite(hjj) && hjj > 0.0)) continue;  // left to the solver's input checks
    int e = 0;
    static_cast<void>(std::frexp(hjj, &e));  // hjj = f·2^e, f ∈ [0.5, 1)
    D[j] = std::ldexp(1.0, -e / 2);
  }
  for (int j = 0; j < n_; ++j) {
    H.col(j) *= D[j];
    C_.col(j).head(nin_) *= D[j];
  }
  for (int i = 0; i < n_; ++i) H.row(i) *= D[i];
  g_.head(n_).array() *= D.array();
  xl_.segment(iu_, nu_).array() /= D.head(nu_).array();
  xu_.segment(iu_, nu_).array() /= D.head(nu_).array();
  return true;
}

// For two points a, b on one rigid body, the force pair (d, −d) along d = p_a − p_b is
// internal: it has no net wrench, so Jcᵀ maps it to zero. With R = [d t₁ t₂] orthonormal, the
// pair's block of T is [R R; R −R]/√2: the first three columns (in a's slot) move the
// resultant, the last three (in b's slot) the difference, of which the first is internal:
// its column of Jcᵀ T is at rounding level, as the QR basis' are, at a fraction of the QR's
// cost. Any orthonormal T gives the same QP solution; T only decides its rounding.
template <DynamicModel Model>
bool OperationalSpaceController<Model>::pairBasis(typename Model::Data& data, Eigen::MatrixXd& T) const {
  for (int i = 0; i < nc_; ++i) {
    const auto si = static_cast<std::size_t>(i);
    if (activeIndex_[si] >= 0 && (partner_[si] < 0 || activeIndex_[static_cast<std::size_t>(partner_[si])] < 0))
      return false;
  }
  T.setZero();
  const double s = std::sqrt(0.5);
  for (int i = 0; i < nc_; ++i) {
    const auto si = static_cast<std::size_t>(i);
    const int j = partner_[si];
    if (activeIndex_[si] < 0 || j < i) continue;
    const ContactPoint& a = contacts_[si];
    const ContactPoint& b = contacts_[static_cast<std::size_t>(j)];
    Eigen::Matrix3d R;
    R.col(0) = (model_.bodyRotation(data, a.body) * (a.offset - b.offset)).normalized();
    const Eigen::Vector3d e = std::abs(R(0, 0)) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    R.col(1) = (e - R.col(0).dot(e) * R.col(0)).normalized();
    R.col(2) = R.col(0).cross(R.col(1));
    R *= s;
    const int ra = 3 * activeIndex_[si], rb = 3 * activeIndex_[static_cast<std::size_t>(j)];
    T.block<3, 3>(ra, ra) = R;
    T.block<3, 3>(rb, ra) = R;
    T.block<3, 3>(ra, rb) = R;
    T.block<3, 3>(rb, rb) = -R;
  }
  return true;
}

template <DynamicModel Model>
void OperationalSpaceController<Model>::storeSolution() {
  const int nlc = 3 * nac_;
  uOut_ = xSol_.segment(iu_, nu_);
  loopForces_ = xSol_.segment(ih_, nl_);
  forces_.setZero();
  for (int i = 0; i < nc_; ++i) {
    const int s = activeIndex_[static_cast<std::size_t>(i)];
    if (s >= 0) forces_.col(i) = xSol_.segment<3>(il_ + 3 * s);
  }
  if (settings_.formulation == OscFormulation::Full) {
    vdot_ = xSol_.head(nv_);
    slack_.head(nlc) = xSol_.segment(ie_, nlc);
  } else {
    vdot_ = a0_;
    vdot_.noalias() += A_.leftCols(n_) * zw_.head(n_);
    slack_.head(nlc) = Jcdv_.head(nlc);
    slack_.head(nlc).noalias() += Jc_.topRows(nlc) * vdot_;
  }
  nacSol_ = nac_;
}

}  // namespace romrl::control
