#pragma once
// Definitions of CassieModel (Simbody). Included by <romrl/sim.hpp>.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <set>

#include "romrl/robot/cassie_model.hpp"
#include "romrl/robot/detail/urdf_simbody.hpp"

namespace romrl {
namespace detail {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

inline Eigen::Matrix3d skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d S;
  S << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return S;
}
inline Eigen::Vector3d toEigen(const SimTK::Vec3& v) { return {v[0], v[1], v[2]}; }
inline SimTK::Vec3 toSimTK(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
// SimTK::Mat33 (and Rotation) store their 9 elements column-major, as Eigen does.
static_assert(sizeof(SimTK::Rotation) == 9 * sizeof(double), "SimTK::Rotation layout");
inline Eigen::Matrix3d toEigen(const SimTK::Rotation& m) {
  return Eigen::Map<const Eigen::Matrix3d>(reinterpret_cast<const double*>(&m));
}

struct CassieSystem {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  UrdfTree tree;
  SimTK::State defaultState;
  int nq = 0, nv = 0, nb = 0;
  std::vector<int> uStart, uCount;           // per mobod
  std::vector<int> mbxOffset;                // per mobod: MobilizedBodyIndex − that of mobods[0]
  std::vector<std::vector<int>> ancestors;   // per mobod: itself, parent, ..., root
  std::vector<Eigen::Vector3d> axisB, comB;  // per mobod, body frame
  // Per mobod, for the recursive kinematics: Simbody's joint frames, X_PF (inboard, in the
  // parent body; Ground for the root) and X_MB = X_BM⁻¹ (outboard), and the first q index.
  // A pin turns F into M about their common z axis; the root's X_FM is its quaternion and
  // position.
  std::vector<Eigen::Matrix3d> R_PF, R_MB;
  std::vector<Eigen::Vector3d> p_PF, p_MB;
  std::vector<int> qStart;
  std::vector<Eigen::Matrix3d> inertiaB;     // about the CoM, body frame
  std::vector<double> massB;
  std::vector<int> linkMobod;                // per link
  std::vector<Eigen::Matrix3d> linkR;        // R_BL per link
  std::vector<Eigen::Vector3d> linkP;        // p_BL per link
  std::vector<std::string> qNames, vNames, actNames;
  std::vector<int> springV;                  // v indices of the spring joints
  std::vector<double> springK;
  double totalMass = 0;
  struct Rod {
    int thighLink, heelLink;
    Eigen::Vector3d pThigh, pHeel;  // in the link frames
  } rods[2];
};

struct CassieWorkspace {
  SimTK::State state;
  Eigen::VectorXd q, v;
  std::vector<Eigen::Matrix3d> R;       // R_WB per mobod
  std::vector<Eigen::Vector3d> p, w, vo, c;  // origin, angular vel, origin vel, CoM (world)
  std::vector<Eigen::Vector3d> aBias, alphaBias;  // Coriolis acceleration of the origin
  std::vector<double> subMass;
  std::vector<Eigen::Vector3d> subMc;
  std::vector<Matrix6d> Ic;
  std::vector<Eigen::Matrix<double, 6, 1>> wrench;
  Eigen::Matrix<double, 6, Eigen::Dynamic> S;  // world motion subspace about the origin
  Eigen::Vector3d com{0, 0, 0}, comVel{0, 0, 0};
  Eigen::MatrixXd M, comJ, loopJ;
  Eigen::VectorXd h, g, passive;
  Eigen::Vector3d comJdv{0, 0, 0};
  Eigen::Vector2d loopJdv{0, 0}, loopErr{0, 0};
  bool haveM = false, haveH = false, haveG = false, haveComJ = false, haveComJdv = false, haveLoop = false,
       haveLoopJdv = false;
  // setStateLazy(): the velocity level (Simbody's velocity stage and w, vo, the Coriolis
  // terms, comVel) is computed on the first query that reads it.
  bool velocityPending = false;
  // Simbody keeps X_GB, V_GB and the total Coriolis accelerations in arrays indexed by
  // MobilizedBodyIndex; when they are contiguous (checked once in makeData) one accessor
  // call per array replaces one per body (each a cache lookup with a dynamic_cast). The
  // numbers read are the same either way.
  bool contiguousCaches = false;
  SimTK::Vector simApplied, simZeroUdot, simResidual;
  SimTK::Vector_<SimTK::SpatialVec> simBodyForces;
  SimTK::Matrix simM;
};

}  // namespace detail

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

template <class V>
void CassieModel<V>::setState(Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                              const Eigen::Ref<const Eigen::VectorXd>& v) const {
  auto& ws = *data.ws_;
  storeState(ws, q, v);
  if (kinematics_ == KinematicsSource::Simbody)
    sys_->system.realize(ws.state, SimTK::Stage::Velocity);  // both stages in one call
  computePositions(ws);
  computeVelocities(ws);
  ws.velocityPending = false;
}

template <class V>
void CassieModel<V>::setStateLazy(Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                                  const Eigen::Ref<const Eigen::VectorXd>& v) const {
  auto& ws = *data.ws_;
  storeState(ws, q, v);
  if (kinematics_ == KinematicsSource::Simbody) sys_->system.realize(ws.state, SimTK::Stage::Position);
  computePositions(ws);
  ws.velocityPending = true;
}

template <class V>
void CassieModel<V>::completeVelocity(detail::CassieWorkspace& ws) const {
  if (!ws.velocityPending) return;
  if (kinematics_ == KinematicsSource::Simbody) sys_->system.realize(ws.state, SimTK::Stage::Velocity);
  computeVelocities(ws);
  ws.velocityPending = false;
}

template <class V>
void CassieModel<V>::computePositions(detail::CassieWorkspace& ws) const {
  if (kinematics_ == KinematicsSource::Simbody)
    posesFromSimbody(ws, ws.contiguousCaches);
  else
    posesRecursive(ws);
  finishPositions(ws);
}

template <class V>
void CassieModel<V>::computeVelocities(detail::CassieWorkspace& ws) const {
  if (kinematics_ == KinematicsSource::Simbody)
    velocitiesFromSimbody(ws, ws.contiguousCaches);
  else
    velocitiesRecursive(ws);
  finishVelocities(ws);
}

template <class V>
void CassieModel<V>::setStateReference(Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                                       const Eigen::Ref<const Eigen::VectorXd>& v) const {
  auto& ws = *data.ws_;
  storeState(ws, q, v);
  sys_->system.realize(ws.state, SimTK::Stage::Velocity);
  posesFromSimbody(ws, false);
  finishPositions(ws);
  velocitiesFromSimbody(ws, false);
  finishVelocities(ws);
  ws.velocityPending = false;
}

template <class V>
void CassieModel<V>::storeState(detail::CassieWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q,
                                const Eigen::Ref<const Eigen::VectorXd>& v) const {
  ROMRL_ASSERT(q.size() == kNq && v.size() == kNv, "CassieModel: setState needs q with nq entries and v with nv");
  ws.q = q;
  ws.v = v;
  // Simbody's state too (its reference paths realize from it on demand).
  SimTK::Vector& sq = ws.state.updQ();
  for (int i = 0; i < kNq; ++i) sq[i] = q[i];
  SimTK::Vector& su = ws.state.updU();
  for (int i = 0; i < kNv; ++i) su[i] = v[i];
  ws.haveM = ws.haveH = ws.haveG = ws.haveComJ = ws.haveComJdv = ws.haveLoop = ws.haveLoopJdv = false;
}

template <class V>
void CassieModel<V>::posesFromSimbody(detail::CassieWorkspace& ws, bool arrays) const {
  const auto& s = *sys_;
  const auto nb = static_cast<std::size_t>(s.nb);
  const SimTK::Transform* X0 = arrays ? &s.tree.mobods[0].getBodyTransform(ws.state) : nullptr;
  for (std::size_t b = 0; b < nb; ++b) {
    const SimTK::Transform& X = X0 ? X0[s.mbxOffset[b]] : s.tree.mobods[b].getBodyTransform(ws.state);
    ws.R[b] = detail::toEigen(X.R());
    ws.p[b] = detail::toEigen(X.p());
  }
}

// X_GB = X_GP · X_PF · X_FM(q) · X_MB, parents first (mobods are in topological order).
template <class V>
void CassieModel<V>::posesRecursive(detail::CassieWorkspace& ws) const {
  const auto& s = *sys_;
  const auto nb = static_cast<std::size_t>(s.nb);
  for (std::size_t b = 0; b < nb; ++b) {
    const int par = s.tree.parent[b];
    const int q0 = s.qStart[b];
    Eigen::Matrix3d R_FM;
    Eigen::Vector3d p_FM = Eigen::Vector3d::Zero();
    if (par < 0) {
      // Free root: quaternion (normalized, as Simbody does) and position in F.
      R_FM = Eigen::Quaterniond(ws.q[q0], ws.q[q0 + 1], ws.q[q0 + 2], ws.q[q0 + 3]).normalized().toRotationMatrix();
      p_FM = ws.q.template segment<3>(q0 + 4);
    } else {
      const double c = std::cos(ws.q[q0]), sn = std::sin(ws.q[q0]);
      R_FM << c, -sn, 0, sn, c, 0, 0, 0, 1;
    }
    const Eigen::Matrix3d R_PM = s.R_PF[b] * R_FM;
    const Eigen::Matrix3d R_PB = R_PM * s.R_MB[b];
    const Eigen::Vector3d p_PB = s.p_PF[b] + s.R_PF[b] * p_FM + R_PM * s.p_MB[b];
    if (par < 0) {
      ws.R[b] = R_PB;
      ws.p[b] = p_PB;
    } else {
      const auto pb = static_cast<std::size_t>(par);
      ws.R[b].noalias() = ws.R[pb] * R_PB;
      ws.p[b] = ws.p[pb];
      ws.p[b].noalias() += ws.R[pb] * p_PB;
    }
  }
}

template <class V>
void CassieModel<V>::finishPositions(detail::CassieWorkspace& ws) const {
  const auto& s = *sys_;
  const auto nb = static_cast<std::size_t>(s.nb);
  for (std::size_t b = 0; b < nb; ++b) {
    ws.c[b] = ws.p[b] + ws.R[b] * s.comB[b];
    // Motion subspace in world coordinates about the world origin: twist (ω, v_O).
    const int u0 = s.uStart[b];
    if (s.tree.parent[b] < 0) {
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d e = Eigen::Vector3d::Unit(k);
        ws.S.col(u0 + k) << e, ws.p[b].cross(e);
        ws.S.col(u0 + 3 + k) << Eigen::Vector3d::Zero(), e;
      }
    } else {
      const Eigen::Vector3d a = ws.R[b] * s.axisB[b];
      ws.S.col(u0) << a, ws.p[b].cross(a);
    }
    ws.subMass[b] = s.massB[b];
    ws.subMc[b] = s.massB[b] * ws.c[b];
  }
  for (std::size_t b = nb; b-- > 1;) {
    const auto par = static_cast<std::size_t>(s.tree.parent[b]);
    ws.subMass[par] += ws.subMass[b];
    ws.subMc[par] += ws.subMc[b];
  }
  ws.com = ws.subMc[0] / ws.subMass[0];
}

