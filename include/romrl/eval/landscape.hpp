#pragma once
// The landscape runner: closed-loop rollouts of one θ over a task grid, in parallel and
// resumable.
//
//   romrl::eval::LandscapeOptions o;             // the paper's grid, 10 s, settle 6 s
//   o.workers = 2;
//   const auto run = romrl::eval::runLandscape(theta, "out/eval", o);   // → out/eval/cells.csv
//
// Each cell is one WalkingLoop<RomPlanner<Approx>>::run(task, θ) judged by judgeRollout, on
// the simulator of LandscapeOptions::simulator (romrl::Simulator by default; the Simbody
// simulators give a second opinion on a few cells, docs/sim.md).
// Every finished cell is appended (and flushed) to DIR/cells.csv as it completes, so a
// killed run loses only the cells in flight; a rerun reads the file back, skips the cells
// already there (keyed by plane, task, θ hash, duration and settle time), drops a torn last
// line, and at the end rewrites the file in grid order, so the final file is the same for
// any number of workers. One loop and planner per worker; the Cassie models are shared
// read-only. A rollout is deterministic (walkingPlannerOptions stops every solve on its
// evaluation cap), so the result does not depend on the worker count or on the order.
#include <Eigen/Core>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <vector>

#include "romrl/core/worker_pool.hpp"
#include "romrl/env.hpp"
#include "romrl/eval/cells_csv.hpp"
#include "romrl/eval/periodic.hpp"
#include "romrl/rom.hpp"
#include "romrl/sim/simulator_kind.hpp"

namespace romrl::eval {

struct LandscapeProgress {
  std::size_t done = 0, total = 0;  // cells finished in this run / to run in this run
  std::size_t skipped = 0;          // already in the file
  double elapsed = 0.0;             // s of wall time
  double eta() const noexcept { return done > 0 ? elapsed * static_cast<double>(total - done) / static_cast<double>(done) : 0.0; }
  const CellResult* last = nullptr;  // the cell just finished
};

struct LandscapeOptions {
  TaskGridAxes grid = TaskGridAxes::paperEvaluation();
  bool strideTurning = true, strideIncline = true;
  WalkOptions walk = defaultWalk();  // duration 10 s; its settleTime is set from viability
  ViabilityCriteria viability{};     // settle 6 s, tolerances
  std::size_t workers = 0;           // 0 = all cores
  std::size_t maxCells = 0;          // 0 = the whole grid; else only the first N cells of it
  // m, every cell's CoM-height task; 0 = the reference's (referenceComHeight: the standing
  // pose with the pelvis at 0.85 m). Not part of a cell's key: use a new folder to change it.
  double comHeight = 0.0;
  // The simulated robot (part of a cell's key and the CSV's last column), and the
  // RungeKuttaMerson accuracy of the Simbody simulators.
  SimulatorKind simulator = SimulatorKind::Project;
  double nativeAccuracy = 1.0e-3;
  std::function<void(const LandscapeProgress&)> progress;  // called after each cell (under a lock)

