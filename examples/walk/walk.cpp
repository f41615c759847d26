// walk: Cassie walks with a ROM planner in the closed loop (simulator ↔ OSC at 1 kHz,
// planner at 20 Hz) on one task, and reports every step.
//
//   walk [--theta FILE] [--stride M] [--turn RAD_S] [--incline RAD] [--yaw-offset RAD]
//        [--height M] [--duration S] [--delay S] [--log FILE.csv] [--steps FILE.csv] [--quiet]
//        tuning: [--set KEY=VALUE]... [--gain NAME=9 numbers]... [--planner-state-from-sim]
//        tracing: [--trace S] [--trace-plan] [--trace-feet] [--trace-qp]
//
// --theta: a CSV of the 90 parameters of LIP ⊕ monomials ≤ 2 (default θ0 = the LIP).
// Prints per step the achieved vs desired stride, the side step, pelvis height, pelvis
// yaw vs desired, and the torque cost; then a summary and the time per stage.
// Exit status: 0 walked the whole duration, 1 fell or diverged, 2 bad arguments, 3 an
// output file could not be written.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "common/cli.hpp"
#include "romrl/env.hpp"
#include "romrl/rom.hpp"
#include "romrl/sim/simbody_native.hpp"
#include "romrl/viz/replay.hpp"

using namespace romrl;

namespace {

using Approx = LipMonomial2;

constexpr double kMaxIncline = PlannerTask::kMaxIncline;  // rad: the one limit of the planner task

struct Args {
  examples::ThetaArgument theta;
  std::string log_file, steps_file;
  PlannerTask task;
  WalkOptions walk;
  bool quiet = false;
  double trace = 0.0;  // s between trace lines (0 = none)
  bool tracePlan = false, traceFeet = false, traceQp = false;
  std::string simulator = "project";  // project | simbody | simbody-like
  std::string replay;                 // HTML replay file
  PlannerWeights weights = walkingPlannerOptions().weights;
  SolverSettings solver = walkingPlannerOptions().solver;
};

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
  t->W = Eigen::Vector3d(v[0], v[1], v[2]);
  t->Kp = Eigen::Vector3d(v[3], v[4], v[5]);
  t->Kd = Eigen::Vector3d(v[6], v[7], v[8]);
}

constexpr const char* kSetKeys =
    "KEY=VALUE, repeatable. Controller: wsoft, waccel, winput, wforce (OSC weights), depth (touchdown depth), "
    "apex (swing apex height), romramp, balanceramp (gain ramps), swingworld (0/1), romfrozen (0/1); "
    "double-support weight transfer: loadramp (s), loadfactor, unload (0/1); planner weights: plan_pos, plan_vel, "
    "plan_pred, plan_ipred, plan_yvel, plan_reg; planner solver: plan_xtol, plan_ftol, plan_maxeval";

// --set KEY=VALUE (keys in kSetKeys).
void setOption(control::WalkingSettings& s, PlannerWeights& w, SolverSettings& so, const std::string& spec) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos) throw CLI::ValidationError("--set", "needs KEY=VALUE, got '" + spec + "'");
  const std::string key = spec.substr(0, eq);
  std::vector<double> parsed;
  if (!examples::parseNumberList(spec.substr(eq + 1), parsed) || parsed.size() != 1)
    throw CLI::ValidationError("--set", key + ": '" + spec.substr(eq + 1) + "' is not a finite number");
  const double v = parsed[0];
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
  else if (key == "plan_pred") w.predicted_velocity = v;
  else if (key == "plan_ipred") w.intermediate_predicted_velocity = v;
  else if (key == "plan_yvel") w.lateral_velocity_offset = v;
  else if (key == "plan_reg") w.regularization = v;
  else if (key == "plan_xtol") so.xtol_rel = v;
  else if (key == "plan_ftol") so.ftol_rel = v;
  else if (key == "plan_maxeval") so.max_evaluations = static_cast<int>(v);
  else throw CLI::ValidationError("--set", "unknown key '" + key + "'");
}

