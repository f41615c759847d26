#pragma once
// The walking tasks on a grid: one type for the curriculum's training tasks (learn/) and for
// the evaluation's landscapes (eval/).
//
// A task is a stride (m per step), a turning rate (rad/s, positive = left) and a ground
// incline (rad, positive = downhill). The grid has two planes, as the paper's landscapes:
// stride × turning at incline 0, and stride × incline at turning 0 (a nonzero incline is
// never combined with a nonzero turning rate).
//
// Axis values are exact: `exactAxis(lo, hi, count)` gives, for each k, the double nearest to
// lo + (hi − lo)·k/(count − 1) computed in exact arithmetic (lo and hi read as decimals with
// up to 9 places). So the training grid's stride 0.2 is 0.2, not 0.20000000000000004, zero
// is +0, and a symmetric axis is symmetric to the bit.
//
// Ids (stable; stride varies fastest):
//   plane StrideTurning: id = t·nS + s                    (t = turning index, s = stride index)
//   plane StrideIncline: id = nS·nT + g'·nS + s           (g' = incline index g; without the
//                         duplicates the incline-0 row is left out, so g' = g − [g > g0])
// With the training axes: 0…71 stride × turning (turning 0 = ids 32…39), 72…175 stride ×
// incline (incline 0 = ids 120…127); without duplicates 72…167 and no incline-0 row.
//
// 176 or 168 tasks. The reference lists the two planes one after the other, 72 + 104 = 176
// entries, and uses 176 as "every task" (density = max_n_rollouts / 176; PIPELINE.md §1.5),
// so its list holds the 8 straight flat tasks (incline 0, turning 0) twice, once per plane.
// TaskGrid does the same by default (`sharedTasksTwice = true`): the two copies are two ids,
// each with the neighbours of its own plane, so |Γ_d|, N_γ and the growth match the
// reference's numbers. `twin(id)` names the other copy. With `sharedTasksTwice = false` each
// straight flat task is one id (168 in all) whose neighbours are those of both planes.
//
// An axis need not hold 0 when the tasks are shared twice (the paper's evaluation grid has
// 30 turning rates, none of them 0): the other plane then lies off that axis, its tasks
// carry index −1 along it and value 0, and no task is straight flat in both planes.
#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "romrl/env/walking_task.hpp"

namespace romrl {

// count exact values from lo to hi (both included; count = 1 gives {lo}). lo and hi are
// read as decimals with up to 9 places, |lo|, |hi| ≤ 100, 1 ≤ count ≤ 10001: within these
// bounds numerator and denominator are exact doubles, so one division rounds correctly.
inline std::vector<double> exactAxis(double lo, double hi, int count) {
  if (!(std::isfinite(lo) && std::isfinite(hi)) || std::abs(lo) > 100.0 || std::abs(hi) > 100.0)
    throw std::invalid_argument("romrl exactAxis: the ends must be finite and within ±100");
  if (count < 1 || count > 10001) throw std::invalid_argument("romrl exactAxis: count must be in 1..10001");
  const auto a = static_cast<std::int64_t>(std::llround(lo * 1e9));
  const auto b = static_cast<std::int64_t>(std::llround(hi * 1e9));
  std::vector<double> v;
  v.reserve(static_cast<std::size_t>(count));
  if (count == 1) {
    v.push_back(static_cast<double>(a) / 1e9);
    return v;
  }
  const std::int64_t n = count - 1;
  const double den = static_cast<double>(n) * 1e9;  // ≤ 1e13: exact
  for (std::int64_t k = 0; k <= n; ++k) {
    const std::int64_t num = a * (n - k) + b * k;  // |num| ≤ 1e11·1e4 = 1e15 < 2^53: exact
    v.push_back(num == 0 ? 0.0 : static_cast<double>(num) / den);
  }
  return v;
}

enum class TaskPlane : std::uint8_t { StrideTurning, StrideIncline };

constexpr const char* toString(TaskPlane p) noexcept {
  return p == TaskPlane::StrideTurning ? "stride-turning" : "stride-incline";
}
inline bool parsePlane(const std::string& s, TaskPlane& p) noexcept {
  if (s == "stride-turning") p = TaskPlane::StrideTurning;
  else if (s == "stride-incline") p = TaskPlane::StrideIncline;
  else return false;
  return true;
}

// The three coordinates of a walking task set on a walking task (the one place they are
// copied): the rest of `base` (CoM height, yaw offsets) is kept.
inline WalkingTask withCoordinates(WalkingTask base, double stride, double turning, double incline) noexcept {
  base.strideLength = stride;
  base.turningRate = turning;
  base.groundIncline = incline;
  return base;
}

// A point of the task space without the rest of a task: the validation tasks of a run, a
// replayed task. Order as the command lines give it: stride, turning, incline.
struct TaskCoordinates {
  double stride = 0.0;   // m per step
  double turning = 0.0;  // rad/s, positive = left
  double incline = 0.0;  // rad, positive = downhill
};

// A task type the grid can make: withCoordinates(base, stride, turning, incline), found by
// argument-dependent lookup in the task's namespace, returns `base` with the three
// coordinates set. The learning layer needs nothing else of an environment's task.
template <class T>
concept GridTaskType = std::copyable<T> && requires(const T& base, double v) {
  { withCoordinates(base, v, v, v) } -> std::same_as<T>;
};

template <GridTaskType T>
T withCoordinates(const T& base, const TaskCoordinates& c) {
  return withCoordinates(base, c.stride, c.turning, c.incline);
}

struct TaskGridAxes {
  std::vector<double> stride = exactAxis(-0.1, 0.6, 8);    // m per step
  std::vector<double> incline = exactAxis(-0.6, 0.6, 13);  // rad, positive = downhill
  std::vector<double> turning = exactAxis(-1.8, 1.8, 9);   // rad/s
  bool sharedTasksTwice = true;  // the reference's 176 (true) or 168 unique tasks (false)

