#pragma once
// One walk from the command line, shared by the user's `walk` example and the developers'
// `walk_lab` tool (tools/walk_lab): the user-facing flags, the walk on the chosen
// simulator, the step table and summary, the output files and the exit status. walk_lab
// adds tuning, tracing and simulator numerics on top through WalkSettings and a tracer.
//
//   examples::WalkArgs a;                  // filled by addWalkOptions + examples::parse
//   const Cassie model;  const CassieFixedSpring qpModel;  examples::NoTracer none;
//   return examples::runWalk("walk", a, examples::WalkSettings::defaults(), model, qpModel, none);
//
// Exit status: 0 walked the whole duration, 1 fell or diverged, 2 bad arguments or model file, 3 an
// output file could not be written.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "common/cli.hpp"
#include "common/simulator_option.hpp"
#include "romrl/env.hpp"
#include "romrl/rom.hpp"
#include "romrl/viz/replay.hpp"

namespace romrl::examples {

using WalkApprox = LipMonomial2;

// What a user chooses: the task, θ, the simulator and the outputs.
struct WalkArgs {
  ThetaArgument theta;
  std::string logFile, stepsFile;
  WalkingTask task;  // CoM height 0 = the reference's (the walk resolves it: comHeightOf)
  WalkOptions walk;
  bool quiet = false;
  SimulatorKind simulator = SimulatorKind::Project;
  std::string replay;  // HTML replay file
};

// What only a developer changes (walk_lab's flags): planner weights and solver, and the
// numerics of either simulator. The controller's settings live in WalkArgs::walk.
struct WalkSettings {
  PlannerWeights weights;
  SolverSettings solver;
  double nativeAccuracy = 1.0e-3;  // RungeKuttaMerson accuracy of the simbody simulators
#ifdef ROMRL_HAVE_MUJOCO
  // The mujoco simulator's physics (walk_lab --mujoco); the ground and the control period
  // come from the walk, as for the other simulators.
  MujocoOptions mujoco = mujocoOptionsFor(SimulatorOptions{});
#endif
  static WalkSettings defaults() {
    const PlannerOptions po = walkingPlannerOptions();
    WalkSettings s;
    s.weights = po.weights;
    s.solver = po.solver;
    return s;
  }
};

// A tracer that traces nothing (walk's).
struct NoTracer {
  bool active() const { return false; }
  void operator()(double, Cassie::Data&, const control::WalkingController<CassieFixedSpring>&) const {}
};

// The user's flags.
inline void addWalkOptions(CLI::App& app, WalkArgs& a) {
  a.task.strideLength = 0.1;
  a.walk.duration = 10.0;
  useDefaults(app);
  const auto isFinite = finite();
  addThetaOption(app, a.theta, {ReducedOrderModel<WalkApprox>::kParameters},
                 "CSV of the 90 parameters of LIP + monomials <= 2 (default: theta0 = the LIP)");
  app.add_option("--stride", a.task.strideLength, "stride length, m per step")->check(isFinite);
  app.add_option("--turn", a.task.turningRate, "turning rate, rad/s (positive = left)")->check(isFinite);
  app.add_option("--incline", a.task.groundIncline, "ground incline, rad (positive = downhill)")
      ->check(range(-WalkingTask::kMaxIncline, WalkingTask::kMaxIncline));
  app.add_option("--yaw-offset", a.task.yawOffset, "extra heading change at the first touchdown, rad")->check(isFinite);
  app.add_option("--height", a.task.comHeight,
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
  app.add_option("--duration", a.walk.duration, "simulated time, s")->check(range(0.0, 3600.0));
  app.add_option("--delay", a.walk.plannerDelay, "planner latency, s, in [0, planner period)")
      ->check(range(0.0, a.walk.plannerPeriod, true));
  app.add_option("--log", a.logFile, "write the rollout (100 Hz, project simulator) as CSV to this file")->type_name("FILE.csv");
  app.add_option("--steps", a.stepsFile, "write the step table as CSV to this file")->type_name("FILE.csv");
  app.add_flag("--quiet", a.quiet, "no step table, only the summary");
  addSimulatorOption(app, a.simulator);
  app.add_option("--replay", a.replay, "write a self-contained HTML replay of the walk (docs/replay.md)")
      ->type_name("FILE.html");
}

inline bool writeStepsCsv(const std::string& path, const WalkResult& r) {
  std::ofstream out(path);
  if (!out) return false;
  out << "index,time,stance,stride,stride_desired,stride_planned,side_step,pelvis_height,yaw,yaw_desired,torque_cost,mean_torque_sq\n";
  for (const StepRecord& s : r.steps)
    out << s.index << ',' << s.time << ',' << toString(s.stance) << ',' << s.stride << ','
        << s.strideDesired << ',' << s.stridePlanned << ',' << s.sideStep << ',' << s.pelvisHeight << ',' << s.yaw
        << ',' << s.yawDesired << ',' << s.torqueCost << ',' << s.meanTorqueSq << '\n';
  return static_cast<bool>(out);
}

// The step table (unless quiet), the summary after the settle time, the planner's and the
// QP's failures and the time per stage.
inline void printWalkReport(const WalkResult& r, double settleTime, bool quiet) {
  if (!quiet) {
    std::printf("%5s %7s %5s %8s %8s %8s %7s %7s %8s %8s %10s\n", "step", "t", "foot", "stride", "desired", "planned",
                "side", "pelvis", "yaw", "yaw_des", "torque²");
    for (const StepRecord& s : r.steps)
      std::printf("%5d %7.3f %5s %+8.3f %+8.3f %+8.3f %7.3f %7.3f %+8.3f %+8.3f %10.0f\n", s.index, s.time,
                  s.stance == Side::Left ? "L" : "R", s.stride, s.strideDesired, s.stridePlanned, s.sideStep,
                  s.pelvisHeight, s.yaw, s.yawDesired, s.meanTorqueSq);
  }
  const WalkSummary& m = r.summary;
  std::printf("outcome: %s at t = %.3f s%s%s\n", r.walked() ? "walked" : toString(r.outcome), r.time,
              r.message.empty() ? "" : ": ", r.message.c_str());
  if (m.steps > 0)
    std::printf("after %.1f s: %d steps, stride %.3f m (max error %.3f), side step %.3f m, pelvis %.3f m, yaw rate %+.3f "
                "rad/s, torque cost %.0f N²m² per s\n",
                settleTime, m.steps, m.strideMean, m.strideMaxError, m.sideStepMean, m.pelvisHeightMean,
                m.yawRate, m.torqueCostPerSecond);
  else
    std::printf("after %.1f s: no steps to summarize\n", settleTime);
  int fallbacks = 0;
  for (std::size_t i = 0; i < r.plannerStatus.size(); ++i)
    if (i != static_cast<std::size_t>(PlanStatus::Solved) && i != static_cast<std::size_t>(PlanStatus::RoundoffLimited))
      fallbacks += r.plannerStatus[i];
  const StageTimes& st = r.times;
  std::printf("planner: %d calls, %d not solved; QP failures: %ld of %ld ticks\n", r.plannerCalls, fallbacks,
              r.qpFailures, r.ticks);
  if (r.ticks > 0 && st.total > 0.0)  // shares of nothing would print nan
    std::printf("time: %.3f s for %.3f s simulated (real-time factor %.2f): simulation %.1f%%, model+OSC setup %.1f%%, "
                "QP %.1f%%, planner %.1f%%\n",
                st.total, r.time, st.realTimeFactor(r.time), 100 * st.simulation / st.total, 100 * st.model / st.total,
                100 * st.qp / st.total, 100 * st.planner / st.total);
  else
    std::printf("time: %.3f s, nothing simulated\n", st.total);
}

// The walk on simulator Sim (romrl::Simulator, SimbodyNativeSimulator or MujocoSimulator) with its options.
template <class Sim, class Tracer>
int walkOn(const char* program, const WalkArgs& a, const WalkSettings& s, const Cassie& model,
           const CassieFixedSpring& qpModel, const Eigen::VectorXd& theta, typename Sim::Options simOptions,
           Tracer& tracer) {
  PlannerOptions po = walkingPlannerOptions(a.walk.controller);
  po.weights = s.weights;
  po.solver = s.solver;
  RomPlanner<WalkApprox> planner(ReducedOrderModel<WalkApprox>{}, po);
  WalkingLoop<RomPlanner<WalkApprox>, Springed, FixedSpring, Sim> loop(model, qpModel, planner,
                                                                      withSimulatorOptions(a.walk, simOptions));
  RolloutLog log(100.0);
  RolloutLog* logPtr = a.logFile.empty() ? nullptr : &log;
  viz::RolloutRecorder<Cassie> rec(model);
  rec.setTask(a.task, comHeightOf(a.task, model));
  // The observer makes the loop evaluate the simulated model every tick: only when needed.
  auto observe = [&](double t, Cassie::Data& d, const control::WalkingController<CassieFixedSpring>& c) {
    if (!a.replay.empty()) rec(t, d, c);
    if (tracer.active()) tracer(t, d, c);
  };
  const bool observed = !a.replay.empty() || tracer.active();
  const WalkResult r = observed ? loop.run(a.task, theta, logPtr, observe) : loop.run(a.task, theta, logPtr);
  bool writeFailed = false;  // any output file that could not be written
  if (!a.replay.empty()) {
    rec.setInfo("outcome", r.walked() ? "walked" : r.message);
    rec.setInfo("simulator", toString(a.simulator));
    try {
      viz::writeReplayHtml(a.replay, rec.recording());
      std::printf("replay: %s\n", a.replay.c_str());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: %s\n", program, e.what());
      writeFailed = true;
    }
  }
  printWalkReport(r, a.walk.settleTime, a.quiet);
  if (!a.logFile.empty() && log.rows() == 0) std::fprintf(stderr, "%s: --log records rows of the project's simulator only\n", program);
  else if (!a.logFile.empty()) {
    if (!log.writeCsv(a.logFile)) {
      std::fprintf(stderr, "%s: cannot write %s\n", program, a.logFile.c_str());
      writeFailed = true;
    } else std::printf("log: %zu rows in %s\n", log.rows(), a.logFile.c_str());
  }
  if (!a.stepsFile.empty() && !writeStepsCsv(a.stepsFile, r)) {
    std::fprintf(stderr, "%s: cannot write %s\n", program, a.stepsFile.c_str());
    writeFailed = true;
  }
  if (writeFailed) return 3;
  return r.walked() ? 0 : 1;
}

// Checks the outputs, prints the task and walks on the chosen simulator. `a` has been
// parsed (a bad θ file has already stopped the parse with readThetaCsv's message); build
// the models after the parse, so that bad flags fail at once.
template <class Tracer>
int runWalk(const char* program, WalkArgs& a, const WalkSettings& s, const Cassie& model,
            const CassieFixedSpring& qpModel, Tracer& tracer) {
  if (!a.replay.empty()) {  // fail before the walk, not after it
    std::ofstream probe(a.replay, std::ios::app);
    if (!probe) {
      std::fprintf(stderr, "%s: --replay: cannot write '%s'\n", program, a.replay.c_str());
      return 2;
    }
  }
  Eigen::VectorXd theta = ReducedOrderModel<WalkApprox>::lipTheta();
  if (!a.theta.path.empty()) theta = a.theta.file.values;
  const double comHeight = comHeightOf(a.task, model);  // as the walk will resolve it
  std::printf("task: stride %.3f m, turning %.3f rad/s, incline %.3f rad, yaw offset %.3f rad, CoM height %.4f m, %.1f s; "
              "theta %s\n",
              a.task.strideLength, a.task.turningRate, a.task.groundIncline, a.task.yawOffset, comHeight,
              a.walk.duration, a.theta.path.empty() ? "LIP (theta0)" : a.theta.path.c_str());
#ifdef ROMRL_HAVE_MUJOCO
  if (a.simulator == SimulatorKind::Mujoco) {
    MujocoOptions o = s.mujoco;
    o.incline = a.walk.sim.incline;
    o.controlPeriod = a.walk.sim.controlPeriod;
    return walkOn<MujocoSimulator<Springed>>(program, a, s, model, qpModel, theta, o, tracer);
  }
#endif
  return withSimulator(a.simulator, a.walk.sim, s.nativeAccuracy, [&]<class Sim>(std::type_identity<Sim>, const auto& o) {
    return walkOn<Sim>(program, a, s, model, qpModel, theta, o, tracer);
  });
}

}  // namespace romrl::examples
