#pragma once
// The training tasks and the curriculum of the paper (§IV-D, Algorithm 2).
//
// The task domain Γ_d is TaskGrid (env/task_grid.hpp): the training grid's two planes,
// 176 ids (the straight flat tasks twice, as the reference) or 168 unique.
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
#include "romrl/env/task_grid.hpp"

namespace romrl::learn {

// The task grid is env's (env/task_grid.hpp), one type for training and evaluation.
using romrl::GridTask;
using romrl::GridTaskType;
using romrl::TaskCoordinates;
using romrl::TaskGrid;
using romrl::TaskGridAxes;
using romrl::TaskPlane;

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

  // Why these options cannot make a curriculum, or empty (the house rule for options).
  std::string validate() const {
    if (growthPeriod < 1) return "growthPeriod (N_c) must be ≥ 1";
    if (!(samplingRatio >= 0.0 && samplingRatio <= 1.0)) return "samplingRatio (rho) must be in [0, 1]";
    if (minTasks < 1) return "minTasks must be ≥ 1";
    return {};
  }
};

class Curriculum {
 public:
  explicit Curriculum(TaskGrid grid = TaskGrid{}, CurriculumOptions options = {})
      : grid_(std::move(grid)), options_(options) {
    if (const std::string why = options_.validate(); !why.empty()) throw std::invalid_argument("romrl Curriculum: " + why);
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
  // The active tasks with each straight flat task once (the grid may hold it in both
  // planes, as the reference's 176 do): a comparison walks each physical task once.
  std::vector<int> activeWithoutTwins() const {
    std::vector<int> out;
    for (int id : activeList_) {
      const int twin = grid_.twin(id);
      if (twin < 0 || id < twin || !active_[static_cast<std::size_t>(twin)]) out.push_back(id);
    }
    return out;
  }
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
      if (!sameGrid(s, grid_.axes().stride) || !sameGrid(g, grid_.axes().incline) ||
          !sameGrid(t, grid_.axes().turning) || twice != grid_.axes().sharedTasksTwice)
        fail(ar, "the curriculum was saved for another task grid");
      // The same grid, its values rounded otherwise (a run started before the axes were
      // exact holds lo + k·step, e.g. 0.20000000000000004): the run goes on with the values
      // it started with, so that a resume reproduces it to the bit.
      if (s != grid_.axes().stride || g != grid_.axes().incline || t != grid_.axes().turning)
        grid_ = TaskGrid(TaskGridAxes{std::move(s), std::move(g), std::move(t), twice});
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
  // Two axes of one grid: the same length and values within 1e-9 of each other.
  static bool sameGrid(const std::vector<double>& a, const std::vector<double>& b) noexcept {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (!(std::abs(a[i] - b[i]) <= 1e-9)) return false;
    return true;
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
