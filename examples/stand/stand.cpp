// Stands Cassie on (possibly inclined) ground under the stand controller and writes
// the rollout as CSV.
//   stand [--time 5] [--incline 0.1] [--dt 0.001] [--csv stand.csv] [--rate 100]
//         [--law kv|hc] [--vt 0.001] [--fixed-spring]
// Exit status: 0 stood the whole time, 1 fell or diverged, 2 bad arguments or model error.
#include <cstdio>
#include <cstring>
#include <string>

#include "common/cli.hpp"

#include "romrl/core/timer.hpp"
#include "romrl/control.hpp"  // StandController
#include "romrl/sim.hpp"

namespace {

struct Args {
  double time = 5.0, incline = 0.0, dt = 1e-3, rate = 100.0, vt = 1e-3;
  std::string csv = "stand.csv", law = "kv";
  bool fixedSpring = false;
};

template <class Variant>
int run(const Args& a) {
  using namespace romrl;
  const CassieModel<Variant> model;
  SimulatorOptions opt;
  opt.incline = a.incline;
  opt.timeStep = a.dt;
  opt.contact.transitionVelocity = a.vt;
  if (a.law == "hc") {
    opt.contact.law = ContactLaw::HuntCrossley;
    opt.contact.stiffness = 2e6;
    opt.contact.damping = 20.0;
  }
  if (const std::string why = opt.validate(); !why.empty()) {  // e.g. a --dt that does not divide 1 ms
    std::fprintf(stderr, "stand: %s\n", why.c_str());
    return 2;
  }
  Simulator<Variant> sim(model, opt);
  const StandingPose pose = standingPose(model, a.incline);
  if (!pose.converged) std::printf("warning: standing pose did not converge (IK %.2e)\n", pose.ikResidual);
  StandController<Variant> ctrl(model, pose.q, pose.u);
  sim.setState(pose.q, pose.v);
  auto d = model.makeData();
  model.setState(d, sim.q(), sim.v());
  Eigen::Vector3d toe0[2];
  for (int s = 0; s < 2; ++s) toe0[s] = model.pointPosition(d, model.toeBody(sideAt(s)), Eigen::Vector3d::Zero());
  RolloutLog log(a.rate);
  Stopwatch sw;
  const Outcome o = sim.stepTo(a.time, ctrl, &log);
  const double wall = sw.seconds();
  model.setState(d, sim.q(), sim.v());
  double creep = 0;
  for (int s = 0; s < 2; ++s)
    creep = std::max(creep, (model.pointPosition(d, model.toeBody(sideAt(s)), Eigen::Vector3d::Zero()) - toe0[s]).norm());
  std::printf("model %s, incline %.3f rad, dt %.4g s, contact %s vt %.3g\n", Variant::kName, a.incline, a.dt,
              a.law.c_str(), a.vt);
  std::printf("outcome %s%s%s at t = %.3f s after %ld steps\n", toString(o), sim.message().empty() ? "" : ": ",
              sim.message().c_str(), sim.time(), sim.steps());
  std::printf("wall %.3f s, real-time factor %.2f\n", wall, sim.time() / wall);
  std::printf("pelvis z %.4f m, max rod error %.2e m, max penetration %.2f mm, foot creep %.2f mm\n",
              sim.q()[6], sim.maxRodError(), 1e3 * sim.maxPenetration(), 1e3 * creep);
  if (!a.csv.empty()) {
    if (log.writeCsv(a.csv))
      std::printf("wrote %zu rows x %zu columns to %s\n", log.rows(), log.columns().size(), a.csv.c_str());
    else
      std::printf("could not write %s\n", a.csv.c_str());
  }
  return o == Outcome::Running ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  CLI::App app{"Stands Cassie on (possibly inclined) ground under the stand controller and writes the rollout as CSV.\n"
               "Exit status: 0 stood the whole time, 1 fell or diverged, 2 bad arguments or model error.",
               "stand"};
  romrl::examples::useDefaults(app);
  app.add_option("--time", a.time, "simulated time, s")->check(romrl::examples::range(0.0, 3600.0));
  app.add_option("--incline", a.incline, "ground incline, rad (positive = downhill)")
      ->check(romrl::examples::range(-romrl::WalkingTask::kMaxIncline, romrl::WalkingTask::kMaxIncline));
  app.add_option("--dt", a.dt, "simulator time step, s (a divisor of the 1 ms control period)")
      ->check(romrl::examples::range(1e-6, 1e-3));
  app.add_option("--csv", a.csv, "rollout CSV file ('' = none)")->type_name("FILE");
  app.add_option("--rate", a.rate, "CSV rows per simulated second, Hz")->check(romrl::examples::range(0.1, 1e6));
  app.add_option("--law", a.law, "contact law: kv (stiffness-velocity) or hc (Hunt-Crossley)")
      ->check(CLI::IsMember({"kv", "hc"}));
  app.add_option("--vt", a.vt, "contact friction transition velocity, m/s")->check(romrl::examples::above(0.0, 10.0));
  app.add_flag("--fixed-spring", a.fixedSpring, "the fixed-spring Cassie (springs welded) instead of the springed one");
  if (const int rc = romrl::examples::parse(app, argc, argv); rc >= 0) return rc;
  return romrl::examples::guardedMain("stand", [&] { return a.fixedSpring ? run<romrl::FixedSpring>(a) : run<romrl::Springed>(a); });
}
