#pragma once
// A small rigid-body biped satisfying romrl::KinematicModel, for testing the ROM
// embedding without Simbody. Exact kinematics of a tree of 1-dof joints:
//
//   world ─Px─Py─Pz─Rz─Ry─Rx─► pelvis      (floating base as yaw-pitch-roll, q = v)
//   pelvis ─Rx(hip roll)─Ry(hip pitch)─P−z(leg length)─► toe_{left,right}
//
// Every body carries a point mass at an offset, so the CoM moves with every joint. All
// Jacobians and J̇v are exact (recursive velocity / bias-acceleration propagation).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <string_view>
#include <vector>

namespace romrl::test {

class PointMassBiped {
 public:
  enum class JointType { Revolute, Prismatic };
  struct Body {
    std::string_view name;
    int parent;               // −1 = world
    JointType type;
    Eigen::Vector3d axis;     // in the parent body's frame (joint frame = parent frame)
    Eigen::Vector3d offset;   // joint origin in the parent body's frame
    double mass;
    Eigen::Vector3d com;      // point-mass offset in this body's frame
  };

  struct Data {
    Eigen::VectorXd q, v;
    std::vector<Eigen::Matrix3d> R;     // R_WB
    std::vector<Eigen::Vector3d> p;     // body origin, world
    std::vector<Eigen::Vector3d> w;     // angular velocity, world
    std::vector<Eigen::Vector3d> vo;    // origin velocity, world
    std::vector<Eigen::Vector3d> alpha; // bias angular acceleration (v̇ = 0)
    std::vector<Eigen::Vector3d> ao;    // bias origin acceleration (v̇ = 0)
    std::vector<Eigen::Vector3d> axis;  // joint axis, world
  };

  PointMassBiped() {
    const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(), Z = Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d O = Eigen::Vector3d::Zero();
    bodies_ = {
        {"base_x", -1, JointType::Prismatic, X, O, 0.0, O},
        {"base_y", 0, JointType::Prismatic, Y, O, 0.0, O},
        {"base_z", 1, JointType::Prismatic, Z, O, 0.0, O},
        {"base_yaw", 2, JointType::Revolute, Z, O, 0.0, O},
        {"base_pitch", 3, JointType::Revolute, Y, O, 0.0, O},
        {"pelvis", 4, JointType::Revolute, X, O, 12.0, {0.03, 0.01, 0.08}},
        {"hip_left", 5, JointType::Revolute, X, {0.0, 0.135, -0.05}, 1.5, {0.0, 0.02, -0.05}},
        {"thigh_left", 6, JointType::Revolute, Y, O, 2.0, {0.05, 0.0, -0.2}},
        {"toe_left", 7, JointType::Prismatic, -Z, {0.0, 0.0, -0.1}, 0.4, {0.02, 0.03, -0.01}},
        {"hip_right", 5, JointType::Revolute, X, {0.0, -0.135, -0.05}, 1.5, {0.0, -0.02, -0.05}},
        {"thigh_right", 9, JointType::Revolute, Y, O, 2.0, {0.05, 0.0, -0.2}},
        {"toe_right", 10, JointType::Prismatic, -Z, {0.0, 0.0, -0.1}, 0.4, {0.02, -0.03, -0.01}},
    };
    for (const auto& b : bodies_) mass_ += b.mass;
  }

  int nq() const { return static_cast<int>(bodies_.size()); }
  int nv() const { return nq(); }
  int nu() const { return 6; }
  double totalMass() const { return mass_; }
  int bodyIndex(std::string_view name) const {
    for (int i = 0; i < nq(); ++i)
      if (bodies_[i].name == name) return i;
    return -1;
  }

  Data makeData() const {
    Data d;
    const auto n = bodies_.size();
    d.q = Eigen::VectorXd::Zero(nq());
    d.v = Eigen::VectorXd::Zero(nv());
    d.R.resize(n);
    d.p.resize(n);
    d.w.resize(n);
    d.vo.resize(n);
    d.alpha.resize(n);
    d.ao.resize(n);
    d.axis.resize(n);
    return d;
  }

