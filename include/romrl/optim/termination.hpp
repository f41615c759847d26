#pragma once
// Why a CMA-ES run stopped: one flag per criterion, reported by name.
#include <cstdint>
#include <optional>
#include <string>

namespace romrl::optim {

enum class StopReason : std::uint32_t {
  MaxFevals = 1u << 0,      // evaluation budget spent
  MaxIter = 1u << 1,        // generation budget spent
  FTarget = 1u << 2,        // best f of a generation <= fTarget
  TolFun = 1u << 3,         // f-range of the generation and of the recent best values < tolFun
  TolX = 1u << 4,           // every sigma*sqrt(C_ii) and sigma*|p_c,i| < tolX
  TolUpSigma = 1u << 5,     // sigma/sigma0 > tolUpSigma * sqrt(max eigenvalue of C): creeping
  ConditionCov = 1u << 6,   // condition number of C > tolConditionCov
  NoEffectAxis = 1u << 7,   // adding 0.1 sigma along a principal axis leaves the mean unchanged
  NoEffectCoord = 1u << 8,  // adding 0.2 sigma*sqrt(C_ii) leaves some mean coordinate unchanged
  Stagnation = 1u << 9,     // medians of best and median f did not improve over a long window
  Callback = 1u << 10,      // a callback asked to stop
  Numerical = 1u << 11,     // the covariance became non-finite or its eigensolver failed
};

inline constexpr StopReason kAllStopReasons[] = {
    StopReason::MaxFevals, StopReason::MaxIter,      StopReason::FTarget,      StopReason::TolFun,
    StopReason::TolX,      StopReason::TolUpSigma,   StopReason::ConditionCov, StopReason::NoEffectAxis,
    StopReason::NoEffectCoord, StopReason::Stagnation, StopReason::Callback,   StopReason::Numerical};

// pycma-compatible names.
constexpr const char* name(StopReason r) noexcept {
  switch (r) {
    case StopReason::MaxFevals: return "maxfevals";
    case StopReason::MaxIter: return "maxiter";
    case StopReason::FTarget: return "ftarget";
    case StopReason::TolFun: return "tolfun";
    case StopReason::TolX: return "tolx";
    case StopReason::TolUpSigma: return "tolupsigma";
    case StopReason::ConditionCov: return "conditioncov";
    case StopReason::NoEffectAxis: return "noeffectaxis";
    case StopReason::NoEffectCoord: return "noeffectcoord";
    case StopReason::Stagnation: return "stagnation";
    case StopReason::Callback: return "callback";
    case StopReason::Numerical: return "numerical";
  }
  return "unknown";
}

// A set of stop reasons (several criteria can fire in the same generation).
class StopFlags {
 public:
  constexpr StopFlags() noexcept = default;
  constexpr explicit StopFlags(std::uint32_t bits) noexcept : bits_(bits) {}
  constexpr StopFlags(StopReason r) noexcept : bits_(static_cast<std::uint32_t>(r)) {}  // NOLINT: implicit on purpose
  constexpr bool any() const noexcept { return bits_ != 0; }
  constexpr bool has(StopReason r) const noexcept { return (bits_ & static_cast<std::uint32_t>(r)) != 0; }
  // True when r is the only reason set.
  constexpr bool only(StopReason r) const noexcept { return bits_ == static_cast<std::uint32_t>(r); }
  constexpr void set(StopReason r) noexcept { bits_ |= static_cast<std::uint32_t>(r); }
  constexpr void clear() noexcept { bits_ = 0; }
  constexpr std::uint32_t bits() const noexcept { return bits_; }
  // Comma-separated names, e.g. "tolfun,tolx"; empty when nothing is set.
  std::string toString() const {
    std::string s;
    for (StopReason r : kAllStopReasons) {
      if (has(r)) {
        if (!s.empty()) s += ',';
        s += name(r);
      }
    }
    return s;
  }
  friend constexpr bool operator==(StopFlags, StopFlags) = default;

 private:
  std::uint32_t bits_ = 0;
};

// Every criterion can be switched off; the defaults are pycma's (cma.CMAOptions, 4.x).
struct TerminationOptions {
  static constexpr std::int64_t kAuto = -1;  // use the dimension-dependent default
  std::int64_t maxFevals = 0;                // 0 = unlimited
  std::int64_t maxIter = kAuto;              // kAuto = 100 + 150 (n+3)^2 / sqrt(lambda); 0 = unlimited
  std::optional<double> fTarget;             // unset = off; compared with the minimised value
  double tolFun = 1e-11;                     // 0 = off
  double tolX = 1e-11;                       // 0 = off
  double tolUpSigma = 1e20;                  // 0 = off
  double tolConditionCov = 1e14;             // 0 = off
  bool noEffectAxis = true;
  bool noEffectCoord = true;
  std::int64_t tolStagnation = kAuto;        // kAuto = 100 + 100 n^1.5 / lambda generations; 0 = off

  // Everything off except the budgets given: the setting of a fixed-budget run such as the
  // paper's (Optuna never stops a study early).
  static TerminationOptions none() {
    TerminationOptions t;
    t.maxIter = 0;
    t.tolFun = 0;
    t.tolX = 0;
    t.tolUpSigma = 0;
    t.tolConditionCov = 0;
    t.noEffectAxis = false;
    t.noEffectCoord = false;
    t.tolStagnation = 0;
    return t;
  }
};

}  // namespace romrl::optim
