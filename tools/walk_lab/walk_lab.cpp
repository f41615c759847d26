// walk_lab: the developers' walk. The walk of build/bin/walk (same flags, same report and
// exit status) plus what a user does not need: controller and planner tuning without a
// rebuild, per-tick traces of the controller, and the numerics of either simulator, for
// studies such as docs/sim.md's like-for-like comparison or docs/control.md's gain sweeps.
//
//   walk_lab [walk's flags] [--set KEY=VALUE]... [--gain NAME=9 numbers]... [--planner-state-from-sim]
//            [--trace S] [--trace-plan] [--trace-feet] [--trace-qp]
//            [--sim-step S] [--sim-integrator euler|rk4] [--spring-implicitness θ] [--native-accuracy A]
//            [--contact-stiffness K] [--contact-damping B] [--friction-transition V] [--sim-urdf FILE]
//            [--kinematics recursive|simbody] [--mujoco KEY=VALUE]...
//
// e.g. the project's simulator with fourth-order Runge-Kutta at 50 µs against its default:
//   walk_lab --stride 0.1 --height 0.8 --duration 4 --sim-integrator rk4 --sim-step 5e-5
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "common/walk_run.hpp"

using namespace romrl;

namespace {

// --gain NAME=W0,W1,W2,KP0,KP1,KP2,KD0,KD1,KD2 (NAME: rom, swing, balance, heading,
// hipyaw, toe): overrides one objective's gains, for tuning without a rebuild.
void setGain(control::WalkingSettings& s, const std::string& spec) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos) throw CLI::ValidationError("--gain", "needs NAME=9 comma-separated numbers, got '" + spec + "'");
  const std::string name = spec.substr(0, eq);
  control::WalkingGains& g = s.gains;
  control::TrackingGains* t = name == "rom" ? &g.rom : name == "swing" ? &g.swingFoot : name == "balance" ? &g.balance
                            : name == "heading" ? &g.heading : name == "hipyaw" ? &g.swingHipYaw : name == "toe" ? &g.swingToe
                                                                                                   : nullptr;
  if (!t) throw CLI::ValidationError("--gain", "unknown objective '" + name + "' (rom, swing, balance, heading, hipyaw, toe)");
  std::vector<double> v;
  if (!examples::parseNumberList(spec.substr(eq + 1), v) || v.size() != 9)
    throw CLI::ValidationError("--gain", name + " needs 9 comma-separated numbers (W, Kp, Kd per axis)");
  for (double x : v)
    if (!(x >= 0.0 && x <= 1e9)) throw CLI::ValidationError("--gain", name + ": every weight and gain must be in [0, 1e+09]");
  t->W = Eigen::Vector3d(v[0], v[1], v[2]);
  t->Kp = Eigen::Vector3d(v[3], v[4], v[5]);
  t->Kd = Eigen::Vector3d(v[6], v[7], v[8]);
}

constexpr const char* kSetKeys =
    "KEY=VALUE, repeatable. Controller: wsoft, waccel, winput, wforce (OSC weights), depth (touchdown depth), "
    "apex (swing apex height), romramp, balanceramp (gain ramps), swingworld (0/1), romfrozen (0/1); "
    "double-support weight transfer: loadramp (s), loadfactor, unload (0/1); planner weights: plan_pos, plan_vel, "
    "plan_pred, plan_ipred, plan_yvel, plan_reg; planner solver: plan_xtol, plan_ftol, plan_maxeval, plan_dense (0/1: SLSQP over every knot, not the "
    "condensed NLP)";