// Returns −1 to go on, else the exit code.
int parse(int argc, char** argv, Args& a) {
  a.task.stride_length = 0.1;
  a.task.com_height = 0.0;  // the reference's, computed from the model in main()
  a.walk.duration = 10.0;
  CLI::App app{"Cassie walks one task with the ROM planner in the closed loop (simulator <-> OSC at 1 kHz, planner at "
               "20 Hz) and reports every step.\nExit status: 0 walked the whole duration, 1 fell or diverged, 2 bad "
               "arguments, 3 an output file could not be written.",
               "walk"};
  examples::useDefaults(app);
  const auto finite = examples::finite();
  examples::addThetaOption(app, a.theta, {ReducedOrderModel<Approx>::kParameters},
                           "CSV of the 90 parameters of LIP + monomials <= 2 (default: theta0 = the LIP)");
  app.add_option("--stride", a.task.stride_length, "stride length, m per step")->check(finite);
  app.add_option("--turn", a.task.turning_rate, "turning rate, rad/s (positive = left)")->check(finite);
  app.add_option("--incline", a.task.ground_incline, "ground incline, rad (positive = downhill)")
      ->check(examples::range(-kMaxIncline, kMaxIncline));
  app.add_option("--yaw-offset", a.task.yaw_offset, "extra heading change at the first touchdown, rad")->check(finite);
  app.add_option("--height", a.task.com_height,
                 "desired CoM height above the stance contact point, m (0 = the reference's: the standing pose with "
                 "the pelvis at 0.85 m, 0.7311 m)")
      ->check(CLI::Validator(
          [](std::string& v) -> std::string {
            char* end = nullptr;
            const double h = std::strtod(v.c_str(), &end);
            if (end == v.c_str() || *end != '\0' || !(h == 0.0 || (h >= 0.5 && h <= 1.1))) return "must be 0 or in [0.5, 1.1]";
            return {};
          },
          "0 or [0.5, 1.1]"));
  app.add_option("--duration", a.walk.duration, "simulated time, s")->check(examples::range(0.0, 3600.0));
  app.add_option("--delay", a.walk.plannerDelay, "planner latency, s, in [0, planner period)")
      ->check(examples::range(0.0, a.walk.plannerPeriod, true));
  app.add_option("--log", a.log_file, "write the rollout (100 Hz) as CSV to this file")->type_name("FILE.csv");
  app.add_option("--steps", a.steps_file, "write the step table as CSV to this file")->type_name("FILE.csv");
  app.add_flag("--quiet", a.quiet, "no step table, only the summary");
  app.add_option("--simulator", a.simulator,
                 "project (romrl::Simulator), simbody (Simbody's integrator and force elements) or simbody-like "
                 "(Simbody with the project's physics: rotors for the reflected inertia, its contact law and joint "
                 "limits; about 2000x slower; docs/sim.md)")
      ->check(CLI::IsMember({"project", "simbody", "simbody-like"}));
  app.add_option("--replay", a.replay, "write a self-contained HTML replay of the walk (docs/replay.md)")
      ->type_name("FILE.html");

  const std::string tuning = "Tuning (developers)";
  app.add_option_function<std::string>(
         "--set", [&a](const std::string& v) { setOption(a.walk.controller, a.weights, a.solver, v); }, kSetKeys)
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->trigger_on_parse()
      ->group(tuning);
  app.add_option_function<std::string>(
         "--gain", [&a](const std::string& v) { setGain(a.walk.controller, v); },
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

  const std::string tracing = "Tracing (developers)";
  app.add_option("--trace", a.trace, "print the controller's state every S seconds of simulated time (0 = off)")
      ->type_name("S")
      ->check(examples::range(0.0, examples::kInf))
      ->group(tracing);
  app.add_flag("--trace-plan", a.tracePlan, "print each plan's initial ROM state and footsteps every 50 ticks (or set the variable to 1)")
      ->envname("ROMRL_WALK_TRACE_PLAN")
      ->group(tracing);
  app.add_flag("--trace-feet", a.traceFeet,
               "with --trace S: print the toe heights of both feet every tick from t = S on, instead of the trace lines (or set the variable to 1)")
      ->envname("ROMRL_WALK_TRACE_FEET")
      ->group(tracing);
  app.add_flag("--trace-qp", a.traceQp, "with --trace S: add the QP's weighted residuals and contact forces to each line (or set the variable to 1)")
      ->envname("ROMRL_WALK_TRACE_QP")
      ->group(tracing);
  return examples::parse(app, argc, argv);
}

bool writeSteps(const std::string& path, const WalkResult& r) {
  std::ofstream out(path);
  if (!out) return false;
  out << "index,time,stance,stride,stride_desired,stride_planned,side_step,pelvis_height,yaw,yaw_desired,torque_cost,mean_torque_sq\n";
  for (const StepRecord& s : r.steps)
    out << s.index << ',' << s.time << ',' << (s.stance == Stance::Left ? "left" : "right") << ',' << s.stride << ','
        << s.stride_desired << ',' << s.stride_planned << ',' << s.side_step << ',' << s.pelvis_height << ',' << s.yaw
        << ',' << s.yaw_desired << ',' << s.torque_cost << ',' << s.mean_torque_sq << '\n';
  return static_cast<bool>(out);
}

}  // namespace

