#pragma once
// Definitions of MujocoSimulator. Included by mujoco.hpp.
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>

#include "romrl/sim/detail/control_tick.hpp"
#include "romrl/sim/detail/mujoco_mjcf.hpp"
#include "romrl/sim/detail/mujoco_state_map.hpp"
#include "romrl/sim/mujoco.hpp"

namespace romrl {

inline const char* toString(MujocoIntegrator i) {
  switch (i) {
    case MujocoIntegrator::Euler: return "Euler";
    case MujocoIntegrator::Implicit: return "implicit";
    case MujocoIntegrator::RungeKutta4: return "RK4";
  }
  return "?";
}
inline const char* toString(MujocoCone c) { return c == MujocoCone::Elliptic ? "elliptic" : "pyramidal"; }

inline std::string MujocoOptions::validate() const {
  auto finitePositive = [](double x) { return std::isfinite(x) && x > 0.0; };
  if (!finitePositive(timeStep)) return "time step must be finite and > 0";
  if (!finitePositive(controlPeriod) || controlPeriod < timeStep) return "control period must be finite and ≥ the time step";
  const double n = controlPeriod / timeStep;
  if (std::abs(n - std::round(n)) > 1e-9 * n) return "the time step must divide the control period";
  if (!std::isfinite(incline)) return "incline must be finite";
  if (!finitePositive(contactRadius)) return "contact radius must be finite and > 0";
  if (iterations < 1) return "solver iterations must be ≥ 1";
  return {};
}

namespace detail {

// MuJoCo's model and two data blocks (the rollout's and a scratch one for the checks).
struct MujocoSystem {
  MujocoMjcf mjcf;
  mjModel* m = nullptr;
  mjData* d = nullptr;
  mjData* scratch = nullptr;
  MujocoStateMap map;
  int rod[2] = {-1, -1};       // tendon ids
  int toeGeom[4] = {-1, -1, -1, -1};
  int pelvis = -1, toe[2] = {-1, -1};
  std::vector<int> checkBodies;  // non-foot bodies whose origins must stay above the ground
  int badAccWarnings = 0;
  Eigen::MatrixXd Mmj, T;      // nv × nv
  Eigen::VectorXd h;
  ~MujocoSystem() {
    if (scratch) mj_deleteData(scratch);
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }
};

// Compiles MJCF text through MuJoCo's virtual file system (no file on disk). MuJoCo's XML
// compiler keeps global state (the last model, for mj_saveLastXML): one compile at a time,
// as the environments of a threaded evaluation build their simulators concurrently.
inline mjModel* compileMjcf(const std::string& xml) {
  static std::mutex mutex;
  const std::lock_guard<std::mutex> lock(mutex);
  auto vfs = std::make_unique<mjVFS>();  // ~2 MB of fixed arrays: on the heap
  mj_defaultVFS(vfs.get());
  const char* name = "romrl_cassie.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0)
    throw std::runtime_error("MujocoSimulator: cannot make the MJCF file in MuJoCo's VFS");
  const int f = mj_findFileVFS(vfs.get(), name);
  std::copy(xml.begin(), xml.end(), static_cast<char*>(vfs->filedata[f]));
  char err[1000] = "";
  mjModel* m = mj_loadXML(name, vfs.get(), err, sizeof err);
  mj_deleteVFS(vfs.get());
  if (!m) throw std::runtime_error(std::string("MujocoSimulator: MuJoCo rejects the generated model: ") + err);
  return m;
}

}  // namespace detail

template <class V>
MujocoSimulator<V>::MujocoSimulator(const Model& model, const MujocoOptions& options, const std::string& urdfPath)
    : model_(model), opt_(options), data_(model.makeData()), sys_(std::make_unique<detail::MujocoSystem>()) {
  auto& s = *sys_;
  std::set<std::string> weld;
  if (!V::kSprings)
    for (auto j : cassie::kSpringJoints) weld.insert(std::string(j));
  const double step = opt_.timeStep > 0.0 && std::isfinite(opt_.timeStep) ? opt_.timeStep : 1.0e-3;
  MujocoOptions gen = opt_;
  gen.timeStep = step;  // validate() reports a bad one in setState
  if (!(gen.contactRadius > 0.0)) gen.contactRadius = 0.005;
  s.mjcf = detail::generateMujocoMjcf(model, gen, urdfPath, weld);
  s.m = detail::compileMjcf(s.mjcf.xml);
  s.d = mj_makeData(s.m);
  s.scratch = mj_makeData(s.m);
  s.map = detail::MujocoStateMap(s.m, model);
  // The rods: MuJoCo's tendon equality holds length − length(qpos0) at polycoef[0].
  for (int k = 0; k < 2; ++k) {
    s.rod[k] = mj_name2id(s.m, mjOBJ_TENDON, detail::kMjRodTendon[k]);
    const int e = mj_name2id(s.m, mjOBJ_EQUALITY, detail::kMjRodTendon[k]);
    if (s.rod[k] < 0 || e < 0) throw std::runtime_error("MujocoSimulator: the rod tendons are missing");
    s.m->eq_data[e * mjNEQDATA] = cassie::kAchillesLength - s.m->tendon_length0[s.rod[k]];
  }
  for (int k = 0; k < 4; ++k) s.toeGeom[k] = mj_name2id(s.m, mjOBJ_GEOM, detail::kMjToeGeom[k]);
  s.pelvis = mj_name2id(s.m, mjOBJ_BODY, model.bodyName(model.pelvisBody()).c_str());
  for (int k = 0; k < 2; ++k) s.toe[k] = mj_name2id(s.m, mjOBJ_BODY, model.bodyName(model.toeBody(sideAt(k))).c_str());
  if (s.pelvis < 0 || s.toe[0] < 0 || s.toe[1] < 0) throw std::runtime_error("MujocoSimulator: pelvis or toe body missing");
  // The non-foot link origins romrl::Simulator checks against the ground.
  const char* bodies[] = {"pelvis", "yaw_left", "yaw_right", "hip_left", "hip_right", "thigh_left", "thigh_right",
                          "knee_left", "knee_right", "shin_left", "shin_right", "tarsus_left", "tarsus_right"};
  for (const char* b : bodies) {
    const int id = mj_name2id(s.m, mjOBJ_BODY, b);
    if (id >= 0) s.checkBodies.push_back(id);
  }
  mu_ = opt_.friction >= 0 ? opt_.friction : (opt_.incline == 0.0 ? cassie::kFrictionFlat : cassie::kFrictionIncline);
  s.Mmj.resize(kNv, kNv);
  s.T.resize(kNv, kNv);
  s.h.resize(kNv);
  q_ = model.neutralConfiguration();
  v_ = Eigen::VectorXd::Zero(kNv);
  u_ = uCmd_ = uTick_ = Eigen::VectorXd::Zero(kNu);
}

template <class V>
MujocoSimulator<V>::~MujocoSimulator() = default;

template <class V>
const std::string& MujocoSimulator<V>::mjcf() const {
  return sys_->mjcf.xml;
}
template <class V>
const mjModel_* MujocoSimulator<V>::mujocoModel() const {
  return sys_->m;
}
template <class V>
const mjData_* MujocoSimulator<V>::mujocoData() const {
  return sys_->d;
}

template <class V>
Outcome MujocoSimulator<V>::fail(Outcome o, const std::string& why) {
  outcome_ = o;
  message_ = why;
  return o;
}

template <class V>
double MujocoSimulator<V>::rodError() const {
  const auto& s = *sys_;
  return std::max(std::abs(s.d->ten_length[s.rod[0]] - cassie::kAchillesLength),
                  std::abs(s.d->ten_length[s.rod[1]] - cassie::kAchillesLength));
}

// Newton steps on the rod error (minimum-norm in the joint speeds), then v onto the
// tangent, with the model's own constraint: MuJoCo starts from a closed four-bar.
template <class V>
bool MujocoSimulator<V>::project() {
  Eigen::MatrixXd G(2, kNv);
  for (int it = 0; it < 8; ++it) {
    model_.setState(data_, q_, v_);
    const Eigen::Vector2d phi = model_.loopConstraintError(data_);
    if (!phi.allFinite()) return false;
    if (phi.cwiseAbs().maxCoeff() < 1e-12) break;
    model_.loopConstraintJacobian(data_, G);
    const Eigen::VectorXd dq = -G.transpose() * (G * G.transpose()).ldlt().solve(phi);
    for (int i = 6; i < kNv; ++i) q_[i + 1] += dq[i];
  }
  model_.setState(data_, q_, v_);
  model_.loopConstraintJacobian(data_, G);
  v_ -= G.transpose() * (G * G.transpose()).ldlt().solve(G * v_);
  return model_.loopConstraintError(data_).cwiseAbs().maxCoeff() < 1e-8;
}

template <class V>
Outcome MujocoSimulator<V>::setState(const Eigen::Ref<const Eigen::VectorXd>& q,
                                     const Eigen::Ref<const Eigen::VectorXd>& v, double time) {
  auto& s = *sys_;
  outcome_ = Outcome::Running;
  message_.clear();
  maxRodErr_ = maxPen_ = 0;
  steps_ = 0;
  t_ = time;
  if (std::string why = opt_.validate(); !why.empty()) return fail(Outcome::Diverged, "invalid options: " + why);
  if (q.size() != kNq || v.size() != kNv || !q.allFinite() || !v.allFinite() || !std::isfinite(time))
    return fail(Outcome::Diverged, "setState: wrong size or not finite");
  q_ = q;
  v_ = v;
  const double qn = q_.head<4>().norm();
  if (!(qn > 1e-12)) return fail(Outcome::Diverged, "setState: zero quaternion");
  q_.head<4>() /= qn;
  if (!project()) return fail(Outcome::Diverged, "setState: cannot close the rods");
  mj_resetData(s.m, s.d);
  s.map.toMujoco(q_, v_, s.d->qpos, s.d->qvel);
  s.d->time = time;
  mj_forward(s.m, s.d);
  s.badAccWarnings = s.d->warning[mjWARN_BADQACC].number;
  readState();
  return checkOutcome();
}

template <class V>
void MujocoSimulator<V>::readState() {
  const auto& s = *sys_;
  s.map.fromMujoco(s.d->qpos, s.d->qvel, q_, v_);
  t_ = s.d->time;
}

template <class V>
void MujocoSimulator<V>::applyControl() {
  u_ = uCmd_;
  for (int i = 0; i < kNu; ++i)
    if (!std::isfinite(u_[i])) u_[i] = 0.0;
  if (opt_.saturate) u_ = u_.cwiseMax(-model_.torqueLimits()).cwiseMin(model_.torqueLimits());
  for (int i = 0; i < kNu; ++i) sys_->d->ctrl[i] = u_[i];  // actuators in kMotors order
}

template <class V>
Outcome MujocoSimulator<V>::checkOutcome() {
  const auto& s = *sys_;
  const mjData* d = s.d;
  if (d->warning[mjWARN_BADQACC].number != s.badAccWarnings)
    return fail(Outcome::Diverged, "MuJoCo: bad qacc (the data were reset)");
  if (!q_.allFinite() || !v_.allFinite()) return fail(Outcome::Diverged, "state is not finite");
  if (v_.cwiseAbs().maxCoeff() > opt_.maxSpeed) return fail(Outcome::Diverged, "speed beyond the bound");
  const double rod = rodError();
  maxRodErr_ = std::max(maxRodErr_, rod);
  if (!(rod <= opt_.rodTolerance)) return fail(Outcome::Diverged, "rod error beyond rodTolerance");
  const Eigen::Vector3d n(std::sin(opt_.incline), 0.0, std::cos(opt_.incline));
  auto height = [&](const double* p) { return n[0] * p[0] + n[1] * p[1] + n[2] * p[2]; };
  for (int k = 0; k < 4; ++k)
    if (s.toeGeom[k] >= 0) maxPen_ = std::max(maxPen_, -height(d->geom_xpos + 3 * s.toeGeom[k]));
  const double zp = d->xpos[3 * s.pelvis + 2];
  for (int k = 0; k < 2; ++k)
    if (opt_.stopOnFall && zp - d->xpos[3 * s.toe[k] + 2] < opt_.fallHeight)
      return fail(Outcome::Fallen, "pelvis too close to a toe");
  if (opt_.contactEnabled && opt_.stopOnFall)
    for (int b : s.checkBodies)
      if (height(d->xpos + 3 * b) < 0) return fail(Outcome::Fallen, std::string("body ") + mj_id2name(s.m, mjOBJ_BODY, b) + " touches the ground");
  return Outcome::Running;
}

template <class V>
template <class Controller>
Outcome MujocoSimulator<V>::stepTo(double tEnd, Controller&& controller) {
  if (outcome_ != Outcome::Running) return outcome_;
  if (!std::isfinite(tEnd)) return fail(Outcome::Diverged, "end time is not finite");
  auto& s = *sys_;
  const double period = opt_.controlPeriod;
  const int substeps = std::max(1, static_cast<int>(std::lround(period / opt_.timeStep)));
  const double t0 = t_;
  const long ticks = std::max(0L, static_cast<long>(std::floor((tEnd - t_) / period + 1e-9)));
  Eigen::VectorXd& u = uTick_;  // storage of its own: no allocation per tick
  for (long k = 0; k < ticks; ++k) {
    u = uCmd_;
    if (std::string why; !detail::runControlTick(controller, t_, q_, v_, u, why)) return fail(Outcome::Diverged, why);
    uCmd_ = u;
    applyControl();
    for (int i = 0; i < substeps; ++i) {
      mj_step(s.m, s.d);
      ++steps_;
      readState();
      if (checkOutcome() != Outcome::Running) return outcome_;
    }
    // Ticks on the grid t0 + k·period, as the other simulators (no drift of the sum).
    s.d->time = t0 + static_cast<double>(k + 1) * period;
    t_ = s.d->time;
  }
  return outcome_;
}

template <class V>
void MujocoSimulator<V>::massMatrix(const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Ref<Eigen::MatrixXd> M) {
  auto& s = *sys_;
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(kNv);
  s.map.toMujoco(q, v, s.scratch->qpos, s.scratch->qvel);
  mj_forward(s.m, s.scratch);
  mj_fullM(s.m, s.Mmj.data(), s.scratch->qM);  // symmetric: row- or column-major alike
  s.map.velocityMap(q, s.T);
  M = s.T.transpose() * s.Mmj * s.T;
}

template <class V>
void MujocoSimulator<V>::biasForces(const Eigen::Ref<const Eigen::VectorXd>& q,
                                    const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::Ref<Eigen::VectorXd> h) {
  auto& s = *sys_;
  s.map.toMujoco(q, v, s.scratch->qpos, s.scratch->qvel);
  mj_forward(s.m, s.scratch);
  for (int i = 0; i < kNv; ++i) s.h[i] = s.scratch->qfrc_bias[i] - s.scratch->qfrc_passive[i];
  s.map.velocityMap(q, s.T);
  h = s.T.transpose() * s.h;
}

template <class V>
void MujocoSimulator<V>::acceleration(const Eigen::Ref<const Eigen::VectorXd>& q,
                                      const Eigen::Ref<const Eigen::VectorXd>& v,
                                      const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> vdot) {
  auto& s = *sys_;
  s.map.toMujoco(q, v, s.scratch->qpos, s.scratch->qvel);
  for (int i = 0; i < kNu; ++i) {
    double ui = std::isfinite(u[i]) ? u[i] : 0.0;
    if (opt_.saturate) ui = std::clamp(ui, -model_.torqueLimits()[i], model_.torqueLimits()[i]);
    s.scratch->ctrl[i] = ui;
  }
  mj_forward(s.m, s.scratch);
  s.map.accelerationFromMujoco(q, s.scratch->qacc, vdot);
}

template <class V>
Eigen::Matrix<double, 3, 4> MujocoSimulator<V>::contactForces() const {
  Eigen::Matrix<double, 3, 4> F = Eigen::Matrix<double, 3, 4>::Zero();
  const auto& s = *sys_;
  for (int c = 0; c < s.d->ncon; ++c) {
    const mjContact& con = s.d->contact[c];
    int k = -1;
    for (int i = 0; i < 4; ++i)
      if (con.geom1 == s.toeGeom[i] || con.geom2 == s.toeGeom[i]) k = i;
    if (k < 0) continue;
    mjtNum f[6];
    mj_contactForce(s.m, s.d, c, f);  // contact frame: rows normal (geom1 → geom2), tangents
    Eigen::Vector3d w = Eigen::Vector3d::Zero();
    for (int r = 0; r < 3; ++r)
      for (int j = 0; j < 3; ++j) w[j] += con.frame[3 * r + j] * f[r];
    // The normal points from geom1 to geom2: the force on geom2 is +w, on geom1 −w.
    F.col(k) = con.geom2 == s.toeGeom[k] ? w : Eigen::Vector3d(-w);
  }
  return F;
}

}  // namespace romrl
