#pragma once
// CassieModel: what setState computed, read per frame: the state, the CoM, points and
// bodies, their Jacobians and J̇v. Part of cassie_model_impl.hpp.
#include "romrl/robot/cassie/system.hpp"

namespace romrl {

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

}  // namespace romrl
