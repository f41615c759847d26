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
#include <cstring>
#include <string>
#include <vector>

#include "romrl/planner.hpp"
#include "romrl/rom.hpp"

using namespace romrl;

namespace {

struct Args {
  std::string theta_file;
  PlannerState state;
  PlannerTask task;
  PlannerOptions options;
  int repeat = 0;
};

[[noreturn]] void usage(const char* msg) {
  std::fprintf(stderr, "plan_once: %s\n", msg);
  std::fprintf(stderr,
               "usage: plan_once [--theta FILE] [--state x,y,z,xd,yd,zd] [--phase P] [--stance left|right]\n"
               "                 [--stride M] [--turn RAD_S] [--incline RAD] [--duration S] [--height M]\n"
               "                 [--n-step N] [--knots K] [--fixed-spring] [--repeat R]\n");
  std::exit(2);
}

double number(const char* s, const char* what) {
  char* end = nullptr;
  const double v = std::strtod(s, &end);
  if (end == s || *end != '\0') usage((std::string("not a number for ") + what + ": '" + s + "'").c_str());
  return v;
}

Args parse(int argc, char** argv) {
  Args a;
  a.state.y = Eigen::Vector3d(-0.05, -0.1, 0.8);
  a.state.ydot = Eigen::Vector3d(0.3, 0.2, 0.0);
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) usage(("missing value after " + k).c_str());
      return argv[++i];
    };
    if (k == "--theta") a.theta_file = value();
    else if (k == "--state") {
      std::string s = value();
      std::replace(s.begin(), s.end(), ',', ' ');
      double v[6];
      int n = 0;
      char* p = s.data();
      while (n < 6) {
        char* end = nullptr;
        v[n] = std::strtod(p, &end);
        if (end == p) break;
        p = end;
        ++n;
      }
      if (n != 6) usage("--state needs 6 comma-separated numbers x,y,z,xd,yd,zd");
      a.state.y = Eigen::Vector3d(v[0], v[1], v[2]);
      a.state.ydot = Eigen::Vector3d(v[3], v[4], v[5]);
    } else if (k == "--phase") a.state.phase = number(value(), "--phase");
    else if (k == "--stance") {
      const std::string s = value();
      if (s == "left") a.state.stance = Stance::Left;
      else if (s == "right") a.state.stance = Stance::Right;
      else usage("--stance is left or right");
    } else if (k == "--stride") a.task.stride_length = number(value(), "--stride");
    else if (k == "--turn") a.task.turning_rate = number(value(), "--turn");
    else if (k == "--incline") a.task.ground_incline = number(value(), "--incline");
    else if (k == "--duration") a.task.step_duration = number(value(), "--duration");
    else if (k == "--height") a.task.com_height = number(value(), "--height");
    else if (k == "--n-step") a.options.n_step = static_cast<int>(number(value(), "--n-step"));
    else if (k == "--knots") a.options.knots_per_mode = static_cast<int>(number(value(), "--knots"));
    else if (k == "--repeat") a.repeat = static_cast<int>(number(value(), "--repeat"));
    else if (k == "--fixed-spring") {
      const auto keep = a.options;
      a.options = PlannerOptions::fixedSpring();
      a.options.n_step = keep.n_step;
      a.options.knots_per_mode = keep.knots_per_mode;
      a.task.step_duration = 0.35;
    } else if (k == "--help" || k == "-h") usage("help");
    else usage(("unknown option " + k).c_str());
  }
  if (a.options.n_step < 1 || a.options.n_step > 10) usage("--n-step must be in 1..10");
  if (a.options.knots_per_mode < 2 || a.options.knots_per_mode > 40) usage("--knots must be in 2..40");
  return a;
}

void print(const Plan& p) {
  std::printf("status %s%s, %d evaluations, %d variables, %d equalities, %d inequalities\n", toString(p.status),
              p.fallback ? " (fallback plan)" : "", p.stats.evaluations, p.stats.variables, p.stats.equalities,
              p.stats.inequalities);
  std::printf("cost %.6g, max constraint violation %.2e\n", p.stats.cost, p.stats.max_violation);
  std::printf("time: plan() %.1f us, of which NLopt %.1f us (romrl callbacks %.1f us)\n", p.stats.solve_seconds * 1e6,
              p.stats.nlopt_seconds * 1e6, p.stats.callback_seconds * 1e6);
  for (int i = 0; i < p.n_modes; ++i) {
    const PlanMode& m = p.modes[i];
    std::printf("mode %d: %s stance, t = [%.3f, %.3f] s, %d knots, foot (%.3f, %.3f, %.3f), yaw %.3f\n", i,
                m.stance == Stance::Left ? "left" : "right", m.t0, m.tEnd(), m.knots, m.foot_world.x(),
                m.foot_world.y(), m.foot_world.z(), m.yaw);
    for (int j = 0; j < m.knots; ++j)
      std::printf("   knot %d  y = (%+.4f %+.4f %+.4f)  ydot = (%+.4f %+.4f %+.4f)  yddot = (%+.3f %+.3f %+.3f)\n", j,
                  m.z[j][0], m.z[j][1], m.z[j][2], m.z[j][3], m.z[j][4], m.z[j][5], m.ydd[j].x(), m.ydd[j].y(),
                  m.ydd[j].z());
    std::printf("   touchdown: local (%+.4f, %+.4f), world (%.4f, %.4f, %.4f)\n", p.footsteps_local[i].x(),
                p.footsteps_local[i].y(), p.footsteps_world[i].x(), p.footsteps_world[i].y(),
                p.footsteps_world[i].z());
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
  const bool first_fallback = p.fallback;
  if (a.repeat > 0) {
    std::vector<double> us;
    std::vector<int> evals;
    int not_solved = 0;
    PlannerState s = a.state;
    const double T = a.task.step_duration + a.options.double_support;
    for (int r = 0; r < a.repeat; ++r) {
      s = stateAlongPlan(planner.lastPlan(), s.time + 0.05, T);
      const Plan& q = planner.plan(s, a.task, theta);
      us.push_back(q.stats.solve_seconds * 1e6);
      evals.push_back(q.stats.evaluations);
      not_solved += q.status != PlanStatus::Solved;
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
                not_solved);
  }
  return first_fallback ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  const Args a = parse(argc, argv);
  if (a.theta_file.empty()) return run<LipMonomial2>(a, ReducedOrderModel<LipMonomial2>::lipTheta());
  const ThetaFile f = readThetaCsv(a.theta_file, {ReducedOrderModel<LipMonomial2>::kParameters,
                                                  ReducedOrderModel<FixedLipMonomial1>::kParameters});
  if (!f.ok()) {
    std::fprintf(stderr, "plan_once: %s\n", f.message.c_str());
    return 2;
  }
  std::printf("theta: %zd values from %s\n", static_cast<std::ptrdiff_t>(f.values.size()), a.theta_file.c_str());
  if (f.values.size() == ReducedOrderModel<LipMonomial2>::kParameters) return run<LipMonomial2>(a, f.values);
  return run<FixedLipMonomial1>(a, f.values);
}
