#pragma once
// The ROM embedding y = r(q): CoM − stance-foot contact point, expressed in the
// pelvis-yaw frame, mirrored about the x–z plane for right stance.
//
//   d(q) = p_CoM(q) − p_foot(q)                     (world)
//   ψ(q) = atan2(R_WP(1,0), R_WP(0,0))              (yaw of the pelvis x axis)
//   y    = S_σ · Rz(ψ)ᵀ · d,   S_σ = diag(1, σ, 1), σ = +1 left stance, −1 right stance
//
// How the time-varying yaw frame enters (YawFrame option):
//  - YawFrame::Differentiated (default): y is a function of q alone, and ẏ, J, J̇v are its
//    exact derivatives, rotation of the frame included:
//        ẏ    = S Rᵀ (ḋ − ψ̇ ẑ×d)
//        J    = S Rᵀ (J_d − (ẑ×d)·J_ψ)
//        J̇v   = S Rᵀ (J̇_d v − (J̇_ψ v)(ẑ×d) − 2ψ̇ ẑ×ḋ + ψ̇² ẑ×(ẑ×d))
//    with ψ̇ = J_ψ v = kᵀω, k = (−a_z a_x/ρ, −a_z a_y/ρ, 1), a = pelvis x axis,
//    ρ = a_x² + a_y², ω = pelvis angular velocity. Then ÿ = J v̇ + J̇v holds exactly, which
//    is what an OSC that tracks ÿ needs.
//  - YawFrame::Frozen: the frame is treated as fixed at its current yaw (as a "world yaw
//    view frame" does): ẏ = S Rᵀ ḋ, J = S Rᵀ J_d, J̇v = S Rᵀ J̇_d v. Cheaper, and equal to the
//    above when the pelvis does not yaw.
//
// Templated on romrl::KinematicModel; body names and the contact point are configurable
// with Cassie's as defaults.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <string>
#include <utility>

#include "romrl/core/side.hpp"
#include "romrl/robot/robot_model.hpp"

namespace romrl {

enum class YawFrame { Differentiated, Frozen };

struct EmbeddingConfig {
  std::string pelvisBody = "pelvis";
  std::string leftFootBody = "toe_left";
  std::string rightFootBody = "toe_right";
  // Midpoint of Cassie's toe-front (−0.0457, 0.112, 0) and toe-rear (0.088, 0, 0) points,
  // in the toe frame (both feet use the same offset).
  Eigen::Vector3d leftContactPoint{0.02115, 0.056, 0.0};
  Eigen::Vector3d rightContactPoint{0.02115, 0.056, 0.0};
  YawFrame yawFrame = YawFrame::Differentiated;
};

enum class EmbeddingStatus { Ok, MissingBody };

// Everything one embedding query computes (per thread; sized at makeData()).
struct EmbeddingData {
  Eigen::Vector3d y = Eigen::Vector3d::Zero();       // r(q)
  Eigen::Vector3d ydot = Eigen::Vector3d::Zero();    // J v
  Eigen::Vector3d JdotV = Eigen::Vector3d::Zero();   // J̇ v
  Eigen::MatrixXd J;                                 // 3 × nv
  double yaw = 0.0;                                  // ψ
  double yawRate = 0.0;                              // ψ̇
  Eigen::Vector3d footPosition = Eigen::Vector3d::Zero();   // world stance contact point
  Eigen::Vector3d comPosition = Eigen::Vector3d::Zero();    // world CoM
  // scratch
  Eigen::MatrixXd Jcom, Jfoot, Jomega;
  Eigen::RowVectorXd Jyaw;
};

template <KinematicModel Robot>
class RomEmbedding {
 public:
  RomEmbedding(const Robot& robot, EmbeddingConfig config = {})
      : robot_(&robot), config_(std::move(config)) {
    pelvis_ = robot.bodyIndex(config_.pelvisBody);
    left_ = robot.bodyIndex(config_.leftFootBody);
    right_ = robot.bodyIndex(config_.rightFootBody);
  }

  // MissingBody when a configured body name is not in the robot.
  EmbeddingStatus status() const noexcept {
    return (pelvis_ < 0 || left_ < 0 || right_ < 0) ? EmbeddingStatus::MissingBody : EmbeddingStatus::Ok;
  }
  const EmbeddingConfig& config() const noexcept { return config_; }
  const Robot& robot() const noexcept { return *robot_; }

  EmbeddingData makeData() const {
    EmbeddingData d;
    const int nv = robot_->nv();
    d.J = Eigen::MatrixXd::Zero(3, nv);
    d.Jcom = Eigen::MatrixXd::Zero(3, nv);
    d.Jfoot = Eigen::MatrixXd::Zero(3, nv);
    d.Jomega = Eigen::MatrixXd::Zero(3, nv);
    d.Jyaw = Eigen::RowVectorXd::Zero(nv);
    return d;
  }

  // World position of a foot's contact point (the ROM's stance point of that side).
  Eigen::Vector3d footPosition(typename Robot::Data& robotData, Side side) const { return footPoint(robotData, side); }

