// Stands Cassie on (possibly inclined) ground under the stand controller and writes
// the rollout as CSV.
//   stand [--time 5] [--incline 0.1] [--dt 0.001] [--csv stand.csv] [--rate 100]
//         [--law kv|hc] [--vt 0.001] [--fixed-spring]
#include <cstdio>
#include <cstring>
#include <string>

#include "romrl/core/timer.hpp"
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
  try {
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
    Simulator<Variant> sim(model, opt);
    const StandingPose pose = standingPose(model, a.incline);
    if (!pose.converged) std::printf("warning: standing pose did not converge (IK %.2e)\n", pose.ikResidual);
    StandController<Variant> ctrl(model, pose.q, pose.u);
    sim.setState(pose.q, pose.v);
    auto d = model.makeData();
    model.setState(d, sim.q(), sim.v());
    Eigen::Vector3d toe0[2];
    for (int s = 0; s < 2; ++s) toe0[s] = model.pointPosition(d, model.toeBody(s ? Side::Right : Side::Left), Eigen::Vector3d::Zero());
    RolloutLog log(a.rate);
    Stopwatch sw;
    const Outcome o = sim.stepTo(a.time, ctrl, &log);
    const double wall = sw.seconds();
    model.setState(d, sim.q(), sim.v());
    double creep = 0;
    for (int s = 0; s < 2; ++s)
      creep = std::max(creep, (model.pointPosition(d, model.toeBody(s ? Side::Right : Side::Left), Eigen::Vector3d::Zero()) - toe0[s]).norm());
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
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto next = [&]() -> const char* { return i + 1 < argc ? argv[++i] : ""; };
    if (k == "--time") a.time = std::atof(next());
    else if (k == "--incline") a.incline = std::atof(next());
    else if (k == "--dt") a.dt = std::atof(next());
    else if (k == "--rate") a.rate = std::atof(next());
    else if (k == "--vt") a.vt = std::atof(next());
    else if (k == "--csv") a.csv = next();
    else if (k == "--law") a.law = next();
    else if (k == "--fixed-spring") a.fixedSpring = true;
    else {
      std::printf("usage: stand [--time s] [--incline rad] [--dt s] [--csv file|''] [--rate Hz] [--law kv|hc] [--vt m/s] [--fixed-spring]\n");
      return k == "--help" ? 0 : 2;
    }
  }
  return a.fixedSpring ? run<romrl::FixedSpring>(a) : run<romrl::Springed>(a);
}