// --set KEY=VALUE (keys in kSetKeys).
void setOption(control::WalkingSettings& s, PlannerWeights& w, SolverSettings& so, const std::string& spec) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos) throw CLI::ValidationError("--set", "needs KEY=VALUE, got '" + spec + "'");
  const std::string key = spec.substr(0, eq);
  std::vector<double> parsed;
  if (!examples::parseNumberList(spec.substr(eq + 1), parsed) || parsed.size() != 1)
    throw CLI::ValidationError("--set", key + ": '" + spec.substr(eq + 1) + "' is not a finite number");
  const double v = parsed[0];
  // The 0/1 switches take 0 or 1, plan_maxeval a count, every other key a number within ±1e9.
  const bool isSwitch = key == "swingworld" || key == "unload" || key == "romfrozen" || key == "plan_dense";
  if (isSwitch && v != 0.0 && v != 1.0)
    throw CLI::ValidationError("--set", key + ": '" + spec.substr(eq + 1) + "' is not 0 or 1");
  if (key == "plan_maxeval" && !(v == std::floor(v) && v >= 1.0 && v <= 1e9))
    throw CLI::ValidationError("--set", key + ": '" + spec.substr(eq + 1) + "' is not an integer in [1, 1000000000]");
  if (!(std::abs(v) <= 1e9))
    throw CLI::ValidationError("--set", key + ": '" + spec.substr(eq + 1) + "' is not in [-1e+09, 1e+09]");
  if (key == "wsoft") s.osc.wSoftContact = v;
  else if (key == "waccel") s.osc.wAccel = v;
  else if (key == "winput") s.osc.wInput = v;
  else if (key == "wforce") s.osc.wForce = v;
  else if (key == "depth") s.touchdownDepth = v;
  else if (key == "swingworld") s.swingRelativeToCom = v == 0.0;
  else if (key == "loadramp") s.loadRampTime = v;
  else if (key == "loadfactor") s.loadFactor = v;
  else if (key == "unload") s.unloadOverDoubleSupport = v != 0.0;
  else if (key == "romfrozen") s.romFrozenYaw = v != 0.0;
  else if (key == "apex") s.swing.apexHeight = v;
  else if (key == "romramp") s.gains.romRampFrom = v;
  else if (key == "balanceramp") s.gains.balanceRampFrom = v;
  else if (key == "plan_pos") w.position = v;
  else if (key == "plan_vel") w.velocity = v;
  else if (key == "plan_pred") w.predictedVelocity = v;
  else if (key == "plan_ipred") w.intermediatePredictedVelocity = v;
  else if (key == "plan_yvel") w.lateralVelocityOffset = v;
  else if (key == "plan_reg") w.regularization = v;
  else if (key == "plan_xtol") so.xtolRel = v;
  else if (key == "plan_ftol") so.ftolRel = v;
  else if (key == "plan_maxeval") so.maxEvaluations = static_cast<int>(v);
  else if (key == "plan_dense") so.formulation = v != 0.0 ? PlanFormulation::Dense : PlanFormulation::Condensed;
  else throw CLI::ValidationError("--set", "unknown key '" + key + "'");
}

// Prints the controller's state: every `every` s of simulated time, or with `feet` every
// tick from t = every on the toe heights; `plan`: each plan's start state and footsteps
// every 50 ticks; `qp`: the QP's weighted residuals and contact forces on each line.
struct Tracer {
  const Cassie* model_ = nullptr;  // set before the walk
  double every = 0.0;
  bool plan = false, feet = false, qp = false;
  long tick_ = 0;
  double next_ = 0.0;

