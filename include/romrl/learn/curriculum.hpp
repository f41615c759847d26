#pragma once
// The training tasks and the curriculum of the paper (§IV-D, Algorithm 2).
//
// TaskGrid: the discretized task domain Γ_d in two planes, stride × turning at incline 0
// and stride × incline at turning 0 (a nonzero incline is never combined with a nonzero
// turning rate). Paper values: stride −0.1…0.6 m by 0.1 (8), incline −0.6…0.6 rad by 0.1
// (13, positive = downhill), turning −1.8…1.8 rad/s by 0.45 (9).
//
// 176 or 168 tasks. The reference lists the two planes one after the other, 72 + 104 = 176
// entries, and uses 176 as "every task" (density = max_n_rollouts / 176; PIPELINE.md §1.5),
// so its list holds the 8 straight flat tasks (incline 0, turning 0) twice, once per plane.
// TaskGrid does the same by default (`sharedTasksTwice = true`): the two copies are two ids,
// each with the neighbours of its own plane, so |Γ_d|, N_γ and the growth match the
// reference's numbers. `twin(id)` names the other copy. With `sharedTasksTwice = false` each
// straight flat task is one id (168 in all) whose neighbours are those of both planes.
//
// Ids (stable; stride varies fastest):
//   plane StrideTurning: id = t·nS + s                    (t = turning index, s = stride index)
//   plane StrideIncline: id = nS·nT + g'·nS + s           (g' = incline index g; without the
//                         duplicates the incline-0 row is left out, so g' = g − [g > g0])
// With the paper's axes: 0…71 stride × turning (turning 0 = ids 32…39), 72…175 stride ×
// incline (incline 0 = ids 120…127); without duplicates 72…167 and no incline-0 row.
//
// Curriculum (Algorithm 2): the active set starts as the grid tasks inside a box (default:
// stride ∈ {−0.1, 0, 0.1, 0.2} straight on flat ground); each generation samples
// N_γ = max(3, ⌊ρ·|Γ_d|⌋) active tasks (never more than |Γ_d|); every N_c generations each
// task that succeeded at least once in that window activates its grid neighbours, then the
// window is cleared.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "romrl/core/rng.hpp"
#include "romrl/planner/types.hpp"

