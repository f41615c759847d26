#pragma once
// CassieModel: construction from the URDF (the Simbody system, the bodies, joint and motor
// parameters), Data, and what the model knows (sizes, names, indices, integrate).
// Part of cassie_model_impl.hpp.
#include "romrl/robot/cassie/system.hpp"

namespace romrl {

template <class V>
CassieModel<V>::Data::Data(std::unique_ptr<detail::CassieWorkspace> ws) : ws_(std::move(ws)) {}
template <class V>
CassieModel<V>::Data::Data(Data&&) noexcept = default;
template <class V>
typename CassieModel<V>::Data& CassieModel<V>::Data::operator=(Data&&) noexcept = default;
template <class V>
CassieModel<V>::Data::~Data() = default;

template <class V>
std::string CassieModel<V>::defaultUrdfPath() {
  if (const char* dir = std::getenv("ROMRL_DATA_DIR")) return std::string(dir) + "/cassie/cassie.urdf";
#ifdef ROMRL_DATA_DIR
  return std::string(ROMRL_DATA_DIR) + "/cassie/cassie.urdf";
#else
  return "data/cassie/cassie.urdf";
#endif
}

namespace detail {
// The index of a link or joint the Cassie model needs; throws UrdfError naming it if absent.
inline int requireInUrdf(const std::string& urdfPath, const char* kind, int idx, std::string_view name) {
  if (idx < 0) throw UrdfError(urdfPath, std::string(kind) + " [" + std::string(name) + "]", "missing (needed by the Cassie model)");
  return idx;
}
}  // namespace detail

// Simbody checks the system as it is built and throws its own exceptions; a description
// it refuses is a UrdfError like any other.
template <class V>
CassieModel<V>::CassieModel(const std::string& urdfPath, KinematicsSource kinematics) : kinematics_(kinematics) {
  try {
    auto sys = buildSystem(urdfPath);
    sys_ = sys;
    locateBodies(*sys, urdfPath);
    setJointParameters(*sys, urdfPath);
  } catch (const SimTK::Exception::Base& e) {
    throw UrdfError(urdfPath, "", std::string("Simbody rejects the model: ") + e.getMessage());
  }
}

// The Simbody system of the URDF (spring joints welded for the fixed-spring variant) and
// the per-body tables the model's own kinematics read: ancestors, axes, inertias, and the
// q/v names. Throws UrdfError when the file is not a Cassie of this variant.
template <class V>
std::shared_ptr<detail::CassieSystem> CassieModel<V>::buildSystem(const std::string& urdfPath) {
  auto sys = std::make_shared<detail::CassieSystem>();
  std::set<std::string> weld;
  if (!V::kSprings)
    for (auto j : cassie::kSpringJoints) weld.insert(std::string(j));
  sys->tree = detail::buildUrdfTree(urdfPath, weld, sys->matter);
  auto& tree = sys->tree;
  sys->system.realizeTopology();
  sys->defaultState = sys->system.getDefaultState();
  const auto& s = sys->defaultState;
  sys->nq = s.getNQ();
  sys->nv = s.getNU();
  sys->nb = static_cast<int>(tree.mobods.size());
  for (const auto& mb : tree.mobods)
    sys->mbxOffset.push_back(static_cast<int>(mb.getMobilizedBodyIndex()) - static_cast<int>(tree.mobods[0].getMobilizedBodyIndex()));
  if (sys->nq != kNq || sys->nv != kNv)
    throw UrdfError(urdfPath, "", std::string("not a Cassie: the ") + V::kName + " model needs nq=" +
                                      std::to_string(kNq) + ", nv=" + std::to_string(kNv) + " but the file gives nq=" +
                                      std::to_string(sys->nq) + ", nv=" + std::to_string(sys->nv));
  sys->qNames.assign(static_cast<std::size_t>(sys->nq), "");
  sys->vNames.assign(static_cast<std::size_t>(sys->nv), "");
  for (int b = 0; b < sys->nb; ++b) {
    const auto& mb = tree.mobods[static_cast<std::size_t>(b)];
    const int q0 = mb.getFirstQIndex(s), u0 = mb.getFirstUIndex(s);
    sys->uStart.push_back(u0);
    sys->uCount.push_back(mb.getNumU(s));
    std::vector<int> anc;
    for (int a = b; a >= 0; a = tree.parent[static_cast<std::size_t>(a)]) anc.push_back(a);
    sys->ancestors.push_back(anc);
    sys->axisB.push_back(detail::toEigen(tree.axis[static_cast<std::size_t>(b)]));
    sys->comB.push_back(detail::toEigen(tree.com[static_cast<std::size_t>(b)]));
    sys->inertiaB.push_back(tree.inertiaAboutCom[static_cast<std::size_t>(b)]);
    sys->massB.push_back(tree.mass[static_cast<std::size_t>(b)]);
    const SimTK::Transform& X_PF = mb.getDefaultInboardFrame();
    const SimTK::Transform X_MB = ~mb.getDefaultOutboardFrame();
    sys->R_PF.push_back(detail::toEigen(X_PF.R()));
    sys->p_PF.push_back(detail::toEigen(X_PF.p()));
    sys->R_MB.push_back(detail::toEigen(X_MB.R()));
    sys->p_MB.push_back(detail::toEigen(X_MB.p()));
    sys->qStart.push_back(q0);
    sys->totalMass += tree.mass[static_cast<std::size_t>(b)];
    if (tree.parent[static_cast<std::size_t>(b)] < 0) {
      if (mb.getNumQ(s) != 7) throw UrdfError(urdfPath, "", "the root must be floating");
      const char* qn[] = {"base_qw", "base_qx", "base_qy", "base_qz", "base_x", "base_y", "base_z"};
      const char* vn[] = {"base_wx", "base_wy", "base_wz", "base_vx", "base_vy", "base_vz"};
      for (int i = 0; i < 7; ++i) sys->qNames[static_cast<std::size_t>(q0 + i)] = qn[i];
      for (int i = 0; i < 6; ++i) sys->vNames[static_cast<std::size_t>(u0 + i)] = vn[i];
    } else {
      auto& j = tree.joints[static_cast<std::size_t>(tree.joint[static_cast<std::size_t>(b)])];
      j.q = q0;
      j.u = u0;
      sys->qNames[static_cast<std::size_t>(q0)] = j.name;
      sys->vNames[static_cast<std::size_t>(u0)] = j.name;
    }
  }
  for (const auto& l : tree.links) {
    sys->linkMobod.push_back(l.mobod);
    sys->linkR.push_back(detail::toEigen(l.X_BL.R()));
    sys->linkP.push_back(detail::toEigen(l.X_BL.p()));
  }
  return sys;
}

// The bodies the controller and the loop closures need: pelvis, toes, the achilles rods.
template <class V>
void CassieModel<V>::locateBodies(detail::CassieSystem& sys, const std::string& urdfPath) {
  auto need = [&](const char* kind, int idx, std::string_view name) {
    return detail::requireInUrdf(urdfPath, kind, idx, name);
  };
  pelvis_ = need("link", bodyIndex("pelvis"), "pelvis");
  toe_[0] = need("link", bodyIndex("toe_left"), "toe_left");
  toe_[1] = need("link", bodyIndex("toe_right"), "toe_right");
  const char* thigh[] = {"thigh_left", "thigh_right"};
  const char* heel[] = {"heel_spring_left", "heel_spring_right"};
  for (int k = 0; k < 2; ++k) {
    sys.rods[k].thighLink = need("link", bodyIndex(thigh[k]), thigh[k]);
    sys.rods[k].heelLink = need("link", bodyIndex(heel[k]), heel[k]);
    const auto& pt = k == 0 ? cassie::kRodOnThighLeft : cassie::kRodOnThighRight;
    sys.rods[k].pThigh = {pt[0], pt[1], pt[2]};
    sys.rods[k].pHeel = {cassie::kRodOnHeelSpring[0], cassie::kRodOnHeelSpring[1], cassie::kRodOnHeelSpring[2]};
    rods_[k] = {sys.rods[k].thighLink, sys.rods[k].pThigh, sys.rods[k].heelLink, sys.rods[k].pHeel,
                cassie::kAchillesLength};
  }
}

// Joint limits and damping from the URDF; motors (reflected inertia, torque limits,
// gears) and spring stiffnesses from cassie_constants.hpp.
template <class V>
void CassieModel<V>::setJointParameters(detail::CassieSystem& sys, const std::string& urdfPath) {
  auto need = [&](const char* kind, int idx, std::string_view name) {
    return detail::requireInUrdf(urdfPath, kind, idx, name);
  };
  const auto& tree = sys.tree;
  const double inf = std::numeric_limits<double>::infinity();
  armature_ = Eigen::VectorXd::Zero(kNv);
  stiffness_ = Eigen::VectorXd::Zero(kNv);
  damping_ = Eigen::VectorXd::Zero(kNv);
  lower_ = Eigen::VectorXd::Constant(kNv, -inf);
  upper_ = Eigen::VectorXd::Constant(kNv, inf);
  torqueLimit_.resize(kNu);
  gear_.resize(kNu);
  for (const auto& j : tree.joints) {
    damping_[j.u] = j.damping;
    if (j.hasLimits) {
      lower_[j.u] = j.lower;
      upper_[j.u] = j.upper;
    }
  }
  for (int i = 0; i < kNu; ++i) {
    const auto& m = cassie::kMotors[static_cast<std::size_t>(i)];
    const int ji = need("joint", tree.jointIndex(std::string(m.joint)), m.joint);
    const int u = tree.joints[static_cast<std::size_t>(ji)].u;
    actuatorV_.push_back(u);
    sys.actNames.emplace_back(m.joint);
    armature_[u] = m.reflectedInertia;
    torqueLimit_[i] = m.torqueLimit;
    gear_[i] = m.gear;
  }
  if constexpr (V::kSprings) {
    for (auto name : cassie::kSpringJoints) {
      const int ji = need("joint", tree.jointIndex(std::string(name)), name);
      const int u = tree.joints[static_cast<std::size_t>(ji)].u;
      const double k = name.starts_with("knee") ? cassie::kKneeSpringStiffness : cassie::kHeelSpringStiffness;
      stiffness_[u] = k;
      sys.springV.push_back(u);
      sys.springK.push_back(k);
    }
  }
}

template <class V>
typename CassieModel<V>::Data CassieModel<V>::makeData() const {
  auto ws = std::make_unique<detail::CassieWorkspace>();
  const auto& s = *sys_;
  ws->state = s.defaultState;
  s.system.realize(ws->state, SimTK::Stage::Velocity);
  const auto nb = static_cast<std::size_t>(s.nb);
  ws->q = Eigen::VectorXd::Zero(kNq);
  ws->q[0] = 1.0;
  ws->v = Eigen::VectorXd::Zero(kNv);
  ws->R.assign(nb, Eigen::Matrix3d::Identity());
  ws->p.assign(nb, Eigen::Vector3d::Zero());
  ws->w = ws->vo = ws->c = ws->aBias = ws->alphaBias = ws->subMc = ws->p;
  ws->subMass.assign(nb, 0.0);
  ws->Ic.assign(nb, detail::Matrix6d::Zero());
  ws->wrench.assign(nb, Eigen::Matrix<double, 6, 1>::Zero());
  ws->S = Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, kNv);
  ws->M = Eigen::MatrixXd::Zero(kNv, kNv);
  ws->comJ = Eigen::MatrixXd::Zero(3, kNv);
  ws->loopJ = Eigen::MatrixXd::Zero(2, kNv);
  ws->h = Eigen::VectorXd::Zero(kNv);
  ws->g = Eigen::VectorXd::Zero(kNv);
  ws->passive = Eigen::VectorXd::Zero(kNv);
  ws->simApplied.resize(kNv);
  ws->simApplied = 0;
  ws->simZeroUdot.resize(kNv);
  ws->simZeroUdot = 0;
  ws->simResidual.resize(kNv);
  ws->simBodyForces.resize(s.matter.getNumBodies());
  ws->simBodyForces = SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0));
  ws->simM.resize(kNv, kNv);
  {
    // Are the per-body cache entries one array each (see CassieWorkspace)?
    const auto& st = ws->state;
    const auto& mobods = s.tree.mobods;
    const SimTK::Transform* X0 = &mobods[0].getBodyTransform(st);
    const SimTK::SpatialVec* V0 = &mobods[0].getBodyVelocity(st);
    const SimTK::SpatialVec* A0 = &s.matter.getTotalCoriolisAcceleration(st, mobods[0].getMobilizedBodyIndex());
    bool ok = true;
    for (std::size_t b = 0; b < nb; ++b) {
      const int k = s.mbxOffset[b];
      ok = ok && &mobods[b].getBodyTransform(st) == X0 + k && &mobods[b].getBodyVelocity(st) == V0 + k &&
           &s.matter.getTotalCoriolisAcceleration(st, mobods[b].getMobilizedBodyIndex()) == A0 + k;
    }
    ws->contiguousCaches = ok;
  }
  Data d(std::move(ws));
  Eigen::VectorXd q0 = neutralConfiguration();
  setState(d, q0, Eigen::VectorXd::Zero(kNv));
  return d;
}

