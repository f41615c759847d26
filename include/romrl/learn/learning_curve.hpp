#pragma once
// The learning curve of a training run: DIR/learning_curve.png (and the gnuplot script
// DIR/learning_curve.gp beside it) drawn from DIR/generations.csv.
//
// generations.csv has a header line and the columns
//   generation,best_return,mean_return,median_return,sigma,active_tasks,sampled_tasks,
//   success_rate,rollouts,seconds
// (found by name, so their order may change; sampled_tasks and success_rate are optional).
// Top panel: best / mean / median return per generation (left axis) and σ (right axis, log),
// and, when DIR/validation.csv has rows, the learned estimate's return on the fixed
// validation tasks (its column validation_return): the sampled J moves with the tasks
// drawn, the validation return only with θ.
// Bottom panel: the active tasks |Γ_d| and the sampled tasks N_γ (left), the success rate
// (right, 0…1).
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "romrl/core/gnuplot.hpp"
#include "romrl/learn/run_folder.hpp"

namespace romrl::learn {

namespace detail {

inline std::vector<std::string> splitCsvLine(std::string line) {
  if (!line.empty() && line.back() == '\r') line.pop_back();
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) {
    const auto b = cell.find_first_not_of(" \t");
    const auto e = cell.find_last_not_of(" \t");
    out.push_back(b == std::string::npos ? std::string() : cell.substr(b, e - b + 1));
  }
  return out;
}

}  // namespace detail

namespace detail {

// A CSV log's header and its number of non-blank data rows.
struct CsvShape {
  std::vector<std::string> header;
  int rows = 0;
  int column(const std::string& name) const noexcept {  // gnuplot's 1-based column, 0 = absent
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i) + 1;
    return 0;
  }
};
// false if the file cannot be read or has no header line.
inline bool readCsvShape(const std::string& path, CsvShape& out) {
  std::ifstream in(path);
  std::string line;
  if (!in || !std::getline(in, line)) return false;
  out.header = splitCsvLine(line);
  out.rows = 0;
  while (std::getline(in, line))
    if (line.find_first_not_of(" \t\r") != std::string::npos) ++out.rows;
  return true;
}

// The columns the figure draws (1-based; 0 = absent, for the optional ones).
struct CurveColumns {
  int gen = 0, best = 0, mean = 0, median = 0, sigma = 0, active = 0, sampled = 0, success = 0;
  int signal = 0;              // the selection signal (runs started before it have none)
  int valGen = 0, valRet = 0;  // of validation.csv; both 0 = no validation curve
  int rows = 0;                // generations so far
};