  void setState(Data& d, const Eigen::VectorXd& q, const Eigen::VectorXd& v) const {
    d.q = q;
    d.v = v;
    for (int i = 0; i < nq(); ++i) {
      const Body& b = bodies_[i];
      Eigen::Matrix3d Rp = Eigen::Matrix3d::Identity();
      Eigen::Vector3d pp = Eigen::Vector3d::Zero(), wp = pp, vp = pp, alp = pp, ap = pp;
      if (b.parent >= 0) {
        Rp = d.R[b.parent];
        pp = d.p[b.parent];
        wp = d.w[b.parent];
        vp = d.vo[b.parent];
        alp = d.alpha[b.parent];
        ap = d.ao[b.parent];
      }
      const Eigen::Vector3d a = Rp * b.axis;
      d.axis[i] = a;
      const double qi = q[i], vi = v[i];
      Eigen::Vector3d r = Rp * b.offset;  // parent origin → joint/child origin
      if (b.type == JointType::Revolute) {
        d.R[i] = Rp * Eigen::AngleAxisd(qi, b.axis).toRotationMatrix();
        d.p[i] = pp + r;
        d.w[i] = wp + a * vi;
        d.vo[i] = vp + wp.cross(r);
        d.alpha[i] = alp + wp.cross(a * vi);
        d.ao[i] = ap + alp.cross(r) + wp.cross(wp.cross(r));
      } else {
        r += a * qi;
        d.R[i] = Rp;
        d.p[i] = pp + r;
        d.w[i] = wp;
        d.vo[i] = vp + wp.cross(r) + a * vi;
        d.alpha[i] = alp;
        d.ao[i] = ap + alp.cross(r) + wp.cross(wp.cross(r)) + 2.0 * wp.cross(a * vi);
      }
    }
  }

  Eigen::Vector3d pointPosition(const Data& d, int body, const Eigen::Vector3d& c) const {
    return d.p[body] + d.R[body] * c;
  }
  Eigen::Vector3d pointVelocity(const Data& d, int body, const Eigen::Vector3d& c) const {
    return d.vo[body] + d.w[body].cross(d.R[body] * c);
  }
  Eigen::Vector3d pointJdotV(const Data& d, int body, const Eigen::Vector3d& c) const {
    const Eigen::Vector3d rc = d.R[body] * c;
    return d.ao[body] + d.alpha[body].cross(rc) + d.w[body].cross(d.w[body].cross(rc));
  }
  void pointJacobian(const Data& d, int body, const Eigen::Vector3d& c, Eigen::Ref<Eigen::MatrixXd> J) const {
    J.setZero();
    const Eigen::Vector3d pt = pointPosition(d, body, c);
    for (int j = body; j >= 0; j = bodies_[j].parent) {
      if (bodies_[j].type == JointType::Revolute)
        J.col(j) = d.axis[j].cross(pt - d.p[j]);
      else
        J.col(j) = d.axis[j];
    }
  }

  Eigen::Vector3d comPosition(const Data& d) const {
    Eigen::Vector3d s = Eigen::Vector3d::Zero();
    for (int i = 0; i < nq(); ++i) s += bodies_[i].mass * pointPosition(d, i, bodies_[i].com);
    return s / mass_;
  }
  Eigen::Vector3d comVelocity(const Data& d) const {
    Eigen::Vector3d s = Eigen::Vector3d::Zero();
    for (int i = 0; i < nq(); ++i) s += bodies_[i].mass * pointVelocity(d, i, bodies_[i].com);
    return s / mass_;
  }
  Eigen::Vector3d comJdotV(const Data& d) const {
    Eigen::Vector3d s = Eigen::Vector3d::Zero();
    for (int i = 0; i < nq(); ++i) s += bodies_[i].mass * pointJdotV(d, i, bodies_[i].com);
    return s / mass_;
  }
  void comJacobian(const Data& d, Eigen::Ref<Eigen::MatrixXd> J) const {
    J.setZero();
    for (int i = 0; i < nq(); ++i) {
      if (bodies_[i].mass == 0.0) continue;
      const Eigen::Vector3d pt = pointPosition(d, i, bodies_[i].com);
      const double wgt = bodies_[i].mass / mass_;
      for (int j = i; j >= 0; j = bodies_[j].parent) {
        if (bodies_[j].type == JointType::Revolute)
          J.col(j) += wgt * d.axis[j].cross(pt - d.p[j]);
        else
          J.col(j) += wgt * d.axis[j];
      }
    }
  }

  Eigen::Matrix3d bodyRotation(const Data& d, int body) const { return d.R[body]; }
  Eigen::Vector3d bodyAngularVelocity(const Data& d, int body) const { return d.w[body]; }
  Eigen::Vector3d bodyAngularJdotV(const Data& d, int body) const { return d.alpha[body]; }
  void bodyAngularJacobian(const Data& d, int body, Eigen::Ref<Eigen::MatrixXd> J) const {
    J.setZero();
    for (int j = body; j >= 0; j = bodies_[j].parent)
      if (bodies_[j].type == JointType::Revolute) J.col(j) = d.axis[j];
  }

 private:
  std::vector<Body> bodies_;
  double mass_ = 0.0;
};

}  // namespace romrl::test