  // Position only (cheap): y = r(q) for the robot state already set in robotData.
  Eigen::Vector3d position(typename Robot::Data& robotData, Side stance) const {
    const auto& R = robot_->bodyRotation(robotData, pelvis_);
    const double yaw = std::atan2(R(1, 0), R(0, 0));
    const Eigen::Vector3d d = robot_->comPosition(robotData) - footPoint(robotData, stance);
    return mirror(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix().transpose() * d, stance);
  }

  // y, ẏ, J (3 × nv) and J̇v for the robot state already set in robotData (setState).
  // Allocation-free after makeData().
  void compute(typename Robot::Data& robotData, Side stance, EmbeddingData& out) const {
    const int body = stance == Side::Left ? left_ : right_;
    const Eigen::Vector3d& c = stance == Side::Left ? config_.leftContactPoint : config_.rightContactPoint;

    const Eigen::Matrix3d Rp = robot_->bodyRotation(robotData, pelvis_);
    const double yaw = std::atan2(Rp(1, 0), Rp(0, 0));
    const double cy = std::cos(yaw), sy = std::sin(yaw);
    Eigen::Matrix3d RyawT;
    RyawT << cy, sy, 0, -sy, cy, 0, 0, 0, 1;

    out.comPosition = robot_->comPosition(robotData);
    out.footPosition = robot_->pointPosition(robotData, body, c);
    const Eigen::Vector3d d = out.comPosition - out.footPosition;
    const Eigen::Vector3d dd = robot_->comVelocity(robotData) - robot_->pointVelocity(robotData, body, c);
    robot_->comJacobian(robotData, out.Jcom);
    robot_->pointJacobian(robotData, body, c, out.Jfoot);
    const Eigen::Vector3d JdotVd = robot_->comJdotV(robotData) - robot_->pointJdotV(robotData, body, c);
    out.Jcom -= out.Jfoot;    // J_d, in place

    out.yaw = yaw;
    if (config_.yawFrame == YawFrame::Frozen) {
      out.yawRate = 0.0;
      out.y = RyawT * d;
      out.ydot = RyawT * dd;
      out.J.noalias() = RyawT * out.Jcom;
      out.JdotV = RyawT * JdotVd;
    } else {
      // ψ̇ = kᵀω with k from the pelvis x axis a (see the header comment).
      const Eigen::Vector3d a = Rp.col(0);
      const Eigen::Vector3d w = robot_->bodyAngularVelocity(robotData, pelvis_);
      const double rho = a.x() * a.x() + a.y() * a.y();
      const Eigen::Vector3d k(-a.z() * a.x() / rho, -a.z() * a.y() / rho, 1.0);
      const Eigen::Vector3d adot = w.cross(a);
      const double rhodot = 2.0 * (a.x() * adot.x() + a.y() * adot.y());
      const Eigen::Vector3d kdot(-(adot.z() * a.x() + a.z() * adot.x()) / rho + a.z() * a.x() * rhodot / (rho * rho),
                                 -(adot.z() * a.y() + a.z() * adot.y()) / rho + a.z() * a.y() * rhodot / (rho * rho),
                                 0.0);
      robot_->bodyAngularJacobian(robotData, pelvis_, out.Jomega);
      out.Jyaw.noalias() = k.transpose() * out.Jomega;
      const double psidot = k.dot(w);
      const double JdotVyaw = k.dot(robot_->bodyAngularJdotV(robotData, pelvis_)) + kdot.dot(w);
      out.yawRate = psidot;

      const Eigen::Vector3d zxd(-d.y(), d.x(), 0.0);     // ẑ × d
      const Eigen::Vector3d zxdd(-dd.y(), dd.x(), 0.0);  // ẑ × ḋ
      const Eigen::Vector3d zxzxd(-d.x(), -d.y(), 0.0);  // ẑ × (ẑ × d)
      out.y = RyawT * d;
      out.ydot = RyawT * (dd - psidot * zxd);
      out.J.noalias() = RyawT * out.Jcom;
      out.J.noalias() -= (RyawT * zxd) * out.Jyaw;
      out.JdotV = RyawT * (JdotVd - JdotVyaw * zxd - 2.0 * psidot * zxdd + psidot * psidot * zxzxd);
    }
    if (stance == Side::Right) {
      out.y.y() = -out.y.y();
      out.ydot.y() = -out.ydot.y();
      out.J.row(1) *= -1.0;
      out.JdotV.y() = -out.JdotV.y();
    }
  }

  static Eigen::Vector3d mirror(Eigen::Vector3d v, Side stance) noexcept {
    if (stance == Side::Right) v.y() = -v.y();
    return v;
  }

  int pelvisBody() const noexcept { return pelvis_; }
  int footBody(Side s) const noexcept { return s == Side::Left ? left_ : right_; }
  const Eigen::Vector3d& contactPoint(Side s) const noexcept {
    return s == Side::Left ? config_.leftContactPoint : config_.rightContactPoint;
  }

 private:
  Eigen::Vector3d footPoint(typename Robot::Data& robotData, Side stance) const {
    return robot_->pointPosition(robotData, footBody(stance), contactPoint(stance));
  }

  const Robot* robot_;
  EmbeddingConfig config_;
  int pelvis_ = -1, left_ = -1, right_ = -1;
};

}  // namespace romrl