template <class V>
void CassieModel<V>::velocitiesFromSimbody(detail::CassieWorkspace& ws, bool arrays) const {
  const auto& s = *sys_;
  const auto nb = static_cast<std::size_t>(s.nb);
  const SimTK::SpatialVec* V0 = nullptr;
  const SimTK::SpatialVec* A0 = nullptr;
  if (arrays) {
    V0 = &s.tree.mobods[0].getBodyVelocity(ws.state);
    A0 = &s.matter.getTotalCoriolisAcceleration(ws.state, s.tree.mobods[0].getMobilizedBodyIndex());
  }
  for (std::size_t b = 0; b < nb; ++b) {
    const auto& mb = s.tree.mobods[b];
    const int k = s.mbxOffset[b];
    const SimTK::SpatialVec& Vb = V0 ? V0[k] : mb.getBodyVelocity(ws.state);
    const SimTK::SpatialVec& Ab = A0 ? A0[k] : s.matter.getTotalCoriolisAcceleration(ws.state, mb.getMobilizedBodyIndex());
    ws.w[b] = detail::toEigen(Vb[0]);
    ws.vo[b] = detail::toEigen(Vb[1]);
    ws.alphaBias[b] = detail::toEigen(Ab[0]);
    ws.aBias[b] = detail::toEigen(Ab[1]);
  }
}

