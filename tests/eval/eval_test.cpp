// Evaluation: the periodic-gait detector on synthetic step sequences, the comparison on
// hand-made landscapes, the resumable cells CSV, and a real evaluation of a tiny grid
// (real Simbody rollouts, real NLopt plans, short horizons).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "romrl/eval/compare.hpp"
#include "romrl/eval/landscape.hpp"
#include "support/cassie_models.hpp"

using namespace romrl;
using namespace romrl::eval;

namespace {

constexpr double kStep = 0.45;  // s per step (0.35 single + 0.10 double support)

// n steady steps: stride 0.2, side step 0.25, pelvis 0.85, yaw `rate` per second, 100 N²m²
// per second of torque cost.
std::vector<StepRecord> steady(int n, double rate = 0.0) {
  std::vector<StepRecord> s(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    StepRecord& r = s[static_cast<std::size_t>(i)];
    r.index = i;
    r.stance = sideAt(i % 2);
    r.time = kStep * (i + 1);
    r.stride = 0.2;
    r.sideStep = 0.25;
    r.pelvisHeight = 0.85;
    r.yaw = rate * r.time;
    r.torqueCost = 100.0 * kStep;
  }
  return s;
}

std::string tempDir(const std::string& name) {
  const auto p = std::filesystem::temp_directory_path() / ("romrl_eval_test_" + name);
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p.string();
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST_CASE("periodic: a steady gait passes; the stretch, achieved task and cost are measured after the settle time", "[eval]") {
  const std::vector<StepRecord> s = steady(20);  // touchdowns at 0.45 … 9.0 s
  const PeriodicGait g = findPeriodicGait(s, 6.0);
  REQUIRE(g.periodic());
  // The first window step's previous touchdown is the first at or after 6 s (step 13, t = 6.3).
  CHECK(s[static_cast<std::size_t>(g.first - 1)].time >= 6.0);
  CHECK(s[static_cast<std::size_t>(g.first - 2)].time < 6.0);
  CHECK(g.last == 19);
  CHECK(g.stride == Approx(0.2));
  CHECK(g.sideStep == Approx(0.25));
  CHECK(g.pelvisHeight == Approx(0.85));
  CHECK(g.yawRate == Approx(0.0).margin(1e-12));
  CHECK(g.cost == Approx(100.0));
  CHECK(g.duration == Approx(kStep * (g.last - g.first + 1)));
  CHECK(g.variation.stride == 0.0);
}

TEST_CASE("periodic: each criterion alone fails it, and says which", "[eval]") {
  struct Case {
    double StepRecord::*field;
    double jump;
    GaitCheck expect;
  };
  // Alternating values: the variation over every window is the jump.
  const Case cases[] = {{&StepRecord::stride, 0.021, GaitCheck::Stride},
                        {&StepRecord::sideStep, 0.031, GaitCheck::SideStep},
                        {&StepRecord::pelvisHeight, 0.031, GaitCheck::PelvisHeight},
                        {&StepRecord::yaw, 0.101, GaitCheck::Yaw}};
  for (const Case& c : cases) {
    std::vector<StepRecord> s = steady(20);
    for (std::size_t i = 0; i < s.size(); i += 2) s[i].*(c.field) += c.jump;
    const PeriodicGait g = findPeriodicGait(s, 2.0);
    CHECK_FALSE(g.periodic());
    CHECK(g.check == c.expect);
    CHECK(g.windows > 0);
    CHECK(std::isnan(g.cost) == false);
    CHECK(g.cost == 0.0);
    // Just below the limit it passes.
    std::vector<StepRecord> ok = steady(20);
    for (std::size_t i = 0; i < ok.size(); i += 2) ok[i].*(c.field) += c.jump - 0.0015;
    CHECK(findPeriodicGait(ok, 2.0).periodic());
  }
}

TEST_CASE("periodic: a turning gait is judged by the per-step yaw change", "[eval]") {
  const std::vector<StepRecord> s = steady(20, 0.9);  // 0.405 rad per step
  CHECK_FALSE(findPeriodicGait(s, 2.0, 0.0).periodic());  // as straight walking: the yaw grows
  const PeriodicGait g = findPeriodicGait(s, 2.0, 0.9);
  REQUIRE(g.periodic());
  CHECK(g.yawRate == Approx(0.9));
  // Inner and outer strides of a turn differ: per stance foot they are steady, so it passes;
  // judged as a straight gait (pooled) it fails on the stride.
  std::vector<StepRecord> lr = s;
  for (std::size_t i = 0; i < lr.size(); i += 2) lr[i].stride += 0.04;
  CHECK(findPeriodicGait(lr, 2.0, 0.9).periodic());
  for (auto& x : lr) x.yaw = 0.0;
  CHECK(findPeriodicGait(lr, 2.0, 0.0).check == GaitCheck::Stride);
  // A per-step yaw change that differs between two steps of the same foot by 0.12 rad fails it.
  std::vector<StepRecord> w = s;
  for (std::size_t i = 0; i < w.size(); i += 4) w[i].yaw += 0.12;
  const PeriodicGait gw = findPeriodicGait(w, 2.0, 0.9);
  CHECK_FALSE(gw.periodic());
  CHECK(gw.check == GaitCheck::Yaw);
  // So does a stride that differs between two steps of the same foot.
  std::vector<StepRecord> ws = s;
  for (std::size_t i = 0; i < ws.size(); i += 4) ws[i].stride += 0.021;
  CHECK(findPeriodicGait(ws, 2.0, 0.9).check == GaitCheck::Stride);
}

TEST_CASE("periodic: only windows after the settle time count", "[eval]") {
  // Steady until 5 s, then alternating strides: nothing periodic after 6 s.
  std::vector<StepRecord> s = steady(20);
  for (auto& r : s)
    if (r.time > 5.0 && r.index % 2 == 0) r.stride += 0.05;
  CHECK(findPeriodicGait(s, 0.0).periodic());
  const PeriodicGait late = findPeriodicGait(s, 6.0);
  CHECK_FALSE(late.periodic());
  CHECK(late.check == GaitCheck::Stride);
  // The reverse: aperiodic early, steady from 4 s on; the stretch starts after the settle.
  std::vector<StepRecord> r = steady(20);
  for (auto& x : r)
    if (x.time < 4.0 && x.index % 2 == 0) x.stride += 0.05;
  const PeriodicGait g = findPeriodicGait(r, 1.0);
  REQUIRE(g.periodic());
  CHECK(g.first == 7);  // steps 3 … 6 hold perturbed strides (indices 4 and 6)
  CHECK(g.stride == Approx(0.2));
  // Too few steps after the settle time.
  const PeriodicGait few = findPeriodicGait(steady(20), 8.0);
  CHECK(few.check == GaitCheck::TooFewSteps);
  CHECK(few.windows == 0);
  CHECK(findPeriodicGait({}, 0.0).check == GaitCheck::TooFewSteps);
}

TEST_CASE("viability: walked, periodic and on task within the tolerances", "[eval]") {
  WalkResult r;
  r.outcome = Outcome::Running;
  r.steps = steady(24);
  WalkingTask t;
  t.strideLength = 0.2;
  CHECK(judgeRollout(r, t).viable());
  t.strideLength = 0.26;   // achieved 0.2: 6 cm off
  CHECK_FALSE(judgeRollout(r, t).viable());
  CHECK_FALSE(judgeRollout(r, t).strideOk);
  t.strideLength = 0.24;
  CHECK(judgeRollout(r, t).viable());
  ViabilityCriteria tight;
  tight.strideTolerance = 0.03;
  CHECK_FALSE(judgeRollout(r, t, tight).viable());
  // Turning 10 %: commanded 1.0, achieved 0.9 is in, 0.85 is out.
  r.steps = steady(24, 0.9);
  t.strideLength = 0.2;
  t.turningRate = 0.99;
  CHECK(judgeRollout(r, t).viable());
  t.turningRate = 1.06;
  CHECK_FALSE(judgeRollout(r, t).turningOk);
  r.outcome = Outcome::Fallen;
  t.turningRate = 0.9;
  CHECK_FALSE(judgeRollout(r, t).viable());
}

namespace {

CellResult cell(Plane p, double stride, double y, bool viable, double cost) {
  CellResult c;
  c.task = {p, stride, p == Plane::StrideTurning ? y : 0.0, p == Plane::StrideIncline ? y : 0.0};
  c.thetaHash.assign(1, 'h');
  c.viable = viable;
  c.check = viable ? GaitCheck::Periodic : GaitCheck::Stride;
  c.cost = viable ? cost : NAN;
  return c;
}

}  // namespace

TEST_CASE("comparison: ratios, gained, lost and region change on hand-made landscapes", "[eval]") {
  const Plane T = Plane::StrideTurning, I = Plane::StrideIncline;
  // Turning plane, 2 × 3: A viable on 5 (one gained), B on 5 (one lost), both on 4.
  const std::vector<CellResult> a = {cell(T, 0.0, -1, true, 80),  cell(T, 0.0, 0, true, 90),  cell(T, 0.0, 1, true, 100),
                                     cell(T, 0.1, -1, true, 120), cell(T, 0.1, 0, true, 50),  cell(T, 0.1, 1, false, 0),
                                     cell(I, 0.0, 0.0, true, 10), cell(I, 0.1, 0.0, true, 10), cell(I, 0.2, 0.0, false, 0)};
  const std::vector<CellResult> b = {cell(T, 0.0, -1, true, 100), cell(T, 0.0, 0, true, 100), cell(T, 0.0, 1, true, 100),
                                     cell(T, 0.1, -1, true, 100), cell(T, 0.1, 0, false, 0),  cell(T, 0.1, 1, true, 70),
                                     cell(I, 0.0, 0.0, true, 20), cell(I, 0.1, 0.0, false, 0), cell(I, 0.2, 0.0, false, 0)};
  const auto cmp = compareLandscapes(a, b);
  REQUIRE(cmp.size() == 2);
  const PlaneComparison& t = cmp[0];
  CHECK(t.plane == T);
  CHECK(t.cells.size() == 6);
  CHECK(t.viableA == 5);
  CHECK(t.viableB == 5);
  CHECK(t.both == 4);
  CHECK(t.gained == 1);
  CHECK(t.lost == 1);
  CHECK(t.neither == 0);
  CHECK(t.regionChangePct == 0.0);
  CHECK(t.meanRatio == Approx((0.8 + 0.9 + 1.0 + 1.2) / 4));
  CHECK(t.minRatio == Approx(0.8));
  CHECK(t.minRatioTask.turning == -1);
  CHECK(t.maxRatio == Approx(1.2));
  CHECK(t.cells[4].kind == CellKind::Gained);
  CHECK(t.cells[5].kind == CellKind::Lost);
  CHECK(std::isnan(t.cells[4].ratio));
  const PlaneComparison& i = cmp[1];
  CHECK(i.viableA == 2);
  CHECK(i.viableB == 1);
  CHECK(i.regionChangePct == Approx(100.0));
  CHECK(i.gained == 1);
  CHECK(i.neither == 1);
  CHECK(i.meanRatio == Approx(0.5));
  // Cells evaluated for one model only are left out and counted.
  std::vector<CellResult> b2 = b;
  b2.pop_back();
  CHECK(comparePlane(I, a, b2).onlyInA == 1);
  CHECK(comparePlane(I, a, b2).cells.size() == 2);
  const auto m = maxViableStrideByIncline(a);
  CHECK(m.at("0") == 0.1);

  // The heat maps and the Markdown.
  const std::string dir = tempDir("compare");
  const PlotResult pr = plotComparison(t, dir + "/compare_stride-turning", "A", "B");
  CHECK(pr.scriptWritten);
  if (gnuplotAvailable()) CHECK(pr.rendered);
  const std::string csv = slurp(dir + "/compare_stride-turning.csv");
  CHECK(csv.find(",gained\n") != std::string::npos);
  CHECK(csv.find(",lost\n") != std::string::npos);
  const std::string md = comparisonMarkdown(cmp, a, b, "A", "B");
  CHECK(md.find("| stride-incline | 3 | 2 | 1 | +100.0 % |") != std::string::npos);
  const PlotResult pl = plotLandscape(a, T, dir + "/landscape", "A");
  CHECK(pl.scriptWritten);
}

TEST_CASE("cells CSV: rows round-trip, a torn last line is reported, malformed rows are skipped", "[eval]") {
  CellResult c = cell(Plane::StrideIncline, 0.2125, -0.0411765, true, 1234.5);
  c.duration = 10;
  c.settle = 6;
  c.steps = 21;
  c.windowSteps = 9;
  c.message = "a, b\nc";
  const std::string row = cellsCsvRow(c);
  CHECK(std::count(row.begin(), row.end(), ',') == kCellsCsvColumns - 1);
  CellResult back;
  REQUIRE(parseCellsCsvRow(row.substr(0, row.size() - 1), back));
  CHECK(cellKey(back) == cellKey(c));
  CHECK(back.cost == Approx(1234.5));
  CHECK(back.viable);
  CHECK(back.windowSteps == 9);
  CellResult nv = cell(Plane::StrideTurning, 0.1, 0.45, false, 0);
  nv.check = GaitCheck::Yaw;
  REQUIRE(parseCellsCsvRow(cellsCsvRow(nv).substr(0, cellsCsvRow(nv).size() - 1), back));
  CHECK(back.check == GaitCheck::Yaw);
  CHECK(std::isnan(back.cost));

  const std::string dir = tempDir("csv");
  const std::string path = dir + "/cells.csv";
  {
    std::ofstream out(path, std::ios::binary);
    out << cellsCsvHeader() << '\n' << row << "garbage,row\n" << row.substr(0, 30);
  }
  const CellsFile f = readCellsCsv(path);
  CHECK(f.cells.size() == 1);
  CHECK(f.malformed == 1);
  CHECK(f.torn);
  CHECK(f.goodBytes == std::string(cellsCsvHeader()).size() + 1 + row.size() + 12);
  CHECK(readCellsCsv(dir + "/missing.csv").cells.empty());
}

TEST_CASE("cells CSV: the simulator is the last column and part of the key; rows without it are the project's",
          "[eval]") {
  CellResult c = cell(Plane::StrideTurning, 0.1, 0.45, true, 900.0);
  c.simulator = SimulatorKind::SimbodyLike;
  const std::string row = cellsCsvRow(c);
  CHECK(row.size() > 14);
  CHECK(row.substr(row.size() - 14) == ",simbody-like\n");
  CellResult back;
  REQUIRE(parseCellsCsvRow(row.substr(0, row.size() - 1), back));
  CHECK(back.simulator == SimulatorKind::SimbodyLike);
  CHECK(cellKey(back) == cellKey(c));
  CellResult project = c;
  project.simulator = SimulatorKind::Project;
  CHECK(cellKey(project) != cellKey(c));
  // A row of a file written before the column (25 fields): the project's simulator.
  const std::string oldRow = row.substr(0, row.size() - 1 - std::string(",simbody-like").size());
  REQUIRE(parseCellsCsvRow(oldRow, back));
  CHECK(back.simulator == SimulatorKind::Project);
  CHECK(cellKey(back) == cellKey(project));
  // An unknown simulator name is a malformed row; mujoco is a known one (in every build,
  // so a file written with MuJoCo reads anywhere).
  CHECK_FALSE(parseCellsCsvRow(oldRow + ",gazebo", back));
  REQUIRE(parseCellsCsvRow(oldRow + ",mujoco", back));
  CHECK(back.simulator == SimulatorKind::Mujoco);
}

namespace {

// Two straight cells, one turning cell, one beyond the library's incline limit.
LandscapeOptions tinyGrid(double duration, std::size_t workers) {
  LandscapeOptions o;
  o.grid.stride = {0.1};
  o.grid.turning = {0.0, 0.45};
  o.grid.incline = {0.75};  // beyond WalkingTask::kMaxIncline (0.7)
  o.walk.duration = duration;
  o.viability.settleTime = 1.0;
  o.workers = workers;
  return o;
}

}  // namespace

TEST_CASE("landscape runner: a tiny grid of real rollouts, deterministic across worker counts; the CSV is complete",
          "[eval][rollout]") {
  const Eigen::VectorXd theta = ReducedOrderModel<LipMonomial2>::lipTheta();
  const std::string d1 = tempDir("tiny1"), d2 = tempDir("tiny2");
  const LandscapeRun r1 = runLandscape(theta, d1, tinyGrid(3.0, 1));
  REQUIRE(r1.ok());
  REQUIRE(r1.cells.size() == 3);
  CHECK(r1.ran == 3);
  const CellResult& straight = r1.cells[0];
  CHECK(straight.task.plane == Plane::StrideTurning);
  CHECK(straight.outcome == Outcome::Running);
  CHECK(straight.steps >= 5);
  CHECK(std::abs(straight.stride - 0.1) < 0.05);
  if (straight.periodic()) {
    CHECK(straight.cost > 0.0);
    CHECK(straight.windowSteps >= 4);
  }
  // |incline| 0.75 is beyond the walking loop's limit: recorded as diverged with its message.
  const CellResult& steep = r1.cells[2];
  CHECK(steep.task.plane == Plane::StrideIncline);
  CHECK(steep.outcome == Outcome::Diverged);
  CHECK_FALSE(steep.viable);
  CHECK_FALSE(steep.message.empty());
  // Two workers: the same file, byte for byte.
  const LandscapeRun r2 = runLandscape(theta, d2, tinyGrid(3.0, 2));
  REQUIRE(r2.ok());
  const std::string f1 = slurp(d1 + "/cells.csv");
  CHECK(f1 == slurp(d2 + "/cells.csv"));
  CHECK(std::count(f1.begin(), f1.end(), '\n') == 4);
  CHECK(f1.rfind(cellsCsvHeader(), 0) == 0);
  // The file read back gives the same rows.
  const CellsFile back = readCellsCsv(d1 + "/cells.csv");
  REQUIRE(back.cells.size() == 3);
  CHECK(cellKey(back.cells[1]) == cellKey(r1.cells[1]));
  CHECK(back.cells[1].stride == Approx(r1.cells[1].stride).epsilon(1e-5));
}

TEST_CASE("runCell: one cell, with an observer attached, is the landscape's row for it", "[eval][rollout]") {
  const Eigen::VectorXd theta = ReducedOrderModel<LipMonomial2>::lipTheta();
  const std::string d = tempDir("cell");
  LandscapeOptions o = tinyGrid(3.0, 1);
  const LandscapeRun run = runLandscape(theta, d, o);
  REQUIRE(run.ok());
  const Cassie model;
  const CassieFixedSpring qpModel;
  int ticks = 0;
  WalkResult walk;
  const CellResult c = runCell(model, qpModel, theta, run.cells[1].task, o,
                               [&](double, Cassie::Data&, const auto&) { ++ticks; }, &walk);
  CHECK(ticks == walk.ticks);
  CHECK(ticks >= 2900);
  // Same row, byte for byte: the observer only reads.
  CHECK(cellsCsvRow(c) == cellsCsvRow(run.cells[1]));
}

TEST_CASE("landscape runner: resumes, runs nothing twice, recovers from a torn last line", "[eval][rollout]") {
  const Eigen::VectorXd theta = ReducedOrderModel<LipMonomial2>::lipTheta();
  const std::string d = tempDir("resume");
  LandscapeOptions o = tinyGrid(1.0, 2);
  o.maxCells = 1;
  const LandscapeRun part = runLandscape(theta, d, o);
  REQUIRE(part.ok());
  CHECK(part.ran == 1);
  o.maxCells = 0;
  const LandscapeRun rest = runLandscape(theta, d, o);
  CHECK(rest.ran == 2);
  CHECK(rest.skipped == 1);
  const std::string full = slurp(d + "/cells.csv");
  const LandscapeRun again = runLandscape(theta, d, o);
  CHECK(again.ran == 0);
  CHECK(again.skipped == 3);
  CHECK(slurp(d + "/cells.csv") == full);
  // A killed write: the last row cut in half. That cell alone runs again, to the same row.
  std::filesystem::resize_file(d + "/cells.csv", full.size() - 20);
  const LandscapeRun torn = runLandscape(theta, d, o);
  CHECK(torn.tornLine);
  CHECK(torn.ran == 1);
  CHECK(torn.skipped == 2);
  CHECK(slurp(d + "/cells.csv") == full);
  // Another θ in the same file: its cells are new, the old rows are kept.
  Eigen::VectorXd other = theta;
  other[0] += 1e-3;
  o.maxCells = 1;
  const LandscapeRun second = runLandscape(other, d, o);
  CHECK(second.ran == 1);
  CHECK(readCellsCsv(d + "/cells.csv").cells.size() == 4);
}

TEST_CASE("landscape runner on Simbody's simulator: its own rows beside the project's in one file", "[eval][rollout]") {
  const Eigen::VectorXd theta = ReducedOrderModel<LipMonomial2>::lipTheta();
  const std::string d = tempDir("simbody");
  LandscapeOptions o = tinyGrid(0.6, 1);
  o.viability.settleTime = 0.2;
  o.maxCells = 1;  // the straight 0.1 m cell
  const LandscapeRun project = runLandscape(theta, d, o);
  REQUIRE(project.ok());
  o.simulator = SimulatorKind::Simbody;  // the default native model, RungeKuttaMerson 1e-3
  const LandscapeRun native = runLandscape(theta, d, o);
  REQUIRE(native.ok());
  CHECK(native.ran == 1);  // not taken from the project's row
  REQUIRE(native.cells.size() == 1);
  const CellResult& n = native.cells[0];
  CHECK(n.simulator == SimulatorKind::Simbody);
  CHECK(n.outcome == Outcome::Running);  // 0.6 s of standing start and first step: upright
  CHECK(n.time == Approx(0.6).margin(1e-6));
  CHECK(cellKey(n) != cellKey(project.cells[0]));
  const CellsFile f = readCellsCsv(d + "/cells.csv");
  REQUIRE(f.cells.size() == 2);
  CHECK(f.cells[0].simulator == SimulatorKind::Project);
  CHECK(f.cells[1].simulator == SimulatorKind::Simbody);
  // Rerun: both simulators' cells are found, nothing runs.
  CHECK(runLandscape(theta, d, o).ran == 0);
  o.simulator = SimulatorKind::Project;
  CHECK(runLandscape(theta, d, o).ran == 0);
}

TEST_CASE("judgeRollout on a real 6 s LIP walk: straight 0.1 m is periodic and viable, its cost is Σ uᵀu dt per second",
          "[eval][rollout]") {
  const Cassie& model = romrl::testing::springed();
  const CassieFixedSpring& qpModel = romrl::testing::fixedSpring();
  WalkOptions wo;
  wo.duration = 6.0;
  RomPlanner<LipMonomial2> planner(ReducedOrderModel<LipMonomial2>{}, walkingPlannerOptions(wo.controller));
  WalkingLoop<RomPlanner<LipMonomial2>> loop(model, qpModel, planner, wo);
  WalkingTask task;
  task.strideLength = 0.1;
  const WalkResult r = loop.run(task, ReducedOrderModel<LipMonomial2>::lipTheta());
  REQUIRE(r.walked());
  ViabilityCriteria c;
  c.settleTime = 2.0;
  const CellVerdict v = judgeRollout(r, task, c);
  REQUIRE(v.gait.periodic());
  CHECK(v.viable());
  CHECK(v.gait.variation.stride < 0.02);
  CHECK(std::abs(v.gait.stride - 0.1) < 0.05);
  double cost = 0.0;
  for (int i = v.gait.first; i <= v.gait.last; ++i) cost += r.steps[static_cast<std::size_t>(i)].torqueCost;
  const double dt = r.steps[static_cast<std::size_t>(v.gait.last)].time - r.steps[static_cast<std::size_t>(v.gait.first - 1)].time;
  CHECK(v.gait.cost == Approx(cost / dt));
  CHECK(v.gait.cost > 1000.0);
  // Demanding 0.2 m of it: off task (10 cm), not viable, still periodic.
  WalkingTask other = task;
  other.strideLength = 0.2;
  const CellVerdict off = judgeRollout(r, other, c);
  CHECK(off.gait.periodic());
  CHECK_FALSE(off.strideOk);
  CHECK_FALSE(off.viable());
}

TEST_CASE("turned pelvis: the pelvis holds heading + offset while the walk goes on straight ahead", "[eval][rollout]") {
  const Cassie& model = romrl::testing::springed();
  const CassieFixedSpring& qpModel = romrl::testing::fixedSpring();
  WalkOptions wo;
  wo.duration = 5.0;
  RomPlanner<LipMonomial2> planner(ReducedOrderModel<LipMonomial2>{}, walkingPlannerOptions(wo.controller));
  WalkingLoop<RomPlanner<LipMonomial2>> loop(model, qpModel, planner, wo);
  WalkingTask task;
  task.strideLength = 0.2;
  task.pelvisYawOffset = 0.4;
  Eigen::Vector3d p0 = Eigen::Vector3d::Constant(NAN), p1 = p0;
  double t0 = 0.0, t1 = 0.0;
  auto obs = [&](double t, Cassie::Data& d, const control::WalkingController<CassieFixedSpring>&) {
    if (t < 3.0) return;
    const Eigen::Vector3d p = model.pointPosition(d, model.pelvisBody(), Eigen::Vector3d::Zero());
    if (std::isnan(p0.x())) p0 = p, t0 = t;
    p1 = p, t1 = t;
  };
  const WalkResult r = loop.run(task, ReducedOrderModel<LipMonomial2>::lipTheta(), nullptr, obs);
  REQUIRE(r.walked());
  REQUIRE(r.steps.size() > 4);
  // The pelvis turned by the offset (StepRecord::yaw: the pelvis yaw at touchdown).
  CHECK(std::abs(r.steps.back().yaw - 0.4) < 0.05);
  // The walk keeps to the commanded heading 0: if the ROM frame followed the pelvis it
  // would head 0.4 rad to the left (measured: 0.093 rad of drift over 3–5 s).
  const Eigen::Vector3d dp = p1 - p0;
  CHECK(std::abs(std::atan2(dp.y(), dp.x())) < 0.15);
  const double stride = dp.x() / (t1 - t0) * (wo.controller.timing.singleSupport + wo.controller.timing.doubleSupport);
  CHECK(std::abs(stride - 0.2) < 0.03);
}
