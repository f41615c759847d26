#pragma once
// Tracking objectives of the operational space controller.
//
// An objective is a task-space quantity y(q) of dimension k ≤ 3 with its Jacobian J
// (k × nv) and velocity product J̇v, so that ÿ = J v̇ + J̇v. Given a desired trajectory
// value y_d, velocity ẏ_d and acceleration ÿ_d it asks for the PD acceleration
//   ÿ_cmd = ÿ_d + ratio · (Kp (y_d ⊖ y) + Kd (ẏ_d − ẏ))
// and contributes the cost ‖J v̇ + J̇v − ÿ_cmd‖²_W (W diagonal) to the OSC QP.
// `ratio` scales the feedback only (the reference's gain ramps); W = 0 in a direction
// drops that direction from the cost.
//
// To add an objective, derive from TrackingObjective<Model> and implement evaluate():
// fill J(), JdotV(), and the errors (y_d ⊖ y, ẏ_d − ẏ) through setErrors(). It must not
// allocate (use members sized in the constructor).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <string>
#include <utility>

#include "romrl/robot/robot_model.hpp"
#include "romrl/rom/embedding.hpp"

namespace romrl::control {

struct TrackingGains {
  Eigen::Vector3d W = Eigen::Vector3d::Zero();
  Eigen::Vector3d Kp = Eigen::Vector3d::Zero();
  Eigen::Vector3d Kd = Eigen::Vector3d::Zero();
};

template <KinematicModel Model>
class TrackingObjective {
 public:
  TrackingObjective(std::string name, int dim, int nv, const TrackingGains& gains)
      : name_(std::move(name)), dim_(dim), gains_(gains), J_(Eigen::MatrixXd::Zero(3, nv)) {}
  virtual ~TrackingObjective() = default;
  TrackingObjective(const TrackingObjective&) = delete;
  TrackingObjective& operator=(const TrackingObjective&) = delete;

  // Fills J, J̇v and the errors for the state already set in `data`.
  virtual void evaluate(const Model& model, typename Model::Data& data) = 0;

  // Desired trajectory value/velocity/acceleration (the objective's coordinates; an
  // orientation takes its desired value through its own setter).
  void setDesired(const Eigen::Vector3d& y, const Eigen::Vector3d& ydot = Eigen::Vector3d::Zero(),
                  const Eigen::Vector3d& yddot = Eigen::Vector3d::Zero()) {
    yDes_ = y;
    ydotDes_ = ydot;
    yddotDes_ = yddot;
  }
  void setGains(const TrackingGains& g) { gains_ = g; }
  void setRatio(double r) { ratio_ = r; }            // feedback scale (gain ramps)
  void setWeightScale(double s) { weightScale_ = s; }  // W multiplier (0 = off this tick)
  void setActive(bool a) { active_ = a; }

  const std::string& name() const { return name_; }
  int dim() const { return dim_; }
  bool active() const { return active_ && weightScale_ > 0.0; }
  const TrackingGains& gains() const { return gains_; }
  double ratio() const { return ratio_; }
  double weightScale() const { return weightScale_; }
  const Eigen::Vector3d& desiredValue() const { return yDes_; }
  const Eigen::Vector3d& desiredVelocity() const { return ydotDes_; }
  const Eigen::Vector3d& desiredAcceleration() const { return yddotDes_; }
  const Eigen::MatrixXd& J() const { return J_; }  // rows 0..dim−1 valid
  const Eigen::Vector3d& JdotV() const { return JdotV_; }
  const Eigen::Vector3d& error() const { return e_; }
  const Eigen::Vector3d& errorRate() const { return edot_; }

  // ÿ_cmd after evaluate().
  Eigen::Vector3d commandedAcceleration() const {
    Eigen::Vector3d a = yddotDes_ + ratio_ * (gains_.Kp.cwiseProduct(e_) + gains_.Kd.cwiseProduct(edot_));
    for (int i = dim_; i < 3; ++i) a[i] = 0.0;
    return a;
  }
  // Effective diagonal weight.
  Eigen::Vector3d weight() const {
    Eigen::Vector3d w = weightScale_ * gains_.W;
    for (int i = dim_; i < 3; ++i) w[i] = 0.0;
    return w;
  }

 protected:
  void setErrors(const Eigen::Vector3d& e, const Eigen::Vector3d& edot) {
    e_ = e;
    edot_ = edot;
  }
  Eigen::MatrixXd& Jmut() { return J_; }
  Eigen::Vector3d& JdotVmut() { return JdotV_; }

