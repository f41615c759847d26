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
// Exit status: 0 done, 1 an output could not be written, 2 bad arguments, θ or model file.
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

// Every flag of the program.
struct Args {
  std::string thetaA, thetaB, grid = "paper", plane = "both", out;
  std::size_t workers = 0, maxCells = 0, progressEvery = 0;
  double duration = 10.0, settle = 6.0, strideTol = 0.05, turningTol = 0.10, turningFloor = 0.05;
  std::string strideValues, turningValues, inclineValues, nameA, nameB, replayCell, replayFile;
  SimulatorKind simulator = SimulatorKind::Project;
};

// Parses the command line; ≥ 0: exit with that status (help, or a bad flag).
int parseArgs(int argc, char** argv, Args& x) {
  CLI::App app{"evaluate: closed-loop cost landscapes of a θ over the task grid, and A against B", "evaluate"};
  app.add_option("--theta", x.thetaA, "θ file of model A (90 values, LIP ⊕ monomials ≤ 2)")->required();
  app.add_option("--against", x.thetaB, "θ file of model B to compare A against (e.g. data/theta/theta0_lip_monomial2.csv)");
  app.add_option("--grid", x.grid, "task grid: paper (25 strides × 30 turning / 35 inclines) or coarse (the 176 training tasks)")
      ->capture_default_str()
      ->check(CLI::IsMember({"paper", "coarse"}));
  app.add_option("--plane", x.plane, "planes: stride-turning (incline 0), stride-incline (turning 0) or both")
      ->capture_default_str()
      ->check(CLI::IsMember({"stride-turning", "stride-incline", "both"}));
  app.add_option("--workers", x.workers, "parallel rollouts (0 = all cores)")
      ->capture_default_str()
      ->check(examples::integer(0, 1024));
  app.add_option("--out", x.out, "output folder (created; rerunning resumes)")->required();
  app.add_option("--duration", x.duration, "simulated seconds per rollout")->capture_default_str()->check(examples::range(0.5, 600.0));
  app.add_option("--settle", x.settle, "seconds before periodic windows and the cost count")
      ->capture_default_str()
      ->check(examples::range(0.0, 600.0));
  app.add_option("--max-cells", x.maxCells, "run only the first N cells of the grid (0 = all)")
      ->capture_default_str()
      ->check(examples::nonNegative<std::size_t>());
  app.add_option("--stride-values", x.strideValues, "comma-separated strides (m) replacing the grid's")
      ->check(examples::numberList(examples::kStrideRange));
  app.add_option("--turning-values", x.turningValues, "comma-separated turning rates (rad/s) replacing the grid's")
      ->check(examples::numberList(examples::kTurningRange));
  app.add_option("--incline-values", x.inclineValues, "comma-separated inclines (rad) replacing the grid's")
      ->check(examples::numberList(examples::kInclineRange));
  app.add_option("--stride-tol", x.strideTol, "viable: |achieved − commanded stride| ≤ this (m)")
      ->capture_default_str()
      ->check(examples::range(0.0, 10.0));
  app.add_option("--turning-tol", x.turningTol, "viable: turning-rate error ≤ this fraction of the commanded rate")
      ->capture_default_str()
      ->check(examples::range(0.0, 100.0));
  app.add_option("--turning-floor", x.turningFloor, "viable: ... or ≤ this (rad/s), whichever is larger")
      ->capture_default_str()
      ->check(examples::range(0.0, 10.0));
  app.add_option("--name-a", x.nameA, "label of A in figures and summary (default: file stem)");
  app.add_option("--name-b", x.nameB, "label of B (default: file stem)");
  app.add_option("--replay-cell", x.replayCell,
                 "run only this cell of A (STRIDE,TURNING,INCLINE: m, rad/s, rad) and write its HTML replay")
      ->check(examples::taskList());
  app.add_option("--replay", x.replayFile, "the replay file of --replay-cell (default DIR/replay_<cell>.html)");
  examples::addSimulatorOption(app, x.simulator);
  app.add_option("--progress-every", x.progressEvery, "progress line every N cells when not a terminal (0 = about 20 lines)")
      ->capture_default_str()
      ->check(examples::nonNegative<std::size_t>());
  return examples::parse(app, argc, argv);
}

