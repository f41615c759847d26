#pragma once
// Task grids of the evaluation and the per-cell CSV (one row per closed-loop rollout).
//
// Planes: stride × turning at incline 0, stride × incline at turning 0 (the paper's two
// landscapes). A cell is keyed by its plane, task, the θ hash, the rollout's duration and
// settle time and the simulator (the last column; files without it are the project's); the values are written with 6 significant digits and compared in that form,
// so a key read back from the CSV equals the key of the grid cell it came from.
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "romrl/core/file_lock.hpp"
#include "romrl/env/task_grid.hpp"
#include "romrl/eval/periodic.hpp"
#include "romrl/sim/simulator_kind.hpp"

namespace romrl::eval {

// The grid is env's TaskGrid (env/task_grid.hpp), the training tasks' type: the evaluation
// runs the cells of its planes, TaskGridAxes::paperEvaluation() or training().
using Plane = TaskPlane;

// One cell's task as the CSV keys it (a grid task without its indices).
struct CellTask {
  Plane plane = Plane::StrideTurning;
  double stride = 0.0, turning = 0.0, incline = 0.0;
};

// The cells of the chosen planes, stride-turning first, stride outermost. Throws
// std::invalid_argument for axes TaskGrid refuses (empty, not increasing, not finite).
inline std::vector<CellTask> gridCells(const TaskGridAxes& axes, bool strideTurning = true, bool strideIncline = true) {
  const TaskGrid grid(axes);
  std::vector<CellTask> out;
  for (Plane p : {Plane::StrideTurning, Plane::StrideIncline}) {
    if (!(p == Plane::StrideTurning ? strideTurning : strideIncline)) continue;
    for (int id : grid.planeStrideMajor(p)) {
      const GridTask& g = grid.at(id);
      out.push_back({p, g.stride, g.turning, g.incline});
    }
  }
  return out;
}

// FNV-1a over the bytes of θ's values: the same numbers give the same hash whatever the
// file's formatting.
inline std::string thetaHash(const Eigen::Ref<const Eigen::VectorXd>& theta) {
  std::uint64_t h = 1469598103934665603ull;
  for (Eigen::Index i = 0; i < theta.size(); ++i) {
    double d = theta[i];
    if (d == 0.0) d = 0.0;  // −0 and +0 alike
    unsigned char b[sizeof(double)];
    std::memcpy(b, &d, sizeof d);
    for (unsigned char c : b) {
      h ^= c;
      h *= 1099511628211ull;
    }
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

inline std::string fmt6(double v) {
  if (std::isnan(v)) return "nan";
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v == 0.0 ? 0.0 : v);
  return b;
}

// One evaluated cell (a CSV row).
struct CellResult {
  CellTask task;
  std::string thetaHash;
  double duration = 0.0, settle = 0.0;  // s
  Outcome outcome = Outcome::Running;
  double time = 0.0;                    // simulated time reached
  int steps = 0;                        // touchdowns
  GaitCheck check = GaitCheck::TooFewSteps;
  bool periodic() const noexcept { return check == GaitCheck::Periodic; }
  int windowSteps = 0;                  // steps in the periodic stretch
  WindowVariation variation{};          // of the first periodic window, or of the closest one
  double stride = 0.0, sideStep = 0.0, pelvisHeight = 0.0, yawRate = 0.0;     // over the stretch
  double cost = NAN;                    // H, N²m² per s (NaN when not periodic)
  bool taskOk = false, viable = false;
  std::string message;                  // why the rollout ended early (no commas)
  SimulatorKind simulator = SimulatorKind::Project;
};

inline std::string cellKey(const CellTask& t, const std::string& hash, double duration, double settle,
                           SimulatorKind sim = SimulatorKind::Project) {
  return std::string(toString(t.plane)) + '|' + fmt6(t.stride) + '|' + fmt6(t.turning) + '|' + fmt6(t.incline) + '|' +
         hash + '|' + fmt6(duration) + '|' + fmt6(settle) + '|' + toString(sim);
}
inline std::string cellKey(const CellResult& c) {
  return cellKey(c.task, c.thetaHash, c.duration, c.settle, c.simulator);
}

inline const char* cellsCsvHeader() {
  return "plane,stride,turning,incline,theta_hash,duration,settle,outcome,time,steps,periodic,failed,var_stride,var_side_step,"
         "var_pelvis_height,var_yaw,window_steps,"
         "stride_achieved,side_step,pelvis_height,yaw_rate,cost,task_ok,viable,message,simulator";
}
constexpr int kCellsCsvColumns = 26;
constexpr int kCellsCsvColumnsWithoutSimulator = 25;  // files written before the column: the project's simulator

inline bool parseOutcome(const std::string& s, Outcome& o) noexcept {
  for (Outcome c : {Outcome::Running, Outcome::Fallen, Outcome::Diverged})
    if (s == toString(c)) {
      o = c;
      return true;
    }
  return false;
}

// The row of a cell, newline included. "failed" is the failing periodic criterion, or "-".
inline std::string cellsCsvRow(const CellResult& c) {
  std::string msg = c.message;
  for (char& ch : msg)
    if (ch == ',' || ch == '\n' || ch == '\r' || ch == '"') ch = ' ';
  char num[512];
  std::snprintf(num, sizeof num, "%.4f,%d,%s,%s,%.4g,%.4g,%.4g,%.4g,%d,%.6g,%.6g,%.6g,%.6g,%.8g,%s,%s,", c.time, c.steps,
                c.periodic() ? "yes" : "no", c.periodic() ? "-" : toString(c.check), c.variation.stride,
                c.variation.sideStep, c.variation.pelvisHeight, c.variation.yaw, c.windowSteps, c.stride, c.sideStep,
                c.pelvisHeight, c.yawRate, c.cost, c.taskOk ? "yes" : "no", c.viable ? "yes" : "no");
  return std::string(toString(c.task.plane)) + ',' + fmt6(c.task.stride) + ',' + fmt6(c.task.turning) + ',' +
         fmt6(c.task.incline) + ',' + c.thetaHash + ',' + fmt6(c.duration) + ',' + fmt6(c.settle) + ',' +
         toString(c.outcome) + ',' + num + msg + ',' + toString(c.simulator) + '\n';
}

// Parses one row (without its newline); false when it is malformed.
inline bool parseCellsCsvRow(const std::string& line, CellResult& c) {
  std::vector<std::string> f;
  std::string cur;
  for (char ch : line) {
    if (ch == ',') {
      f.push_back(cur);
      cur.clear();
    } else cur += ch;
  }
  f.push_back(cur);
  if (static_cast<int>(f.size()) != kCellsCsvColumns && static_cast<int>(f.size()) != kCellsCsvColumnsWithoutSimulator)
    return false;
  auto num = [](const std::string& s, double& v) {
    if (s == "nan") {
      v = NAN;
      return true;
    }
    char* end = nullptr;
    v = std::strtod(s.c_str(), &end);
    return !s.empty() && end && *end == '\0';
  };
  auto yesno = [](const std::string& s, bool& b) {
    if (s != "yes" && s != "no") return false;
    b = s == "yes";
    return true;
  };
  // A count: a whole number 0 … INT_MAX (anything else, NaN included, would not fit an int).
  auto count = [&num](const std::string& s, int& v) {
    double d = 0;
    if (!num(s, d) || !(d >= 0 && d <= static_cast<double>(std::numeric_limits<int>::max())) || d != std::floor(d))
      return false;
    v = static_cast<int>(d);
    return true;
  };
  bool periodic = false;
  if (!parsePlane(f[0], c.task.plane) || !num(f[1], c.task.stride) || !num(f[2], c.task.turning) ||
      !num(f[3], c.task.incline) || f[4].empty() || !num(f[5], c.duration) || !num(f[6], c.settle) ||
      !parseOutcome(f[7], c.outcome) || !num(f[8], c.time) || !count(f[9], c.steps) || !yesno(f[10], periodic) ||
      !num(f[12], c.variation.stride) || !num(f[13], c.variation.sideStep) ||
      !num(f[14], c.variation.pelvisHeight) || !num(f[15], c.variation.yaw) || !count(f[16], c.windowSteps) ||
      !num(f[17], c.stride) || !num(f[18], c.sideStep) || !num(f[19], c.pelvisHeight) || !num(f[20], c.yawRate) ||
      !num(f[21], c.cost) || !yesno(f[22], c.taskOk) || !yesno(f[23], c.viable))
    return false;
  c.thetaHash = f[4];
  if (periodic) c.check = GaitCheck::Periodic;
  else if (!parseGaitCheck(f[11], c.check) || c.check == GaitCheck::Periodic) return false;
  c.message = f[24];
  c.simulator = SimulatorKind::Project;
  if (f.size() == static_cast<std::size_t>(kCellsCsvColumns) && !parseSimulatorKind(f[25], c.simulator)) return false;
  return true;
}

struct CellsFile {
  std::vector<CellResult> cells;  // the well-formed rows, in file order
  int malformed = 0;              // complete lines that did not parse (skipped)
  bool torn = false;              // the file ended in a partial line (a killed write)
  std::uintmax_t goodBytes = 0;   // length up to the end of the last complete line
  std::string error;              // set when the file exists but cannot be read
};

// Reads DIR/cells.csv-style files; a missing file gives an empty result.
inline CellsFile readCellsCsv(const std::string& path) {
  CellsFile out;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return out;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    out.error = "cannot read '" + path + "'";
    return out;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string all = ss.str();
  std::size_t pos = 0;
  bool header = true;
  while (pos < all.size()) {
    const std::size_t nl = all.find('\n', pos);
    if (nl == std::string::npos) {
      out.torn = true;  // no newline: the write was cut off
      break;
    }
    std::string line = all.substr(pos, nl - pos);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    pos = nl + 1;
    out.goodBytes = pos;
    if (header) {
      header = false;
      if (line.rfind("plane,", 0) == 0) continue;
    }
    if (line.empty()) continue;
    CellResult c;
    if (parseCellsCsvRow(line, c)) out.cells.push_back(std::move(c));
    else ++out.malformed;
  }
  return out;
}

// Writes a whole cells file (header + rows) atomically: to PATH.tmp, then renamed.
// Replaces the file durably (files::writeDurably: a synced temporary file renamed over it,
// then the folder synced), so a power loss leaves either the old file or the new one.
inline bool writeCellsCsv(const std::string& path, const std::vector<CellResult>& cells) {
  std::string text = std::string(cellsCsvHeader()) + '\n';
  for (const CellResult& c : cells) text += cellsCsvRow(c);
  try {
    files::writeDurably(path, text);
  } catch (const std::exception&) {
    return false;
  }
  return true;
}

}  // namespace romrl::eval
