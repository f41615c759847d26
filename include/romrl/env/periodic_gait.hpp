#pragma once
// Periodic-gait detection and viability of one closed-loop walk (the paper's Table II), from
// its touchdowns. In the environment layer, so that a training rollout can be judged as it
// ends (GaitJudge, env/walk_observers.hpp) the way eval judges a grid cell (eval/periodic.hpp).
//
// A rollout's touchdowns (StepRecord) are searched for a window of `window` consecutive
// footsteps over which every per-step quantity varies less than its limit, where the
// variation of a quantity over a window is max − min of its values at those steps:
//
//   stride          StepRecord::stride          < 2 cm
//   side step       StepRecord::sideStep       < 3 cm
//   pelvis height   StepRecord::pelvisHeight   < 3 cm
//   pelvis yaw      StepRecord::yaw             < 0.1 rad  (turning task: the per-step
//                   yaw change yaw_i − yaw_{i−1}, since the yaw itself grows with time)
//
// A turning gait is periodic over two steps, not one: the stride is measured along the
// pelvis heading at touchdown, which in a turn sits between the two feet's headings, so the
// inner and the outer foot's strides differ by ≈ 2·w·sin(Δψ/2) (w the side step, Δψ the
// per-step yaw change: ≈ 3.6 cm for w = 0.18 m at 0.45 rad/s; pooled, every turning cell of
// a 55-cell LIP test grid failed on the stride though its turning rate was met), and the
// per-step yaw change alternates likewise. For a turning task every variation is therefore
// taken among the window's left steps and among its right steps (the larger of the two);
// straight walking pools all steps, as the table reads.
//
// Every per-step quantity of a window step i refers to the interval (t_{i−1}, t_i], so a
// window counts only when the touchdown before its first step is at or after the settle
// time. The periodic stretch is the first passing window extended step by step while the
// next window (shifted by one) passes too; the achieved task (mean stride, side step,
// pelvis height, yaw rate) and the cost H = Σ uᵀu dt / duration (N²m² per second) are
// measured over that stretch.
//
// A rollout is viable when it walked the whole duration (no fall, no divergence), has a
// periodic stretch, and its achieved stride and turning rate are within tolerance of the
// task (ViabilityCriteria).
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "romrl/env/walk_options.hpp"
#include "romrl/env/walking_task.hpp"
#include "romrl/sim/simulator.hpp"