template <class V>
int CassieModel<V>::nBodies() const {
  return static_cast<int>(sys_->tree.links.size());
}
template <class V>
int CassieModel<V>::bodyIndex(std::string_view link) const {
  const auto& L = sys_->tree.links;
  for (std::size_t i = 0; i < L.size(); ++i)
    if (L[i].name == link) return static_cast<int>(i);
  return -1;
}
template <class V>
const std::string& CassieModel<V>::bodyName(int body) const {
  return sys_->tree.links.at(static_cast<std::size_t>(body)).name;
}
template <class V>
int CassieModel<V>::positionIndex(std::string_view name) const {
  for (std::size_t i = 0; i < sys_->qNames.size(); ++i)
    if (sys_->qNames[i] == name) return static_cast<int>(i);
  return -1;
}
template <class V>
int CassieModel<V>::velocityIndex(std::string_view name) const {
  for (std::size_t i = 0; i < sys_->vNames.size(); ++i)
    if (sys_->vNames[i] == name) return static_cast<int>(i);
  return -1;
}
template <class V>
int CassieModel<V>::actuatorIndex(std::string_view name) const {
  for (std::size_t i = 0; i < sys_->actNames.size(); ++i)
    if (sys_->actNames[i] == name) return static_cast<int>(i);
  return -1;
}
template <class V>
const std::string& CassieModel<V>::positionName(int i) const {
  return sys_->qNames.at(static_cast<std::size_t>(i));
}
template <class V>
const std::string& CassieModel<V>::velocityName(int i) const {
  return sys_->vNames.at(static_cast<std::size_t>(i));
}
template <class V>
const std::string& CassieModel<V>::actuatorName(int i) const {
  return sys_->actNames.at(static_cast<std::size_t>(i));
}
template <class V>
int CassieModel<V>::actuatorVelocityIndex(int actuator) const {
  return actuatorV_.at(static_cast<std::size_t>(actuator));
}
template <class V>
double CassieModel<V>::totalMass() const {
  return sys_->totalMass;
}
template <class V>
void CassieModel<V>::actuationMatrix(Eigen::Ref<Eigen::MatrixXd> B) const {
  ROMRL_ASSERT(B.rows() == kNv && B.cols() == kNu, "CassieModel: B must be nv × nu");

  B.setZero();
  for (int i = 0; i < kNu; ++i) B(actuatorV_[static_cast<std::size_t>(i)], i) = 1.0;
}
template <class V>
Eigen::VectorXd CassieModel<V>::neutralConfiguration() const {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(kNq);
  q[0] = 1.0;
  return q;
}
template <class V>
void CassieModel<V>::integrate(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v,
                               double dt, Eigen::Ref<Eigen::VectorXd> qOut) const {
  ROMRL_ASSERT(q.size() == kNq && v.size() == kNv && qOut.size() == kNq, "CassieModel::integrate: q, qOut need nq entries, v nv");

  // Joints: q̇ = v. Base (q 0..6 = quaternion, position; v 0..5 = ω, ṗ in the world).
  const Eigen::Vector3d w = v.template segment<3>(0) * dt;
  const double angle = w.norm();
  Eigen::Quaterniond dq = angle > 1e-14 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, w / angle))
                                        : Eigen::Quaterniond(1.0, 0.5 * w.x(), 0.5 * w.y(), 0.5 * w.z());
  const Eigen::Quaterniond q0(q[0], q[1], q[2], q[3]);
  Eigen::Quaterniond q1 = dq * q0;
  q1.normalize();
  for (int i = 7; i < kNq; ++i) qOut[i] = q[i] + dt * v[i - 1];
  qOut[0] = q1.w();
  qOut[1] = q1.x();
  qOut[2] = q1.y();
  qOut[3] = q1.z();
  qOut.template segment<3>(4) = q.template segment<3>(4) + dt * v.template segment<3>(3);
}

}  // namespace romrl