namespace romrl::learn {

// count values lo, lo + step, …, computed as lo + k·step (a value within 1e-12 of 0 is 0).
inline std::vector<double> gridAxis(double lo, double step, int count) {
  std::vector<double> v;
  v.reserve(static_cast<std::size_t>(std::max(count, 0)));
  for (int k = 0; k < count; ++k) {
    const double x = lo + k * step;
    v.push_back(std::abs(x) < 1e-12 ? 0.0 : x);
  }
  return v;
}

struct TaskGridAxes {
  std::vector<double> stride = gridAxis(-0.1, 0.1, 8);    // m per step
  std::vector<double> incline = gridAxis(-0.6, 0.1, 13);  // rad, positive = downhill; must hold 0
  std::vector<double> turning = gridAxis(-1.8, 0.45, 9);  // rad/s; must hold 0
  bool sharedTasksTwice = true;  // the reference's 176 (true) or 168 unique tasks (false)
};

enum class TaskPlane : std::uint8_t { StrideTurning, StrideIncline };

struct GridTask {
  TaskPlane plane = TaskPlane::StrideTurning;
  int strideIndex = 0, inclineIndex = 0, turningIndex = 0;  // indices into the axes
  double stride = 0.0, incline = 0.0, turning = 0.0;
  bool straightFlat = false;  // incline 0 and turning 0: in both planes
};

class TaskGrid {
 public:
  explicit TaskGrid(TaskGridAxes axes = {}) : axes_(std::move(axes)) {
    checkAxis(axes_.stride, "stride");
    checkAxis(axes_.incline, "incline");
    checkAxis(axes_.turning, "turning");
    g0_ = zeroIndex(axes_.incline, "incline");
    t0_ = zeroIndex(axes_.turning, "turning");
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
  int zeroInclineIndex() const noexcept { return g0_; }
  int zeroTurningIndex() const noexcept { return t0_; }

  const GridTask& at(int id) const {
    checkId(id);
    return tasks_[static_cast<std::size_t>(id)];
  }

  // The planner task of an id: stride, turning and incline set; stepDuration, comHeight
  // and yawOffset keep the PlannerTask defaults (the caller fills them).
  PlannerTask task(int id) const {
    const GridTask& g = at(id);
    PlannerTask p;
    p.strideLength = g.stride;
    p.turningRate = g.turning;
    p.groundIncline = g.incline;
    return p;
  }

  // The id at these indices in this plane, or −1 if the point is outside the grid or the
  // plane. Without duplicates the straight flat tasks are found from either plane.
  int find(TaskPlane plane, int s, int g, int t) const noexcept {
    const int nS = strideCount();
    if (s < 0 || s >= nS || g < 0 || g >= inclineCount() || t < 0 || t >= turningCount()) return -1;
    if (plane == TaskPlane::StrideTurning) {
      if (g != g0_) return -1;
      return t * nS + s;
    }
    if (t != t0_) return -1;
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
  static int zeroIndex(const std::vector<double>& v, const char* name) {
    for (std::size_t i = 0; i < v.size(); ++i)
      if (std::abs(v[i]) <= 1e-12) return static_cast<int>(i);
    throw std::invalid_argument(std::string("romrl TaskGrid: the ") + name +
                                " axis must contain 0 (the planes meet there)");
  }
  void checkId(int id) const {
    if (id < 0 || id >= size())
      throw std::out_of_range("romrl TaskGrid: task id " + std::to_string(id) + " is not in 0.." +
                              std::to_string(size() - 1));
  }
  void add(TaskPlane p, int s, int g, int t) {
    GridTask k;
    k.plane = p;
    k.strideIndex = s;
    k.inclineIndex = g;
    k.turningIndex = t;
    k.stride = axes_.stride[static_cast<std::size_t>(s)];
    k.incline = axes_.incline[static_cast<std::size_t>(g)];
    k.turning = axes_.turning[static_cast<std::size_t>(t)];
    k.straightFlat = g == g0_ && t == t0_;
    tasks_.push_back(k);
  }

  TaskGridAxes axes_;
  int g0_ = 0, t0_ = 0;
  std::vector<GridTask> tasks_;
};

// A closed box in task space; grid tasks inside it are active from the start.
struct TaskBox {
  double strideMin = -0.25, strideMax = 0.25;    // m (the reference's sl ∈ [−0.25, 0.25])
  double inclineMin = -0.05, inclineMax = 0.05;  // rad (gi ∈ [−0.05, 0.05])
  double turningMin = -0.25, turningMax = 0.25;  // rad/s (tr ∈ [−0.25, 0.25])
  bool contains(const GridTask& g) const noexcept {
    return g.stride >= strideMin && g.stride <= strideMax && g.incline >= inclineMin && g.incline <= inclineMax &&
           g.turning >= turningMin && g.turning <= turningMax;
  }
};

struct CurriculumOptions {
  TaskBox initial{};          // the initial active set Γ_d
  int growthPeriod = 30;      // N_c: generations per growth window
  double samplingRatio = 0.1;  // ρ_γ
  int minTasks = 3;           // N_γ ≥ this (and ≤ |Γ_d|)

  void validate() const {
    if (growthPeriod < 1) throw std::invalid_argument("romrl Curriculum: growthPeriod (N_c) must be ≥ 1");
    if (!(samplingRatio >= 0.0 && samplingRatio <= 1.0))
      throw std::invalid_argument("romrl Curriculum: samplingRatio (rho) must be in [0, 1]");
    if (minTasks < 1) throw std::invalid_argument("romrl Curriculum: minTasks must be ≥ 1");
  }
};

class Curriculum {
 public:
  explicit Curriculum(TaskGrid grid = TaskGrid{}, CurriculumOptions options = {})
      : grid_(std::move(grid)), options_(options) {
    options_.validate();
    const auto n = static_cast<std::size_t>(grid_.size());
    active_.assign(n, 0);
    window_.assign(n, 0);
    for (int id = 0; id < grid_.size(); ++id)
      if (options_.initial.contains(grid_.at(id))) active_[static_cast<std::size_t>(id)] = 1;
    rebuildActiveList();
    if (activeList_.empty()) throw std::invalid_argument("romrl Curriculum: the initial box holds no grid task");
  }

  const TaskGrid& grid() const noexcept { return grid_; }
  const CurriculumOptions& options() const noexcept { return options_; }
  int generation() const noexcept { return generation_; }  // completed generations
  const std::vector<int>& active() const noexcept { return activeList_; }  // ascending ids
  int activeCount() const noexcept { return static_cast<int>(activeList_.size()); }
  bool isActive(int id) const {
    grid_.at(id);
    return active_[static_cast<std::size_t>(id)] != 0;
  }
  // Whether the task succeeded at least once in the current window.
  bool succeededInWindow(int id) const {
    grid_.at(id);
    return window_[static_cast<std::size_t>(id)] != 0;
  }

  // N_γ = min(|Γ_d|, max(minTasks, ⌊ρ·|Γ_d|⌋)); the 1e-9 keeps ρ·n from flooring below an
  // integer it equals on paper.
  int tasksPerGeneration() const noexcept {
    const int n = activeCount();
    const int byRatio = static_cast<int>(std::floor(options_.samplingRatio * n + 1e-9));
    return std::min(n, std::max(options_.minTasks, byRatio));
  }

  // The generation's tasks: N_γ distinct active ids, in draw order. Procedure: a partial
  // Fisher–Yates shuffle of the ascending active list, a[i] ↔ a[i + rng.below(n − i)] for
  // i = 0 … N_γ − 1, then the first N_γ entries. Exactly N_γ draws of Rng::below, so the
  // result is a function of the Rng state and the active set alone.
  std::vector<int> sample(Rng& rng) const {
    std::vector<int> a = activeList_;
    const int n = static_cast<int>(a.size()), k = tasksPerGeneration();
    for (int i = 0; i < k; ++i) {
      const auto j = i + static_cast<int>(rng.below(static_cast<std::uint64_t>(n - i)));
      std::swap(a[static_cast<std::size_t>(i)], a[static_cast<std::size_t>(j)]);
    }
    a.resize(static_cast<std::size_t>(k));
    return a;
  }

  // One episode's outcome in the current generation (success = reached its end).
  void record(int taskId, bool success) {
    if (!isActive(taskId))
      throw std::invalid_argument("romrl Curriculum: task " + std::to_string(taskId) + " is not active");
    if (success) window_[static_cast<std::size_t>(taskId)] = 1;
  }

  // Closes a generation. At the end of every N_c-th one, each task that succeeded in the
  // window activates its neighbours (tasks activated now do not spread further in the same
  // step) and the window is cleared. Returns how many tasks became active.
  int endGeneration() {
    ++generation_;
    if (generation_ % options_.growthPeriod != 0) return 0;
    std::vector<std::uint8_t> next = active_;
    for (int id = 0; id < grid_.size(); ++id) {
      if (!window_[static_cast<std::size_t>(id)]) continue;
      for (int n : grid_.neighbours(id)) next[static_cast<std::size_t>(n)] = 1;
    }
    const int before = activeCount();
    active_ = std::move(next);
    std::fill(window_.begin(), window_.end(), std::uint8_t{0});
    rebuildActiveList();
    return activeCount() - before;
  }

  // Checkpoint state: the generation counter, the active set and the window, after a
  // description of the grid (sizes and axis values) that loading checks, so a checkpoint of
  // another grid fails instead of loading garbage. Works with optim::checkpoint::Writer and
  // Reader (and any archive with their call operator and kLoading).
  template <class Archive>
  void serialize(Archive& ar) {
    std::uint32_t version = 1;
    std::vector<double> s = grid_.axes().stride, g = grid_.axes().incline, t = grid_.axes().turning;
    bool twice = grid_.axes().sharedTasksTwice;
    std::int32_t gen = generation_;
    ar(version);
    ar(s);
    ar(g);
    ar(t);
    ar(twice);
    ar(gen);
    if constexpr (Archive::kLoading) {
      if (version != 1) fail(ar, "curriculum format version " + std::to_string(version) + " is not supported");
      if (s != grid_.axes().stride || g != grid_.axes().incline || t != grid_.axes().turning ||
          twice != grid_.axes().sharedTasksTwice)
        fail(ar, "the curriculum was saved for another task grid");
      std::vector<std::uint8_t> act, win;
      ar(act);
      ar(win);
      const auto n = static_cast<std::size_t>(grid_.size());
      if (act.size() != n || win.size() != n || gen < 0) fail(ar, "the curriculum state has the wrong size");
      for (std::size_t i = 0; i < n; ++i)
        if (act[i] > 1 || win[i] > 1 || (win[i] && !act[i])) fail(ar, "the curriculum state is inconsistent");
      active_ = std::move(act);
      window_ = std::move(win);
      generation_ = gen;
      rebuildActiveList();
      if (activeList_.empty()) fail(ar, "the curriculum has no active task");
    } else {
      ar(active_);
      ar(window_);
    }
  }

 private:
  template <class Archive>
  [[noreturn]] static void fail(Archive& ar, const std::string& what) {
    if constexpr (requires { ar.fail(what); }) ar.fail(what);
    throw std::runtime_error("romrl Curriculum: " + what);
  }
  void rebuildActiveList() {
    activeList_.clear();
    for (int id = 0; id < grid_.size(); ++id)
      if (active_[static_cast<std::size_t>(id)]) activeList_.push_back(id);
  }

  TaskGrid grid_;
  CurriculumOptions options_;
  std::vector<std::uint8_t> active_;  // 1 = in Γ_d
  std::vector<std::uint8_t> window_;  // 1 = succeeded at least once in the current window
  std::vector<int> activeList_;
  int generation_ = 0;
};

}  // namespace romrl::learn