// The landscape's settings from the flags; "" or what is wrong with them.
std::string landscapeOptions(const Args& x, LandscapeOptions& o) {
  o.simulator = x.simulator;
  o.grid = x.grid == "coarse" ? TaskGridAxes::training() : TaskGridAxes::paperEvaluation();
  std::string err;
  if (!x.strideValues.empty() && !parseAxis(x.strideValues, o.grid.stride, err)) return "--stride-values: " + err;
  if (!x.turningValues.empty() && !parseAxis(x.turningValues, o.grid.turning, err)) return "--turning-values: " + err;
  if (!x.inclineValues.empty() && !parseAxis(x.inclineValues, o.grid.incline, err)) return "--incline-values: " + err;
  if (x.settle >= x.duration) {
    char b[128];
    std::snprintf(b, sizeof b, "--settle (%g s) must be below --duration (%g s)", x.settle, x.duration);
    return b;
  }
  o.strideTurning = x.plane != "stride-incline";
  o.strideIncline = x.plane != "stride-turning";
  o.walk.duration = x.duration;
  o.viability.settleTime = x.settle;
  o.viability.strideTolerance = x.strideTol;
  o.viability.turningTolerance = x.turningTol;
  o.viability.turningFloor = x.turningFloor;
  o.workers = x.workers;
  o.maxCells = x.maxCells;
  return {};
}

// --replay-cell: the cell's task, checked; "" or what is wrong.
std::string replayCellTask(const Args& x, const LandscapeOptions& o, CellTask& cell) {
  std::vector<double> v;
  std::string err;
  if (!parseList(x.replayCell, v, err) || v.size() != 3)
    return "--replay-cell: " + (err.empty() ? std::string("give STRIDE,TURNING,INCLINE (three numbers)") : err);
  cell.stride = v[0];
  cell.turning = v[1];
  cell.incline = v[2];
  cell.plane = cell.incline != 0.0 ? Plane::StrideIncline : Plane::StrideTurning;
  if (const std::string why = validateTask(cellTask(cell, o.comHeight)); !why.empty()) return "--replay-cell: " + why;
  return {};
}

// Runs one cell of A as the landscape does and writes its HTML replay with the verdict.
int replayOneCell(Args x, LandscapeOptions o, const ThetaFile& a, const CellTask& cell) {
  if (x.replayFile.empty()) {
    char name[128];
    std::snprintf(name, sizeof name, "replay_%+.3f_%+.3f_%+.3f.html", cell.stride, cell.turning, cell.incline);
    x.replayFile = (std::filesystem::path(x.out) / name).string();
  }
  std::error_code ec;
  std::filesystem::create_directories(x.out, ec);
  const Cassie model;
  const CassieFixedSpring qpModel;
  viz::RolloutRecorder<Cassie> rec(model);
  rec.setTitle("Cassie, " + (x.nameA.empty() ? stemName(x.thetaA) : x.nameA) + ", one landscape cell");
  const WalkingTask task = cellTask(cell, o.comHeight);
  rec.setTask(task, comHeightOf(task, model));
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
    viz::writeReplayHtml(x.replayFile, rec.recording());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "evaluate: %s\n", e.what());
    return 1;
  }
  std::printf("cell stride %+.3f m, turning %+.3f rad/s, incline %+.3f rad: %s (%s)\n", cell.stride, cell.turning,
              cell.incline, c.viable ? "viable" : "not viable", verdict);
  if (!c.message.empty()) std::printf("  %s\n", c.message.c_str());
  std::printf("replay: %s (%d frames over %.2f s)\n", x.replayFile.c_str(), rec.recording().frames(),
              rec.recording().duration());
  return 0;
}

