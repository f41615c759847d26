#pragma once
// What every example's command line shares (CLI11): one parse-and-exit rule, range checks
// for every numeric flag (real, integer, list and task values), and a θ-file option
// validated by the library's readThetaCsv while parsing, so a bad value or file stops the
// program before anything is built.
//
//   CLI::App app{"walk: ...", "walk"};  romrl::examples::useDefaults(app);
//   app.add_option("--stride", stride, "m per step")->check(romrl::examples::range(-1.0, 1.0));
//   app.add_option("--steps", n, "count")->check(romrl::examples::integer(1, 100000));
//   app.add_option("--seed", seed, "seed")->check(romrl::examples::nonNegative<std::uint64_t>());
//   if (const int rc = romrl::examples::parse(app, argc, argv); rc >= 0) return rc;
//
// Exit codes: 0 after --help; 2 for an unknown flag, a bad value or a bad θ file, with one
// line on stderr: "NAME: what is wrong (see NAME --help)", e.g.
// "train: --com-height: 'nan' is not in [0, 1.2] (see train --help)".
// tests/cli runs every numeric flag of every program with nan, ±inf, -1, 1e308, "" and abc.
#include <CLI/CLI.hpp>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "romrl/env/walking_task.hpp"
#include "romrl/robot/urdf_error.hpp"
#include "romrl/rom/theta_io.hpp"

namespace romrl::examples {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

// --help shows every option's default value.
inline void useDefaults(CLI::App& app) {
  app.option_defaults()->always_capture_default();
  app.get_formatter()->column_width(34);
}

// Prints the one-line error and returns 2.
inline int usageError(const CLI::App& app, const std::string& what) {
  std::fprintf(stderr, "%s: %s (see %s --help)\n", app.get_name().c_str(), what.c_str(), app.get_name().c_str());
  return 2;
}

// A program's body, with what escapes it as one line on stderr instead of terminate():
// exit 2 for a model description that cannot be read (a missing or malformed URDF: the
// message names the file and the element), 1 for anything else.
template <class Body>
int guardedMain(const char* program, Body&& body) {
  try {
    return body();
  } catch (const UrdfError& e) {
    std::fprintf(stderr, "%s: %s\n", program, e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", program, e.what());
    return 1;
  }
}

// Parses argv; returns −1 to go on, else the exit code (0 after --help, 2 for an error).
inline int parse(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);  // prints the help to stdout
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return usageError(app, e.what());
  }
  return -1;
}

// Every numeric flag takes one of these (or a vector option checks each entry with one):
// nan, ±inf, "", words, numbers out of the range and, for an integer flag, fractions,
// negatives for unsigned ones and overflow are rejected while parsing, with one message
// that quotes the value and names the allowed range, e.g. "'nan' is not in [0, 1.2]".
// Ranges are finite, so a huge value (1e308) is rejected too.

// A range's end as --help and the messages print it: 1000000, 0.05, 1e-06, 2^64-1.
inline std::string formatNumber(double x) {
  if (x == std::floor(x) && std::abs(x) < 1e7) return std::to_string(static_cast<long long>(x));
  char b[32];
  std::snprintf(b, sizeof b, "%g", x);
  return b;
}
inline std::string formatInteger(unsigned long long x) {
  if (x == std::numeric_limits<std::uint64_t>::max()) return "2^64-1";
  if (x == static_cast<unsigned long long>(std::numeric_limits<std::int64_t>::max())) return "2^63-1";
  if (x == std::numeric_limits<std::uint32_t>::max()) return "2^32-1";
  if (x == static_cast<unsigned long long>(std::numeric_limits<std::int32_t>::max())) return "2^31-1";
  return std::to_string(x);
}

// An interval of finite numbers: [lo, hi], (lo, hi] with openLow, [lo, hi) with openHigh
// (an infinite end is no bound, but every flag has finite ones).
struct Interval {
  double lo = -kInf, hi = kInf;
  bool openLow = false, openHigh = false;

