#pragma once
// The one place where romrl's q/v meet MuJoCo's qpos/qvel (tests/mujoco checks it).
//
//   romrl   q = [qw qx qy qz, x y z, joints…]   v = [ω (world), v_origin (world), joint rates…]
//   MuJoCo  qpos = [x y z, qw qx qy qz, joints…] qvel = [v_origin (world), ω (body), joint rates…]
//
// Both quaternions are (w, x, y, z) and rotate body to world; MuJoCo's free-joint angular
// velocity is in the body frame, ω_body = Rᵀ ω_world. Joints are matched by name (MuJoCo
// orders them by body, the model by Simbody's mobilizer order; the generated MJCF keeps
// that order, but nothing here relies on it).
#include <mujoco/mujoco.h>

#include <Eigen/Dense>
#include <stdexcept>
#include <string>
#include <vector>

namespace romrl::detail {

class MujocoStateMap {
 public:
  MujocoStateMap() = default;
  // `Model`: a CassieModel (positionName / velocityIndex by name). Throws when a joint of
  // the model has no MuJoCo joint of the same name or the sizes differ.
  template <class Model>
  MujocoStateMap(const mjModel* m, const Model& model) : nq_(model.nq()), nv_(model.nv()) {
    if (m->nq != nq_ || m->nv != nv_)
      throw std::runtime_error("MujocoStateMap: MuJoCo has nq=" + std::to_string(m->nq) + ", nv=" +
                               std::to_string(m->nv) + ", the model " + std::to_string(nq_) + "/" + std::to_string(nv_));
    const int base = mj_name2id(m, mjOBJ_JOINT, "base");
    if (base < 0 || m->jnt_type[base] != mjJNT_FREE) throw std::runtime_error("MujocoStateMap: no free joint 'base'");
    baseQpos_ = m->jnt_qposadr[base];
    baseQvel_ = m->jnt_dofadr[base];
    quat_ = model.positionIndex("base_qw");
    pos_ = model.positionIndex("base_x");
    omega_ = model.velocityIndex("base_wx");
    vel_ = model.velocityIndex("base_vx");
    for (int i = 0; i < nq_; ++i) {
      const std::string& name = model.positionName(i);
      if (name.starts_with("base_")) continue;
      const int j = mj_name2id(m, mjOBJ_JOINT, name.c_str());
      if (j < 0 || m->jnt_type[j] != mjJNT_HINGE) throw std::runtime_error("MujocoStateMap: no MuJoCo hinge " + name);
      joints_.push_back({i, model.velocityIndex(name), m->jnt_qposadr[j], m->jnt_dofadr[j]});
    }
  }

  void toMujoco(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v, double* qpos,
                double* qvel) const {
    for (int k = 0; k < 3; ++k) qpos[baseQpos_ + k] = q[pos_ + k];
    for (int k = 0; k < 4; ++k) qpos[baseQpos_ + 3 + k] = q[quat_ + k];
    const Eigen::Vector3d wb = rotation(q).transpose() * v.segment<3>(omega_);
    for (int k = 0; k < 3; ++k) {
      qvel[baseQvel_ + k] = v[vel_ + k];
      qvel[baseQvel_ + 3 + k] = wb[k];
    }
    for (const auto& j : joints_) {
      qpos[j.qpos] = q[j.q];
      qvel[j.qvel] = v[j.v];
    }
  }

  void fromMujoco(const double* qpos, const double* qvel, Eigen::Ref<Eigen::VectorXd> q,
                  Eigen::Ref<Eigen::VectorXd> v) const {
    for (int k = 0; k < 3; ++k) q[pos_ + k] = qpos[baseQpos_ + k];
    for (int k = 0; k < 4; ++k) q[quat_ + k] = qpos[baseQpos_ + 3 + k];
    const Eigen::Vector3d wb(qvel[baseQvel_ + 3], qvel[baseQvel_ + 4], qvel[baseQvel_ + 5]);
    v.segment<3>(omega_) = rotation(q) * wb;
    for (int k = 0; k < 3; ++k) v[vel_ + k] = qvel[baseQvel_ + k];
    for (const auto& j : joints_) {
      q[j.q] = qpos[j.qpos];
      v[j.v] = qvel[j.qvel];
    }
  }

  // T with qvel = T v at configuration q (nv × nv): a permutation of the joints and the
  // base block [0 I; Rᵀ 0]. Ṫ v = 0: d/dt(Rᵀ ω) = Rᵀ ω̇ − ω_b × ω_b = Rᵀ ω̇.
  void velocityMap(const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Ref<Eigen::MatrixXd> T) const {
    T.setZero();
    T.block<3, 3>(baseQvel_, vel_).setIdentity();
    T.block<3, 3>(baseQvel_ + 3, omega_) = rotation(q).transpose();
    for (const auto& j : joints_) T(j.qvel, j.v) = 1.0;
  }
  // v̇ from MuJoCo's qacc (Ṫ v = 0, so v̇ = T⁻¹ qacc).
  void accelerationFromMujoco(const Eigen::Ref<const Eigen::VectorXd>& q, const double* qacc,
                              Eigen::Ref<Eigen::VectorXd> vdot) const {
    const Eigen::Vector3d ab(qacc[baseQvel_ + 3], qacc[baseQvel_ + 4], qacc[baseQvel_ + 5]);
    vdot.segment<3>(omega_) = rotation(q) * ab;
    for (int k = 0; k < 3; ++k) vdot[vel_ + k] = qacc[baseQvel_ + k];
    for (const auto& j : joints_) vdot[j.v] = qacc[j.qvel];
  }

  int nq() const { return nq_; }
  int nv() const { return nv_; }

 private:
  // R_WB of the base quaternion (w, x, y, z), normalized.
  Eigen::Matrix3d rotation(const Eigen::Ref<const Eigen::VectorXd>& q) const {
    return Eigen::Quaterniond(q[quat_], q[quat_ + 1], q[quat_ + 2], q[quat_ + 3]).normalized().toRotationMatrix();
  }
  struct Joint {
    int q, v, qpos, qvel;
  };
  int nq_ = 0, nv_ = 0;
  int baseQpos_ = 0, baseQvel_ = 0, quat_ = 0, pos_ = 0, omega_ = 0, vel_ = 0;
  std::vector<Joint> joints_;
};

}  // namespace romrl::detail