// The tolerances judge every cell's task_ok and viable, and are not part of a cell's key:
// cells judged with other tolerances must not be mixed with new ones in one folder.
// Returns −1 to go on, else the exit status.
int checkJudging(const Args& x) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(x.out, ec);
  const std::string judging = (fs::path(x.out) / "judging.txt").string();
  char mine[256];
  std::snprintf(mine, sizeof mine, "stride_tol %.17g\nturning_tol %.17g\nturning_floor %.17g\n", x.strideTol,
                x.turningTol, x.turningFloor);
  std::ifstream in(judging);
  if (in) {
    std::stringstream have;
    have << in.rdbuf();
    if (have.str() != mine) {
      std::fprintf(stderr,
                   "evaluate: %s holds cells judged with other tolerances (%s has\n%s), not\n%s"
                   "rerun with those flags (--stride-tol, --turning-tol, --turning-floor) or choose another --out\n",
                   x.out.c_str(), judging.c_str(), have.str().c_str(), mine);
      return 2;
    }
    return -1;
  }
  try {
    files::writeDurably(judging, mine);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "evaluate: %s\n", e.what());
    return 1;
  }
  return -1;
}

// One model's landscape into `dir`, with a progress line every `every` cells (a live one on a
// terminal).
LandscapeRun runModel(const Eigen::VectorXd& theta, const std::string& dir, const std::string& label,
                      LandscapeOptions o, std::size_t every, bool tty) {
  o.progress = [&label, every, tty](const LandscapeProgress& p) {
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
  return runLandscape<Approx>(theta, dir, o);
}

// The figures, DIR/summary.md (also printed) and, with B, DIR/comparison.csv; the number of
// outputs that could not be written.
int writeReport(const Args& x, const LandscapeOptions& o, std::size_t cellsPerModel, const ThetaFile& a,
                const ThetaFile& b, const LandscapeRun& ra, const LandscapeRun& rb, const std::string& dirB) {
  namespace fs = std::filesystem;
  int failures = 0;
  std::vector<std::string> pngs;
  auto render = [&](const PlotResult& r) {
    if (r.rendered) pngs.push_back(r.pngPath);
    else {
      std::fprintf(stderr, "evaluate: %s\n", r.message.c_str());
      if (!r.scriptWritten) ++failures;
    }
  };
  std::vector<Plane> planes;
  if (o.strideTurning) planes.push_back(Plane::StrideTurning);
  if (o.strideIncline) planes.push_back(Plane::StrideIncline);
  const bool withB = !x.thetaB.empty();
  for (Plane p : planes) {
    render(plotLandscape(ra.cells, p, (fs::path(x.out) / (std::string("landscape_") + toString(p))).string(), x.nameA));
    if (withB)
      render(plotLandscape(rb.cells, p, (fs::path(dirB) / (std::string("landscape_") + toString(p))).string(), x.nameB));
  }
  std::ostringstream md;
  md << "# Evaluation\n\n"
     << "A: `" << x.thetaA << "` (θ hash " << thetaHash(a.values) << ")";
  if (withB) md << "; B: `" << x.thetaB << "` (θ hash " << thetaHash(b.values) << ")";
  md << "\n\nGrid: " << x.grid << ", planes: " << x.plane << ", " << cellsPerModel << " cells per model; " << x.duration
     << " s rollouts on the " << toString(o.simulator) << " simulator, cost and periodic windows after " << x.settle
     << " s; viable: walked, periodic (4 steps: stride < 2 cm, "
     << "side step < 3 cm, pelvis height < 3 cm, yaw < 0.1 rad), stride within " << x.strideTol
     << " m, turning rate within " << 100 * x.turningTol << " % (at least " << x.turningFloor << " rad/s).\n\n"
     << landscapeMarkdown(ra.cells, x.nameA) << "\n";
  if (withB) {
    md << landscapeMarkdown(rb.cells, x.nameB) << "\n";
    const std::vector<PlaneComparison> cmp = compareLandscapes(ra.cells, rb.cells);
    md << comparisonMarkdown(cmp, ra.cells, rb.cells, x.nameA, x.nameB) << "\n";
    if (!writeComparisonSummaryCsv((fs::path(x.out) / "comparison.csv").string(), cmp)) ++failures;
    for (const PlaneComparison& pc : cmp)
      render(plotComparison(pc, (fs::path(x.out) / (std::string("compare_") + toString(pc.plane))).string(), x.nameA,
                            x.nameB));
  }
  md << "Figures:";
  for (const std::string& p : pngs) md << " `" << fs::relative(p, x.out).string() << "`";
  md << "\n";
  {
    std::ofstream f((fs::path(x.out) / "summary.md").string());
    f << md.str();
    if (!f) ++failures;
  }
  std::printf("%s", md.str().c_str());
  return failures;
}

}  // namespace