// Body angular velocity ω, origin velocity v and their values at v̇ = 0 of the
// accelerations (the Coriolis terms), parents first. A joint moves B about the origin of M,
// a point fixed in the parent: v_M = v_P + ω_P × (p_M − p_P), v_B = v_M + ω_B × (p_B − p_M),
// and the same two rigid-body transports for the accelerations with ω̇_B = ω̇_P + ω_P × a u
// (a pin's axis a turns with the parent).
template <class V>
void CassieModel<V>::velocitiesRecursive(detail::CassieWorkspace& ws) const {
  const auto& s = *sys_;
  const auto nb = static_cast<std::size_t>(s.nb);
  for (std::size_t b = 0; b < nb; ++b) {
    const int par = s.tree.parent[b];
    const int u0 = s.uStart[b];
    if (par < 0) {
      // Free root: u = [ω; v_M] in F (F fixed in Ground); v̇_M and ω̇ are u̇ exactly.
      const Eigen::Vector3d pM = s.p_PF[b] + s.R_PF[b] * ws.q.template segment<3>(s.qStart[b] + 4);
      const Eigen::Vector3d d2 = ws.p[b] - pM;
      ws.w[b] = s.R_PF[b] * ws.v.template segment<3>(u0);
      ws.vo[b] = s.R_PF[b] * ws.v.template segment<3>(u0 + 3) + ws.w[b].cross(d2);
      ws.alphaBias[b].setZero();
      ws.aBias[b] = ws.w[b].cross(ws.w[b].cross(d2));
      continue;
    }
    const auto pb = static_cast<std::size_t>(par);
    const Eigen::Vector3d& wP = ws.w[pb];
    const Eigen::Vector3d pM = ws.p[pb] + ws.R[pb] * s.p_PF[b];
    const Eigen::Vector3d d1 = pM - ws.p[pb], d2 = ws.p[b] - pM;
    const Eigen::Vector3d axisRate = (ws.R[pb] * s.R_PF[b].col(2)) * ws.v[u0];
    ws.w[b] = wP + axisRate;
    ws.vo[b] = ws.vo[pb] + wP.cross(d1) + ws.w[b].cross(d2);
    ws.alphaBias[b] = ws.alphaBias[pb] + wP.cross(axisRate);
    const Eigen::Vector3d aM = ws.aBias[pb] + ws.alphaBias[pb].cross(d1) + wP.cross(wP.cross(d1));
    ws.aBias[b] = aM + ws.alphaBias[b].cross(d2) + ws.w[b].cross(ws.w[b].cross(d2));
  }
}

