// turned_pelvis: walk forward with the pelvis turned away from the walking direction (the
// paper's §V-D, a task the ROM was not trained for), with a given θ and with the LIP.
//
//   turned_pelvis [--theta FILE] [--offset RAD] [--stride M] [--duration S] [--settle S] [--csv FILE]
//
// The task sets WalkingTask::pelvisYawOffset: the pelvis-yaw regularization target is the
// heading + offset, while the ROM frame, the footsteps and the stride follow the walking
// direction. Reported per model, over the walk after the settle time: the achieved heading
// (direction of the pelvis displacement) against the commanded 0, the pelvis-yaw error
// against heading + offset, the stride (displacement along the heading per step) against
// the task, the lateral drift, and the torque cost per second.
// Exit status: 0 both walked, 1 one fell or diverged, 2 bad arguments, θ or model file.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "../common/cli.hpp"
#include "romrl/env.hpp"
#include "romrl/rom.hpp"

using namespace romrl;

namespace {

using Approx = LipMonomial2;

struct Report {
  std::string name;
  WalkResult walk;
  double heading = NAN, speedAlong = NAN, speedLateral = NAN, stride = NAN;
  double yawErrorMean = NAN, yawErrorMax = NAN, cost = NAN;
};

Report walkTurned(const std::string& name, const Eigen::VectorXd& theta, const WalkingTask& task, const WalkOptions& wo,
                  const Cassie& model, const CassieFixedSpring& qpModel) {
  RomPlanner<Approx> planner(ReducedOrderModel<Approx>{}, walkingPlannerOptions(wo.controller));
  WalkingLoop<RomPlanner<Approx>> loop(model, qpModel, planner, wo);
  struct Sample {
    double t;
    Eigen::Vector3d p;
    double yaw;
  };
  std::vector<Sample> samples;
  samples.reserve(static_cast<std::size_t>(wo.duration * 100) + 2);
  long tick = 0;
  auto obs = [&](double t, Cassie::Data& d, const control::WalkingController<CassieFixedSpring>&) {
    if (tick++ % 10 != 0 || t < wo.settleTime) return;
    samples.push_back({t, model.pointPosition(d, model.pelvisBody(), Eigen::Vector3d::Zero()),
                       control::yawOf(model.bodyRotation(d, model.pelvisBody()))});
  };
  Report r;
  r.name = name;
  r.walk = loop.run(task, theta, nullptr, obs);
  if (samples.size() >= 2) {
    const Sample& a = samples.front();
    const Sample& b = samples.back();
    const Eigen::Vector3d dp = b.p - a.p;
    const double dt = b.t - a.t;
    r.heading = std::atan2(dp.y(), dp.x());
    // The commanded heading is the start's (yaw 0 on the standing pose) + yawOffset.
    const double h = task.yawOffset;
    r.speedAlong = (std::cos(h) * dp.x() + std::sin(h) * dp.y()) / dt;
    r.speedLateral = (-std::sin(h) * dp.x() + std::cos(h) * dp.y()) / dt;
    r.stride = r.speedAlong * (wo.controller.timing.singleSupport + wo.controller.timing.doubleSupport);
    double sum = 0.0, mx = 0.0;
    for (const Sample& s : samples) {
      const double e = std::abs(std::remainder(s.yaw - (h + task.pelvisYawOffset), 2.0 * M_PI));
      sum += e;
      mx = std::max(mx, e);
    }
    r.yawErrorMean = sum / samples.size();
    r.yawErrorMax = mx;
  }
  r.cost = r.walk.summary.torqueCostPerSecond;
  return r;
}

}  // namespace

