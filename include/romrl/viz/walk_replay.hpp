#pragma once
// One call from a θ and a task to a replay page: walks the standard closed loop (springed
// Cassie simulated, fixed-spring OSC, WalkingLoop<RomPlanner<Approx>>) with a
// RolloutRecorder attached and writes the self-contained HTML file. Used by the examples'
// --replay flags (walk, evaluate --replay-cell, train --replay-generation).
//
//   const WalkResult r = viz::writeWalkReplay("gen_24.html", theta, task, walkOptions, "generation 24");
//
// The walk is the same as without the recorder (an observer only reads). Throws
// std::runtime_error when the file cannot be written; a fall is not an error (the replay
// shows it, and the result says so).
#include <Eigen/Core>

#include <string>

#include "romrl/env.hpp"
#include "romrl/rom.hpp"
#include "romrl/viz/replay.hpp"

namespace romrl::viz {

template <class Approx = LipMonomial2>
WalkResult writeWalkReplay(const std::string& path, const Eigen::VectorXd& theta, const WalkingTask& task,
                           const WalkOptions& walk, const std::string& title, const RecorderOptions& recorder = {},
                           const ReplayOptions& page = {}) {
  const Cassie model;
  const CassieFixedSpring qpModel;
  RomPlanner<Approx> planner(ReducedOrderModel<Approx>{}, walkingPlannerOptions(walk.controller));
  WalkingLoop<RomPlanner<Approx>> loop(model, qpModel, planner, walk);
  RolloutRecorder<Cassie> rec(model, recorder);
  rec.setTitle(title);
  rec.setTask(task, comHeightOf(task, model));
  const WalkResult r = loop.run(task, theta, nullptr, rec);
  rec.setInfo("outcome", r.walked() ? "walked " + std::to_string(r.steps.size()) + " steps" : r.message);
  writeReplayHtml(path, rec.recording(), page);
  return r;
}

}  // namespace romrl::viz