 private:
  std::string name_;
  int dim_;
  TrackingGains gains_;
  Eigen::Vector3d yDes_ = Eigen::Vector3d::Zero(), ydotDes_ = Eigen::Vector3d::Zero(),
                  yddotDes_ = Eigen::Vector3d::Zero();
  double ratio_ = 1.0, weightScale_ = 1.0;
  bool active_ = true;
  Eigen::MatrixXd J_;
  Eigen::Vector3d JdotV_ = Eigen::Vector3d::Zero(), e_ = Eigen::Vector3d::Zero(), edot_ = Eigen::Vector3d::Zero();
};

// Yaw of a rotation's x axis about the world z axis.
inline double yawOf(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }
inline Eigen::Matrix3d yawRotation(double yaw) {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

// Where a translation or orientation objective expresses its rows: the world frame, or
// the frame of the pelvis yaw (treated as frozen at its current value for J̇v, as the
// reference's "world yaw view frame" does).
enum class TrackingFrame { World, PelvisYaw };

// Centre of mass, world position (in the chosen frame).
template <KinematicModel Model>
class ComTracking : public TrackingObjective<Model> {
 public:
  ComTracking(const Model& model, const TrackingGains& g, TrackingFrame frame = TrackingFrame::World)
      : TrackingObjective<Model>("com", 3, model.nv(), g), frame_(frame),
        pelvis_(model.bodyIndex("pelvis")), Jw_(Eigen::MatrixXd::Zero(3, model.nv())) {}
  void evaluate(const Model& model, typename Model::Data& data) override {
    model.comJacobian(data, Jw_);
    const Eigen::Matrix3d R = frameRotation(model, data);
    this->Jmut().noalias() = R.transpose() * Jw_;
    this->JdotVmut() = R.transpose() * model.comJdotV(data);
    this->setErrors(this->desiredValue() - R.transpose() * model.comPosition(data),
                    this->desiredVelocity() - R.transpose() * model.comVelocity(data));
  }

 private:
  Eigen::Matrix3d frameRotation(const Model& model, typename Model::Data& data) const {
    if (frame_ == TrackingFrame::World || pelvis_ < 0) return Eigen::Matrix3d::Identity();
    return yawRotation(yawOf(model.bodyRotation(data, pelvis_)));
  }
  TrackingFrame frame_;
  int pelvis_;
  Eigen::MatrixXd Jw_;
};

// A body point (body, offset in the body frame); optionally relative to the CoM
// (p − p_CoM), the reference's swing-foot objective.
template <KinematicModel Model>
class PointTracking : public TrackingObjective<Model> {
 public:
  PointTracking(const Model& model, std::string name, int body, const Eigen::Vector3d& offset,
                const TrackingGains& g, TrackingFrame frame = TrackingFrame::World, bool relativeToCom = false)
      : TrackingObjective<Model>(std::move(name), 3, model.nv(), g), body_(body), offset_(offset), frame_(frame),
        relative_(relativeToCom), pelvis_(model.bodyIndex("pelvis")), Jw_(Eigen::MatrixXd::Zero(3, model.nv())),
        Jc_(Eigen::MatrixXd::Zero(3, model.nv())) {}
  void setBody(int body, const Eigen::Vector3d& offset) {
    body_ = body;
    offset_ = offset;
  }
  int body() const { return body_; }
  void evaluate(const Model& model, typename Model::Data& data) override {
    model.pointJacobian(data, body_, offset_, Jw_);
    Eigen::Vector3d p = model.pointPosition(data, body_, offset_);
    Eigen::Vector3d pd = model.pointVelocity(data, body_, offset_);
    Eigen::Vector3d a = model.pointJdotV(data, body_, offset_);
    if (relative_) {
      model.comJacobian(data, Jc_);
      Jw_ -= Jc_;
      p -= model.comPosition(data);
      pd -= model.comVelocity(data);
      a -= model.comJdotV(data);
    }
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    if (frame_ == TrackingFrame::PelvisYaw && pelvis_ >= 0) R = yawRotation(yawOf(model.bodyRotation(data, pelvis_)));
    this->Jmut().noalias() = R.transpose() * Jw_;
    this->JdotVmut() = R.transpose() * a;
    this->setErrors(this->desiredValue() - R.transpose() * p, this->desiredVelocity() - R.transpose() * pd);
  }

 private:
  int body_;
  Eigen::Vector3d offset_;
  TrackingFrame frame_;
  bool relative_;
  int pelvis_;
  Eigen::MatrixXd Jw_, Jc_;
};

// A body's orientation. Error = log(R_d R_WBᵀ) (world axes), then expressed in the
// chosen frame; desired angular velocity/acceleration in that frame too (setDesired).
template <KinematicModel Model>
class OrientationTracking : public TrackingObjective<Model> {
 public:
  OrientationTracking(const Model& model, std::string name, int body, const TrackingGains& g,
                      TrackingFrame frame = TrackingFrame::PelvisYaw)
      : TrackingObjective<Model>(std::move(name), 3, model.nv(), g), body_(body), frame_(frame),
        pelvis_(model.bodyIndex("pelvis")), Jw_(Eigen::MatrixXd::Zero(3, model.nv())) {}
  void setDesiredRotation(const Eigen::Matrix3d& Rd) { Rd_ = Rd; }
  const Eigen::Matrix3d& desiredRotation() const { return Rd_; }
  void evaluate(const Model& model, typename Model::Data& data) override {
    model.bodyAngularJacobian(data, body_, Jw_);
    const Eigen::Matrix3d Rb = model.bodyRotation(data, body_);
    const Eigen::AngleAxisd aa(Rd_ * Rb.transpose());
    const Eigen::Vector3d eWorld = aa.angle() * aa.axis();
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    if (frame_ == TrackingFrame::PelvisYaw && pelvis_ >= 0) R = yawRotation(yawOf(model.bodyRotation(data, pelvis_)));
    this->Jmut().noalias() = R.transpose() * Jw_;
    this->JdotVmut() = R.transpose() * model.bodyAngularJdotV(data, body_);
    this->setErrors(R.transpose() * eWorld, this->desiredVelocity() - R.transpose() * model.bodyAngularVelocity(data, body_));
  }

 private:
  int body_;
  TrackingFrame frame_;
  int pelvis_;
  Eigen::Matrix3d Rd_ = Eigen::Matrix3d::Identity();
  Eigen::MatrixXd Jw_;
};

// One joint (a scalar; positionIndex into q, velocityIndex into v). Desired value in
// setDesired(...)[0]. Needs the model to expose the state it was set to (q(data), v(data)).
template <KinematicModel Model>
  requires requires(const Model& m, typename Model::Data& d) {
    m.q(d)[0];
    m.v(d)[0];
  }
class JointTracking : public TrackingObjective<Model> {
 public:
  JointTracking(const Model& model, std::string name, int qIndex, int vIndex, const TrackingGains& g)
      : TrackingObjective<Model>(std::move(name), 1, model.nv(), g), qi_(qIndex), vi_(vIndex) {
    this->Jmut()(0, vi_) = 1.0;
  }
  void setJoint(int qIndex, int vIndex) {
    this->Jmut()(0, vi_) = 0.0;
    qi_ = qIndex;
    vi_ = vIndex;
    this->Jmut()(0, vi_) = 1.0;
  }
  void evaluate(const Model& model, typename Model::Data& data) override {
    this->JdotVmut().setZero();
    const double e = this->desiredValue()[0] - model.q(data)[qi_];
    const double ed = this->desiredVelocity()[0] - model.v(data)[vi_];
    this->setErrors(Eigen::Vector3d(e, 0, 0), Eigen::Vector3d(ed, 0, 0));
  }

 private:
  int qi_, vi_;
};

// The ROM coordinates y = CoM − stance mid-contact (pelvis-yaw frame, or the walking
// direction's with a frame yaw offset; mirrored for right stance), through RomEmbedding:
// ÿ = J v̇ + J̇v exactly.
template <KinematicModel Model>
class RomTracking : public TrackingObjective<Model> {
 public:
  RomTracking(const Model& model, const TrackingGains& g, EmbeddingConfig config = {})
      : TrackingObjective<Model>("rom", 3, model.nv(), g), embedding_(model, std::move(config)),
        ed_(embedding_.makeData()) {}
  void setStance(Side s) { stance_ = s; }
  Side stance() const { return stance_; }
  // Tracks y in a frame yawed by −offset from the pelvis (the walking direction of a
  // turned pelvis, PlannerTask::pelvisYawOffset): y_w = R_z(offset)·y_p, likewise ẏ, J
  // and J̇v (exact for a constant offset). 0 = the pelvis-yaw frame (untouched, bit for bit).
  void setFrameYawOffset(double offset) { frameYawOffset_ = offset; }
  double frameYawOffset() const { return frameYawOffset_; }
  // A pelvis-yaw-frame ROM vector (mirrored for the stance) in the tracking frame.
  Eigen::Vector3d inTrackingFrame(Eigen::Vector3d v) const {
    if (frameYawOffset_ != 0.0) rotate(v.x(), v.y());
    return v;
  }
  const RomEmbedding<Model>& embedding() const { return embedding_; }
  const EmbeddingData& embeddingData() const { return ed_; }
  void evaluate(const Model& /*model*/, typename Model::Data& data) override {
    embedding_.compute(data, stance_, ed_);
    if (frameYawOffset_ != 0.0) toWalkingFrame();
    this->Jmut() = ed_.J;
    this->JdotVmut() = ed_.JdotV;
    this->setErrors(this->desiredValue() - ed_.y, this->desiredVelocity() - ed_.ydot);
  }

 private:
  // (x, y) → R_z(offset)·(x, y) in unmirrored coordinates: unmirror (right stance),
  // rotate, mirror.
  void rotate(double& x, double& y) const {
    const double sg = stance_ == Side::Right ? -1.0 : 1.0;
    const double c = std::cos(frameYawOffset_), s = std::sin(frameYawOffset_);
    const double yu = sg * y;
    const double xr = c * x - s * yu, yr = s * x + c * yu;
    x = xr;
    y = sg * yr;
  }
  void toWalkingFrame() {
    rotate(ed_.y.x(), ed_.y.y());
    rotate(ed_.ydot.x(), ed_.ydot.y());
    rotate(ed_.JdotV.x(), ed_.JdotV.y());
    for (Eigen::Index j = 0; j < ed_.J.cols(); ++j) rotate(ed_.J(0, j), ed_.J(1, j));
  }
  RomEmbedding<Model> embedding_;
  EmbeddingData ed_;
  Side stance_ = Side::Left;
  double frameYawOffset_ = 0.0;
};

}  // namespace romrl::control
