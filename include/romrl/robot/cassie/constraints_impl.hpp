#pragma once
// CassieModel: the achilles rods' loop closures: Jacobian, J̇v and error. Part of
// cassie_model_impl.hpp.
#include "romrl/robot/cassie/system.hpp"

namespace romrl {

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

}  // namespace romrl