// The walk on simulator Sim (romrl::Simulator or SimbodyNativeSimulator).
template <class Sim>
int walkOn(const Args& a, const Cassie& model, const CassieFixedSpring& qpModel, const Eigen::VectorXd& theta,
           typename Sim::Options simOptions) {
  PlannerOptions po = walkingPlannerOptions(a.walk.controller);
  po.weights = a.weights;
  po.solver = a.solver;
  RomPlanner<Approx> planner(ReducedOrderModel<Approx>{}, po);
  WalkingLoop<RomPlanner<Approx>, Springed, FixedSpring, Sim> loop(model, qpModel, planner,
                                                               withSimulatorOptions(a.walk, simOptions));
  RolloutLog log(100.0);
  double nextTrace = 0.0;
  const bool tracePlans = a.tracePlan;
  long tick = 0;
  auto trace = [&](double t, Cassie::Data& d, const control::WalkingController<CassieFixedSpring>& c) {
    if (tracePlans && tick++ % 50 == 0 && c.hasPlan()) {
      // The plan made at this tick: its initial ROM state and its footsteps (mode frames).
      const Plan& p = c.plan();
      const Vector6d& z0 = p.modes[0].z[0];
      std::printf("plan t %.3f %s %-5s knots %d y %+.3f %+.3f %.3f yd %+.3f %+.3f | steps", t, toString(p.status),
                  p.modes[0].stance == Stance::Left ? "left" : "right", p.modes[0].knots, z0[0], z0[1], z0[2], z0[3],
                  z0[4]);
      for (int i = 0; i < p.n_modes; ++i)
        std::printf(" (%+.3f %+.3f)", p.footsteps_local[static_cast<std::size_t>(i)].x(), p.footsteps_local[static_cast<std::size_t>(i)].y());
      for (int i = 1; i < p.n_modes; ++i) {
        const Vector6d& zi = p.modes[static_cast<std::size_t>(i)].z[0];
        std::printf(" | m%d start %+.3f %+.3f v %+.3f %+.3f", i, zi[0], zi[1], zi[3], zi[4]);
      }
      std::printf(" | end v %+.3f %+.3f\n", p.final_state[3], p.final_state[4]);
    }
    // --trace-feet with --trace S: every tick from S on, the simulated toe-front and
    // toe-rear heights of both feet (does a foot land flat, roll, lift?).
    if (a.traceFeet && t >= a.trace) {
      std::printf("feet t %.3f %-28s", t, control::toString(c.lastTick().gait.state));
      for (Side side : {Side::Left, Side::Right}) {
        const int b = model.toeBody(side);
        std::printf(" | %s front %+.4f rear %+.4f", side == Side::Left ? "L" : "R",
                    model.pointPosition(d, b, Cassie::toeFront()).z(), model.pointPosition(d, b, Cassie::toeRear()).z());
      }
      std::printf("\n");
      return;
    }
    if (a.trace <= 0.0 || t + 1e-9 < nextTrace) return;
    nextTrace += a.trace;
    const control::WalkingTick& k = c.lastTick();
    const Eigen::Vector3d com = model.comPosition(d);
    const Eigen::Matrix3d R = model.bodyRotation(d, model.pelvisBody());
    const auto& rom = c.romTracking();
    const auto& sw = c.swingFootTracking();
    const Eigen::Vector3d sv = model.pointVelocity(d, model.toeBody(k.modeStance == Stance::Left ? Side::Left : Side::Right),
                                                   Cassie::toeMid());
    const Eigen::VectorXd& u = c.u();
    if (a.traceQp) {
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
  };
  // The observer makes the loop evaluate the simulated model every tick: only when tracing.
  RolloutLog* logPtr = a.log_file.empty() ? nullptr : &log;
  viz::RolloutRecorder<Cassie> rec(model);
  rec.setTask(a.task);
  auto observe = [&](double t, Cassie::Data& d, const control::WalkingController<CassieFixedSpring>& c) {
    if (!a.replay.empty()) rec(t, d, c);
    if (a.trace > 0.0 || tracePlans) trace(t, d, c);
  };
  const bool observed = !a.replay.empty() || a.trace > 0.0 || tracePlans;
  const WalkResult r = observed ? loop.run(a.task, theta, logPtr, observe) : loop.run(a.task, theta, logPtr);
  bool writeFailed = false;  // any output file that could not be written
  if (!a.replay.empty()) {
    rec.setInfo("outcome", r.walked() ? "walked" : r.message);
    rec.setInfo("simulator", a.simulator);
    try {
      viz::writeReplayHtml(a.replay, rec.recording());
      std::printf("replay: %s\n", a.replay.c_str());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "walk: %s\n", e.what());
      writeFailed = true;
    }
  }

  if (!a.quiet) {
    std::printf("%5s %7s %5s %8s %8s %8s %7s %7s %8s %8s %10s\n", "step", "t", "foot", "stride", "desired", "planned",
                "side", "pelvis", "yaw", "yaw_des", "torque²");
    for (const StepRecord& s : r.steps)
      std::printf("%5d %7.3f %5s %+8.3f %+8.3f %+8.3f %7.3f %7.3f %+8.3f %+8.3f %10.0f\n", s.index, s.time,
                  s.stance == Stance::Left ? "L" : "R", s.stride, s.stride_desired, s.stride_planned, s.side_step,
                  s.pelvis_height, s.yaw, s.yaw_desired, s.mean_torque_sq);
  }
  const WalkSummary& m = r.summary;
  std::printf("outcome: %s at t = %.3f s%s%s\n", r.walked() ? "walked" : toString(r.outcome), r.time,
              r.message.empty() ? "" : ": ", r.message.c_str());
  if (m.steps > 0)
    std::printf("after %.1f s: %d steps, stride %.3f m (max error %.3f), side step %.3f m, pelvis %.3f m, yaw rate %+.3f "
                "rad/s, torque cost %.0f N²m² per s\n",
                a.walk.settleTime, m.steps, m.stride_mean, m.stride_max_error, m.side_step_mean, m.pelvis_height_mean,
                m.yaw_rate, m.torque_cost_per_second);
  else
    std::printf("after %.1f s: no steps to summarize\n", a.walk.settleTime);
  int fallbacks = 0;
  for (std::size_t i = 0; i < r.planner_status.size(); ++i)
    if (i != static_cast<std::size_t>(PlanStatus::Solved) && i != static_cast<std::size_t>(PlanStatus::RoundoffLimited))
      fallbacks += r.planner_status[i];
  const StageTimes& st = r.times;
  std::printf("planner: %d calls, %d not solved; QP failures: %ld of %ld ticks\n", r.planner_calls, fallbacks,
              r.qp_failures, r.ticks);
  if (r.ticks > 0 && st.total > 0.0)  // shares of nothing would print nan
    std::printf("time: %.3f s for %.3f s simulated (real-time factor %.2f): simulation %.1f%%, model+OSC setup %.1f%%, "
                "QP %.1f%%, planner %.1f%%\n",
                st.total, r.time, st.realTimeFactor(r.time), 100 * st.simulation / st.total, 100 * st.model / st.total,
                100 * st.qp / st.total, 100 * st.planner / st.total);
  else
    std::printf("time: %.3f s, nothing simulated\n", st.total);
  if (!a.log_file.empty() && log.rows() == 0) std::fprintf(stderr, "walk: --log records rows of the project's simulator only\n");
  else if (!a.log_file.empty()) {
    if (!log.writeCsv(a.log_file)) {
      std::fprintf(stderr, "walk: cannot write %s\n", a.log_file.c_str());
      writeFailed = true;
    } else std::printf("log: %zu rows in %s\n", log.rows(), a.log_file.c_str());
  }
  if (!a.steps_file.empty() && !writeSteps(a.steps_file, r)) {
    std::fprintf(stderr, "walk: cannot write %s\n", a.steps_file.c_str());
    writeFailed = true;
  }
  if (writeFailed) return 3;
  return r.walked() ? 0 : 1;
}