namespace romrl {


struct PeriodicCriteria {
  int window = 4;               // consecutive footsteps
  double stride = 0.02;         // m, max − min of the stride
  double sideStep = 0.03;       // m
  double pelvisHeight = 0.03;   // m
  double yaw = 0.1;             // rad: of the yaw (straight) or of the per-step yaw change (turning)
};

// Why a rollout is not periodic (the first failing criterion of the window that came
// closest), or Periodic.
enum class GaitCheck { Periodic, TooFewSteps, Stride, SideStep, PelvisHeight, Yaw };

constexpr const char* toString(GaitCheck c) noexcept {
  switch (c) {
    case GaitCheck::Periodic: return "periodic";
    case GaitCheck::TooFewSteps: return "too-few-steps";
    case GaitCheck::Stride: return "stride";
    case GaitCheck::SideStep: return "side-step";
    case GaitCheck::PelvisHeight: return "pelvis-height";
    case GaitCheck::Yaw: return "yaw";
  }
  return "?";
}

inline bool parseGaitCheck(const std::string& s, GaitCheck& out) noexcept {
  for (GaitCheck c : {GaitCheck::Periodic, GaitCheck::TooFewSteps, GaitCheck::Stride, GaitCheck::SideStep,
                      GaitCheck::PelvisHeight, GaitCheck::Yaw})
    if (s == toString(c)) {
      out = c;
      return true;
    }
  return false;
}

// max − min of each quantity over one window.
struct WindowVariation {
  double stride = 0.0, sideStep = 0.0, pelvisHeight = 0.0, yaw = 0.0;
};

struct PeriodicGait {
  GaitCheck check = GaitCheck::TooFewSteps;
  bool periodic() const noexcept { return check == GaitCheck::Periodic; }
  int windows = 0;             // candidate windows after the settle time
  int first = -1, last = -1;   // step indices of the periodic stretch (inclusive)
  WindowVariation variation;   // the first periodic window's, or the closest window's
  // Over the stretch (zero when not periodic):
  double stride = 0.0, sideStep = 0.0, pelvisHeight = 0.0;    // m, means
  double yawRate = 0.0;        // rad/s
  double duration = 0.0;       // s, t_last − t_{first−1}
  double cost = 0.0;           // H: Σ uᵀu dt over the stretch per second, N²m²
};

namespace detail {

inline WindowVariation windowVariation(const std::vector<StepRecord>& s, int first, int n, bool turning) {
  // [stance][quantity]; straight walking pools both stances (index 0).
  double lo[2][4], hi[2][4];
  for (int k = 0; k < 2; ++k) {
    std::fill(lo[k], lo[k] + 4, std::numeric_limits<double>::infinity());
    std::fill(hi[k], hi[k] + 4, -std::numeric_limits<double>::infinity());
  }
  for (int i = first; i < first + n; ++i) {
    const StepRecord& r = s[static_cast<std::size_t>(i)];
    const double yaw = turning ? r.yaw - s[static_cast<std::size_t>(i - 1)].yaw : r.yaw;
    const double v[4] = {r.stride, r.sideStep, r.pelvisHeight, yaw};
    const int g = turning && r.stance == Side::Right ? 1 : 0;
    for (int k = 0; k < 4; ++k) {
      lo[g][k] = std::min(lo[g][k], v[k]);
      hi[g][k] = std::max(hi[g][k], v[k]);
    }
  }
  double var[4] = {0, 0, 0, 0};
  for (int g = 0; g < 2; ++g)
    for (int k = 0; k < 4; ++k)
      if (hi[g][k] >= lo[g][k]) var[k] = std::max(var[k], hi[g][k] - lo[g][k]);
  return {var[0], var[1], var[2], var[3]};
}

// The first failing criterion (in the table's order) and the largest variation/limit.
inline GaitCheck judge(const WindowVariation& w, const PeriodicCriteria& c, double& worst) {
  const double r[4] = {w.stride / c.stride, w.sideStep / c.sideStep, w.pelvisHeight / c.pelvisHeight, w.yaw / c.yaw};
  const GaitCheck k[4] = {GaitCheck::Stride, GaitCheck::SideStep, GaitCheck::PelvisHeight, GaitCheck::Yaw};
  worst = 0.0;
  GaitCheck failed = GaitCheck::Periodic;
  for (int i = 0; i < 4; ++i) {
    const double ri = std::isfinite(r[i]) ? r[i] : std::numeric_limits<double>::infinity();
    worst = std::max(worst, ri);
    if (!(ri < 1.0) && failed == GaitCheck::Periodic) failed = k[i];
  }
  return failed;
}

}  // namespace detail

// Searches `steps` for the periodic stretch after `settleTime`. turningRate ≠ 0 makes it a
// turning gait (see the header comment): yaw criterion on the per-step yaw change, and
// every variation taken per stance foot.
inline PeriodicGait findPeriodicGait(const std::vector<StepRecord>& steps, double settleTime, double turningRate = 0.0,
                                     const PeriodicCriteria& c = {}) {
  PeriodicGait g;
  const int n = static_cast<int>(steps.size());
  const int w = std::max(1, c.window);
  const bool turning = turningRate != 0.0;
  // The first window step i needs its previous touchdown at or after the settle time.
  int start = 1;
  while (start < n && steps[static_cast<std::size_t>(start - 1)].time < settleTime) ++start;
  double closest = std::numeric_limits<double>::infinity();
  GaitCheck closestCheck = GaitCheck::TooFewSteps;
  for (int first = start; first + w <= n; ++first) {
    ++g.windows;
    const WindowVariation v = detail::windowVariation(steps, first, w, turning);
    double worst = 0.0;
    const GaitCheck k = detail::judge(v, c, worst);
    if (k == GaitCheck::Periodic) {
      g.check = GaitCheck::Periodic;
      g.variation = v;
      g.first = first;
      g.last = first + w - 1;
      while (g.last + 1 < n) {
        double wo = 0.0;
        if (detail::judge(detail::windowVariation(steps, g.last + 2 - w, w, turning), c, wo) != GaitCheck::Periodic) break;
        ++g.last;
      }
      break;
    }
    if (worst < closest) {
      closest = worst;
      closestCheck = k;
      g.variation = v;
    }
  }
  if (!g.periodic()) {
    g.check = closestCheck;
    return g;
  }
  const StepRecord& before = steps[static_cast<std::size_t>(g.first - 1)];
  const StepRecord& end = steps[static_cast<std::size_t>(g.last)];
  double cost = 0.0;
  for (int i = g.first; i <= g.last; ++i) {
    const StepRecord& r = steps[static_cast<std::size_t>(i)];
    g.stride += r.stride;
    g.sideStep += r.sideStep;
    g.pelvisHeight += r.pelvisHeight;
    cost += r.torqueCost;
  }
  const double m = g.last - g.first + 1;
  g.stride /= m;
  g.sideStep /= m;
  g.pelvisHeight /= m;
  g.duration = end.time - before.time;
  if (g.duration > 0.0) {
    g.yawRate = (end.yaw - before.yaw) / g.duration;
    g.cost = cost / g.duration;
  }
  return g;
}

struct ViabilityCriteria {
  PeriodicCriteria periodic{};
  double settleTime = 6.0;         // s: windows start after it (the paper logs the cost after 6 s)
  double strideTolerance = 0.05;   // m: |achieved − commanded stride|
  // Turning: |achieved − commanded rate| ≤ max(turningTolerance·|commanded|, turningFloor);
  // the floor keeps straight walking (commanded 0) from needing an exact zero.
  double turningTolerance = 0.10;
  double turningFloor = 0.05;      // rad/s
};

// Why a rollout is or is not viable.
struct CellVerdict {
  Outcome outcome = Outcome::Running;
  PeriodicGait gait{};
  bool strideOk = false, turningOk = false;
  bool taskOk() const noexcept { return strideOk && turningOk; }
  bool viable() const noexcept { return outcome == Outcome::Running && gait.periodic() && taskOk(); }
};

// The verdict on a walk's touchdowns `steps` that ended with `outcome` on `task`.
inline CellVerdict judgeGait(const std::vector<StepRecord>& steps, Outcome outcome, const WalkingTask& task,
                             const ViabilityCriteria& c = {}) {
  CellVerdict v;
  v.outcome = outcome;
  v.gait = findPeriodicGait(steps, c.settleTime, task.turningRate, c.periodic);
  if (v.gait.periodic()) {
    v.strideOk = std::abs(v.gait.stride - task.strideLength) <= c.strideTolerance;
    v.turningOk = std::abs(v.gait.yawRate - task.turningRate) <=
                   std::max(c.turningTolerance * std::abs(task.turningRate), c.turningFloor);
  }
  return v;
}

}  // namespace romrl