  bool active() const { return every > 0.0 || plan; }
  void operator()(double t, Cassie::Data& d, const control::WalkingController<CassieFixedSpring>& c) {
    const Cassie& model = *model_;
    if (plan && tick_++ % 50 == 0 && c.hasPlan()) {
      // The plan made at this tick: its initial ROM state and its footsteps (mode frames).
      const Plan& p = c.plan();
      const Vector6d& z0 = p.modes[0].z[0];
      std::printf("plan t %.3f %s %-5s knots %d y %+.3f %+.3f %.3f yd %+.3f %+.3f | steps", t, toString(p.status),
                  toString(p.modes[0].stance), p.modes[0].knots, z0[0], z0[1], z0[2], z0[3],
                  z0[4]);
      for (int i = 0; i < p.nModes; ++i)
        std::printf(" (%+.3f %+.3f)", p.footstepsLocal[static_cast<std::size_t>(i)].x(), p.footstepsLocal[static_cast<std::size_t>(i)].y());
      for (int i = 1; i < p.nModes; ++i) {
        const Vector6d& zi = p.modes[static_cast<std::size_t>(i)].z[0];
        std::printf(" | m%d start %+.3f %+.3f v %+.3f %+.3f", i, zi[0], zi[1], zi[3], zi[4]);
      }
      std::printf(" | end v %+.3f %+.3f\n", p.finalState[3], p.finalState[4]);
    }
    // --trace-feet with --trace S: every tick from S on, the simulated toe-front and
    // toe-rear heights of both feet (does a foot land flat, roll, lift?).
    if (feet && t >= every) {
      std::printf("feet t %.3f %-28s", t, control::toString(c.lastTick().gait.state));
      for (Side side : {Side::Left, Side::Right}) {
        const int b = model.toeBody(side);
        std::printf(" | %s front %+.4f rear %+.4f", side == Side::Left ? "L" : "R",
                    model.pointPosition(d, b, Cassie::toeFront()).z(), model.pointPosition(d, b, Cassie::toeRear()).z());
      }
      std::printf("\n");
      return;
    }
    if (every <= 0.0 || t + 1e-9 < next_) return;
    next_ += every;
    const control::WalkingTick& k = c.lastTick();
    const Eigen::Vector3d com = model.comPosition(d);
    const Eigen::Matrix3d R = model.bodyRotation(d, model.pelvisBody());
    const auto& rom = c.romTracking();
    const auto& sw = c.swingFootTracking();
    const Eigen::Vector3d sv = model.pointVelocity(d, model.toeBody(k.modeStance),
                                                   Cassie::toeMid());
    const Eigen::VectorXd& u = c.u();
    if (qp) {
      // Weighted residual of each objective and the contact slack of the QP solution.
      const auto& osc = c.osc();
      const Eigen::VectorXd vd = osc.vdot();
      auto cost = [&](const auto& o) {
        if (!o.active()) return 0.0;
        const Eigen::Vector3d r = (o.J() * vd).head(3) + o.JdotV() - o.commandedAcceleration();
        return (o.weight().array() * r.array().square()).sum();
      };
      std::printf("   qp: rom %.2f swing %.2f balance %.2f slack %.3f | f_qp", cost(rom), cost(sw), cost(c.balanceTracking()),
                  osc.contactSlack().norm());
      for (int i = 0; i < 4; ++i) std::printf(" %+.0f,%+.0f,%+.0f", osc.contactForce(i).x(), osc.contactForce(i).y(), osc.contactForce(i).z());
      const Eigen::Vector3d ca = sw.commandedAcceleration(), da = sw.desiredAcceleration(), dv = sw.desiredVelocity();
      std::printf("\n   swing: cmd %+.1f %+.1f %+.1f ff %+.1f %+.1f %+.1f vd %+.2f %+.2f %+.2f ed %+.2f %+.2f %+.2f\n", ca.x(), ca.y(), ca.z(),
                  da.x(), da.y(), da.z(), dv.x(), dv.y(), dv.z(), sw.errorRate().x(), sw.errorRate().y(), sw.errorRate().z());
    }
    std::printf("t %.3f %-28s ph %.2f qp %s plan %s | com %+.3f %+.3f %.3f | rom e %+.3f %+.3f %+.3f yd %+.3f %+.3f %.3f | "
                "swing e %+.3f %+.3f %+.3f | rpy %+.3f %+.3f %+.3f | stance v %+.3f %+.3f %+.3f | u %+.0f %+.0f %+.0f %+.0f %+.0f / %+.0f %+.0f %+.0f %+.0f %+.0f\n",
                t, control::toString(k.gait.state), k.modePhase, control::toString(k.qp),
                c.hasPlan() ? toString(c.plan().status) : "-", com.x(), com.y(), com.z(), rom.error().x(), rom.error().y(),
                rom.error().z(), rom.desiredValue().x(), rom.desiredValue().y(), rom.desiredValue().z(), sw.error().x(),
                sw.error().y(), sw.error().z(), std::atan2(R(2, 1), R(2, 2)), std::asin(-R(2, 0)), control::yawOf(R), sv.x(), sv.y(),
                sv.z(), u[0], u[2], u[4], u[6], u[8], u[1], u[3], u[5], u[7], u[9]);
  }
};

constexpr const char* kMujocoKeys =
    "KEY=VALUE, repeatable (with --simulator mujoco; docs/sim.md, \"MuJoCo\"): step (s, a divisor of 1 ms), "
    "integrator (0 Euler, 1 implicit, 2 RK4), cone (0 pyramidal, 1 elliptic), iterations, radius (toe spheres, m), "
    "friction (mu, < 0: 0.8 flat / 1.5 inclined), contact_tc, contact_dr (contact solref), contact_d0, contact_d1, "
    "contact_width (solimp), rod_tc, rod_dr, rod_d0, rod_d1 (the rods' equality), limit_tc, limit_dr (joint limits), "
    "refsafe (0/1), rod_tol (m)";