  bool contains(double v) const {
    return std::isfinite(v) && (openLow ? v > lo : v >= lo) && (openHigh ? v < hi : v <= hi);
  }
  // "in [0, 1.2]", "in (0, 1000000]", ">= 0", "a finite number".
  std::string describe() const {
    const bool l = std::isfinite(lo), h = std::isfinite(hi);
    if (l && h)
      return "in " + std::string(openLow ? "(" : "[") + formatNumber(lo) + ", " + formatNumber(hi) + (openHigh ? ")" : "]");
    if (l) return (openLow ? "> " : ">= ") + formatNumber(lo);
    if (h) return (openHigh ? "< " : "<= ") + formatNumber(hi);
    return "a finite number";
  }
  // Empty if s is a number in the interval, else "'s' is not in [lo, hi]" ("is not a
  // number in [lo, hi]" for a word).
  std::string check(const std::string& s) const {
    const bool bounded = std::isfinite(lo) || std::isfinite(hi);
    double v = 0.0;
    if (!CLI::detail::lexical_cast(s, v)) return "'" + s + "' is not " + (bounded ? "a number " : "") + describe();
    if (!contains(v)) return "'" + s + "' is not " + describe();
    return {};
  }
};

inline CLI::Validator intervalValidator(const Interval& in) {
  return CLI::Validator([in](std::string& s) { return in.check(s); }, in.describe());
}

// Any finite number (for a flag whose every finite value is meaningful; prefer a range).
inline CLI::Validator finite() { return intervalValidator(Interval{}).description(""); }

// A finite number in [lo, hi] (openHigh: [lo, hi)); --help shows "in [lo, hi]".
inline CLI::Validator range(double lo, double hi, bool openHigh = false) {
  return intervalValidator(Interval{lo, hi, false, openHigh});
}

// A finite number in (lo, hi] (e.g. a step size or a stiffness: above(0.0, 1e6)).
inline CLI::Validator above(double lo, double hi = kInf) { return intervalValidator(Interval{lo, hi, true, false}); }

// An integer in [lo, hi], read as CLI11 reads it (strtoll/strtoull, base 0); rejects
// fractions ("1.5"), exponents ("1e3"), a minus sign when lo >= 0 (an unsigned flag
// would wrap "-3" to 2^64-3) and values past the type (CLI11 would saturate some).
inline CLI::Validator integer(long long lo, unsigned long long hi) {
  const std::string desc = "in [" + (lo < 0 ? std::to_string(lo) : formatInteger(static_cast<unsigned long long>(lo))) +
                           ", " + formatInteger(hi) + "]";
  return CLI::Validator(
      [lo, hi, desc](std::string& s) -> std::string {
        const std::string bad = "'" + s + "' is not an integer " + desc;
        const std::size_t first = s.find_first_not_of(" \t");
        if (first == std::string::npos) return bad;
        const char* begin = s.c_str();
        char* end = nullptr;
        errno = 0;
        if (s[first] == '-') {
          const long long v = std::strtoll(begin, &end, 0);
          return errno == ERANGE || end != begin + s.size() || v < lo ? bad : std::string();
        }
        const unsigned long long v = std::strtoull(begin, &end, 0);
        if (errno == ERANGE || end != begin + s.size() || v > hi) return bad;
        if (lo > 0 && v < static_cast<unsigned long long>(lo)) return bad;
        return {};
      },
      desc);
}

// Every value of the integer type T from 0 (e.g. a seed: nonNegative<std::uint64_t>()).
template <class T>
CLI::Validator nonNegative() {
  static_assert(std::is_integral_v<T>);
  return integer(0, static_cast<unsigned long long>(std::numeric_limits<T>::max()));
}

