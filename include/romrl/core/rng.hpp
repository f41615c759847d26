#pragma once
// Deterministic random numbers: xoshiro256** streams seeded through SplitMix64, with the
// library's own uniform and normal transforms. std::normal_distribution is avoided on
// purpose: its output differs between standard libraries, so the same seed would not give
// the same run everywhere. Nothing here is global or time-seeded.
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

namespace romrl {

namespace detail {
__extension__ typedef unsigned __int128 Uint128;  // GCC/Clang builtin; __extension__ keeps -Wpedantic quiet
}  // namespace detail

// SplitMix64 step: turns any 64-bit value (seed, stream id) into a well-mixed word.
constexpr std::uint64_t splitMix64(std::uint64_t& state) noexcept {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// Mixes a seed with a stream index into a seed for an independent stream.
constexpr std::uint64_t deriveSeed(std::uint64_t seed, std::uint64_t stream) noexcept {
  std::uint64_t s = seed;
  std::uint64_t a = splitMix64(s);
  std::uint64_t t = stream ^ 0xD1B54A32D192ED03ULL;
  std::uint64_t b = splitMix64(t);
  std::uint64_t mixed = a ^ (b + 0x9E3779B97F4A7C15ULL + (a << 6) + (a >> 2));
  return splitMix64(mixed);
}

// Everything needed to continue a generator bit-identically (checkpoints store this).
struct RngState {
  std::array<std::uint64_t, 4> words{};
  double spareNormal = 0.0;
  bool hasSpare = false;
  friend bool operator==(const RngState&, const RngState&) = default;
};

// One stream of xoshiro256** (Blackman & Vigna). Period 2^256 - 1; streams made from
// different (seed, stream) pairs are statistically independent for practical purposes.
class Rng {
 public:
  using result_type = std::uint64_t;

  explicit Rng(std::uint64_t seed = 0, std::uint64_t stream = 0) noexcept { reseed(seed, stream); }

  void reseed(std::uint64_t seed, std::uint64_t stream = 0) noexcept {
    std::uint64_t s = deriveSeed(seed, stream);
    for (auto& w : state_.words) w = splitMix64(s);
    // An all-zero state is the one fixed point of xoshiro; SplitMix64 never yields four
    // zeros in a row, but keep the guard explicit.
    if ((state_.words[0] | state_.words[1] | state_.words[2] | state_.words[3]) == 0) state_.words[0] = 1;
    state_.hasSpare = false;
    state_.spareNormal = 0.0;
  }

  static constexpr result_type min() noexcept { return 0; }
  static constexpr result_type max() noexcept { return std::numeric_limits<result_type>::max(); }

  result_type operator()() noexcept { return next(); }

  result_type next() noexcept {
    auto& s = state_.words;
    const std::uint64_t result = rotl(s[1] * 5, 7) * 9;
    const std::uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return result;
  }

  // Uniform in [0, 1) with 53 random bits.
  double uniform() noexcept { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

  // Uniform in (0, 1): never exactly zero, safe for logarithms.
  double uniformOpen() noexcept { return (static_cast<double>(next() >> 11) + 0.5) * 0x1.0p-53; }

  double uniform(double lo, double hi) noexcept { return lo + (hi - lo) * uniform(); }

  // Uniform integer in [0, n) without modulo bias (Lemire's multiply-shift with rejection).
  std::uint64_t below(std::uint64_t n) noexcept {
    if (n == 0) return 0;
    detail::Uint128 m = static_cast<detail::Uint128>(next()) * n;
    auto low = static_cast<std::uint64_t>(m);
    if (low < n) {
      const std::uint64_t threshold = (0 - n) % n;
      while (low < threshold) {
        m = static_cast<detail::Uint128>(next()) * n;
        low = static_cast<std::uint64_t>(m);
      }
    }
    return static_cast<std::uint64_t>(m >> 64);
  }

  // Standard normal by Marsaglia's polar method. Only +, *, / , sqrt and log are used;
  // the second value of each pair is kept (and checkpointed) so no draw is wasted.
  double normal() noexcept {
    if (state_.hasSpare) {
      state_.hasSpare = false;
      return state_.spareNormal;
    }
    double u, v, s;
    do {
      u = 2.0 * uniform() - 1.0;
      v = 2.0 * uniform() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double factor = std::sqrt(-2.0 * std::log(s) / s);
    state_.spareNormal = v * factor;
    state_.hasSpare = true;
    return u * factor;
  }

  // Advances the stream by 2^128 draws: cheap way to split one seed into many streams.
  void jump() noexcept {
    static constexpr std::uint64_t kJump[] = {0x180EC6D33CFD0ABAULL, 0xD5A61266F0C9392CULL,
                                              0xA9582618E03FC9AAULL, 0x39ABDC4529B1661CULL};
    std::array<std::uint64_t, 4> acc{};
    for (std::uint64_t word : kJump) {
      for (int b = 0; b < 64; ++b) {
        if (word & (std::uint64_t{1} << b)) {
          for (int k = 0; k < 4; ++k) acc[k] ^= state_.words[k];
        }
        next();
      }
    }
    state_.words = acc;
    state_.hasSpare = false;
  }

  const RngState& state() const noexcept { return state_; }
  void setState(const RngState& s) noexcept { state_ = s; }

  friend bool operator==(const Rng& a, const Rng& b) noexcept { return a.state_ == b.state_; }

 private:
  static constexpr std::uint64_t rotl(std::uint64_t x, int k) noexcept { return (x << k) | (x >> (64 - k)); }
  RngState state_;
};

}  // namespace romrl