template <class V>
void CassieModel<V>::finishVelocities(detail::CassieWorkspace& ws) const {
  const auto& s = *sys_;
  const auto nb = static_cast<std::size_t>(s.nb);
  Eigen::Vector3d mv = Eigen::Vector3d::Zero();
  for (std::size_t b = 0; b < nb; ++b) mv += s.massB[b] * (ws.vo[b] + ws.w[b].cross(ws.c[b] - ws.p[b]));
  ws.comVel = mv / s.totalMass;
}

template <class V>
const Eigen::VectorXd& CassieModel<V>::q(const Data& data) const {
  return data.ws_->q;
}
template <class V>
const Eigen::VectorXd& CassieModel<V>::v(const Data& data) const {
  return data.ws_->v;
}

template <class V>
Eigen::Vector3d CassieModel<V>::comPosition(Data& data) const {
  return data.ws_->com;
}
template <class V>
Eigen::Vector3d CassieModel<V>::comVelocity(Data& data) const {
  completeVelocity(*data.ws_);
  return data.ws_->comVel;
}
template <class V>
void CassieModel<V>::comJacobian(Data& data, Eigen::Ref<Eigen::MatrixXd> J) const {
  ROMRL_ASSERT(J.rows() == 3 && J.cols() == kNv, "CassieModel: J must be 3 × nv");

  auto& ws = *data.ws_;
  const auto& s = *sys_;
  if (!ws.haveComJ) {
    // Column of speed k of body b's mobilizer: (m_subtree / M)·(v_O + a × c_subtree).
    for (std::size_t b = 0; b < static_cast<std::size_t>(s.nb); ++b) {
      const Eigen::Vector3d csub = ws.subMc[b] / ws.subMass[b];
      const double f = ws.subMass[b] / s.totalMass;
      for (int k = s.uStart[b]; k < s.uStart[b] + s.uCount[b]; ++k)
        ws.comJ.col(k) = f * (ws.S.col(k).template tail<3>() + ws.S.col(k).template head<3>().cross(csub));
    }
    ws.haveComJ = true;
  }
  J = ws.comJ;
}
template <class V>
Eigen::Vector3d CassieModel<V>::comJdotV(Data& data) const {
  auto& ws = *data.ws_;
  const auto& s = *sys_;
  if (!ws.haveComJdv) {
    completeVelocity(ws);
    Eigen::Vector3d a = Eigen::Vector3d::Zero();
    for (std::size_t b = 0; b < static_cast<std::size_t>(s.nb); ++b) {
      const Eigen::Vector3d r = ws.c[b] - ws.p[b];
      a += s.massB[b] * (ws.aBias[b] + ws.alphaBias[b].cross(r) + ws.w[b].cross(ws.w[b].cross(r)));
    }
    ws.comJdv = a / s.totalMass;
    ws.haveComJdv = true;
  }
  return ws.comJdv;
}

