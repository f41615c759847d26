#pragma once
// A standing controller: joint PD around a reference pose plus the static torques of
// that pose, with CoM feedback at the ankles (toe motors). Pure joint PD does not hold
// Cassie up: the series knee spring and the passive tarsus leave an under-actuated
// sagittal mode through which the CoM drifts over the toes; the ankle term moves the
// centre of pressure to catch it.
#include <Eigen/Core>
#include <cmath>

#include "romrl/robot/cassie_model.hpp"

namespace romrl {

struct StandGains {
  // Per motor type: hip roll, hip yaw, hip pitch, knee, toe.
  double kp[5] = {400.0, 300.0, 500.0, 500.0, 200.0};
  double kd[5] = {8.0, 6.0, 10.0, 10.0, 4.0};
  double comKp = 400.0;  // N·m per m of CoM offset ahead of the feet
  double comKd = 80.0;   // N·m per m/s
  // Frontal plane: the line feet cannot resist roll, so pelvis roll is held by
  // lengthening the leg on the side it rolls towards (differential knee torque).
  double rollKp = 2000.0;  // N·m per rad of pelvis roll
  double rollKd = 100.0;   // N·m per rad/s
};

template <class Variant = Springed>
class StandController {
 public:
  using Model = CassieModel<Variant>;

  StandController(const Model& model, const Eigen::VectorXd& qRef, const Eigen::VectorXd& uRef,
                  const StandGains& gains = {})
      : model_(model), data_(model.makeData()), qRef_(qRef), uRef_(uRef), gains_(gains) {
    for (int i = 0; i < model.nu(); ++i) qIndex_[i] = model.actuatorVelocityIndex(i) + 1;
    model.setState(data_, qRef, Eigen::VectorXd::Zero(model.nv()));
    // The toe joint turns about the toe frame's z; its world y component tells which
    // sign of toe torque pushes the toes down (moves the centre of pressure forward).
    for (int s = 0; s < 2; ++s)
      toeSign_[s] = model.bodyRotation(data_, model.toeBody(sideAt(s)))(1, 2) > 0 ? 1.0 : -1.0;
  }

  // u = uRef + Kp (qRef − q) − Kd q̇ + ankle CoM feedback (no allocation).
  void operator()(double /*t*/, const Eigen::VectorXd& q, const Eigen::VectorXd& v, Eigen::Ref<Eigen::VectorXd> u) {
    model_.setState(data_, q, v);
    for (int i = 0; i < model_.nu(); ++i) {
      const int type = i / 2;
      const int qi = qIndex_[i];
      u[i] = uRef_[i] + gains_.kp[type] * (qRef_[qi] - q[qi]) - gains_.kd[type] * v[qi - 1];
    }
    const Eigen::Vector3d c = model_.comPosition(data_);
    const Eigen::Vector3d cd = model_.comVelocity(data_);
    double xFeet = 0;
    for (int s = 0; s < 2; ++s)
      xFeet += 0.5 * model_.pointPosition(data_, model_.toeBody(sideAt(s)), Model::toeMid()).x();
    const double ankle = gains_.comKp * (c.x() - xFeet) + gains_.comKd * cd.x();
    u[8] += toeSign_[0] * ankle;
    u[9] += toeSign_[1] * ankle;
    const Eigen::Matrix3d R = model_.bodyRotation(data_, model_.pelvisBody());
    const double roll = std::atan2(R(2, 1), R(2, 2));
    const double rollRate = model_.bodyAngularVelocity(data_, model_.pelvisBody()).x();
    const double leg = gains_.rollKp * roll + gains_.rollKd * rollRate;
    u[6] -= leg;  // knee_left
    u[7] += leg;  // knee_right
  }

 private:
  const Model& model_;
  typename Model::Data data_;
  Eigen::VectorXd qRef_, uRef_;
  StandGains gains_;
  int qIndex_[10];
  double toeSign_[2];
};

}  // namespace romrl
