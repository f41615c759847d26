// evaluate: closed-loop cost landscapes of one θ over the paper's task grid, and the
// comparison of two θ (A against B, e.g. learned against the LIP).
//
//   evaluate --theta A.csv [--against B.csv] [--grid paper|coarse] [--plane stride-turning|stride-incline|both]
//            [--workers N] --out DIR [--duration S] [--settle S] [--max-cells N] [--stride-values LIST] ...
//            [--simulator project|simbody|simbody-like]
//   evaluate --theta A.csv --out DIR --replay-cell STRIDE,TURNING,INCLINE [--replay FILE.html]
//
// Writes DIR/cells.csv (A; B in DIR/against/cells.csv), DIR/summary.md, the single-model
// landscapes DIR/landscape_<plane>.png (B: DIR/against/...), and with --against the ratio
// maps DIR/compare_<plane>.png and DIR/comparison.csv. Resumable: rerun the same command
// and only the cells missing from the CSV files run. docs/eval.md explains the outputs.
// --replay-cell runs that one cell of A as the landscape does and writes its HTML replay
// (default DIR/replay_<stride>_<turning>_<incline>.html) with the cell's verdict.
// --simulator runs the rollouts on one of Simbody's simulators instead of the project's (a
// second opinion on a few cells: the like-for-like one is about 2000x slower, docs/sim.md);
// the simulator is part of each cell's key, so a rerun on another simulator never reuses
// these cells (use another folder to keep both sets of figures).
// Exit status: 0 done, 1 an output could not be written, 2 bad arguments or θ file.
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "common/cli.hpp"
#include "common/simulator_option.hpp"
#include "romrl/core/file_lock.hpp"
#include "romrl/core/workers.hpp"
#include "romrl/eval/compare.hpp"
#include "romrl/eval/landscape.hpp"
#include "romrl/viz/replay.hpp"

using namespace romrl;
using namespace romrl::eval;

