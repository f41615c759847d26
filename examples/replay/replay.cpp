// replay: walks Cassie on one task (the closed loop of examples/walk) and writes the
// rollout as a self-contained HTML replay (docs/replay.md): open it in any browser.
//
//   replay [--stride M] [--turn RAD_S] [--incline RAD] [--height M] [--duration S] [--theta FILE.csv]
//          [--fps N] [--out FILE.html]
//
// Exit status: 0 walked the whole duration, 1 fell or diverged (the replay is written
// all the same: it shows the fall), 2 bad arguments or model file, 3 the file could not be written.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <string>

#include "../common/cli.hpp"
#include "romrl/env.hpp"
#include "romrl/rom.hpp"
#include "romrl/viz/replay.hpp"

using namespace romrl;

static int run(int argc, char** argv) {
  using Approx = LipMonomial2;
  WalkingTask task;  // CoM height 0 = the reference's
  task.strideLength = 0.2;
  WalkOptions walk;
  walk.duration = 10.0;
  std::string thetaFile, out = "replay.html";
  viz::RecorderOptions ro;

  CLI::App app{"Walk Cassie on one task and write a self-contained HTML replay of the rollout", "replay"};
  app.add_option("--stride", task.strideLength, "stride length, m")->capture_default_str()->check(examples::intervalValidator(examples::kStrideRange));
  app.add_option("--turn", task.turningRate, "turning rate, rad/s")->capture_default_str()->check(examples::intervalValidator(examples::kTurningRange));
  app.add_option("--incline", task.groundIncline, "ground incline, rad (positive: downhill)")
      ->capture_default_str()->check(examples::intervalValidator(examples::kInclineRange));
  app.add_option("--height", task.comHeight, "CoM-height task, m (0 = the reference's, from the standing pose)")
      ->capture_default_str()->check(examples::range(0.0, 1.1));
  app.add_option("--duration", walk.duration, "simulated seconds")->capture_default_str()->check(examples::range(0.0, 600.0));
  app.add_option("--theta", thetaFile, "CSV of the 90 ROM parameters (default: the LIP, theta0)");
  app.add_option("--fps", ro.fps, "frames per simulated second")->capture_default_str()->check(examples::range(1.0, 1000.0));
  app.add_option("--out", out, "the HTML file to write")->capture_default_str();
  if (const int rc = examples::parse(app, argc, argv); rc >= 0) return rc;

  Eigen::VectorXd theta = ReducedOrderModel<Approx>::lipTheta();
  if (!thetaFile.empty()) {
    const ThetaFile tf = readThetaCsv(thetaFile, {ReducedOrderModel<Approx>::kParameters});
    if (!tf.ok()) {
      std::fprintf(stderr, "replay: --theta: %s\n", tf.message.c_str());
      return 2;
    }
    theta = tf.values;
  }
  const Cassie model;
  const CassieFixedSpring qpModel;
  RomPlanner<Approx> planner(ReducedOrderModel<Approx>{}, walkingPlannerOptions(walk.controller));
  WalkingLoop<RomPlanner<Approx>> loop(model, qpModel, planner, walk);

  viz::RolloutRecorder<Cassie> rec(model, ro);
  rec.setTitle("Cassie, " + std::string(thetaFile.empty() ? "LIP (theta0)" : thetaFile));
  rec.setTask(task, comHeightOf(task, model));
  const WalkResult r = loop.run(task, theta, nullptr, rec);
  rec.setInfo("outcome", r.walked() ? "walked " + std::to_string(r.steps.size()) + " steps" : r.message);
  try {
    viz::writeReplayHtml(out, rec.recording());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "replay: %s\n", e.what());
    return 3;
  }
  std::printf("%s: %d frames over %.2f s, %zu plans, %.0f kB (%s)\n", out.c_str(), rec.recording().frames(),
              rec.recording().duration(), rec.recording().plans.size(),
              static_cast<double>(std::filesystem::file_size(out)) / 1000.0, r.walked() ? "walked" : r.message.c_str());
  return r.walked() ? 0 : 1;
}

int main(int argc, char** argv) {
  return romrl::examples::guardedMain("replay", [&] { return run(argc, argv); });
}