  // The paper's training tasks Γ_d (§IV-D): stride −0.1…0.6 m by 0.1 (8), incline
  // −0.6…0.6 rad by 0.1 (13), turning −1.8…1.8 rad/s by 0.45 (9); 8 × 9 + 8 × 13 = 176.
  static TaskGridAxes training() { return {}; }
  // The paper's closed-loop evaluation grid (Fig. 4, 5): 25 strides −0.2…0.7 m, 30 turning
  // rates ±1.8 rad/s, 35 inclines ±0.7 rad; 25 × 30 + 25 × 35 cells.
  static TaskGridAxes paperEvaluation() {
    return {exactAxis(-0.2, 0.7, 25), exactAxis(-0.7, 0.7, 35), exactAxis(-1.8, 1.8, 30), true};
  }
};

struct GridTask {
  TaskPlane plane = TaskPlane::StrideTurning;
  int strideIndex = 0, inclineIndex = 0, turningIndex = 0;  // indices into the axes (−1: off the axis, value 0)
  double stride = 0.0, incline = 0.0, turning = 0.0;
  bool straightFlat = false;  // incline 0 and turning 0: in both planes
};

class TaskGrid {
 public:
  explicit TaskGrid(TaskGridAxes axes = {}) : axes_(std::move(axes)) {
    checkAxis(axes_.stride, "stride");
    checkAxis(axes_.incline, "incline");
    checkAxis(axes_.turning, "turning");
    g0_ = zeroIndex(axes_.incline);
    t0_ = zeroIndex(axes_.turning);
    if (!axes_.sharedTasksTwice && (g0_ < 0 || t0_ < 0))
      throw std::invalid_argument(
          "romrl TaskGrid: without duplicated straight flat tasks the incline and turning axes must contain 0 "
          "(the planes meet there)");
    const int nS = strideCount(), nG = inclineCount(), nT = turningCount();
    for (int t = 0; t < nT; ++t)
      for (int s = 0; s < nS; ++s) add(TaskPlane::StrideTurning, s, g0_, t);
    for (int g = 0; g < nG; ++g) {
      if (g == g0_ && !axes_.sharedTasksTwice) continue;
      for (int s = 0; s < nS; ++s) add(TaskPlane::StrideIncline, s, g, t0_);
    }
  }

  const TaskGridAxes& axes() const noexcept { return axes_; }
  int size() const noexcept { return static_cast<int>(tasks_.size()); }
  int strideCount() const noexcept { return static_cast<int>(axes_.stride.size()); }
  int inclineCount() const noexcept { return static_cast<int>(axes_.incline.size()); }
  int turningCount() const noexcept { return static_cast<int>(axes_.turning.size()); }
  int zeroInclineIndex() const noexcept { return g0_; }  // −1 if the incline axis has no 0
  int zeroTurningIndex() const noexcept { return t0_; }  // −1 if the turning axis has no 0

  const GridTask& at(int id) const {
    checkId(id);
    return tasks_[static_cast<std::size_t>(id)];
  }

  // The task of an id: its stride, turning and incline set on `base` (a WalkingTask keeps
  // its CoM height and yaw offsets).
  template <GridTaskType T = WalkingTask>
  T task(int id, const T& base = {}) const {
    const GridTask& g = at(id);
    return withCoordinates(base, g.stride, g.turning, g.incline);
  }
  TaskCoordinates coordinates(int id) const {
    const GridTask& g = at(id);
    return {g.stride, g.turning, g.incline};
  }

