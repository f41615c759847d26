#pragma once
// What every example's command line shares (CLI11): one parse-and-exit rule, a finite-number
// check, and a θ-file option validated by the library's readThetaCsv while parsing, so a bad
// file stops the program before anything is built.
//
//   CLI::App app{"walk: ..."};  romrl::examples::useDefaults(app);
//   app.add_option("--stride", stride, "m per step")->check(romrl::examples::finite());
//   app.add_option("--duration", t, "s")->check(romrl::examples::range(0.0, 3600.0));
//   if (const int rc = romrl::examples::parse(app, argc, argv); rc >= 0) return rc;
//
// Exit codes: 0 after --help; 2 for an unknown flag, a bad value or a bad θ file, with one
// line on stderr: "NAME: what is wrong (see NAME --help)".
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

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

// Rejects nan and ±inf, which CLI11 converts like any number (and which pass CLI::Range).
inline CLI::Validator finite() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        double v = 0.0;
        if (!CLI::detail::lexical_cast(s, v)) return "'" + s + "' is not a number";
        if (!std::isfinite(v)) return "'" + s + "' is not a finite number";
        return {};
      },
      "");
}

// A finite number in [lo, hi] (an infinite bound is no bound; openHigh: [lo, hi)), with a
// short description for --help and a short message ("'7' is not in [0, 1]").
inline CLI::Validator range(double lo, double hi, bool openHigh = false) {
  auto str = [](double x) {
    std::ostringstream o;
    o << x;
    return o.str();
  };
  std::string desc;
  if (std::isfinite(lo) && std::isfinite(hi)) desc = "in [" + str(lo) + ", " + str(hi) + (openHigh ? ")" : "]");
  else if (std::isfinite(lo)) desc = ">= " + str(lo);
  else if (std::isfinite(hi)) desc = (openHigh ? "< " : "<= ") + str(hi);
  return CLI::Validator(
      [lo, hi, openHigh, desc](std::string& s) -> std::string {
        double v = 0.0;
        if (!CLI::detail::lexical_cast(s, v)) return "'" + s + "' is not a number";
        if (!std::isfinite(v)) return "'" + s + "' is not a finite number";
        if (v < lo || v > hi || (openHigh && v == hi)) return "'" + s + "' is not " + desc;
        return {};
      },
      desc);
}

// A finite number > lo.
inline CLI::Validator above(double lo) {
  auto str = [](double x) {
    std::ostringstream o;
    o << x;
    return o.str();
  };
  const std::string desc = "> " + str(lo);
  return CLI::Validator(
      [lo, desc](std::string& s) -> std::string {
        double v = 0.0;
        if (!CLI::detail::lexical_cast(s, v)) return "'" + s + "' is not a number";
        if (!std::isfinite(v)) return "'" + s + "' is not a finite number";
        if (!(v > lo)) return "'" + s + "' is not " + desc;
        return {};
      },
      desc);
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
