#pragma once
// The files of a training run's folder, named in one place: the Trainer writes them, the
// learning curve and `train` read and add to them, and a resume finds them here. The
// layout (docs/learning.md, "A run's folder"):
//
//   generations.csv  rollouts.csv  validation.csv     one row per generation / rollout / validation
//   theta/gen_<g>.csv  theta/mean_<g>.csv             generation g's best candidate, its mean
//   theta/best.csv  theta/mean.csv                    the best so far, the newest mean
//   checkpoint/state.bin  state_<g>.bin  optimizer_<g>.bin
//   config.json  train.log  learning_curve.{png,gp}  comparison.csv  replay/gen_<g>.html  .lock
#include <string>
#include <string_view>

namespace romrl::learn {

struct RunFolder {
  std::string dir;

  static constexpr std::string_view kGenerations = "generations.csv";
  static constexpr std::string_view kRollouts = "rollouts.csv";
  static constexpr std::string_view kValidation = "validation.csv";
  static constexpr std::string_view kGuard = "guard.csv";

  std::string file(std::string_view name) const { return dir + "/" + std::string(name); }
  std::string generations() const { return file(kGenerations); }
  std::string rollouts() const { return file(kRollouts); }
  std::string validation() const { return file(kValidation); }
  std::string guard() const { return file(kGuard); }  // the region guard's checks (Trainer)
  std::string config() const { return file("config.json"); }
  std::string log() const { return file("train.log"); }
  std::string comparison() const { return file("comparison.csv"); }
  std::string learningCurve() const { return file("learning_curve"); }  // the figure's stem: .png, .gp
  std::string lock() const { return file(".lock"); }

  std::string thetaDir() const { return file("theta"); }
  std::string bestTheta(long generation) const { return thetaDir() + "/gen_" + std::to_string(generation) + ".csv"; }
  std::string meanTheta(long generation) const { return thetaDir() + "/mean_" + std::to_string(generation) + ".csv"; }
  std::string bestThetaSoFar() const { return thetaDir() + "/best.csv"; }
  std::string newestMeanTheta() const { return thetaDir() + "/mean.csv"; }

  std::string checkpointDir() const { return file("checkpoint"); }
  std::string state() const { return checkpointDir() + "/state.bin"; }
  std::string state(long generation) const { return checkpointDir() + "/state_" + std::to_string(generation) + ".bin"; }
  std::string optimizer(long generation) const {
    return checkpointDir() + "/optimizer_" + std::to_string(generation) + ".bin";
  }
  // The region guard's last accepted optimizer state, as of the checkpoint of `generation`.
  std::string guardOptimizer(long generation) const {
    return checkpointDir() + "/guard_" + std::to_string(generation) + ".bin";
  }

  std::string replay(long generation) const { return file("replay") + "/gen_" + std::to_string(generation) + ".html"; }

  // What a finished run holds, as `train` says it.
  std::string summary() const {
    return dir + "/{generations.csv, rollouts.csv, validation.csv, theta/mean.csv, theta/mean_<g>.csv, "
                 "theta/gen_<g>.csv, theta/best.csv, learning_curve.png, config.json, comparison.csv}";
  }
};

}  // namespace romrl::learn