  // The id at these indices in this plane, or −1 if the point is outside the grid or the
  // plane. Without duplicates the straight flat tasks are found from either plane.
  int find(TaskPlane plane, int s, int g, int t) const noexcept {
    const int nS = strideCount();
    if (s < 0 || s >= nS) return -1;
    if (plane == TaskPlane::StrideTurning) {
      if (g != g0_ || t < 0 || t >= turningCount()) return -1;
      return t * nS + s;
    }
    if (t != t0_ || g < 0 || g >= inclineCount()) return -1;
    if (!axes_.sharedTasksTwice) {
      if (g == g0_) return t0_ * nS + s;
      if (g > g0_) --g;
    }
    return nS * turningCount() + g * nS + s;
  }

  // The other copy of a straight flat task (duplicates kept), else −1.
  int twin(int id) const {
    const GridTask& g = at(id);
    if (!g.straightFlat || !axes_.sharedTasksTwice) return -1;
    const TaskPlane other = g.plane == TaskPlane::StrideTurning ? TaskPlane::StrideIncline : TaskPlane::StrideTurning;
    return find(other, g.strideIndex, g.inclineIndex, g.turningIndex);
  }

  // ±1 index along each dimension of the task's own plane (both planes for a straight flat
  // task without duplicates), inside the grid; ascending ids.
  std::vector<int> neighbours(int id) const {
    const GridTask& g = at(id);
    std::vector<int> out;
    auto push = [&](TaskPlane p, int s, int gi, int t) {
      const int n = find(p, s, gi, t);
      if (n >= 0 && n != id) out.push_back(n);
    };
    const bool both = g.straightFlat && !axes_.sharedTasksTwice;
    const int s = g.strideIndex, gi = g.inclineIndex, t = g.turningIndex;
    if (g.plane == TaskPlane::StrideTurning || both) {
      push(TaskPlane::StrideTurning, s - 1, gi, t);
      push(TaskPlane::StrideTurning, s + 1, gi, t);
      push(TaskPlane::StrideTurning, s, gi, t - 1);
      push(TaskPlane::StrideTurning, s, gi, t + 1);
    }
    if (g.plane == TaskPlane::StrideIncline || both) {
      push(TaskPlane::StrideIncline, s - 1, gi, t);
      push(TaskPlane::StrideIncline, s + 1, gi, t);
      push(TaskPlane::StrideIncline, s, gi - 1, t);
      push(TaskPlane::StrideIncline, s, gi + 1, t);
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }

  // The ids of one plane with the stride outermost (the evaluation's cell order: for each
  // stride, every turning rate or incline), the other plane's axis innermost.
  std::vector<int> planeStrideMajor(TaskPlane plane) const {
    std::vector<int> out;
    for (int s = 0; s < strideCount(); ++s) {
      if (plane == TaskPlane::StrideTurning) {
        for (int t = 0; t < turningCount(); ++t) out.push_back(find(plane, s, g0_, t));
      } else {
        for (int g = 0; g < inclineCount(); ++g) {
          const int id = find(plane, s, g, t0_);
          // without duplicates the incline-0 task is the stride-turning plane's id
          out.push_back(id);
        }
      }
    }
    return out;
  }

 private:
  static void checkAxis(const std::vector<double>& v, const char* name) {
    if (v.empty()) throw std::invalid_argument(std::string("romrl TaskGrid: the ") + name + " axis is empty");
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!std::isfinite(v[i]))
        throw std::invalid_argument(std::string("romrl TaskGrid: the ") + name + " axis has a non-finite value");
      if (i > 0 && !(v[i] > v[i - 1]))
        throw std::invalid_argument(std::string("romrl TaskGrid: the ") + name + " axis is not strictly increasing");
    }
  }
  // The index of 0 on an axis (a value within 1e-12 of it), or −1.
  static int zeroIndex(const std::vector<double>& v) noexcept {
    for (std::size_t i = 0; i < v.size(); ++i)
      if (std::abs(v[i]) <= 1e-12) return static_cast<int>(i);
    return -1;
  }
  void checkId(int id) const {
    if (id < 0 || id >= size())
      throw std::out_of_range("romrl TaskGrid: task id " + std::to_string(id) + " is not in 0.." +
                              std::to_string(size() - 1));
  }
  static double valueAt(const std::vector<double>& axis, int i) noexcept {
    return i < 0 ? 0.0 : axis[static_cast<std::size_t>(i)];
  }
  void add(TaskPlane p, int s, int g, int t) {
    GridTask k;
    k.plane = p;
    k.strideIndex = s;
    k.inclineIndex = g;
    k.turningIndex = t;
    k.stride = valueAt(axes_.stride, s);
    k.incline = valueAt(axes_.incline, g);
    k.turning = valueAt(axes_.turning, t);
    k.straightFlat = g == g0_ && t == t0_ && g >= 0 && t >= 0;
    tasks_.push_back(k);
  }

  TaskGridAxes axes_;
  int g0_ = -1, t0_ = -1;
  std::vector<GridTask> tasks_;
};

}  // namespace romrl
