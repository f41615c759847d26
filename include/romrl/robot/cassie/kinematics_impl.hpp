#pragma once
// CassieModel: setState and its two kinematics backends, the recursive one over Simbody's
// tree and joint frames (KinematicsSource::Recursive) and Simbody's own stages
// (KinematicsSource::Simbody). Part of cassie_model_impl.hpp.
#include "romrl/robot/cassie/system.hpp"

namespace romrl {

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

}  // namespace romrl