template <class V>
Eigen::Vector3d CassieModel<V>::pointPosition(Data& data, int body, const Eigen::Vector3d& p) const {
  ROMRL_ASSERT(body >= 0 && body < nBodies(), "CassieModel: body index out of range");

  const auto& ws = *data.ws_;
  const auto& s = *sys_;
  const auto i = static_cast<std::size_t>(body);
  const auto b = static_cast<std::size_t>(s.linkMobod[i]);
  return ws.p[b] + ws.R[b] * (s.linkP[i] + s.linkR[i] * p);
}
template <class V>
Eigen::Vector3d CassieModel<V>::pointVelocity(Data& data, int body, const Eigen::Vector3d& p) const {
  ROMRL_ASSERT(body >= 0 && body < nBodies(), "CassieModel: body index out of range");

  completeVelocity(*data.ws_);
  const auto& ws = *data.ws_;
  const auto b = static_cast<std::size_t>(sys_->linkMobod[static_cast<std::size_t>(body)]);
  return ws.vo[b] + ws.w[b].cross(pointPosition(data, body, p) - ws.p[b]);
}
template <class V>
void CassieModel<V>::pointJacobian(Data& data, int body, const Eigen::Vector3d& p,
                                   Eigen::Ref<Eigen::MatrixXd> J) const {
  ROMRL_ASSERT(body >= 0 && body < nBodies(), "CassieModel: body index out of range");
  ROMRL_ASSERT(J.rows() == 3 && J.cols() == kNv, "CassieModel: J must be 3 × nv");

  const auto& ws = *data.ws_;
  const auto& s = *sys_;
  const Eigen::Vector3d pw = pointPosition(data, body, p);
  J.setZero();
  for (int a : s.ancestors[static_cast<std::size_t>(s.linkMobod[static_cast<std::size_t>(body)])]) {
    const auto ua = static_cast<std::size_t>(a);
    for (int k = s.uStart[ua]; k < s.uStart[ua] + s.uCount[ua]; ++k)
      J.col(k) = ws.S.col(k).template tail<3>() + ws.S.col(k).template head<3>().cross(pw);
  }
}
template <class V>
Eigen::Vector3d CassieModel<V>::pointJdotV(Data& data, int body, const Eigen::Vector3d& p) const {
  ROMRL_ASSERT(body >= 0 && body < nBodies(), "CassieModel: body index out of range");

  completeVelocity(*data.ws_);
  const auto& ws = *data.ws_;
  const auto b = static_cast<std::size_t>(sys_->linkMobod[static_cast<std::size_t>(body)]);
  const Eigen::Vector3d r = pointPosition(data, body, p) - ws.p[b];
  return ws.aBias[b] + ws.alphaBias[b].cross(r) + ws.w[b].cross(ws.w[b].cross(r));
}
template <class V>
Eigen::Matrix3d CassieModel<V>::bodyRotation(Data& data, int body) const {
  ROMRL_ASSERT(body >= 0 && body < nBodies(), "CassieModel: body index out of range");

  const auto i = static_cast<std::size_t>(body);
  return data.ws_->R[static_cast<std::size_t>(sys_->linkMobod[i])] * sys_->linkR[i];
}
template <class V>
Eigen::Vector3d CassieModel<V>::bodyAngularVelocity(Data& data, int body) const {
  ROMRL_ASSERT(body >= 0 && body < nBodies(), "CassieModel: body index out of range");

  completeVelocity(*data.ws_);
  return data.ws_->w[static_cast<std::size_t>(sys_->linkMobod[static_cast<std::size_t>(body)])];
}
template <class V>
void CassieModel<V>::bodyAngularJacobian(Data& data, int body, Eigen::Ref<Eigen::MatrixXd> J) const {
  ROMRL_ASSERT(body >= 0 && body < nBodies(), "CassieModel: body index out of range");
  ROMRL_ASSERT(J.rows() == 3 && J.cols() == kNv, "CassieModel: J must be 3 × nv");

  const auto& ws = *data.ws_;
  const auto& s = *sys_;
  J.setZero();
  for (int a : s.ancestors[static_cast<std::size_t>(s.linkMobod[static_cast<std::size_t>(body)])]) {
    const auto ua = static_cast<std::size_t>(a);
    for (int k = s.uStart[ua]; k < s.uStart[ua] + s.uCount[ua]; ++k) J.col(k) = ws.S.col(k).template head<3>();
  }
}
template <class V>
Eigen::Vector3d CassieModel<V>::bodyAngularJdotV(Data& data, int body) const {
  ROMRL_ASSERT(body >= 0 && body < nBodies(), "CassieModel: body index out of range");

  completeVelocity(*data.ws_);
  return data.ws_->alphaBias[static_cast<std::size_t>(sys_->linkMobod[static_cast<std::size_t>(body)])];
}
template <class V>
void CassieModel<V>::frameJacobian(Data& data, int body, const Eigen::Vector3d& p, Eigen::Ref<Eigen::MatrixXd> J) const {
  ROMRL_ASSERT(J.rows() == 6 && J.cols() == kNv, "CassieModel: J must be 6 × nv");

  bodyAngularJacobian(data, body, J.topRows(3));
  pointJacobian(data, body, p, J.bottomRows(3));
}
template <class V>
Eigen::Matrix<double, 6, 1> CassieModel<V>::frameJdotV(Data& data, int body, const Eigen::Vector3d& p) const {
  Eigen::Matrix<double, 6, 1> r;
  r << bodyAngularJdotV(data, body), pointJdotV(data, body, p);
  return r;
}

