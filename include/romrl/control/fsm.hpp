#pragma once
// Time-based walking state machine: left support → double support → right support →
// double support → left support … with fixed durations. A pure function of time, so the
// same time always gives the same state (deterministic rollouts, no hidden history).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "romrl/core/side.hpp"

namespace romrl::control {

enum class GaitState : std::uint8_t {
  LeftSupport,              ///< left foot in stance, right foot swinging
  DoubleSupportLeftToRight,  ///< both feet down, weight moving to the right foot
  RightSupport,
  DoubleSupportRightToLeft,
};

constexpr const char* toString(GaitState s) noexcept {
  switch (s) {
    case GaitState::LeftSupport: return "left_support";
    case GaitState::DoubleSupportLeftToRight: return "double_support_left_to_right";
    case GaitState::RightSupport: return "right_support";
    case GaitState::DoubleSupportRightToLeft: return "double_support_right_to_left";
  }
  return "unknown";
}

struct GaitTiming {
  double singleSupport = 0.30;   ///< s
  double doubleSupport = 0.10;   ///< s; 0 skips the double-support states
  /// The springed Cassie's timing (reference configuration).
  static constexpr GaitTiming springed() noexcept { return {0.30, 0.10}; }
  /// The fixed-spring Cassie's timing: no double support.
  static constexpr GaitTiming fixedSpring() noexcept { return {0.35, 0.0}; }
};

struct GaitPhase {
  GaitState state = GaitState::LeftSupport;
  double phase = 0.0;             ///< progress through the state, in [0, 1)
  double timeInState = 0.0;     ///< s since the last switch
  double lastSwitchTime = 0.0;  ///< s, absolute: when this state began
  double stateDuration = 0.0;    ///< s
  /// Both feet are in contact (a double-support state).
  bool doubleSupport = false;
  /// The foot in stance; in double support, the foot whose single support just ended.
  Side stance = Side::Left;
  /// The foot in stance in the next single-support state (for double support: the foot
  /// taking the weight; for single support: the swing foot).
  Side nextStance = Side::Right;
  long long step = 0;             ///< number of switches since the start
  /// Whether the foot on `side` is in contact in this state.
  constexpr bool inContact(Side side) const noexcept { return doubleSupport || stance == side; }
};

class GaitFsm {
 public:
  /// The state machine enters `initial` at time t0. Throws std::invalid_argument for a
  /// non-positive single-support or a negative double-support duration, or a non-finite t0
  /// (construction happens once, outside the control loop).
  explicit GaitFsm(GaitTiming timing = GaitTiming::springed(), double t0 = 0.0,
                   GaitState initial = GaitState::LeftSupport)
      : timing_(timing), t0_(t0), initial_(initial) {
    if (!(timing.singleSupport > 0.0) || !std::isfinite(timing.singleSupport) ||
        !(timing.doubleSupport >= 0.0) || !std::isfinite(timing.doubleSupport) || !std::isfinite(t0))
      throw std::invalid_argument("GaitFsm: durations must be finite, single support > 0, double support >= 0");
    if (timing.doubleSupport == 0.0 && isDoubleSupport(initial))
      initial_ = initial == GaitState::DoubleSupportLeftToRight ? GaitState::RightSupport : GaitState::LeftSupport;
  }

  /// The state at time t. Before t0 (or for a non-finite t) the initial state at phase 0.
  GaitPhase at(double t) const noexcept {
    const bool ds = timing_.doubleSupport > 0.0;
    const int states = ds ? 4 : 2;
    const double tau = t - t0_;
    // Position of the initial state in the cycle L, DS(L→R), R, DS(R→L).
    int index = ds ? static_cast<int>(initial_) : (initial_ == GaitState::LeftSupport ? 0 : 1);
    long long step = 0;
    double start = 0.0;  // relative to t0
    if (std::isfinite(tau) && tau > 0.0) {
      const double period = ds ? 2.0 * (timing_.singleSupport + timing_.doubleSupport) : 2.0 * timing_.singleSupport;
      // Times within kSwitchSlack before a switch count as after it: t = k·dt sampled by
      // a fixed-step loop is off by rounding (1.4 − 1.0 = 0.39999999999999991).
      const double cycles = std::floor((tau + kSwitchSlack) / period);
      start = cycles * period;
      step = static_cast<long long>(cycles) * states;
      // Walk the (at most 4) states of the current cycle; the comparison is against each
      // state's end so that a time exactly at a switch belongs to the new state.
      for (int k = 0; k < states; ++k) {
        const double d = duration(stateAt(index, ds));
        if (tau + kSwitchSlack < start + d) break;
        start += d;
        index = (index + 1) % states;
        ++step;
      }
    }
    GaitPhase out;
    out.state = stateAt(index, ds);
    out.stateDuration = duration(out.state);
    out.lastSwitchTime = t0_ + start;
    out.timeInState = std::isfinite(tau) && tau > 0.0 ? std::max(tau - start, 0.0) : 0.0;
    out.phase = std::clamp(out.timeInState / out.stateDuration, 0.0, std::nextafter(1.0, 0.0));
    out.step = step;
    switch (out.state) {
      case GaitState::LeftSupport: out.stance = Side::Left; break;
      case GaitState::DoubleSupportLeftToRight: out.stance = Side::Left, out.doubleSupport = true; break;
      case GaitState::RightSupport: out.stance = Side::Right; break;
      case GaitState::DoubleSupportRightToLeft: out.stance = Side::Right, out.doubleSupport = true; break;
    }
    out.nextStance = opposite(out.stance);
    return out;
  }

  static constexpr double kSwitchSlack = 1e-9;  ///< s

  const GaitTiming& timing() const noexcept { return timing_; }
  double startTime() const noexcept { return t0_; }

 private:
  static bool isDoubleSupport(GaitState s) noexcept {
    return s == GaitState::DoubleSupportLeftToRight || s == GaitState::DoubleSupportRightToLeft;
  }
  static GaitState stateAt(int index, bool ds) noexcept {
    if (ds) return static_cast<GaitState>(index);
    return index == 0 ? GaitState::LeftSupport : GaitState::RightSupport;
  }
  double duration(GaitState s) const noexcept {
    return isDoubleSupport(s) ? timing_.doubleSupport : timing_.singleSupport;
  }

  GaitTiming timing_;
  double t0_;
  GaitState initial_;
};

}  // namespace romrl::control
