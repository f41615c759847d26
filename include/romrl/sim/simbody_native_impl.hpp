#pragma once
// Definitions of SimbodyNativeSimulator. Included by simbody_native.hpp.
#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "romrl/core/field_count.hpp"
#include "romrl/robot/detail/urdf_simbody.hpp"
#include "romrl/sim/detail/control_tick.hpp"
#include "romrl/sim/detail/simbody_project_forces.hpp"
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

inline SimbodyNativeOptions SimbodyNativeOptions::likeForLike(const SimulatorOptions& sim, double accuracy) {
  // Every field of SimulatorOptions is copied below or named here with the reason it is not:
  // timeStep, integrator, springImplicitness and rodProjectionThreshold belong to the
  // project's own step (Simbody integrates with RungeKuttaMerson at `accuracy`); stopOnFall:
  // a Simbody rollout always ends at a fall.
  static_assert(fieldCount<SimulatorOptions>() == 18,
                "SimulatorOptions gained or lost a field: copy it in likeForLike (and mujocoOptionsFor, "
                "sim/simulator_kind.hpp), or say there why it is not");
  SimbodyNativeOptions o;
  o.incline = sim.incline;
  o.controlPeriod = sim.controlPeriod;
  o.integrator = SimbodyIntegrator::RungeKuttaMerson;
  o.accuracy = accuracy;
  o.contactModel = SimbodyContactModel::ProjectPoint;
  o.pointContact = sim.contact;
  o.contactEnabled = sim.contactEnabled;
  o.reflectedInertia = true;
  o.jointLimits = sim.jointLimits;
  o.limitStiffness = sim.limitStiffness;
  o.limitDamping = sim.limitDamping;
  o.gravity = sim.gravity;
  o.jointDamping = sim.jointDamping;
  o.saturate = sim.saturate;
  o.rodTolerance = sim.rodTolerance;
  o.fallHeight = sim.fallHeight;
  o.maxSpeed = sim.maxSpeed;
  return o;
}