// The gnuplot script of the two panels, reading generations.csv (and validation.csv) from
// its own folder.
inline std::string learningCurveScript(const CurveColumns& c) {
  const std::string x = std::to_string(c.gen);
  auto col = [](int k) { return std::to_string(k); };
  // Points as well as lines while a run is short, so its first generations are visible.
  const std::string style = c.rows < 40 ? "linespoints pointsize 0.6" : "lines";
  std::ostringstream s;
  s << "# data: generations.csv (one row per generation)\n"
    << "set datafile separator ','\n"
    << "set datafile columnheaders\n"
    << "set multiplot title 'learning curve'\n"
    << "# both panels share the x extent; the keys sit right of the right axes\n"
    << "set lmargin at screen 0.08\n"
    << "set rmargin at screen 0.72\n"
    << "set tmargin at screen 0.93\n"
    << "set bmargin at screen 0.55\n"
    << "set grid\n"
    << "set key at screen 0.995, screen 0.93 right top box\n"
    << "set autoscale xfix\n"
    << "# top: returns (left axis), sigma (right axis, log)\n"
    << "set ylabel 'return'\n"
    << "set y2label 'sigma'\n"
    << "set logscale y2\n"
    << "set format y2 '%.0e'\n"
    << "set ytics nomirror\n"
    << "set y2tics\n"
    << "set xlabel ''\n"
    << "plot 'generations.csv' using " << x << ":" << col(c.best) << " with " << style
    << " lw 2 lc rgb '#1f77b4' title 'best', \\\n"
    << "     '' using " << x << ":" << col(c.mean) << " with " << style << " lw 1.5 lc rgb '#2ca02c' title 'mean', \\\n"
    << "     '' using " << x << ":" << col(c.median) << " with " << style
    << " lw 1.5 dt 2 lc rgb '#9467bd' title 'median', \\\n"
    << "     '' using " << x << ":" << col(c.sigma) << " axes x1y2 with " << style
    << " lw 1.5 lc rgb '#d62728' title 'sigma (right)'";
  if (c.valGen && c.valRet)
    s << ", \\\n     'validation.csv' using " << col(c.valGen) << ":" << col(c.valRet)
      << " with linespoints pointtype 7 pointsize 0.8 lw 2.5 lc rgb '#000000' title 'validation (mean θ)'";
  s << "\n"
    << "# bottom: the curriculum (tasks) and the success rate\n"
    << "set tmargin at screen 0.47\n"
    << "set bmargin at screen 0.08\n"
    << "set key at screen 0.995, screen 0.47 right top box\n"
    << "unset logscale y2\n"
    << "set format y2 '%g'\n"
    << "set ylabel 'tasks'\n"
    << "set y2label '" << (c.signal ? "success rate, signal" : "success rate") << "'\n"
    << "set y2range [" << (c.signal ? "-1" : "0") << ":1.05]\n"
    << "set yrange [0:*]\n"
    << "set xlabel 'generation'\n"
    << "plot 'generations.csv' using " << x << ":" << col(c.active) << " with steps lw 2 lc rgb '#ff7f0e' title 'active tasks'";
  if (c.sampled)
    s << ", \\\n     '' using " << x << ":" << col(c.sampled) << " with steps lw 1.5 lc rgb '#8c564b' title 'sampled tasks'";
  if (c.success)
    s << ", \\\n     '' using " << x << ":" << col(c.success) << " axes x1y2 with " << style
      << " lw 1.5 lc rgb '#17becf' title 'success rate (right)'";
  // The split-half rank correlation (learn/selection_signal.hpp): per generation, and its trend.
  if (c.signal)
    s << ", \\\n     '' using " << x << ":" << col(c.signal)
      << " axes x1y2 with points pointtype 7 pointsize 0.3 lc rgb '#bcbd22' title 'signal (right)'"
      << ", \\\n     '' using " << x << ":" << col(c.signal)
      << " axes x1y2 smooth bezier lw 2 lc rgb '#7f7f00' title 'signal, trend'";
  s << "\nunset multiplot\n";
  return s.str();
}

}  // namespace detail

// Never throws; the result says whether the script was written and the PNG rendered, and
// why not (no generations.csv, a missing column, no rows yet, no gnuplot).
inline PlotResult renderLearningCurve(const std::string& outDir) {
  PlotResult r;
  const RunFolder folder{outDir};
  const std::string csv = folder.generations();
  detail::CsvShape g;
  if (!detail::readCsvShape(csv, g)) {
    r.message = "cannot read " + csv;
    return r;
  }
  detail::CurveColumns c;
  c.gen = g.column("generation"), c.best = g.column("best_return"), c.mean = g.column("mean_return");
  c.median = g.column("median_return"), c.sigma = g.column("sigma"), c.active = g.column("active_tasks");
  c.sampled = g.column("sampled_tasks"), c.success = g.column("success_rate");
  c.signal = g.column("signal");
  c.rows = g.rows;
  for (const auto& [name, k] : {std::pair<const char*, int>{"generation", c.gen}, {"best_return", c.best},
                                {"mean_return", c.mean}, {"median_return", c.median}, {"sigma", c.sigma},
                                {"active_tasks", c.active}}) {
    if (k == 0) {
      r.message = csv + " has no column '" + name + "'";
      return r;
    }
  }
  // The validation log (optional): generation and validation_return, found by name.
  detail::CsvShape v;
  if (detail::readCsvShape(folder.validation(), v) && v.rows > 0 && v.column("generation") &&
      v.column("validation_return")) {
    c.valGen = v.column("generation");
    c.valRet = v.column("validation_return");
  }
  if (c.rows == 0) {
    r.message = csv + " has no generations yet";
    return r;
  }
  GnuplotFigure fig{folder.learningCurve(), detail::learningCurveScript(c)};
  fig.width = 1100;
  fig.height = 800;
  return renderGnuplot(fig);
}

}  // namespace romrl::learn
