#pragma once
// Definitions of SimbodyNativeSimulator. Included by simbody_native.hpp.
#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "romrl/robot/detail/urdf_simbody.hpp"
#include "romrl/sim/detail/control_tick.hpp"
#include "romrl/sim/simbody_native.hpp"

namespace romrl {

inline const char* toString(SimbodyIntegrator i) {
  switch (i) {
    case SimbodyIntegrator::RungeKuttaMerson: return "RungeKuttaMerson";
    case SimbodyIntegrator::SemiExplicitEuler2: return "SemiExplicitEuler2";
    case SimbodyIntegrator::SemiExplicitEulerFixed: return "SemiExplicitEulerFixed";
    case SimbodyIntegrator::RungeKutta3: return "RungeKutta3";
    case SimbodyIntegrator::RungeKuttaMersonFixed: return "RungeKuttaMersonFixed";
  }
  return "?";
}

namespace detail {

struct SimbodyNativeSystem {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  UrdfTree tree;
  SimTK::Force::DiscreteForces motors;
  SimTK::Constraint::Rod rods[2];
  struct Point {
    SimTK::MobilizedBody body;
    SimTK::Vec3 p;  // in the body frame
  } contact[4], toeOrigin[2], pelvis;
  SimTK::Vec3 normal;
  std::unique_ptr<SimTK::Integrator> integ;
  SimTK::State state;       // setState's assembled state
  SimTK::Vector mobForces;  // nv, motor torques by mobility
  SimTK::Matrix M;
  std::vector<int> motorU;  // v index per actuator
  long stepsBase = 0, realizationsBase = 0;
};

inline SimTK::MobilizedBody& mobodOfLink(UrdfTree& tree, const std::string& link, SimTK::Transform* X_BL) {
  const int li = tree.linkIndex(link);
  if (li < 0) throw std::runtime_error("SimbodyNativeSimulator: URDF has no link " + link);
  const auto& l = tree.links[static_cast<std::size_t>(li)];
  if (X_BL) *X_BL = l.X_BL;
  return tree.mobods[static_cast<std::size_t>(l.mobod)];
}

}  // namespace detail

template <class V>
SimbodyNativeSimulator<V>::SimbodyNativeSimulator(const Model& model, const SimbodyNativeOptions& options,
                                                  const std::string& urdfPath)
    : model_(model), opt_(options), sys_(std::make_unique<detail::SimbodyNativeSystem>()) {
  using namespace SimTK;
  auto& s = *sys_;
  std::set<std::string> weld;
  if (!V::kSprings)
    for (auto j : cassie::kSpringJoints) weld.insert(std::string(j));
  // The builder CassieModel uses: same bodies, same mobilizer order, same q/v layout.
  s.tree = detail::buildUrdfTree(urdfPath, weld, s.matter);
  auto& tree = s.tree;

  Force::Gravity(s.forces, s.matter, -ZAxis, 9.81);
  s.motors = Force::DiscreteForces(s.forces, s.matter);
  for (const auto& j : tree.joints) {
    auto& mb = tree.mobods[static_cast<std::size_t>(j.mobod)];
    if (opt_.jointDamping && j.damping > 0) Force::MobilityLinearDamper(s.forces, mb, MobilizerUIndex(0), j.damping);
    if constexpr (V::kSprings) {
      for (auto name : cassie::kSpringJoints)
        if (j.name == name)
          Force::MobilityLinearSpring(s.forces, mb, MobilizerQIndex(0),
                                      name.starts_with("knee") ? cassie::kKneeSpringStiffness
                                                               : cassie::kHeelSpringStiffness,
                                      0.0);
    }
  }
  const char* thigh[] = {"thigh_left", "thigh_right"};
  const char* heel[] = {"heel_spring_left", "heel_spring_right"};
  for (int k = 0; k < 2; ++k) {
    Transform Xt, Xh;
    auto& mt = detail::mobodOfLink(tree, thigh[k], &Xt);
    auto& mh = detail::mobodOfLink(tree, heel[k], &Xh);
    const auto& pt = k == 0 ? cassie::kRodOnThighLeft : cassie::kRodOnThighRight;
    const auto& ph = cassie::kRodOnHeelSpring;
    s.rods[k] = Constraint::Rod(mt, Xt * Vec3(pt[0], pt[1], pt[2]), mh, Xh * Vec3(ph[0], ph[1], ph[2]),
                                cassie::kAchillesLength);
  }
  // Ground: Simbody's half-space is x > 0 of its frame; x must point along −n, and the
  // plane is moved down by the sphere radius so that sphere penetration = point depth.
  const double g = opt_.incline;
  s.normal = Vec3(std::sin(g), 0.0, std::cos(g));
  const auto& c = opt_.contact;
  const double mu = c.friction >= 0 ? c.friction : (g != 0.0 ? cassie::kFrictionIncline : cassie::kFrictionFlat);
  const Transform X_GH(Rotation(Pi / 2 + g, YAxis), -c.radius * s.normal);
  const char* toe[] = {"toe_left", "toe_right"};
  for (int k = 0; k < 4; ++k) {
    Transform X;
    auto& mb = detail::mobodOfLink(tree, toe[k / 2], &X);
    const auto& p = k % 2 == 0 ? cassie::kToeFront : cassie::kToeRear;
    s.contact[k] = {mb, X * Vec3(p[0], p[1], p[2])};
    SmoothSphereHalfSpaceForce f(s.forces);
    f.setParameters(c.stiffness, c.dissipation, mu, mu, 0.0, c.transitionVelocity, c.constantContactForce,
                    c.hertzSmoothing, 50.0);
    f.setContactSphereBody(mb);
    f.setContactSphereLocationInBody(s.contact[k].p);
    f.setContactSphereRadius(c.radius);
    f.setContactHalfSpaceBody(s.matter.Ground());
    f.setContactHalfSpaceFrame(X_GH);
  }
  for (int k = 0; k < 2; ++k) {
    Transform X;
    auto& mb = detail::mobodOfLink(tree, toe[k], &X);
    s.toeOrigin[k] = {mb, X.p()};
  }
  {
    Transform X;
    auto& mb = detail::mobodOfLink(tree, "pelvis", &X);
    s.pelvis = {mb, X.p()};
  }
  s.system.realizeTopology();
  s.state = s.system.getDefaultState();
  const int nq = s.state.getNQ(), nu = s.state.getNU();
  if (nq != Model::kNq || nu != Model::kNv)
    throw std::runtime_error("SimbodyNativeSimulator: the URDF gives nq=" + std::to_string(nq) + ", nv=" +
                             std::to_string(nu) + ", the model has " + std::to_string(Model::kNq) + "/" +
                             std::to_string(Model::kNv));
  // Same builder, so the layout should agree; check it by name rather than trust it.
  for (const auto& j : tree.joints) {
    const auto& mb = tree.mobods[static_cast<std::size_t>(j.mobod)];
    if (mb.getFirstQIndex(s.state) != model.positionIndex(j.name) ||
        mb.getFirstUIndex(s.state) != model.velocityIndex(j.name))
      throw std::runtime_error("SimbodyNativeSimulator: joint " + j.name + " has another q/v index than in the model");
  }
  for (int i = 0; i < Model::kNu; ++i) s.motorU.push_back(model.actuatorVelocityIndex(i));
  s.mobForces.resize(nu);
  s.mobForces = 0;
  s.M.resize(nu, nu);
  q_ = model.neutralConfiguration();
  v_ = Eigen::VectorXd::Zero(Model::kNv);
  u_ = uCmd_ = Eigen::VectorXd::Zero(Model::kNu);
}

template <class V>
SimbodyNativeSimulator<V>::~SimbodyNativeSimulator() = default;

template <class V>
long SimbodyNativeSimulator<V>::steps() const {
  return sys_->integ ? sys_->integ->getNumStepsTaken() - sys_->stepsBase : 0;
}
template <class V>
long SimbodyNativeSimulator<V>::realizations() const {
  return sys_->integ ? sys_->integ->getNumRealizations() - sys_->realizationsBase : 0;
}

template <class V>
Outcome SimbodyNativeSimulator<V>::fail(Outcome o, const std::string& why) {
  outcome_ = o;
  message_ = why;
  return o;
}

template <class V>
Outcome SimbodyNativeSimulator<V>::setState(const Eigen::Ref<const Eigen::VectorXd>& q,
                                            const Eigen::Ref<const Eigen::VectorXd>& v, double time) {
  using namespace SimTK;
  auto& s = *sys_;
  outcome_ = Outcome::Running;
  message_.clear();
  maxRodErr_ = maxPen_ = 0;
  t_ = time;
  if (q.size() != Model::kNq || v.size() != Model::kNv || !q.allFinite() || !v.allFinite() || !std::isfinite(time))
    return fail(Outcome::Diverged, "setState: wrong size or not finite");
  try {
    s.state = s.system.getDefaultState();
    s.state.setTime(time);
    for (int i = 0; i < Model::kNq; ++i) s.state.updQ()[i] = q[i];
    for (int i = 0; i < Model::kNv; ++i) s.state.updU()[i] = v[i];
    s.mobForces = 0;
    s.motors.setAllMobilityForces(s.state, s.mobForces);
    s.system.realize(s.state, Stage::Position);
    s.system.project(s.state, 1e-10);
    switch (opt_.integrator) {
      case SimbodyIntegrator::RungeKuttaMerson:
        s.integ = std::make_unique<RungeKuttaMersonIntegrator>(s.system);
        break;
      case SimbodyIntegrator::SemiExplicitEuler2:
        s.integ = std::make_unique<SemiExplicitEuler2Integrator>(s.system);
        break;
      case SimbodyIntegrator::RungeKutta3:
        s.integ = std::make_unique<RungeKutta3Integrator>(s.system);
        break;
      case SimbodyIntegrator::SemiExplicitEulerFixed:
        s.integ = std::make_unique<SemiExplicitEulerIntegrator>(s.system, opt_.fixedStep);
        break;
      case SimbodyIntegrator::RungeKuttaMersonFixed:
        s.integ = std::make_unique<RungeKuttaMersonIntegrator>(s.system);
        s.integ->setFixedStepSize(opt_.fixedStep);
        break;
    }
    s.integ->setAccuracy(opt_.accuracy);
    s.integ->setConstraintTolerance(opt_.accuracy);
    if (opt_.integrator != SimbodyIntegrator::SemiExplicitEulerFixed &&
        opt_.integrator != SimbodyIntegrator::RungeKuttaMersonFixed)
      s.integ->setMinimumStepSize(opt_.minimumStep);
    s.integ->setMaximumStepSize(opt_.controlPeriod);
    s.integ->initialize(s.state);
    s.stepsBase = s.integ->getNumStepsTaken();
    s.realizationsBase = s.integ->getNumRealizations();
  } catch (const std::exception& e) {
    return fail(Outcome::Diverged, std::string("setState: Simbody: ") + e.what());
  }
  readState();
  return checkOutcome();
}

template <class V>
void SimbodyNativeSimulator<V>::readState() {
  const SimTK::State& st = sys_->integ->getState();
  for (int i = 0; i < Model::kNq; ++i) q_[i] = st.getQ()[i];
  for (int i = 0; i < Model::kNv; ++i) v_[i] = st.getU()[i];
  t_ = st.getTime();
}

template <class V>
Outcome SimbodyNativeSimulator<V>::checkOutcome() {
  using namespace SimTK;
  auto& s = *sys_;
  if (!q_.allFinite() || !v_.allFinite()) return fail(Outcome::Diverged, "state is not finite");
  if (v_.cwiseAbs().maxCoeff() > opt_.maxSpeed) return fail(Outcome::Diverged, "speed beyond maxSpeed");
  const State& st = s.integ->getState();
  try {
    s.system.realize(st, Stage::Position);
    for (auto& r : s.rods) maxRodErr_ = std::max(maxRodErr_, std::abs(r.getPositionError(st)));
    for (const auto& c : s.contact)
      maxPen_ = std::max(maxPen_, -dot(s.normal, c.body.findStationLocationInGround(st, c.p)));
    const double zPelvis = s.pelvis.body.findStationLocationInGround(st, s.pelvis.p)[2];
    for (const auto& t : s.toeOrigin)
      if (zPelvis - t.body.findStationLocationInGround(st, t.p)[2] < opt_.fallHeight)
        return fail(Outcome::Fallen, "pelvis within fallHeight of a toe");
  } catch (const std::exception& e) {
    return fail(Outcome::Diverged, std::string("Simbody: ") + e.what());
  }
  if (!(maxRodErr_ <= opt_.rodTolerance)) return fail(Outcome::Diverged, "rod error beyond rodTolerance");
  return Outcome::Running;
}

template <class V>
Outcome SimbodyNativeSimulator<V>::advance(double tTick) {
  using namespace SimTK;
  auto& s = *sys_;
  try {
    // Zero-order hold: the new torques enter as a discrete state change, after which
    // Simbody's integrators must be reinitialized (a restart for multistep methods).
    State& as = s.integ->updAdvancedState();
    for (int i = 0; i < Model::kNu; ++i) s.mobForces[s.motorU[static_cast<std::size_t>(i)]] = u_[i];
    s.motors.setAllMobilityForces(as, s.mobForces);
    s.integ->reinitialize(Stage::Dynamics, false);
    // stepTo returns early once after a reinitialization (StartOfContinuousInterval);
    // the rest of the interval is bounded by the minimum step size.
    for (int tries = 0; tries < 8 && s.integ->getTime() < tTick - 1e-12; ++tries) {
      s.integ->stepTo(tTick, tTick);
      if (s.integ->isSimulationOver())
        return fail(Outcome::Diverged, std::string("Simbody integrator stopped: ") +
                                           SimTK::Integrator::getTerminationReasonString(s.integ->getTerminationReason()));
    }
    if (s.integ->getTime() < tTick - 1e-9) return fail(Outcome::Diverged, "Simbody integrator did not reach the tick");
  } catch (const std::exception& e) {
    return fail(Outcome::Diverged, std::string("Simbody: ") + e.what());
  } catch (...) {
    return fail(Outcome::Diverged, "Simbody threw");
  }
  readState();
  return checkOutcome();
}

template <class V>
template <class Controller>
Outcome SimbodyNativeSimulator<V>::stepTo(double tEnd, Controller&& controller) {
  if (outcome_ != Outcome::Running || !sys_->integ) return outcome_;
  if (!std::isfinite(tEnd)) return fail(Outcome::Diverged, "end time is not finite");
  const double period = opt_.controlPeriod;
  const double t0 = t_;
  const long ticks = std::max(0L, static_cast<long>(std::floor((tEnd - t_) / period + 1e-9)));
  Eigen::VectorXd u = uCmd_;
  for (long k = 0; k < ticks; ++k) {
    u = uCmd_;
    if (std::string why; !detail::runControlTick(controller, t_, q_, v_, u, why)) return fail(Outcome::Diverged, why);
    uCmd_ = u;
    u_ = u;
    if (opt_.saturate) u_ = u_.cwiseMax(-model_.torqueLimits()).cwiseMin(model_.torqueLimits());
    for (int i = 0; i < Model::kNu; ++i)
      if (!std::isfinite(u_[i])) u_[i] = 0.0;
    if (advance(t0 + static_cast<double>(k + 1) * period) != Outcome::Running) return outcome_;
  }
  return outcome_;
}

template <class V>
void SimbodyNativeSimulator<V>::massMatrix(const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Ref<Eigen::MatrixXd> M) {
  auto& s = *sys_;
  SimTK::State st = s.system.getDefaultState();
  for (int i = 0; i < Model::kNq; ++i) st.updQ()[i] = q[i];
  s.system.realize(st, SimTK::Stage::Position);
  s.matter.calcM(st, s.M);
  for (int i = 0; i < Model::kNv; ++i)
    for (int j = 0; j < Model::kNv; ++j) M(i, j) = s.M(i, j);
}

}  // namespace romrl