namespace detail {

struct SimbodyNativeSystem {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  UrdfTree tree;
  SimTK::Force::DiscreteForces motors;
  SimTK::Constraint::Rod rods[2];
  using Point = SimbodyStation;
  Point contact[4], toeOrigin[2], pelvis;
  const ProjectForceLaws* laws = nullptr;  // owned by its Force::Custom
  struct Rotor {
    SimTK::MobilizedBody body;
    int jointQ, jointU, q, u;  // the motor joint's and the rotor's own indices
  };
  std::vector<Rotor> rotors;
  SimTK::Vec3 normal;
  std::unique_ptr<SimTK::Integrator> integ;
  SimTK::State state;       // setState's assembled state
  SimTK::State scratch;     // acceleration() and massMatrix()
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
  auto& s = *sys_;
  std::set<std::string> weld;
  if (!V::kSprings)
    for (auto j : cassie::kSpringJoints) weld.insert(std::string(j));
  // The builder CassieModel uses: same bodies, same mobilizer order, same q/v layout.
  s.tree = detail::buildUrdfTree(urdfPath, weld, s.matter);
  addJointForces();
  addRods();
  addGround();
  addRotors();
  finishLayout();
  q_ = model.neutralConfiguration();
  v_ = Eigen::VectorXd::Zero(Model::kNv);
  u_ = uCmd_ = Eigen::VectorXd::Zero(Model::kNu);
}

// Gravity, the motors' discrete forces, joint damping and the leaf springs.
template <class V>
void SimbodyNativeSimulator<V>::addJointForces() {
  using namespace SimTK;
  auto& s = *sys_;
  auto& tree = s.tree;
  if (opt_.gravity) Force::Gravity(s.forces, s.matter, -ZAxis, 9.81);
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
}

// The achilles rods: Simbody's own distance constraints (the four-bar closures).
template <class V>
void SimbodyNativeSimulator<V>::addRods() {
  using namespace SimTK;
  auto& s = *sys_;
  auto& tree = s.tree;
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
}

// The ground: Simbody's smooth spheres, or the project's point contact and joint limits
// as a custom force; the toe points the outcome checks read.
template <class V>
void SimbodyNativeSimulator<V>::addGround() {
  using namespace SimTK;
  const Model& model = model_;
  auto& s = *sys_;
  auto& tree = s.tree;
  // Ground: Simbody's half-space is x > 0 of its frame; x must point along −n, and the
  // plane is moved down by the sphere radius so that sphere penetration = point depth.
  const double g = opt_.incline;
  s.normal = Vec3(std::sin(g), 0.0, std::cos(g));
  const auto& c = opt_.contact;
  const bool sphere = opt_.contactModel == SimbodyContactModel::SmoothSphere;
  const double muSet = sphere ? c.friction : opt_.pointContact.friction;
  const double mu = muSet >= 0 ? muSet : (g != 0.0 ? cassie::kFrictionIncline : cassie::kFrictionFlat);
  const Transform X_GH(Rotation(Pi / 2 + g, YAxis), -c.radius * s.normal);
  const char* toe[] = {"toe_left", "toe_right"};
  for (int k = 0; k < 4; ++k) {
    Transform X;
    auto& mb = detail::mobodOfLink(tree, toe[k / 2], &X);
    const auto& p = k % 2 == 0 ? cassie::kToeFront : cassie::kToeRear;
    s.contact[k] = {mb, X * Vec3(p[0], p[1], p[2])};
    if (!sphere || !opt_.contactEnabled) continue;
    SmoothSphereHalfSpaceForce f(s.forces);
    f.setParameters(c.stiffness, c.dissipation, mu, mu, 0.0, c.transitionVelocity, c.constantContactForce,
                    c.hertzSmoothing, 50.0);
    f.setContactSphereBody(mb);
    f.setContactSphereLocationInBody(s.contact[k].p);
    f.setContactSphereRadius(c.radius);
    f.setContactHalfSpaceBody(s.matter.Ground());
    f.setContactHalfSpaceFrame(X_GH);
  }
  if (!sphere || opt_.jointLimits) {
    auto* laws = new detail::ProjectForceLaws;
    laws->contactEnabled = !sphere && opt_.contactEnabled;
    laws->contact = opt_.pointContact;
    laws->mu = mu;
    laws->normal = s.normal;
    for (int k = 0; k < 4; ++k) laws->points[static_cast<std::size_t>(k)] = s.contact[k];
    if (opt_.jointLimits)
      for (const auto& j : tree.joints)
        if (j.hasLimits) laws->limits.push_back({model.positionIndex(j.name), model.velocityIndex(j.name), j.lower, j.upper});
    laws->limitStiffness = opt_.limitStiffness;
    laws->limitDamping = opt_.limitDamping;
    s.laws = laws;
    Force::Custom(s.forces, laws);  // takes ownership
  }
  for (int k = 0; k < 2; ++k) {
    Transform X;
    auto& mb = detail::mobodOfLink(tree, toe[k], &X);
    s.toeOrigin[k] = {mb, X.p()};
  }
}

// Reflected motor inertia as rotors coupled 1:1 to their joints.
template <class V>
void SimbodyNativeSimulator<V>::addRotors() {
  using namespace SimTK;
  const Model& model = model_;
  auto& s = *sys_;
  auto& tree = s.tree;
  if (opt_.reflectedInertia) {
    // A rotor on a Ground pin spins only about its own axis: its kinetic energy is
    // ½·a·q̇_rotor², and the 1:1 coupler makes that ½·a·q̇_joint², M's diagonal armature.
    // Its mass sits on the fixed axis (no motion, no gravity effect on the robot); the
    // off-axis inertia a/2 only satisfies Simbody's triangle inequality and never moves.
    for (int i = 0; i < Model::kNu; ++i) {
      const auto& m = cassie::kMotors[static_cast<std::size_t>(i)];
      const double a = m.reflectedInertia;
      MobilizedBody::Pin rotor(s.matter.Ground(), Transform(),
                               Body::Rigid(MassProperties(1.0, Vec3(0), Inertia(0.5 * a, 0.5 * a, a))), Transform());
      const int ji = tree.jointIndex(std::string(m.joint));
      if (ji < 0) throw std::runtime_error("SimbodyNativeSimulator: URDF has no motor joint " + std::string(m.joint));
      auto& joint = tree.mobods[static_cast<std::size_t>(tree.joints[static_cast<std::size_t>(ji)].mobod)];
      Vector coef(3);
      coef[0] = 1.0;
      coef[1] = -1.0;
      coef[2] = 0.0;
      std::vector<MobilizedBodyIndex> bodies{rotor.getMobilizedBodyIndex(), joint.getMobilizedBodyIndex()};
      std::vector<MobilizerQIndex> coords{MobilizerQIndex(0), MobilizerQIndex(0)};
      Constraint::CoordinateCoupler(s.matter, new Function::Linear(coef), bodies, coords);
      s.rotors.push_back({rotor, model.positionIndex(m.joint), model.velocityIndex(m.joint), -1, -1});
    }
  }
}

// Topology, the default state, and a check that the q/v layout is the model's.
template <class V>
void SimbodyNativeSimulator<V>::finishLayout() {
  using namespace SimTK;
  const Model& model = model_;
  auto& s = *sys_;
  auto& tree = s.tree;
  {
    Transform X;
    auto& mb = detail::mobodOfLink(tree, "pelvis", &X);
    s.pelvis = {mb, X.p()};
  }
  s.system.realizeTopology();
  s.state = s.system.getDefaultState();
  const int nr = static_cast<int>(s.rotors.size());
  const int nq = s.state.getNQ() - nr, nu = s.state.getNU() - nr;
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
  for (auto& r : s.rotors) {
    r.q = r.body.getFirstQIndex(s.state);
    r.u = r.body.getFirstUIndex(s.state);
    if (r.q < Model::kNq || r.u < Model::kNv)
      throw std::runtime_error("SimbodyNativeSimulator: a rotor coordinate lies inside the model's layout");
  }
  for (int i = 0; i < Model::kNu; ++i) s.motorU.push_back(model.actuatorVelocityIndex(i));
  s.mobForces.resize(nu + nr);
  s.mobForces = 0;
  s.M.resize(nu + nr, nu + nr);
  s.scratch = s.state;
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
  const bool fixed = opt_.integrator == SimbodyIntegrator::SemiExplicitEulerFixed ||
                     opt_.integrator == SimbodyIntegrator::RungeKuttaMersonFixed;
  if (!(opt_.controlPeriod > opt_.minimumStep) || !std::isfinite(opt_.controlPeriod) || !(opt_.accuracy > 0.0) ||
      (fixed && !(opt_.fixedStep > 0.0)))
    return fail(Outcome::Diverged, "setState: controlPeriod must exceed minimumStep; accuracy (and a fixed step) must be > 0");
  try {
    s.state = s.system.getDefaultState();
    s.state.setTime(time);
    for (int i = 0; i < Model::kNq; ++i) s.state.updQ()[i] = q[i];
    for (int i = 0; i < Model::kNv; ++i) s.state.updU()[i] = v[i];
    for (const auto& r : s.rotors) {
      s.state.updQ()[r.q] = q[r.jointQ];
      s.state.updU()[r.u] = v[r.jointU];
    }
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
  SimTK::State& st = s.scratch;
  for (int i = 0; i < Model::kNq; ++i) st.updQ()[i] = q[i];
  for (const auto& r : s.rotors) st.updQ()[r.q] = q[r.jointQ];
  s.system.realize(st, SimTK::Stage::Position);
  s.matter.calcM(st, s.M);
  // Tᵀ M T with T: model speeds → all speeds (identity, plus rotor u = joint u).
  const int n = Model::kNv;
  Eigen::MatrixXd full(s.M.nrow(), s.M.ncol());
  for (int i = 0; i < s.M.nrow(); ++i)
    for (int j = 0; j < s.M.ncol(); ++j) full(i, j) = s.M(i, j);
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(full.rows(), n);
  T.topRows(n).setIdentity();
  for (const auto& r : s.rotors) T(r.u, r.jointU) = 1.0;
  M = T.transpose() * full * T;
}

template <class V>
bool SimbodyNativeSimulator<V>::acceleration(const Eigen::Ref<const Eigen::VectorXd>& q,
                                             const Eigen::Ref<const Eigen::VectorXd>& v,
                                             const Eigen::Ref<const Eigen::VectorXd>& u,
                                             Eigen::Ref<Eigen::VectorXd> vdot) {
  using namespace SimTK;
  auto& s = *sys_;
  try {
    State& st = s.scratch;
    for (int i = 0; i < Model::kNq; ++i) st.updQ()[i] = q[i];
    for (int i = 0; i < Model::kNv; ++i) st.updU()[i] = v[i];
    for (const auto& r : s.rotors) {
      st.updQ()[r.q] = q[r.jointQ];
      st.updU()[r.u] = v[r.jointU];
    }
    Eigen::VectorXd uu = u;
    if (opt_.saturate) uu = uu.cwiseMax(-model_.torqueLimits()).cwiseMin(model_.torqueLimits());
    Vector f(st.getNU(), 0.0);
    for (int i = 0; i < Model::kNu; ++i) f[s.motorU[static_cast<std::size_t>(i)]] = std::isfinite(uu[i]) ? uu[i] : 0.0;
    s.motors.setAllMobilityForces(st, f);
    s.system.realize(st, Stage::Acceleration);
    for (int i = 0; i < Model::kNv; ++i) vdot[i] = st.getUDot()[i];
  } catch (const std::exception&) {
    return false;
  }
  return true;
}

template <class V>
Eigen::Matrix<double, 3, 4> SimbodyNativeSimulator<V>::contactForces() const {
  Eigen::Matrix<double, 3, 4> F = Eigen::Matrix<double, 3, 4>::Zero();
  const auto& s = *sys_;
  if (!s.laws || !s.integ) return F;
  const SimTK::State& st = s.integ->getState();
  s.system.realize(st, SimTK::Stage::Velocity);
  for (int i = 0; i < 4; ++i) {
    const SimTK::Vec3 f = s.laws->contactForce(st, i);
    F.col(i) << f[0], f[1], f[2];
  }
  return F;
}

template <class V>
int SimbodyNativeSimulator<V>::rotors() const {
  return static_cast<int>(sys_->rotors.size());
}

}  // namespace romrl
