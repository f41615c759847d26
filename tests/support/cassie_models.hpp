#pragma once
// The Cassie models a test or benchmark program shares: built once on first use (reading
// the URDF and building the Simbody system), read-only afterwards, so every test case and
// every worker thread of the program uses the same two models.
#include <vector>

#include "romrl/control.hpp"  // StandController, control::ContactPoint
#include "romrl/sim.hpp"

namespace romrl::testing {

// The simulated robot: springed Cassie (knee and heel leaf springs, achilles rods).
inline const Cassie& springed() {
  static const Cassie m;
  return m;
}

// The walking controller's QP model: the springs welded.
inline const CassieFixedSpring& fixedSpring() {
  static const CassieFixedSpring m;
  return m;
}

// The same two models with Simbody's kinematics (KinematicsSource::Simbody): the
// reference the recursive kinematics are tested and benchmarked against.
inline const Cassie& springedSimbodyKinematics() {
  static const Cassie m(Cassie::defaultUrdfPath(), KinematicsSource::Simbody);
  return m;
}
inline const CassieFixedSpring& fixedSpringSimbodyKinematics() {
  static const CassieFixedSpring m(CassieFixedSpring::defaultUrdfPath(), KinematicsSource::Simbody);
  return m;
}

// The CoM-height task of the reference (referenceComHeight of the springed model).
inline double referenceHeight() {
  static const double h = referenceComHeight(springed());
  return h;
}

// The four toe contact points (left front, left rear, right front, right rear), as the
// simulator and the walking controller order them.
template <class Model>
std::vector<control::ContactPoint> toeContacts(const Model& m) {
  return {{m.toeBody(Side::Left), Model::toeFront()},
          {m.toeBody(Side::Left), Model::toeRear()},
          {m.toeBody(Side::Right), Model::toeFront()},
          {m.toeBody(Side::Right), Model::toeRear()}};
}

// A Cassie standing still at `incline`: the standing pose and the stand controller that
// holds it (the start of most simulator tests and benchmarks). start(sim) sets a simulator
// (made with the same incline) to the pose.
template <class V = Springed>
struct StandingStart {
  StandingPose pose;
  StandController<V> ctrl;
  explicit StandingStart(const CassieModel<V>& m, double incline = 0.0)
      : pose(standingPose(m, incline)), ctrl(m, pose.q, pose.u) {}
  template <class Sim>
  Outcome start(Sim& sim) const {
    return sim.setState(pose.q, pose.v);
  }
};

}  // namespace romrl::testing