// Splits "a,b,c" into finite numbers; returns false on any bad token.
inline bool parseNumberList(const std::string& s, std::vector<double>& out) {
  out.clear();
  std::size_t start = 0;
  while (start <= s.size()) {
    const std::size_t comma = s.find(',', start);
    const std::string tok = s.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    double v = 0.0;
    if (tok.empty() || !CLI::detail::lexical_cast(tok, v) || !std::isfinite(v)) return false;
    out.push_back(v);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return true;
}

// "a,b,c" (a string option's value): every entry a number in `in`, at least one entry.
inline CLI::Validator numberList(const Interval& in) {
  const std::string desc = "comma-separated, each " + in.describe();
  return CLI::Validator(
      [in, desc](std::string& s) -> std::string {
        std::vector<double> v;
        if (!parseNumberList(s, v)) return "'" + s + "' is not a comma-separated list of numbers, each " + in.describe();
        for (std::size_t i = 0; i < v.size(); ++i)
          if (!in.contains(v[i])) return "'" + s + "': entry " + std::to_string(i + 1) + " is not " + in.describe();
        return {};
      },
      desc);
}

// The ranges of a task's entries on every program's command line: stride m per step,
// turning rate rad/s, ground incline rad (WalkingTask::kMaxIncline), yaw offset rad.
inline const Interval kStrideRange{-1.0, 1.0};
inline const Interval kTurningRange{-3.0, 3.0};
inline const Interval kInclineRange{-WalkingTask::kMaxIncline, WalkingTask::kMaxIncline};
inline const Interval kYawOffsetRange{-std::numbers::pi, std::numbers::pi};

// Empty if v is a task (STRIDE, TURNING, INCLINE) within the ranges above, else why not.
inline std::string checkTask(const std::vector<double>& v) {
  if (v.size() != 3)
    return "give STRIDE,TURNING,INCLINE, three numbers: stride " + kStrideRange.describe() + " m, turning rate " +
           kTurningRange.describe() + " rad/s, incline " + kInclineRange.describe() + " rad";
  if (!kStrideRange.contains(v[0])) return "stride " + formatNumber(v[0]) + " is not " + kStrideRange.describe() + " m";
  if (!kTurningRange.contains(v[1]))
    return "turning rate " + formatNumber(v[1]) + " is not " + kTurningRange.describe() + " rad/s";
  if (!kInclineRange.contains(v[2])) return "incline " + formatNumber(v[2]) + " is not " + kInclineRange.describe() + " rad";
  return {};
}

// STRIDE,TURNING,INCLINE, or with separator ';' several of them ("0.1,0,0;0.2,0,0").
inline CLI::Validator taskList(char separator = '\0') {
  const std::string desc = std::string("STRIDE,TURNING,INCLINE") + (separator ? std::string(1, separator) + "..." : "");
  return CLI::Validator(
      [separator](std::string& s) -> std::string {
        std::vector<std::string> tasks;
        if (separator) {
          std::stringstream ss(s);
          for (std::string one; std::getline(ss, one, separator);) tasks.push_back(one);
          if (tasks.empty()) tasks.push_back("");
        } else {
          tasks.push_back(s);
        }
        for (const std::string& t : tasks) {
          std::vector<double> v;
          if (!parseNumberList(t, v)) v.clear();  // a bad entry: the message on three numbers
          if (const std::string why = checkTask(v); !why.empty()) return "'" + t + "': " + why;
        }
        return {};
      },
      desc);
}

// Puts a check in front of the ones an option was declared with (e.g. a range on a flag
// that a shared header declares with finite() alone), so its message is the one printed.
inline void checkFirst(CLI::App& app, const std::string& flag, CLI::Validator v) {
  app.get_option(flag)->transform(std::move(v));
}

// walk's and walk_lab's task flags that common/walk_run.hpp declares with finite() alone,
// held to the task ranges above.
inline void boundWalkTaskFlags(CLI::App& app) {
  checkFirst(app, "--stride", intervalValidator(kStrideRange));
  checkFirst(app, "--turn", intervalValidator(kTurningRange));
  checkFirst(app, "--yaw-offset", intervalValidator(kYawOffsetRange));
}

// --theta FILE: read and checked while parsing (cannot open / not a number at line:token /
// wrong count come from readThetaCsv); `file` holds the values after a successful parse.
struct ThetaArgument {
  std::string path;  // empty: the option was not given
  ThetaFile file;
};

inline CLI::Option* addThetaOption(CLI::App& app, ThetaArgument& theta, std::vector<int> sizes,
                                   const std::string& description) {
  return app
      .add_option("--theta", theta.path, description)
      ->type_name("FILE")
      ->check(CLI::Validator(
          [&theta, sizes](std::string& path) -> std::string {
            theta.file = readThetaCsv(path, sizes);
            return theta.file.ok() ? std::string() : theta.file.message;
          },
          ""));
}

}  // namespace romrl::examples