int main(int argc, char** argv) {
  Args a;
  if (const int rc = parse(argc, argv, a); rc >= 0) return rc;
  if (!a.replay.empty()) {  // fail before the walk, not after it
    std::ofstream probe(a.replay, std::ios::app);
    if (!probe) {
      std::fprintf(stderr, "walk: --replay: cannot write '%s'\n", a.replay.c_str());
      return 2;
    }
  }
  // A bad θ file has already stopped the parse with readThetaCsv's message.
  Eigen::VectorXd theta = ReducedOrderModel<Approx>::lipTheta();
  if (!a.theta.path.empty()) theta = a.theta.file.values;
  const Cassie model;                   // simulated: the springed Cassie
  const CassieFixedSpring qpModel;      // the controller's QP model (springs welded)
  if (a.task.com_height == 0.0) a.task.com_height = referenceComHeight(model);
  std::printf("task: stride %.3f m, turning %.3f rad/s, incline %.3f rad, yaw offset %.3f rad, CoM height %.4f m, %.1f s; "
              "theta %s\n",
              a.task.stride_length, a.task.turning_rate, a.task.ground_incline, a.task.yaw_offset, a.task.com_height,
              a.walk.duration, a.theta.path.empty() ? "LIP (theta0)" : a.theta.path.c_str());
  if (a.simulator == "simbody") return walkOn<SimbodyNativeSimulator<Springed>>(a, model, qpModel, theta, {});
  if (a.simulator == "simbody-like")
    return walkOn<SimbodyNativeSimulator<Springed>>(a, model, qpModel, theta,
                                                    SimbodyNativeOptions::likeForLike(a.walk.sim));
  return walkOn<Simulator<Springed>>(a, model, qpModel, theta, a.walk.sim);
}