#ifdef ROMRL_HAVE_MUJOCO
// --mujoco KEY=VALUE (keys in kMujocoKeys).
void setMujoco(MujocoOptions& o, const std::string& spec) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos) throw CLI::ValidationError("--mujoco", "needs KEY=VALUE, got '" + spec + "'");
  const std::string key = spec.substr(0, eq);
  std::vector<double> parsed;
  if (!examples::parseNumberList(spec.substr(eq + 1), parsed) || parsed.size() != 1 || !std::isfinite(parsed[0]))
    throw CLI::ValidationError("--mujoco", key + ": '" + spec.substr(eq + 1) + "' is not a finite number");
  const double x = parsed[0];
  auto in = [&](double lo, double hi) {
    if (!(x >= lo && x <= hi))
      throw CLI::ValidationError("--mujoco", key + " must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return x;
  };
  auto choice = [&](int n) {
    if (x != std::round(x) || x < 0 || x >= n)
      throw CLI::ValidationError("--mujoco", key + " must be an integer in [0, " + std::to_string(n - 1) + "]");
    return static_cast<int>(x);
  };
  if (key == "step") o.timeStep = in(1e-6, 1e-3);
  else if (key == "integrator") o.integrator = static_cast<MujocoIntegrator>(choice(3));
  else if (key == "cone") o.cone = choice(2) == 1 ? MujocoCone::Elliptic : MujocoCone::Pyramidal;
  else if (key == "iterations") o.iterations = static_cast<int>(in(1, 10000));
  else if (key == "radius") o.contactRadius = in(1e-4, 0.1);
  else if (key == "friction") o.friction = in(-1, 10);
  else if (key == "contact_tc") o.solrefContact[0] = in(1e-5, 1);
  else if (key == "contact_dr") o.solrefContact[1] = in(0.01, 100);
  else if (key == "contact_d0") o.solimpContact[0] = in(1e-4, 0.9999);
  else if (key == "contact_d1") o.solimpContact[1] = in(1e-4, 0.9999);
  else if (key == "contact_width") o.solimpContact[2] = in(0, 1);
  else if (key == "rod_tc") o.solrefRod[0] = in(1e-5, 1);
  else if (key == "rod_dr") o.solrefRod[1] = in(0.01, 100);
  else if (key == "rod_d0") o.solimpRod[0] = in(1e-4, 0.9999);
  else if (key == "rod_d1") o.solimpRod[1] = in(1e-4, 0.9999);
  else if (key == "limit_tc") o.solrefLimit[0] = in(1e-5, 1);
  else if (key == "limit_dr") o.solrefLimit[1] = in(0.01, 100);
  else if (key == "refsafe") o.refsafe = choice(2) == 1;
  else if (key == "rod_tol") o.rodTolerance = in(1e-9, 1);
  else throw CLI::ValidationError("--mujoco", "unknown key '" + key + "' (" + kMujocoKeys + ")");
}
#endif

// The walk_lab flags beyond walk's, by group.
void addTuningOptions(CLI::App& app, romrl::examples::WalkArgs& a, romrl::examples::WalkSettings& s) {
  using namespace romrl::examples;
  const std::string tuning = "Tuning";
  app.add_option_function<std::string>(
         "--set", [&](const std::string& v) { setOption(a.walk.controller, s.weights, s.solver, v); }, kSetKeys)
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->trigger_on_parse()
      ->group(tuning);
  app.add_option_function<std::string>(
         "--gain", [&](const std::string& v) { setGain(a.walk.controller, v); },
         "NAME=W0,W1,W2,KP0,KP1,KP2,KD0,KD1,KD2, repeatable: one objective's weights and gains per axis; NAME: rom, "
         "swing, balance, heading, hipyaw, toe")
      ->type_name("NAME=9 numbers")
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->trigger_on_parse()
      ->group(tuning);
  app.add_flag("--planner-state-from-sim", a.walk.plannerStateFromSimulatedModel,
               "feed the planner from the simulated (springed) model instead of the controller's model")
      ->group(tuning);

}

void addTracingOptions(CLI::App& app, Tracer& tracer) {
  using namespace romrl::examples;
  const std::string tracing = "Tracing";
  app.add_option("--trace", tracer.every, "print the controller's state every S seconds of simulated time (0 = off)")
      ->type_name("S")
      ->check(range(0.0, 3600.0))
      ->group(tracing);
  app.add_flag("--trace-plan", tracer.plan, "print each plan's initial ROM state and footsteps every 50 ticks")->group(tracing);
  app.add_flag("--trace-feet", tracer.feet,
               "with --trace S: print the toe heights of both feet every tick from t = S on, instead of the trace lines")
      ->group(tracing);
  app.add_flag("--trace-qp", tracer.qp, "with --trace S: add the QP's weighted residuals and contact forces to each line")
      ->group(tracing);

}

// The numerics flags that are not a field of the walk's options.
struct NumericsFlags {
  std::string integrator = "euler", simUrdf, kinematics = "recursive";
};