static int run(int argc, char** argv) {
  CLI::App app{"turned_pelvis: walk forward with the pelvis turned from the walking direction, θ against the LIP",
               "turned_pelvis"};
  std::string thetaFile, csv;
  double offset = 0.5, stride = 0.2, duration = 10.0, settle = 4.0;
  app.add_option("--theta", thetaFile, "θ file (90 values); without it only the LIP walks");
  app.add_option("--offset", offset, "pelvis yaw from the walking direction (rad)")->capture_default_str()->check(examples::range(-1.5, 1.5));
  app.add_option("--stride", stride, "stride task (m per step, along the walking direction)")
      ->capture_default_str()
      ->check(examples::range(-0.5, 0.8));
  app.add_option("--duration", duration, "simulated seconds")->capture_default_str()->check(examples::range(1.0, 600.0));
  app.add_option("--settle", settle, "seconds left out of the measures")->capture_default_str()->check(examples::range(0.0, 600.0));
  app.add_option("--csv", csv, "write one row per model to this CSV");
  if (const int rc = examples::parse(app, argc, argv); rc >= 0) return rc;
  if (settle >= duration - 0.5) {
    std::fprintf(stderr, "turned_pelvis: --settle must be at least 0.5 s below --duration\n");
    return 2;
  }
  std::vector<std::pair<std::string, Eigen::VectorXd>> models;
  if (!thetaFile.empty()) {
    const ThetaFile f = readThetaCsv(thetaFile, {ReducedOrderModel<Approx>::kParameters});
    if (!f.ok()) {
      std::fprintf(stderr, "turned_pelvis: --theta: %s\n", f.message.c_str());
      return 2;
    }
    models.emplace_back(thetaFile, f.values);
  }
  models.emplace_back("LIP (theta0)", ReducedOrderModel<Approx>::lipTheta());

  WalkingTask task;
  task.strideLength = stride;
  task.comHeight = 0.80;  // m: the height of docs/eval.md's turned-pelvis results (not the reference's)
  task.pelvisYawOffset = offset;
  WalkOptions wo;
  wo.duration = duration;
  wo.settleTime = settle;
  const Cassie model;
  const CassieFixedSpring qpModel;
  std::printf("task: stride %.3f m straight ahead (heading 0), pelvis turned %.3f rad; %.1f s, measured after %.1f s\n",
              stride, offset, duration, settle);
  std::printf("%-28s %-9s %9s %11s %11s %9s %9s %10s %12s\n", "model", "outcome", "heading", "yaw err", "yaw err max",
              "stride", "lateral", "speed", "cost");
  std::printf("%-28s %-9s %9s %11s %11s %9s %9s %10s %12s\n", "", "", "rad", "mean rad", "rad", "m", "m/s", "m/s", "N²m²/s");
  std::vector<Report> reports;
  bool allWalked = true;
  for (const auto& [name, theta] : models) {
    Report r = walkTurned(name, theta, task, wo, model, qpModel);
    allWalked = allWalked && r.walk.walked();
    std::printf("%-28s %-9s %+9.3f %11.3f %11.3f %+9.3f %+9.3f %+10.3f %12.0f\n", name.c_str(),
                r.walk.walked() ? "walked" : toString(r.walk.outcome), r.heading, r.yawErrorMean, r.yawErrorMax, r.stride,
                r.speedLateral, r.speedAlong, r.cost);
    if (!r.walk.walked()) std::printf("  ended at t = %.2f s: %s\n", r.walk.time, r.walk.message.c_str());
    reports.push_back(std::move(r));
  }
  if (!csv.empty()) {
    std::ofstream out(csv);
    out << "model,offset,stride_task,outcome,time,heading,yaw_error_mean,yaw_error_max,stride,lateral_speed,speed,cost\n";
    for (const Report& r : reports)
      out << r.name << ',' << offset << ',' << stride << ',' << toString(r.walk.outcome) << ',' << r.walk.time << ','
          << r.heading << ',' << r.yawErrorMean << ',' << r.yawErrorMax << ',' << r.stride << ',' << r.speedLateral << ','
          << r.speedAlong << ',' << r.cost << '\n';
    if (!out) {
      std::fprintf(stderr, "turned_pelvis: cannot write %s\n", csv.c_str());
      return 1;
    }
  }
  return allWalked ? 0 : 1;
}

int main(int argc, char** argv) {
  return romrl::examples::guardedMain("turned_pelvis", [&] { return run(argc, argv); });
}