  static WalkOptions defaultWalk() {
    WalkOptions w;
    w.duration = 10.0;
    return w;
  }
};

struct LandscapeRun {
  std::vector<CellResult> cells;  // this θ's cells of the grid, in grid order
  std::size_t ran = 0, skipped = 0;
  int malformedRows = 0;          // rows of the old file that did not parse (dropped)
  bool tornLine = false;          // the old file ended in a partial line (dropped)
  std::string error;              // set when the output cannot be written (nothing ran)
  bool ok() const noexcept { return error.empty(); }
};

// Judges one finished rollout into a CSV row.
inline CellResult makeCellResult(const CellTask& t, const std::string& hash, const WalkResult& r, double duration,
                                 const ViabilityCriteria& c, SimulatorKind sim = SimulatorKind::Project) {
  CellResult out;
  out.task = t;
  out.simulator = sim;
  out.thetaHash = hash;
  out.duration = duration;
  out.settle = c.settleTime;
  const CellVerdict v = judgeRollout(r, withCoordinates(WalkingTask{}, t.stride, t.turning, t.incline), c);
  out.outcome = r.outcome;
  out.time = r.time;
  out.steps = static_cast<int>(r.steps.size());
  out.check = v.gait.check;
  out.variation = v.gait.variation;
  out.windowSteps = v.gait.periodic() ? v.gait.last - v.gait.first + 1 : 0;
  out.stride = v.gait.periodic() ? v.gait.stride : r.summary.strideMean;
  out.sideStep = v.gait.periodic() ? v.gait.sideStep : r.summary.sideStepMean;
  out.pelvisHeight = v.gait.periodic() ? v.gait.pelvisHeight : r.summary.pelvisHeightMean;
  out.yawRate = v.gait.periodic() ? v.gait.yawRate : r.summary.yawRate;
  out.cost = v.gait.periodic() ? v.gait.cost : NAN;
  out.taskOk = v.taskOk();
  out.viable = v.viable();
  out.message = r.message;
  return out;
}

// The walking task of a cell: its stride, turning rate and incline at the CoM height (0 =
// the reference's, which the walk resolves: comHeightOf).
inline WalkingTask cellTask(const CellTask& c, double comHeight) {
  WalkingTask task = withCoordinates(WalkingTask{}, c.stride, c.turning, c.incline);
  task.comHeight = comHeight;
  return task;
}

// One cell exactly as runLandscape runs it (same walk, task and verdict), with an observer
// of the control ticks, observer(t, simData, controller): e.g. a viz::RolloutRecorder, to
// watch a cell (evaluate --replay-cell). `walk` (optional) receives the raw rollout.
template <class Approx = LipMonomial2, class Observer>
CellResult runCell(const Cassie& model, const CassieFixedSpring& qpModel, const Eigen::VectorXd& theta,
                   const CellTask& cell, const LandscapeOptions& opt, Observer&& observer,
                   WalkResult* walk = nullptr) {
  WalkOptions w = opt.walk;
  w.settleTime = opt.viability.settleTime;
  const WalkResult r = withSimulator(opt.simulator, w.sim, opt.nativeAccuracy,
                                     [&]<class Sim>(std::type_identity<Sim>, const typename Sim::Options& so) {
    RomPlanner<Approx> planner(ReducedOrderModel<Approx>{}, walkingPlannerOptions(w.controller));
    WalkingLoop<RomPlanner<Approx>, Springed, FixedSpring, Sim> loop(model, qpModel, planner, withSimulatorOptions(w, so));
    return loop.run(cellTask(cell, opt.comHeight), theta, nullptr, std::forward<Observer>(observer));
  });
  CellResult c = makeCellResult(cell, thetaHash(theta), r, w.duration, opt.viability, opt.simulator);
  if (walk) *walk = r;
  return c;
}

namespace detail {

// The grid's cells with those already in the file (same θ, duration, settle, simulator)
// filled in; `todo` the indices still to run.
struct CellPlan {
  std::vector<CellTask> grid;
  std::vector<CellResult> results;
  std::vector<std::size_t> todo;
};
inline CellPlan planCells(const CellsFile& old, const LandscapeOptions& opt, const std::string& hash,
                          const WalkOptions& walk, std::size_t& skipped) {
  std::unordered_map<std::string, std::size_t> done;
  for (std::size_t i = 0; i < old.cells.size(); ++i) done[cellKey(old.cells[i])] = i;
  CellPlan p;
  p.grid = gridCells(opt.grid, opt.strideTurning, opt.strideIncline);
  if (opt.maxCells > 0 && p.grid.size() > opt.maxCells) p.grid.resize(opt.maxCells);
  p.results.resize(p.grid.size());
  for (std::size_t i = 0; i < p.grid.size(); ++i) {
    const auto it = done.find(cellKey(p.grid[i], hash, walk.duration, walk.settleTime, opt.simulator));
    if (it != done.end()) {
      p.results[i] = old.cells[it->second];
      ++skipped;
    } else p.todo.push_back(i);
  }
  return p;
}

// Runs the cells still to do on opt.workers threads (one planner and walking loop each),
// appending each row to `out` as it finishes.
template <class Approx>
void runCells(CellPlan& p, const Eigen::VectorXd& theta, const std::string& hash, const WalkOptions& walk,
              const LandscapeOptions& opt, std::size_t skipped, std::FILE* out) {
  const Cassie model;
  const CassieFixedSpring qpModel;
  WorkerPool pool(opt.workers);
  std::mutex mutex;
  LandscapeProgress prog;
  prog.total = p.todo.size();
  prog.skipped = skipped;
  const auto t0 = std::chrono::steady_clock::now();
  withSimulator(opt.simulator, walk.sim, opt.nativeAccuracy,
                [&]<class Sim>(std::type_identity<Sim>, const typename Sim::Options& so) {
    const BasicWalkOptions<typename Sim::Options> simWalk = withSimulatorOptions(walk, so);
    using Loop = WalkingLoop<RomPlanner<Approx>, Springed, FixedSpring, Sim>;
    std::vector<std::unique_ptr<RomPlanner<Approx>>> planners(pool.size());
    std::vector<std::unique_ptr<Loop>> loops(pool.size());
    pool.parallelFor(p.todo.size(), [&](std::size_t k, std::size_t w) {
      if (!loops[w]) {
        planners[w] = std::make_unique<RomPlanner<Approx>>(ReducedOrderModel<Approx>{}, walkingPlannerOptions(walk.controller));
        loops[w] = std::make_unique<Loop>(model, qpModel, *planners[w], simWalk);
      }
      const std::size_t i = p.todo[k];
      const WalkResult r = loops[w]->run(cellTask(p.grid[i], opt.comHeight), theta);
      CellResult c = makeCellResult(p.grid[i], hash, r, walk.duration, opt.viability, opt.simulator);
      const std::string row = cellsCsvRow(c);
      std::lock_guard<std::mutex> lock(mutex);
      std::fputs(row.c_str(), out);
      std::fflush(out);
      p.results[i] = std::move(c);
      ++prog.done;
      prog.elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      prog.last = &p.results[i];
      if (opt.progress) opt.progress(prog);
    });
  });
}

// The file's final form: the other rows (other θ, other grids) first as they were, then this
// grid in grid order, so the file does not depend on the completion order.
inline bool rewriteCellsInGridOrder(const std::string& path, const std::vector<CellResult>& old,
                                    const std::vector<CellResult>& results) {
  std::unordered_map<std::string, bool> mine;
  for (const CellResult& c : results) mine[cellKey(c)] = true;
  std::vector<CellResult> all;
  for (const CellResult& c : old)
    if (!mine.count(cellKey(c))) all.push_back(c);
  all.insert(all.end(), results.begin(), results.end());
  return writeCellsCsv(path, all);
}

}  // namespace detail

template <class Approx = LipMonomial2>
LandscapeRun runLandscape(const Eigen::VectorXd& theta, const std::string& dir, const LandscapeOptions& opt) {
  namespace fs = std::filesystem;
  LandscapeRun run;
  std::error_code ec;
  fs::create_directories(dir, ec);
  const std::string path = (fs::path(dir) / "cells.csv").string();
  const std::string hash = thetaHash(theta);
  WalkOptions walk = opt.walk;
  walk.settleTime = opt.viability.settleTime;

  // What is already done; the torn tail (if any) is cut so appends start on a fresh line.
  CellsFile old = readCellsCsv(path);
  if (!old.error.empty()) {
    run.error = old.error;
    return run;
  }
  run.malformedRows = old.malformed;
  run.tornLine = old.torn;
  if (old.torn) fs::resize_file(path, old.goodBytes, ec);
  detail::CellPlan plan = detail::planCells(old, opt, hash, walk, run.skipped);

  std::FILE* out = std::fopen(path.c_str(), "ab");
  if (!out) {
    run.error = "cannot write '" + path + "'";
    return run;
  }
  if (old.goodBytes == 0 && std::ftell(out) == 0) {
    std::fprintf(out, "%s\n", cellsCsvHeader());
    std::fflush(out);
  }
  if (!plan.todo.empty()) {
    detail::runCells<Approx>(plan, theta, hash, walk, opt, run.skipped, out);
    run.ran = plan.todo.size();
  }
  std::fclose(out);
  if (!detail::rewriteCellsInGridOrder(path, old.cells, plan.results)) run.error = "cannot rewrite '" + path + "'";
  run.cells = std::move(plan.results);
  return run;
}

}  // namespace romrl::eval