void addNumericsOptions(CLI::App& app, romrl::examples::WalkArgs& a, romrl::examples::WalkSettings& s, NumericsFlags& n) {
  using namespace romrl::examples;
  const std::string numerics = "Simulator numerics";
  app.add_option("--sim-step", a.walk.sim.timeStep,
                 "project simulator: integration step, s (the control period stays 1 ms; a divisor of it)")
      ->check(range(1.0e-6, 1.0e-3))
      ->group(numerics);
  app.add_option("--sim-integrator", n.integrator,
                 "project simulator: euler (linearly implicit, the default) or rk4 (explicit, for accuracy checks)")
      ->check(CLI::IsMember({"euler", "rk4"}))
      ->group(numerics);
  app.add_option("--spring-implicitness", a.walk.sim.springImplicitness,
                 "project simulator, linearly implicit step: θ of the leaf springs' stiffness (0 explicit, the default; "
                 "1 implicit, as before 2026-12-17)")
      ->check(range(0.0, 1.0))
      ->group(numerics);
  app.add_option("--native-accuracy", s.nativeAccuracy, "simbody and simbody-like: RungeKuttaMerson accuracy")
      ->check(range(1.0e-9, 1.0e-1))
      ->group(numerics);
  ContactParams& contact = a.walk.sim.contact;  // simbody-like takes the same law
  app.add_option("--contact-stiffness", contact.stiffness, "project and simbody-like: contact normal stiffness k, N/m")
      ->check(above(0.0, 1e10))
      ->group(numerics);
  app.add_option("--contact-damping", contact.damping, "project and simbody-like: contact normal damping b, N·s/m")
      ->check(range(0.0, 1e8))
      ->group(numerics);
  app.add_option("--friction-transition", contact.transitionVelocity,
                 "project and simbody-like: v_t0, m/s, the slip speed below which friction is viscous")
      ->check(above(0.0, 10.0))
      ->group(numerics);
  app.add_option("--sim-urdf", n.simUrdf,
                 "the simulated robot's description (default: the shipped data/cassie/cassie.urdf); the controller's "
                 "model stays the shipped fixed-spring one")
      ->check(CLI::ExistingFile)
      ->group(numerics);
  app.add_option("--kinematics", n.kinematics,
                 "both models' body kinematics: recursive (the model's own, the default) or simbody (Simbody's "
                 "position and velocity stages; same numbers to rounding, slower)")
      ->check(CLI::IsMember({"recursive", "simbody"}))
      ->group(numerics);
  // Present in every build (one flags table in tests/cli); without MuJoCo it only refuses.
  app.add_option_function<std::string>(
         "--mujoco",
         [&](const std::string& v) {
#ifdef ROMRL_HAVE_MUJOCO
           setMujoco(s.mujoco, v);
#else
           throw CLI::ValidationError("--mujoco", "'" + v + "': this walk_lab was built without MuJoCo (romrl::mujoco)");
#endif
         },
         kMujocoKeys)
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->trigger_on_parse()
      ->group(numerics);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace romrl::examples;
  CLI::App app{"walk_lab: the walk of build/bin/walk with developer tuning, traces and simulator numerics.\nExit "
               "status: 0 walked the whole duration, 1 fell or diverged, 2 bad arguments, 3 an output file could not "
               "be written.",
               "walk_lab"};
  WalkArgs a;
  addWalkOptions(app, a);
  boundWalkTaskFlags(app);  // --stride, --turn, --yaw-offset in the task ranges (common/cli.hpp)
  WalkSettings s = WalkSettings::defaults();
  Tracer tracer;
  NumericsFlags n;
  addTuningOptions(app, a, s);
  addTracingOptions(app, tracer);
  addNumericsOptions(app, a, s, n);
  if (const int rc = parse(app, argc, argv); rc >= 0) return rc;
#ifdef ROMRL_HAVE_MUJOCO
  if (const std::string why = s.mujoco.validate(); !why.empty()) return usageError(app, "--mujoco: " + why);
#endif
  const KinematicsSource source = n.kinematics == "simbody" ? KinematicsSource::Simbody : KinematicsSource::Recursive;
  a.walk.sim.integrator = n.integrator == "rk4" ? Integrator::RungeKutta4 : Integrator::LinearlyImplicitEuler;
  if (const std::string why = a.walk.sim.validate(); !why.empty()) return usageError(app, why);  // e.g. --sim-step
  return guardedMain("walk_lab", [&] {  // a malformed --sim-urdf: one line, exit 2
    const Cassie model(n.simUrdf.empty() ? Cassie::defaultUrdfPath() : n.simUrdf, source);  // simulated: springed
    const CassieFixedSpring qpModel(CassieFixedSpring::defaultUrdfPath(), source);  // the QP model (springs welded)
    tracer.model_ = &model;
    return runWalk("walk_lab", a, s, model, qpModel, tracer);
  });
}
