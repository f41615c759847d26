#pragma once
// Every setting of a training run as one value: what `train` writes to DIR/config.json and
// reads back for --config and --resume, and the checks that keep a run from starting (or
// resuming) with a value that would waste it. The JSON form is in train_config_json.hpp
// (it needs nlohmann-json); this header needs nothing but the standard library.
//
//   TrainConfig c = TrainConfig::paper();   // the paper's experiment
//   if (std::string why = checkTrainConfig(c); !why.empty()) … refuse, saying why
#include <array>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "romrl/core/field_count.hpp"

namespace romrl::learn {

struct TrainConfig {
  std::string rom = "lip-monomial2";  // lip-monomial2 (θ ∈ R^90) or fixed-lip-monomial1 (R^27)
  long generations = 30;
  long maxRollouts = 0;          // stop after the generation that reaches this many rollouts (0 = no limit)
  std::uint64_t seed = 1;
  int episodeSteps = 100;        // T: scored policy steps (20 Hz)
  double warmup = 1.0;           // s before scoring starts (docs/learning.md: chosen by measurement)
  // romrl's learner by default (docs/learning.md, "romrl's learner"): sep-CMA-ES at σ0 = 3e-2
  // with the task-ranks fitness; TrainConfig::paper() is the paper's.
  double sigma0 = 3e-2;
  bool sigmaNormalized = false;  // σ0 relative to the [−bound, bound] box (Optuna ≥ 3.2's reading)
  int population = 0;            // 0 = 4 + ⌊3 ln n⌋
  double bound = 2.0;            // box [−bound, bound] on every θ entry
  double comHeight = 0.0;        // m; 0 = the reference's (standing pose with the pelvis at 0.85 m)
  double density = 0.1;          // ρ: N_γ = max(minTasks, ⌊ρ·|Γ_d|⌋)
  int minTasks = 3;
  int growEvery = 30;            // N_c
  std::string theta0;            // θ0 file; empty = the LIP
  // What CMA-ES ranks (learn/fitness.hpp): "mean-return" (the paper's J) or "task-ranks"
  // (each task's returns ranked among the candidates; tasks every candidate fell on left out)
  // or "viable-ranks" (the same with a viable gait ranked above a walk, above a fall) or
  // "viable-cost" (viable-ranks with the viable gaits ranked by return and torque cost).
  std::string fitness = "task-ranks";
  // "cmaes" (the paper's: full covariance) or "sep-cmaes" (diagonal, Ros & Hansen 2008).
  std::string optimizer = "sep-cmaes";
  // The learned estimate (the CMA-ES mean) on fixed tasks every validateEvery generations
  // (0 = never): stride m, turning rad/s, incline rad. The initial curriculum's strides and
  // the first tasks it grows into, so the LIP walks them all.
  // The region guard (TrainerSettings::guardEvery): every guardEvery generations the learned
  // estimate walks the grid tasks θ0 walks viably, and a loss rolls the optimizer back with σ
  // halved (0 = off; a config.json without the key reads 0).
  long guardEvery = 0;
  double guardShrink = 0.5;      // σ's factor at each rollback of the guard, in (0, 1]
  int validateEvery = 10;
  std::vector<std::array<double, 3>> validationTasks = {
      {-0.1, 0, 0}, {0, 0, 0}, {0.1, 0, 0}, {0.2, 0, 0}, {0.3, 0, 0},
      {0.2, -0.45, 0}, {0.2, 0.45, 0}, {0.2, 0, -0.1}, {0.2, 0, 0.1}};

