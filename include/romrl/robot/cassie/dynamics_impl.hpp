#pragma once
// CassieModel: the mass matrix, gravity, passive and bias forces (own and Simbody's), and
// the energies. Part of cassie_model_impl.hpp.
#include "romrl/robot/cassie/system.hpp"

namespace romrl {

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

}  // namespace romrl
