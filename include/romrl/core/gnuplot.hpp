#pragma once
// Pictures from CSV through gnuplot: every figure romrl draws (learning curves, cost
// landscapes) is data in a CSV file plus a generated gnuplot script kept beside the PNG,
// so a user can restyle it and re-run `gnuplot FILE.gp`. Without gnuplot on the PATH the
// CSV and the script are still written and the result carries a one-line hint.
//
//   romrl::GnuplotFigure fig{"out/learning_curve"};       // writes out/learning_curve.gp
//   fig.script = "set xlabel 'generation'\nplot 'generations.csv' using 1:2 with lines\n";
//   const romrl::PlotResult r = romrl::renderGnuplot(fig);  // → out/learning_curve.png
//   if (!r.rendered) std::fprintf(stderr, "%s\n", r.message.c_str());
//
// The script is run from the figure's folder, so data files can be named relative to it.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace romrl {

struct GnuplotFigure {
  std::string stem;           // path without extension: STEM.gp and STEM.png
  std::string script;         // the plot commands (terminal and output are prepended)
  int width = 900, height = 600;  // pixels
  std::string font = "sans,11";
};

struct PlotResult {
  bool scriptWritten = false;
  bool rendered = false;      // gnuplot ran and STEM.png is not empty
  std::string scriptPath, pngPath;
  std::string message;        // why not rendered, or how to render it by hand
};

// True when a `gnuplot` executable is on the PATH.
inline bool gnuplotAvailable() {
  return std::system("command -v gnuplot >/dev/null 2>&1") == 0;
}

// Quotes a path for a POSIX shell.
inline std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') q += "'\\''";
    else q += c;
  }
  return q + "'";
}

// Writes STEM.gp (pngcairo terminal, output STEM.png, then fig.script) and runs gnuplot
// on it. Never throws; the result says what happened.
inline PlotResult renderGnuplot(const GnuplotFigure& fig) {
  namespace fs = std::filesystem;
  PlotResult r;
  r.scriptPath = fig.stem + ".gp";
  r.pngPath = fig.stem + ".png";
  const fs::path png(r.pngPath);
  {
    std::ofstream out(r.scriptPath);
    if (!out) {
      r.message = "cannot write " + r.scriptPath;
      return r;
    }
    out << "# romrl figure; render with: cd " << (png.has_parent_path() ? png.parent_path().string() : ".")
        << " && gnuplot " << fs::path(r.scriptPath).filename().string() << "\n";
    out << "set terminal pngcairo size " << fig.width << "," << fig.height << " font '" << fig.font << "'\n";
    out << "set output '" << png.filename().string() << "'\n";
    out << fig.script;
    if (!fig.script.empty() && fig.script.back() != '\n') out << '\n';
    out << "unset output\n";
    if (!out) {
      r.message = "cannot write " + r.scriptPath;
      return r;
    }
  }
  r.scriptWritten = true;
  if (!gnuplotAvailable()) {
    r.message = "gnuplot not found: install it (Debian: apt-get install gnuplot-nox) and run 'gnuplot " +
                fs::path(r.scriptPath).filename().string() + "' in " +
                (png.has_parent_path() ? png.parent_path().string() : std::string(".")) + " for " +
                png.filename().string();
    return r;
  }
  const std::string dir = png.has_parent_path() ? png.parent_path().string() : std::string(".");
  const std::string cmd = "cd " + shellQuote(dir) + " && gnuplot " + shellQuote(fs::path(r.scriptPath).filename().string()) +
                          " >/dev/null 2>" + shellQuote(fs::path(r.scriptPath).filename().string() + ".err");
  const int rc = std::system(cmd.c_str());
  std::error_code ec;
  if (rc != 0 || !fs::exists(png, ec) || fs::file_size(png, ec) == 0) {
    r.message = "gnuplot failed on " + r.scriptPath + " (see " + r.scriptPath + ".err)";
    return r;
  }
  fs::remove(r.scriptPath + ".err", ec);
  r.rendered = true;
  return r;
}

}  // namespace romrl