  // The paper's experiment: 1857 generations of full CMA-ES on the mean return at σ0 = 4e-3
  // (θ units), every other setting as above. 4e-3 is the paper's σ0 = 1e-3 read as Optuna ≥
  // 3.2 reads it (relative to the box's width 4), and the step size the σ0 study chose: of
  // 4e-3, 1e-2 and 3e-2, the one whose learned model lost no viable cells (docs/learning.md,
  // "The step size σ0").
  static TrainConfig paper() {
    TrainConfig c;
    c.generations = 1857;
    c.sigma0 = 4e-3;
    c.fitness = "mean-return";
    c.optimizer = "cmaes";
    return c;
  }
  // What a config.json written before a key existed meant by leaving it out: the learner of
  // every run before them (the paper's fitness, full CMA-ES, no budget of rollouts).
  static constexpr const char* kFitnessBefore03 = "mean-return";
  static constexpr const char* kOptimizerBefore03 = "cmaes";
};

// The ranges a setting may take (also the flags' ranges in `train`).
struct TrainConfigLimits {
  static constexpr long kMaxGenerations = 10000000;
  static constexpr long kMaxRollouts = 1000000000000L;
  static constexpr int kMaxEpisodeSteps = 100000;
  static constexpr double kMaxWarmup = 600.0;
  static constexpr double kMaxSigma0 = 1e6, kMaxBound = 1e6;
  static constexpr int kMaxPopulation = 100000;
  static constexpr double kMaxComHeight = 1.2;
  static constexpr int kMaxMinTasks = 1000, kMaxGrowEvery = 1000000, kMaxValidateEvery = 1000000;
  static constexpr std::size_t kMaxValidationTasks = 1000;
  static constexpr double kMaxStride = 1.0, kMaxTurning = 3.0, kMaxIncline = 0.7;  // as validateTask's
};

// The precedence of a run's settings: defaults ← --paper ← a config.json (--config, or the
// resumed run's own) ← the flags given. overrideSettings copies the fields named in `names`
// (config.json's names) from `flags` onto `base`; it returns "" or the first unknown name.
// Every field is listed once here: a field added to TrainConfig stops the build below.
static_assert(fieldCount<TrainConfig>() == 21,
              "TrainConfig gained a field: list it in overrideSettings, train_config_json.hpp and train's flags");
inline std::string overrideSettings(TrainConfig& base, const TrainConfig& flags, const std::vector<std::string>& names) {
  for (const std::string& name : names) {
    bool known = false;
    auto take = [&](const char* field, auto member) {
      if (name != field) return;
      base.*member = flags.*member;
      known = true;
    };
    take("rom", &TrainConfig::rom);
    take("generations", &TrainConfig::generations);
    take("maxRollouts", &TrainConfig::maxRollouts);
    take("seed", &TrainConfig::seed);
    take("episodeSteps", &TrainConfig::episodeSteps);
    take("warmup", &TrainConfig::warmup);
    take("sigma0", &TrainConfig::sigma0);
    take("sigmaNormalized", &TrainConfig::sigmaNormalized);
    take("population", &TrainConfig::population);
    take("bound", &TrainConfig::bound);
    take("comHeight", &TrainConfig::comHeight);
    take("density", &TrainConfig::density);
    take("minTasks", &TrainConfig::minTasks);
    take("growEvery", &TrainConfig::growEvery);
    take("theta0", &TrainConfig::theta0);
    take("fitness", &TrainConfig::fitness);
    take("optimizer", &TrainConfig::optimizer);
    take("guardEvery", &TrainConfig::guardEvery);
    take("guardShrink", &TrainConfig::guardShrink);
    take("validateEvery", &TrainConfig::validateEvery);
    take("validationTasks", &TrainConfig::validationTasks);
    if (!known) return name;
  }
  return {};
}

// What a resumed run may change: only how far it goes (generations, maxRollouts). The first
// of `names` that the run fixes, or "".
inline std::string fixedOnResume(const std::vector<std::string>& names) {
  for (const std::string& n : names)
    if (n != "generations" && n != "maxRollouts") return n;
  return {};
}

// "" if every setting is in its range, else one line naming the first that is not.
inline std::string checkTrainConfig(const TrainConfig& c) {
  using L = TrainConfigLimits;
  auto num = [](double x) {
    std::ostringstream o;
    o << x;
    return o.str();
  };
  auto in = [&](const char* name, double v, double lo, double hi, bool openLow = false) -> std::string {
    if (!std::isfinite(v)) return std::string(name) + " is " + num(v) + ", not a finite number";
    if (v < lo || v > hi || (openLow && v == lo))
      return std::string(name) + " = " + num(v) + " is not in " + (openLow ? "(" : "[") + num(lo) + ", " + num(hi) + "]";
    return {};
  };
  if (c.rom != "lip-monomial2" && c.rom != "fixed-lip-monomial1")
    return "rom '" + c.rom + "' is not lip-monomial2 or fixed-lip-monomial1";
  for (const std::string& why :
       {in("generations", static_cast<double>(c.generations), 0, static_cast<double>(L::kMaxGenerations)),
        in("maxRollouts", static_cast<double>(c.maxRollouts), 0, static_cast<double>(L::kMaxRollouts)),
        in("episodeSteps", c.episodeSteps, 1, L::kMaxEpisodeSteps), in("warmup", c.warmup, 0, L::kMaxWarmup),
        in("sigma0", c.sigma0, 0, L::kMaxSigma0, true), in("population", c.population, 0, L::kMaxPopulation),
        in("bound", c.bound, 0, L::kMaxBound, true), in("comHeight", c.comHeight, 0, L::kMaxComHeight),
        in("density", c.density, 0, 1), in("minTasks", c.minTasks, 1, L::kMaxMinTasks),
        in("growEvery", c.growEvery, 1, L::kMaxGrowEvery), in("validateEvery", c.validateEvery, 0, L::kMaxValidateEvery),
        in("guardEvery", static_cast<double>(c.guardEvery), 0, L::kMaxValidateEvery),
        in("guardShrink", c.guardShrink, 0, 1, true)})
    if (!why.empty()) return why;
  if (c.optimizer != "cmaes" && c.optimizer != "sep-cmaes")
    return "optimizer '" + c.optimizer + "' is not cmaes or sep-cmaes";
  if (c.fitness != "mean-return" && c.fitness != "task-ranks" && c.fitness != "viable-ranks" &&
      c.fitness != "viable-cost")
    return "fitness '" + c.fitness + "' is not mean-return, task-ranks, viable-ranks or viable-cost";
  if (c.population == 1) return "population = 1 is too small for CMA-ES (0 = the default, or at least 2)";
  if (c.validateEvery > 0 && c.validationTasks.empty()) return "validateEvery > 0 needs at least one validation task";
  if (c.validationTasks.size() > L::kMaxValidationTasks)
    return "validationTasks holds " + std::to_string(c.validationTasks.size()) + " tasks, at most " +
           std::to_string(L::kMaxValidationTasks);
  for (std::size_t i = 0; i < c.validationTasks.size(); ++i) {
    const auto& t = c.validationTasks[i];
    const std::string at = "validationTasks[" + std::to_string(i) + "]";
    for (const std::string& why : {in((at + " stride").c_str(), t[0], -L::kMaxStride, L::kMaxStride),
                                   in((at + " turning").c_str(), t[1], -L::kMaxTurning, L::kMaxTurning),
                                   in((at + " incline").c_str(), t[2], -L::kMaxIncline, L::kMaxIncline)})
      if (!why.empty()) return why;
  }
  return {};
}

}  // namespace romrl::learn