static int run(int argc, char** argv) {
  Args x;
  if (const int rc = parseArgs(argc, argv, x); rc >= 0) return rc;
  auto fail = [](const std::string& msg, int rc = 2) {
    std::fprintf(stderr, "evaluate: %s\n", msg.c_str());
    return rc;
  };
  LandscapeOptions o;
  if (const std::string why = landscapeOptions(x, o); !why.empty()) return fail(why);

  const int nTheta = ReducedOrderModel<Approx>::kParameters;
  const ThetaFile a = readThetaCsv(x.thetaA, {nTheta});
  if (!a.ok()) return fail("--theta: " + a.message);
  ThetaFile b;
  if (!x.thetaB.empty()) {
    b = readThetaCsv(x.thetaB, {nTheta});
    if (!b.ok()) return fail("--against: " + b.message);
  }
  if (!x.replayFile.empty() && x.replayCell.empty()) return fail("--replay needs --replay-cell (the cell to replay)");
  if (!x.replayCell.empty()) {
    CellTask cell;
    if (const std::string why = replayCellTask(x, o, cell); !why.empty()) return fail(why);
    return replayOneCell(x, o, a, cell);
  }
  if (x.nameA.empty()) x.nameA = stemName(x.thetaA);
  if (x.nameB.empty() && !x.thetaB.empty()) x.nameB = stemName(x.thetaB);

  const bool tty = isatty(fileno(stderr)) != 0;
  const std::size_t cellsPerModel = [&] {
    std::size_t n = gridCells(o.grid, o.strideTurning, o.strideIncline).size();
    return x.maxCells > 0 ? std::min(n, x.maxCells) : n;
  }();
  std::printf("evaluate: %zu cells per model (%s grid, %s), %.1f s rollouts on the %s simulator, cost after %.1f s, %d "
              "workers\n",
              cellsPerModel, x.grid.c_str(), x.plane.c_str(), x.duration, toString(o.simulator), x.settle,
              resolveWorkers(static_cast<int>(x.workers), "evaluate"));
  std::fflush(stdout);
  if (const int rc = checkJudging(x); rc >= 0) return rc;

  const std::size_t every = x.progressEvery ? x.progressEvery : std::max<std::size_t>(1, cellsPerModel / 20);
  const LandscapeRun ra = runModel(a.values, x.out, x.nameA, o, every, tty);
  if (!ra.ok()) return fail(ra.error, 1);
  if (ra.tornLine) std::fprintf(stderr, "evaluate: %s/cells.csv ended in a partial line (dropped, that cell reruns)\n", x.out.c_str());
  std::printf("%s: %zu cells run, %zu already in %s/cells.csv\n", x.nameA.c_str(), ra.ran, ra.skipped, x.out.c_str());
  LandscapeRun rb;
  const std::string dirB = (std::filesystem::path(x.out) / "against").string();
  if (!x.thetaB.empty()) {
    rb = runModel(b.values, dirB, x.nameB, o, every, tty);
    if (!rb.ok()) return fail(rb.error, 1);
    std::printf("%s: %zu cells run, %zu already in %s/cells.csv\n", x.nameB.c_str(), rb.ran, rb.skipped, dirB.c_str());
  }
  return writeReport(x, o, cellsPerModel, a, b, ra, rb, dirB) ? 1 : 0;
}

int main(int argc, char** argv) {
  return romrl::examples::guardedMain("evaluate", [&] { return run(argc, argv); });
}