template <class V>
const Eigen::MatrixXd& CassieModel<V>::massMatrix(Data& data) const {
  auto& ws = *data.ws_;
  const auto& s = *sys_;
  if (ws.haveM) return ws.M;
  // Composite-rigid-body algorithm on the world-frame motion subspaces: spatial
  // inertias about the world origin, accumulated from the leaves to the root.
  const auto nb = static_cast<std::size_t>(s.nb);
  for (std::size_t b = 0; b < nb; ++b) {
    const double m = s.massB[b];
    const Eigen::Matrix3d C = detail::skew(ws.c[b]);
    auto& I = ws.Ic[b];
    I.template topLeftCorner<3, 3>() = ws.R[b] * s.inertiaB[b] * ws.R[b].transpose() - m * C * C;
    I.template topRightCorner<3, 3>() = m * C;
    I.template bottomLeftCorner<3, 3>() = -m * C;
    I.template bottomRightCorner<3, 3>() = m * Eigen::Matrix3d::Identity();
  }
  for (std::size_t b = nb; b-- > 1;) ws.Ic[static_cast<std::size_t>(s.tree.parent[b])] += ws.Ic[b];
  for (std::size_t b = 0; b < nb; ++b) {
    const int u0 = s.uStart[b], nu = s.uCount[b];
    for (int k = u0; k < u0 + nu; ++k) {
      const Eigen::Matrix<double, 6, 1> F = ws.Ic[b] * ws.S.col(k);
      for (int a : s.ancestors[b]) {
        const auto ua = static_cast<std::size_t>(a);
        for (int j = s.uStart[ua]; j < s.uStart[ua] + s.uCount[ua]; ++j) {
          if (a == static_cast<int>(b) && j > k) continue;
          const double mjk = ws.S.col(j).dot(F);
          ws.M(j, k) = mjk;
          ws.M(k, j) = mjk;
        }
      }
    }
  }
  ws.M.diagonal() += armature_;
  ws.haveM = true;
  return ws.M;
}
template <class V>
void CassieModel<V>::massMatrix(Data& data, Eigen::Ref<Eigen::MatrixXd> M) const {
  ROMRL_ASSERT(M.rows() == kNv && M.cols() == kNv, "CassieModel: M must be nv × nv");

  M = massMatrix(data);
}
template <class V>
void CassieModel<V>::simbodyMassMatrix(Data& data, Eigen::Ref<Eigen::MatrixXd> M) const {
  auto& ws = *data.ws_;
  sys_->system.realize(ws.state, SimTK::Stage::Position);  // a no-op after Simbody's kinematics
  sys_->matter.calcM(ws.state, ws.simM);
  for (int i = 0; i < kNv; ++i)
    for (int j = 0; j < kNv; ++j) M(i, j) = ws.simM(i, j);
}
template <class V>
void CassieModel<V>::gravityForces(Data& data, Eigen::Ref<Eigen::VectorXd> g) const {
  ROMRL_ASSERT(g.size() == kNv, "CassieModel: g needs nv entries");

  auto& ws = *data.ws_;
  if (!ws.haveG) {
    // h's gravity part: −J_comᵀ·(m_total·g_vec) with g_vec = (0, 0, −9.81).
    comJacobian(data, ws.comJ);
    ws.g = (sys_->totalMass * 9.81) * ws.comJ.row(2).transpose();
    ws.haveG = true;
  }
  g = ws.g;
}
template <class V>
void CassieModel<V>::passiveForces(Data& data, Eigen::Ref<Eigen::VectorXd> f) const {
  ROMRL_ASSERT(f.size() == kNv, "CassieModel: f needs nv entries");

  const auto& ws = *data.ws_;
  f = -damping_.cwiseProduct(ws.v);
  for (std::size_t i = 0; i < sys_->springV.size(); ++i) {
    const int u = sys_->springV[i];
    f[u] -= sys_->springK[i] * ws.q[u + 1];  // joint q index = v index + 1 (quaternion)
  }
}
template <class V>
void CassieModel<V>::biasForces(Data& data, Eigen::Ref<Eigen::VectorXd> h) const {
  ROMRL_ASSERT(h.size() == kNv, "CassieModel: h needs nv entries");

  auto& ws = *data.ws_;
  const auto& s = *sys_;
  if (!ws.haveH) {
    completeVelocity(ws);
    // Velocity-product forces by a two-sweep Newton-Euler pass at v̇ = 0: each body's
    // wrench for its Coriolis acceleration (Simbody's, no allocation), moved to the
    // world origin, summed over subtrees and projected on the motion subspaces.
    const auto nb = static_cast<std::size_t>(s.nb);
    for (std::size_t b = 0; b < nb; ++b) {
      const Eigen::Vector3d r = ws.c[b] - ws.p[b];
      const Eigen::Vector3d& w = ws.w[b];
      const Eigen::Vector3d ac = ws.aBias[b] + ws.alphaBias[b].cross(r) + w.cross(w.cross(r));
      const Eigen::Matrix3d Iw = ws.R[b] * s.inertiaB[b] * ws.R[b].transpose();
      const Eigen::Vector3d F = s.massB[b] * ac;
      const Eigen::Vector3d n = Iw * ws.alphaBias[b] + w.cross(Iw * w) + ws.c[b].cross(F);
      ws.wrench[b] << n, F;
    }
    for (std::size_t b = nb; b-- > 1;) ws.wrench[static_cast<std::size_t>(s.tree.parent[b])] += ws.wrench[b];
    for (std::size_t b = 0; b < nb; ++b)
      for (int k = s.uStart[b]; k < s.uStart[b] + s.uCount[b]; ++k) ws.h[k] = ws.S.col(k).dot(ws.wrench[b]);
    gravityForces(data, ws.g);
    passiveForces(data, ws.passive);
    ws.h += ws.g - ws.passive;
    ws.haveH = true;
  }
  h = ws.h;
}
template <class V>
void CassieModel<V>::simbodyBiasForces(Data& data, Eigen::Ref<Eigen::VectorXd> h) const {
  auto& ws = *data.ws_;
  completeVelocity(ws);
  sys_->system.realize(ws.state, SimTK::Stage::Velocity);  // a no-op after Simbody's kinematics
  sys_->matter.calcResidualForceIgnoringConstraints(ws.state, ws.simApplied, ws.simBodyForces, ws.simZeroUdot,
                                                     ws.simResidual);
  Eigen::VectorXd g(kNv), f(kNv);
  gravityForces(data, g);
  passiveForces(data, f);
  for (int i = 0; i < kNv; ++i) h[i] = ws.simResidual[i] + g[i] - f[i];
}

