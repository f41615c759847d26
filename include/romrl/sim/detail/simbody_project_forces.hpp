#pragma once
// romrl::Simulator's penalty laws as one Simbody Force::Custom, for the like-for-like
// configuration of SimbodyNativeSimulator: the same Kelvin–Voigt (or Hunt–Crossley)
// point contact with the same regularized Coulomb friction at the same four toe points,
// and the same joint-limit springs, evaluated explicitly at Simbody's state. The laws
// are those of Simulator::contactTerms and Simulator::step (simulator_impl.hpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "romrl/robot/detail/simbody.hpp"
#include "romrl/sim/simulator.hpp"  // ContactParams, ContactLaw

namespace romrl::detail {

struct SimbodyStation {
  SimTK::MobilizedBody body;
  SimTK::Vec3 p;  // in the body frame
};

class ProjectForceLaws : public SimTK::Force::Custom::Implementation {
 public:
  struct Limit {
    int q, u;  // coordinate and speed index of the joint
    double lower, upper;
  };
  bool contactEnabled = true;
  ContactParams contact{};
  double mu = 0.8;
  SimTK::Vec3 normal{0, 0, 1};
  std::array<SimbodyStation, 4> points{};
  std::vector<Limit> limits;
  double limitStiffness = 5.0e3, limitDamping = 50.0;

  // World-frame force on contact point i at `state` (Velocity stage).
  SimTK::Vec3 contactForce(const SimTK::State& state, int i) const {
    using SimTK::Vec3;
    if (!contactEnabled) return Vec3(0);
    const auto& pt = points[static_cast<std::size_t>(i)];
    const Vec3 p = pt.body.findStationLocationInGround(state, pt.p);
    const double delta = -SimTK::dot(normal, p);
    if (delta <= 0) return Vec3(0);
    const Vec3 vel = pt.body.findStationVelocityInGround(state, pt.p);
    const double vn = SimTK::dot(normal, vel);  // > 0 separating
    const double deltaDot = -vn;
    double fn;
    if (contact.law == ContactLaw::KelvinVoigt)
      fn = contact.stiffness * delta + contact.damping * deltaDot;
    else
      fn = contact.stiffness * delta * std::sqrt(delta) * (1.0 + contact.damping * deltaDot);
    if (fn <= 0) return Vec3(0);
    const Vec3 vtan = vel - vn * normal;
    const double ct = mu * fn / std::max(vtan.norm(), contact.transitionVelocity);
    return fn * normal - ct * vtan;
  }

  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobilityForces) const override {
    for (int i = 0; i < 4; ++i) {
      const SimTK::Vec3 f = contactForce(state, i);
      if (f != SimTK::Vec3(0)) {
        const auto& pt = points[static_cast<std::size_t>(i)];
        pt.body.applyForceToBodyPoint(state, pt.p, f, bodyForces);
      }
    }
    const auto& q = state.getQ();
    const auto& u = state.getU();
    for (const auto& l : limits) {
      const double qj = q[l.q], vj = u[l.u];
      if (qj < l.lower)
        mobilityForces[l.u] += limitStiffness * (l.lower - qj) - limitDamping * std::min(vj, 0.0);
      else if (qj > l.upper)
        mobilityForces[l.u] += limitStiffness * (l.upper - qj) - limitDamping * std::max(vj, 0.0);
    }
  }
  // The joint-limit springs store energy, but nothing here reads the Force energy.
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0.0; }
};

}  // namespace romrl::detail