namespace {

using Approx = LipMonomial2;

std::string clock(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  char b[32];
  const long t = std::lround(s);
  if (t >= 3600) std::snprintf(b, sizeof b, "%ldh%02ldm", t / 3600, (t / 60) % 60);
  else std::snprintf(b, sizeof b, "%ldm%02lds", t / 60, t % 60);
  return b;
}

bool parseList(const std::string& s, std::vector<double>& out, std::string& err) {
  if (examples::parseNumberList(s, out)) return true;
  err = "not a comma-separated list of finite numbers: '" + s + "'";
  return false;
}

// A --*-values list as a grid axis: sorted and without repeats (an axis increases strictly).
bool parseAxis(const std::string& s, std::vector<double>& out, std::string& err) {
  if (!parseList(s, out, err)) return false;
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return true;
}

std::string stemName(const std::string& path) { return std::filesystem::path(path).stem().string(); }

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"evaluate: closed-loop cost landscapes of a θ over the task grid, and A against B", "evaluate"};
  std::string thetaA, thetaB, grid = "paper", plane = "both", out;
  std::size_t workers = 0, maxCells = 0, progressEvery = 0;
  double duration = 10.0, settle = 6.0, strideTol = 0.05, turningTol = 0.10, turningFloor = 0.05;
  std::string strideValues, turningValues, inclineValues, nameA, nameB, replayCell, replayFile;
  app.add_option("--theta", thetaA, "θ file of model A (90 values, LIP ⊕ monomials ≤ 2)")->required();
  app.add_option("--against", thetaB, "θ file of model B to compare A against (e.g. data/theta/theta0_lip_monomial2.csv)");
  app.add_option("--grid", grid, "task grid: paper (25 strides × 30 turning / 35 inclines) or coarse (the 176 training tasks)")
      ->capture_default_str()
      ->check(CLI::IsMember({"paper", "coarse"}));
  app.add_option("--plane", plane, "planes: stride-turning (incline 0), stride-incline (turning 0) or both")
      ->capture_default_str()
      ->check(CLI::IsMember({"stride-turning", "stride-incline", "both"}));
  app.add_option("--workers", workers, "parallel rollouts (0 = all cores)")
      ->capture_default_str()
      ->check(examples::integer(0, 1024));
  app.add_option("--out", out, "output folder (created; rerunning resumes)")->required();
  app.add_option("--duration", duration, "simulated seconds per rollout")->capture_default_str()->check(examples::range(0.5, 600.0));
  app.add_option("--settle", settle, "seconds before periodic windows and the cost count")
      ->capture_default_str()
      ->check(examples::range(0.0, 600.0));
  app.add_option("--max-cells", maxCells, "run only the first N cells of the grid (0 = all)")
      ->capture_default_str()
      ->check(examples::nonNegative<std::size_t>());
  app.add_option("--stride-values", strideValues, "comma-separated strides (m) replacing the grid's")
      ->check(examples::numberList(examples::kStrideRange));
  app.add_option("--turning-values", turningValues, "comma-separated turning rates (rad/s) replacing the grid's")
      ->check(examples::numberList(examples::kTurningRange));
  app.add_option("--incline-values", inclineValues, "comma-separated inclines (rad) replacing the grid's")
      ->check(examples::numberList(examples::kInclineRange));
  app.add_option("--stride-tol", strideTol, "viable: |achieved − commanded stride| ≤ this (m)")
      ->capture_default_str()
      ->check(examples::range(0.0, 10.0));
  app.add_option("--turning-tol", turningTol, "viable: turning-rate error ≤ this fraction of the commanded rate")
      ->capture_default_str()
      ->check(examples::range(0.0, 100.0));
  app.add_option("--turning-floor", turningFloor, "viable: ... or ≤ this (rad/s), whichever is larger")
      ->capture_default_str()
      ->check(examples::range(0.0, 10.0));
  app.add_option("--name-a", nameA, "label of A in figures and summary (default: file stem)");
  app.add_option("--name-b", nameB, "label of B (default: file stem)");
  app.add_option("--replay-cell", replayCell,
                 "run only this cell of A (STRIDE,TURNING,INCLINE: m, rad/s, rad) and write its HTML replay")
      ->check(examples::taskList());
  app.add_option("--replay", replayFile, "the replay file of --replay-cell (default DIR/replay_<cell>.html)");
  LandscapeOptions o;
  examples::addSimulatorOption(app, o.simulator);
  app.add_option("--progress-every", progressEvery, "progress line every N cells when not a terminal (0 = about 20 lines)")
      ->capture_default_str()
      ->check(examples::nonNegative<std::size_t>());
  if (const int rc = examples::parse(app, argc, argv); rc >= 0) return rc;

  o.grid = grid == "coarse" ? TaskGridAxes::training() : TaskGridAxes::paperEvaluation();
  std::string err;
  if (!strideValues.empty() && !parseAxis(strideValues, o.grid.stride, err)) {
    std::fprintf(stderr, "evaluate: --stride-values: %s\n", err.c_str());
    return 2;
  }
  if (!turningValues.empty() && !parseAxis(turningValues, o.grid.turning, err)) {
    std::fprintf(stderr, "evaluate: --turning-values: %s\n", err.c_str());
    return 2;
  }
  if (!inclineValues.empty() && !parseAxis(inclineValues, o.grid.incline, err)) {
    std::fprintf(stderr, "evaluate: --incline-values: %s\n", err.c_str());
    return 2;
  }
  if (settle >= duration) {
    std::fprintf(stderr, "evaluate: --settle (%g s) must be below --duration (%g s)\n", settle, duration);
    return 2;
  }
  o.strideTurning = plane != "stride-incline";
  o.strideIncline = plane != "stride-turning";
  o.walk.duration = duration;
  o.viability.settleTime = settle;
  o.viability.strideTolerance = strideTol;
  o.viability.turningTolerance = turningTol;
  o.viability.turningFloor = turningFloor;
  o.workers = workers;
  o.maxCells = maxCells;

  const int nTheta = ReducedOrderModel<Approx>::kParameters;
  const ThetaFile a = readThetaCsv(thetaA, {nTheta});
  if (!a.ok()) {
    std::fprintf(stderr, "evaluate: --theta: %s\n", a.message.c_str());
    return 2;
  }
  ThetaFile b;
  if (!thetaB.empty()) {
    b = readThetaCsv(thetaB, {nTheta});
    if (!b.ok()) {
      std::fprintf(stderr, "evaluate: --against: %s\n", b.message.c_str());
      return 2;
    }
  }
  if (!replayFile.empty() && replayCell.empty()) {
    std::fprintf(stderr, "evaluate: --replay needs --replay-cell (the cell to replay)\n");
    return 2;
  }
  if (!replayCell.empty()) {
    std::vector<double> v;
    if (!parseList(replayCell, v, err) || v.size() != 3) {
      std::fprintf(stderr, "evaluate: --replay-cell: %s\n",
                   err.empty() ? "give STRIDE,TURNING,INCLINE (three numbers)" : err.c_str());
      return 2;
    }
    CellTask cell;
    cell.stride = v[0];
    cell.turning = v[1];
    cell.incline = v[2];
    cell.plane = cell.incline != 0.0 ? Plane::StrideIncline : Plane::StrideTurning;
    if (const std::string why = validateTask(cellPlannerTask(cell, o.comHeight)); !why.empty()) {
      std::fprintf(stderr, "evaluate: --replay-cell: %s\n", why.c_str());
      return 2;
    }
    if (replayFile.empty()) {
      char name[128];
      std::snprintf(name, sizeof name, "replay_%+.3f_%+.3f_%+.3f.html", cell.stride, cell.turning, cell.incline);
      replayFile = (std::filesystem::path(out) / name).string();
    }
    std::error_code ec;
    std::filesystem::create_directories(out, ec);
    const Cassie model;
    const CassieFixedSpring qpModel;
    o.comHeight = comHeightOrReference(o.comHeight, model);  // once, for the page and the walk
    viz::RolloutRecorder<Cassie> rec(model);
    rec.setTitle("Cassie, " + (nameA.empty() ? stemName(thetaA) : nameA) + ", one landscape cell");
    rec.setTask(cellPlannerTask(cell, o.comHeight));
    rec.setInfo("simulator", toString(o.simulator));
    WalkResult walk;
    const CellResult c = runCell<Approx>(model, qpModel, a.values, cell, o, rec, &walk);
    char verdict[256];
    std::snprintf(verdict, sizeof verdict, "%s, %s%s, stride %.3f m, yaw rate %.3f rad/s", toString(c.outcome),
                  c.periodic() ? "periodic" : "not periodic: ", c.periodic() ? "" : toString(c.check), c.stride,
                  c.yawRate);
    if (c.periodic()) {
      const std::size_t n = std::strlen(verdict);
      std::snprintf(verdict + n, sizeof verdict - n, ", cost %.0f N²m²/s", c.cost);
    }
    rec.setInfo("cell", std::string(c.viable ? "viable" : "not viable") + ", " +
                            (c.periodic() ? std::string("periodic") : std::string("not periodic: ") + toString(c.check)));
    char achieved[128];
    std::snprintf(achieved, sizeof achieved, "stride %.3f m, %.3f rad/s", c.stride, c.yawRate);
    rec.setInfo("achieved", achieved);
    if (c.periodic()) rec.setInfo("cost", std::to_string(std::lround(c.cost)) + " N²m²/s");
    try {
      viz::writeReplayHtml(replayFile, rec.recording());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "evaluate: %s\n", e.what());
      return 1;
    }
    std::printf("cell stride %+.3f m, turning %+.3f rad/s, incline %+.3f rad: %s (%s)\n", cell.stride, cell.turning,
                cell.incline, c.viable ? "viable" : "not viable", verdict);
    if (!c.message.empty()) std::printf("  %s\n", c.message.c_str());
    std::printf("replay: %s (%d frames over %.2f s)\n", replayFile.c_str(), rec.recording().frames(),
                rec.recording().duration());
    return 0;
  }
  if (nameA.empty()) nameA = stemName(thetaA);
  if (nameB.empty() && !thetaB.empty()) nameB = stemName(thetaB);

  namespace fs = std::filesystem;
  const bool tty = isatty(fileno(stderr)) != 0;
  const std::size_t cellsPerModel = [&] {
    std::size_t n = gridCells(o.grid, o.strideTurning, o.strideIncline).size();
    return maxCells > 0 ? std::min(n, maxCells) : n;
  }();
  std::printf("evaluate: %zu cells per model (%s grid, %s), %.1f s rollouts on the %s simulator, cost after %.1f s, %zu "
              "workers\n",
              cellsPerModel, grid.c_str(), plane.c_str(), duration, toString(o.simulator), settle,
              workers ? workers : static_cast<std::size_t>(availableCores()));
  std::fflush(stdout);

  auto runOne = [&](const Eigen::VectorXd& theta, const std::string& dir, const std::string& label) {
    LandscapeOptions oo = o;
    const std::size_t every = progressEvery ? progressEvery : std::max<std::size_t>(1, cellsPerModel / 20);
    oo.progress = [&, every](const LandscapeProgress& p) {
      const double perMin = p.elapsed > 0 ? 60.0 * p.done / p.elapsed : 0.0;
      if (tty) {
        std::fprintf(stderr, "\r%s: %zu/%zu cells (%zu done before), %.1f cells/min, ETA %s   ", label.c_str(), p.done,
                     p.total, p.skipped, perMin, clock(p.eta()).c_str());
        if (p.done == p.total) std::fprintf(stderr, "\n");
      } else if (p.done % every == 0 || p.done == p.total) {
        std::fprintf(stderr, "%s: %zu/%zu cells (%zu done before), %.1f cells/min, elapsed %s, ETA %s\n", label.c_str(),
                     p.done, p.total, p.skipped, perMin, clock(p.elapsed).c_str(), clock(p.eta()).c_str());
      }
    };
    return runLandscape<Approx>(theta, dir, oo);
  };

  // The tolerances judge every cell's task_ok and viable, and are not part of a cell's key:
  // cells judged with other tolerances must not be mixed with new ones in one folder.
  {
    std::error_code ec;
    fs::create_directories(out, ec);
    const std::string judging = (fs::path(out) / "judging.txt").string();
    char mine[256];
    std::snprintf(mine, sizeof mine, "stride_tol %.17g\nturning_tol %.17g\nturning_floor %.17g\n", strideTol,
                  turningTol, turningFloor);
    std::ifstream in(judging);
    if (in) {
      std::stringstream have;
      have << in.rdbuf();
      if (have.str() != mine) {
        std::fprintf(stderr,
                     "evaluate: %s holds cells judged with other tolerances (%s has\n%s), not\n%s"
                     "rerun with those flags (--stride-tol, --turning-tol, --turning-floor) or choose another --out\n",
                     out.c_str(), judging.c_str(), have.str().c_str(), mine);
        return 2;
      }
    } else {
      try {
        files::writeDurably(judging, mine);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "evaluate: %s\n", e.what());
        return 1;
      }
    }
  }

  const LandscapeRun ra = runOne(a.values, out, nameA);
  if (!ra.ok()) {
    std::fprintf(stderr, "evaluate: %s\n", ra.error.c_str());
    return 1;
  }
  if (ra.tornLine) std::fprintf(stderr, "evaluate: %s/cells.csv ended in a partial line (dropped, that cell reruns)\n", out.c_str());
  std::printf("%s: %zu cells run, %zu already in %s/cells.csv\n", nameA.c_str(), ra.ran, ra.skipped, out.c_str());
  LandscapeRun rb;
  const std::string dirB = (fs::path(out) / "against").string();
  if (!thetaB.empty()) {
    rb = runOne(b.values, dirB, nameB);
    if (!rb.ok()) {
      std::fprintf(stderr, "evaluate: %s\n", rb.error.c_str());
      return 1;
    }
    std::printf("%s: %zu cells run, %zu already in %s/cells.csv\n", nameB.c_str(), rb.ran, rb.skipped, dirB.c_str());
  }

  // Figures and the summary.
  int failures = 0;
  std::vector<std::string> pngs;
  auto render = [&](const PlotResult& r) {
    if (r.rendered) pngs.push_back(r.pngPath);
    else {
      std::fprintf(stderr, "evaluate: %s\n", r.message.c_str());
      if (!r.scriptWritten) ++failures;
    }
  };
  const std::vector<Plane> planes = [&] {
    std::vector<Plane> p;
    if (o.strideTurning) p.push_back(Plane::StrideTurning);
    if (o.strideIncline) p.push_back(Plane::StrideIncline);
    return p;
  }();
  for (Plane p : planes) {
    render(plotLandscape(ra.cells, p, (fs::path(out) / (std::string("landscape_") + toString(p))).string(), nameA));
    if (!thetaB.empty())
      render(plotLandscape(rb.cells, p, (fs::path(dirB) / (std::string("landscape_") + toString(p))).string(), nameB));
  }
  std::ostringstream md;
  md << "# Evaluation\n\n"
     << "A: `" << thetaA << "` (θ hash " << thetaHash(a.values) << ")";
  if (!thetaB.empty()) md << "; B: `" << thetaB << "` (θ hash " << thetaHash(b.values) << ")";
  md << "\n\nGrid: " << grid << ", planes: " << plane << ", " << cellsPerModel << " cells per model; " << duration
     << " s rollouts on the " << toString(o.simulator) << " simulator, cost and periodic windows after " << settle << " s; viable: walked, periodic (4 steps: stride < 2 cm, "
     << "side step < 3 cm, pelvis height < 3 cm, yaw < 0.1 rad), stride within " << strideTol << " m, turning rate within "
     << 100 * turningTol << " % (at least " << turningFloor << " rad/s).\n\n"
     << landscapeMarkdown(ra.cells, nameA) << "\n";
  if (!thetaB.empty()) {
    md << landscapeMarkdown(rb.cells, nameB) << "\n";
    const std::vector<PlaneComparison> cmp = compareLandscapes(ra.cells, rb.cells);
    md << comparisonMarkdown(cmp, ra.cells, rb.cells, nameA, nameB) << "\n";
    if (!writeComparisonSummaryCsv((fs::path(out) / "comparison.csv").string(), cmp)) ++failures;
    for (const PlaneComparison& pc : cmp)
      render(plotComparison(pc, (fs::path(out) / (std::string("compare_") + toString(pc.plane))).string(), nameA, nameB));
  }
  md << "Figures:";
  for (const std::string& p : pngs) md << " `" << fs::relative(p, out).string() << "`";
  md << "\n";
  {
    std::ofstream f((fs::path(out) / "summary.md").string());
    f << md.str();
    if (!f) ++failures;
  }
  std::printf("%s", md.str().c_str());
  return failures ? 1 : 0;
}