template <class V>
void CassieModel<V>::loopConstraintJacobian(Data& data, Eigen::Ref<Eigen::MatrixXd> J) const {
  ROMRL_ASSERT(J.rows() == 2 && J.cols() == kNv, "CassieModel: J must be 2 × nv");

  auto& ws = *data.ws_;
  const auto& s = *sys_;
  if (!ws.haveLoop) {
    // Position level only (the rod projection reads these before the velocity level).
    // Row k is eᵀ(J_A − J_H), e the rod's direction. A joint that moves both ends moves
    // them rigidly, adding ω × d to their difference d, and eᵀ(ω × d) = 0: only the joints
    // between the ends (ancestors of one end only) enter, each as ±(eᵀv + ωᵀ(p × e)) of its
    // world motion (ω, v); the shared ones (the base, the hip) are exactly zero.
    ws.loopJ.setZero();
    for (int k = 0; k < 2; ++k) {
      const auto& rod = s.rods[k];
      const Eigen::Vector3d pA = pointPosition(data, rod.thighLink, rod.pThigh);
      const Eigen::Vector3d pH = pointPosition(data, rod.heelLink, rod.pHeel);
      const Eigen::Vector3d d = pA - pH;
      const double len = d.norm();
      const Eigen::Vector3d e = d / len;
      const auto bA = static_cast<std::size_t>(s.linkMobod[static_cast<std::size_t>(rod.thighLink)]);
      const auto bH = static_cast<std::size_t>(s.linkMobod[static_cast<std::size_t>(rod.heelLink)]);
      const auto addEnd = [&](std::size_t own, std::size_t other, const Eigen::Vector3d& p, double sign) {
        const auto& shared = s.ancestors[other];
        const Eigen::Vector3d pe = p.cross(e);
        for (int a : s.ancestors[own]) {
          if (std::find(shared.begin(), shared.end(), a) != shared.end()) continue;
          const auto ua = static_cast<std::size_t>(a);
          for (int j = s.uStart[ua]; j < s.uStart[ua] + s.uCount[ua]; ++j)
            ws.loopJ(k, j) = sign * (e.dot(ws.S.col(j).template tail<3>()) + pe.dot(ws.S.col(j).template head<3>()));
        }
      };
      addEnd(bA, bH, pA, 1.0);
      addEnd(bH, bA, pH, -1.0);
      ws.loopErr[k] = len - cassie::kAchillesLength;
    }
    ws.haveLoop = true;
  }
  J = ws.loopJ;
}
template <class V>
void CassieModel<V>::loopConstraintJdotV(Data& data, Eigen::Ref<Eigen::VectorXd> b) const {
  ROMRL_ASSERT(b.size() == 2, "CassieModel: b needs 2 entries (one per rod)");

  auto& ws = *data.ws_;
  const auto& s = *sys_;
  if (!ws.haveLoopJdv) {
    completeVelocity(ws);
    for (int k = 0; k < 2; ++k) {
      const auto& rod = s.rods[k];
      const Eigen::Vector3d d = pointPosition(data, rod.thighLink, rod.pThigh) - pointPosition(data, rod.heelLink, rod.pHeel);
      const Eigen::Vector3d dd = pointVelocity(data, rod.thighLink, rod.pThigh) - pointVelocity(data, rod.heelLink, rod.pHeel);
      const double len = d.norm();
      const Eigen::Vector3d e = d / len;
      const Eigen::Vector3d ab = pointJdotV(data, rod.thighLink, rod.pThigh) - pointJdotV(data, rod.heelLink, rod.pHeel);
      const double ed = e.dot(dd);
      ws.loopJdv[k] = e.dot(ab) + (dd.squaredNorm() - ed * ed) / len;
    }
    ws.haveLoopJdv = true;
  }
  b = ws.loopJdv;
}
template <class V>
Eigen::Vector2d CassieModel<V>::loopConstraintError(Data& data) const {
  auto& ws = *data.ws_;
  if (!ws.haveLoop) loopConstraintJacobian(data, ws.loopJ);
  return ws.loopErr;
}

template <class V>
double CassieModel<V>::kineticEnergy(Data& data) const {
  const auto& M = massMatrix(data);
  const auto& v = data.ws_->v;
  return 0.5 * v.dot(M * v);
}
template <class V>
double CassieModel<V>::potentialEnergy(Data& data) const {
  const auto& ws = *data.ws_;
  double e = sys_->totalMass * 9.81 * ws.com.z();
  for (std::size_t i = 0; i < sys_->springV.size(); ++i) {
    const double x = ws.q[sys_->springV[i] + 1];
    e += 0.5 * sys_->springK[i] * x * x;
  }
  return e;
}

static_assert(KinematicModel<CassieModel<Springed>>, "CassieModel must satisfy romrl::KinematicModel");
static_assert(DynamicModel<CassieModel<Springed>>, "CassieModel must satisfy romrl::DynamicModel");
static_assert(DynamicModel<CassieModel<FixedSpring>>, "CassieModel<FixedSpring> must satisfy romrl::DynamicModel");

}  // namespace romrl
