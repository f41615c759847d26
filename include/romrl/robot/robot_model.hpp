#pragma once
// The robot-model interface shared by the ROM embedding, the planner and the OSC.
//
// Pinocchio-style split: a model object is immutable after construction; everything a
// query computes or caches lives in its Data (one per thread). setState() fixes the
// state of a Data; every query after it reads that state, and repeated queries for the
// same state are served from the cache. No query allocates on the heap after
// makeData() (callers pass preallocated Eigen::Ref outputs for matrices).
//
// Conventions:
//  - q ∈ R^nq may hold quaternions, so nq ≥ nv; every Jacobian maps the generalized
//    velocity v ∈ R^nv (not q̇).
//  - Positions, velocities and Jacobians are in the world frame unless a name says
//    otherwise. A body point is (body index, offset in that body's frame).
//  - "JdotV" is J̇(q, v)·v, the velocity-product part of a point's acceleration:
//    a = J v̇ + J̇v.
//
// Only the header-light Eigen types appear here, so the concept can be used (and
// tested with a point-mass robot) without Simbody.
#include <Eigen/Core>
#include <concepts>
#include <string_view>

namespace romrl {

// What the ROM embedding and the task-space trajectories need.
template <class M>
concept KinematicModel = requires(const M& model, typename M::Data& data, const Eigen::VectorXd& q,
                                  const Eigen::VectorXd& v, int body, const Eigen::Vector3d& p,
                                  Eigen::Ref<Eigen::MatrixXd> J) {
  typename M::Data;
  { model.nq() } -> std::convertible_to<int>;
  { model.nv() } -> std::convertible_to<int>;
  { model.nu() } -> std::convertible_to<int>;
  { model.makeData() } -> std::same_as<typename M::Data>;
  { model.bodyIndex(std::string_view{}) } -> std::convertible_to<int>;  // -1 when absent
  { model.totalMass() } -> std::convertible_to<double>;
  model.setState(data, q, v);
  { model.comPosition(data) } -> std::convertible_to<Eigen::Vector3d>;
  { model.comVelocity(data) } -> std::convertible_to<Eigen::Vector3d>;
  model.comJacobian(data, J);  // 3 × nv
  { model.comJdotV(data) } -> std::convertible_to<Eigen::Vector3d>;
  { model.pointPosition(data, body, p) } -> std::convertible_to<Eigen::Vector3d>;
  { model.pointVelocity(data, body, p) } -> std::convertible_to<Eigen::Vector3d>;
  model.pointJacobian(data, body, p, J);  // 3 × nv
  { model.pointJdotV(data, body, p) } -> std::convertible_to<Eigen::Vector3d>;
  { model.bodyRotation(data, body) } -> std::convertible_to<Eigen::Matrix3d>;  // R_WB
  { model.bodyAngularVelocity(data, body) } -> std::convertible_to<Eigen::Vector3d>;
  model.bodyAngularJacobian(data, body, J);  // 3 × nv
  { model.bodyAngularJdotV(data, body) } -> std::convertible_to<Eigen::Vector3d>;
};

// What the operational space controller needs on top: the equations of motion
//   M(q) v̇ + h(q, v) = B u + Jcᵀ λc + Jhᵀ λh
// with the holonomic loop closures Jh v̇ + J̇h v = 0. The exact content of h (springs,
// damping, gravity) is documented by each model.
template <class M>
concept DynamicModel = KinematicModel<M> &&
    requires(const M& model, typename M::Data& data, Eigen::Ref<Eigen::MatrixXd> A, Eigen::Ref<Eigen::VectorXd> b) {
  { model.nLoop() } -> std::convertible_to<int>;
  model.massMatrix(data, A);              // nv × nv, reflected motor inertia included
  model.biasForces(data, b);              // h(q, v), nv
  model.actuationMatrix(A);               // B, nv × nu (constant)
  model.loopConstraintJacobian(data, A);  // nLoop × nv
  model.loopConstraintJdotV(data, b);     // nLoop
};

// Joints found by name, as a controller configured by joint names needs them (the
// walking controller's swing hip-yaw and toe joints): q and v indices, −1 when absent.
template <class M>
concept JointIndexedModel = requires(const M& model, std::string_view name) {
  { model.positionIndex(name) } -> std::convertible_to<int>;
  { model.velocityIndex(name) } -> std::convertible_to<int>;
};

// What the walking controller needs: the dynamics, and its joints found by name.
template <class M>
concept WalkingModel = DynamicModel<M> && JointIndexedModel<M>;

}  // namespace romrl
