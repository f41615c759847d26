// plan_once: solve the ROM planner once from a given ROM state and task, print the plan
// and its timing.
//
//   plan_once [--theta FILE] [--state x,y,z,xd,yd,zd] [--phase P] [--stance left|right]
//             [--stride M] [--turn RAD_S] [--incline RAD] [--duration S] [--height M]
//             [--n-step N] [--knots K] [--fixed-spring] [--repeat R]
//
// --theta: a CSV of 90 numbers (LIP ⊕ monomials ≤ 2, the paper's model) or 27 numbers
// (fixed-height LIP ⊕ monomials ≤ 1); default θ0 = the LIP. --repeat R solves R more
// times (warm-started along the plan at 20 Hz) and reports the timing distribution.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "common/cli.hpp"
#include "romrl/planner.hpp"
#include "romrl/rom.hpp"

using namespace romrl;

namespace {

struct Args {
  examples::ThetaArgument theta;
  PlannerState state;
  PlannerTask task;
  PlannerOptions options;
  int repeat = 0;
};

// Returns −1 to go on, else the exit code.
int parse(int argc, char** argv, Args& a) {
  a.state.y = Eigen::Vector3d(-0.05, -0.1, 0.8);
  a.state.ydot = Eigen::Vector3d(0.3, 0.2, 0.0);
  CLI::App app{"Solves the ROM planner once from a given ROM state and task, and prints the plan and its timing.\n"
               "Exit status: 0 planned, 1 the planner fell back, 2 bad arguments.",
               "plan_once"};
  examples::useDefaults(app);
  examples::addThetaOption(app, a.theta,
                           {ReducedOrderModel<LipMonomial2>::kParameters, ReducedOrderModel<FixedLipMonomial1>::kParameters},
                           "CSV of 90 numbers (LIP + monomials <= 2, the paper's model) or 27 (fixed-height LIP + "
                           "monomials <= 1); default: theta0 = the LIP");
  std::vector<double> state{a.state.y.x(), a.state.y.y(), a.state.y.z(), a.state.ydot.x(), a.state.ydot.y(), a.state.ydot.z()};
  app.add_option("--state", state, "ROM state: CoM - stance point and its velocity, left-stance frame")
      ->type_name("x,y,z,xd,yd,zd")
      ->delimiter(',')
      ->expected(6)
      ->check(examples::range(-10.0, 10.0));
  app.add_option("--phase", a.state.phase, "elapsed fraction of the stance mode, in [0, 1)")
      ->check(examples::range(0.0, 1.0, true));
  std::string stance = "left";
  app.add_option("--stance", stance, "stance foot")->check(CLI::IsMember({"left", "right"}));
  app.add_option("--stride", a.task.strideLength, "stride length, m per step")
      ->check(examples::intervalValidator(examples::kStrideRange));
  app.add_option("--turn", a.task.turningRate, "turning rate, rad/s (positive = left)")
      ->check(examples::intervalValidator(examples::kTurningRange));
  app.add_option("--incline", a.task.groundIncline, "ground incline, rad (positive = downhill)")
      ->check(examples::intervalValidator(examples::kInclineRange));
  double duration = a.task.stepDuration;
  auto* durationOpt = app.add_option("--duration", duration, "single-support duration of a step, s (0.35 with --fixed-spring)")
                          ->check(examples::range(0.05, 2.0));
  app.add_option("--height", a.task.comHeight, "desired CoM height, m")->check(examples::range(0.5, 1.1));
  app.add_option("--n-step", a.options.nStep, "modes (steps) in the horizon")->check(examples::integer(1, 10));
  app.add_option("--knots", a.options.knotsPerMode, "knots per full mode")->check(examples::integer(2, 40));
  bool fixedSpring = false;
  app.add_flag("--fixed-spring", fixedSpring, "the reference's fixed-spring timing (0.35 s steps, no double support) and weights");
  app.add_option("--repeat", a.repeat, "solve R more times, warm-started along the plan at 20 Hz, and report the timing")
      ->type_name("R")
      ->check(examples::integer(0, 1000000));
  if (const int rc = examples::parse(app, argc, argv); rc >= 0) return rc;

  a.state.y = Eigen::Vector3d(state[0], state[1], state[2]);
  a.state.ydot = Eigen::Vector3d(state[3], state[4], state[5]);
  a.state.stance = stance == "right" ? Side::Right : Side::Left;
  a.task.stepDuration = duration;
  if (fixedSpring) {
    const auto keep = a.options;
    a.options = PlannerOptions::fixedSpring();
    a.options.nStep = keep.nStep;
    a.options.knotsPerMode = keep.knotsPerMode;
    if (durationOpt->count() == 0) a.task.stepDuration = 0.35;
  }
  return -1;
}

void print(const Plan& p) {
  std::printf("status %s%s, %d evaluations, %s NLP: %d variables, %d equalities, %d inequalities%s\n",
              toString(p.status), p.fallback ? " (fallback plan)" : "", p.stats.evaluations,
              toString(p.stats.formulation), p.stats.variables, p.stats.equalities, p.stats.inequalities,
              p.stats.condensedRetried ? " (after a condensed try)" : "");
  std::printf("cost %.6g, max constraint violation %.2e\n", p.stats.cost, p.stats.maxViolation);
  std::printf("time: plan() %.1f us, of which NLopt %.1f us (romrl callbacks %.1f us)\n", p.stats.solveSeconds * 1e6,
              p.stats.nloptSeconds * 1e6, p.stats.callbackSeconds * 1e6);
  for (int i = 0; i < p.nModes; ++i) {
    const PlanMode& m = p.modes[i];
    std::printf("mode %d: %s stance, t = [%.3f, %.3f] s, %d knots, foot (%.3f, %.3f, %.3f), yaw %.3f\n", i,
                toString(m.stance), m.t0, m.tEnd(), m.knots, m.footWorld.x(),
                m.footWorld.y(), m.footWorld.z(), m.yaw);
    for (int j = 0; j < m.knots; ++j)
      std::printf("   knot %d  y = (%+.4f %+.4f %+.4f)  ydot = (%+.4f %+.4f %+.4f)  yddot = (%+.3f %+.3f %+.3f)\n", j,
                  m.z[j][0], m.z[j][1], m.z[j][2], m.z[j][3], m.z[j][4], m.z[j][5], m.ydd[j].x(), m.ydd[j].y(),
                  m.ydd[j].z());
    std::printf("   touchdown: local (%+.4f, %+.4f), world (%.4f, %.4f, %.4f)\n", p.footstepsLocal[i].x(),
                p.footstepsLocal[i].y(), p.footstepsWorld[i].x(), p.footstepsWorld[i].y(),
                p.footstepsWorld[i].z());
  }
  std::printf("world CoM every 50 ms:\n");
  for (double t = p.startTime(); t <= p.endTime() + 1e-9; t += 0.05) {
    const WorldSample w = p.comWorld(t);
    std::printf("   t %.3f  pos (%.4f %.4f %.4f)  vel (%+.4f %+.4f %+.4f)\n", t, w.position.x(), w.position.y(),
                w.position.z(), w.velocity.x(), w.velocity.y(), w.velocity.z());
  }
}

template <class A>
int run(const Args& a, const Eigen::VectorXd& theta) {
  RomPlanner<A> planner(ReducedOrderModel<A>{}, a.options);
  const Plan& p = planner.plan(a.state, a.task, theta);
  print(p);
  const bool firstFallback = p.fallback;
  if (a.repeat > 0) {
    std::vector<double> us;
    std::vector<int> evals;
    int notSolved = 0;
    PlannerState s = a.state;
    const double T = a.task.stepDuration + a.options.doubleSupport;
    for (int r = 0; r < a.repeat; ++r) {
      s = stateAlongPlan(planner.lastPlan(), s.time + 0.05, T);
      const Plan& q = planner.plan(s, a.task, theta);
      us.push_back(q.stats.solveSeconds * 1e6);
      evals.push_back(q.stats.evaluations);
      notSolved += q.status != PlanStatus::Solved;
      if (q.fallback) {
        s = a.state;
        planner.reset();
      }
    }
    std::sort(us.begin(), us.end());
    std::sort(evals.begin(), evals.end());
    const std::size_t n = us.size();
    std::printf("warm replay at 20 Hz, %zu solves: median %.1f us, p99 %.1f us, max %.1f us; evaluations median %d, "
                "%d not 'solved'\n",
                n, us[n / 2], us[std::min(n - 1, static_cast<std::size_t>(0.99 * n))], us.back(), evals[n / 2],
                notSolved);
  }
  return firstFallback ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  if (const int rc = parse(argc, argv, a); rc >= 0) return rc;
  // A bad θ file has already stopped the parse with readThetaCsv's message.
  if (a.theta.path.empty()) return run<LipMonomial2>(a, ReducedOrderModel<LipMonomial2>::lipTheta());
  const Eigen::VectorXd& theta = a.theta.file.values;
  std::printf("theta: %zd values from %s\n", static_cast<std::ptrdiff_t>(theta.size()), a.theta.path.c_str());
  if (theta.size() == ReducedOrderModel<LipMonomial2>::kParameters) return run<LipMonomial2>(a, theta);
  return run<FixedLipMonomial1>(a, theta);
}
