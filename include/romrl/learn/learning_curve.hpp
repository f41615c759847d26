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

// Never throws; the result says whether the script was written and the PNG rendered, and
// why not (no generations.csv, a missing column, no rows yet, no gnuplot).
inline PlotResult renderLearningCurve(const std::string& outDir) {
  PlotResult r;
  const std::string csv = outDir + "/generations.csv";
  std::ifstream in(csv);
  std::string line;
  if (!in || !std::getline(in, line)) {
    r.message = "cannot read " + csv;
    return r;
  }
  const std::vector<std::string> header = detail::splitCsvLine(line);
  auto column = [&](const std::string& name) -> int {  // gnuplot's 1-based column, 0 = absent
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i) + 1;
    return 0;
  };
  const int gen = column("generation"), best = column("best_return"), mean = column("mean_return"),
            median = column("median_return"), sigma = column("sigma"), active = column("active_tasks"),
            sampled = column("sampled_tasks"), success = column("success_rate");
  for (const auto& [name, c] : {std::pair<const char*, int>{"generation", gen}, {"best_return", best},
                                {"mean_return", mean}, {"median_return", median}, {"sigma", sigma},
                                {"active_tasks", active}}) {
    if (c == 0) {
      r.message = csv + " has no column '" + name + "'";
      return r;
    }
  }
  int rows = 0;
  while (std::getline(in, line))
    if (line.find_first_not_of(" \t\r") != std::string::npos) ++rows;

  // The validation log (optional): generation and validation_return, found by name.
  int valGen = 0, valRet = 0, valRows = 0;
  {
    std::ifstream v(outDir + "/validation.csv");
    std::string vl;
    if (v && std::getline(v, vl)) {
      const std::vector<std::string> vh = detail::splitCsvLine(vl);
      for (std::size_t i = 0; i < vh.size(); ++i) {
        if (vh[i] == "generation") valGen = static_cast<int>(i) + 1;
        if (vh[i] == "validation_return") valRet = static_cast<int>(i) + 1;
      }
      while (std::getline(v, vl))
        if (vl.find_first_not_of(" \t\r") != std::string::npos) ++valRows;
    }
  }
  const bool withValidation = valGen && valRet && valRows > 0;

  const std::string x = std::to_string(gen);
  auto col = [](int c) { return std::to_string(c); };
  // Points as well as lines while a run is short, so its first generations are visible.
  const std::string style = rows < 40 ? "linespoints pointsize 0.6" : "lines";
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
    << "plot 'generations.csv' using " << x << ":" << col(best) << " with " << style
    << " lw 2 lc rgb '#1f77b4' title 'best', \\\n"
    << "     '' using " << x << ":" << col(mean) << " with " << style << " lw 1.5 lc rgb '#2ca02c' title 'mean', \\\n"
    << "     '' using " << x << ":" << col(median) << " with " << style
    << " lw 1.5 dt 2 lc rgb '#9467bd' title 'median', \\\n"
    << "     '' using " << x << ":" << col(sigma) << " axes x1y2 with " << style
    << " lw 1.5 lc rgb '#d62728' title 'sigma (right)'";
  if (withValidation)
    s << ", \\\n     'validation.csv' using " << col(valGen) << ":" << col(valRet)
      << " with linespoints pointtype 7 pointsize 0.8 lw 2.5 lc rgb '#000000' title 'validation (mean θ)'";
  s << "\n"
    << "# bottom: the curriculum (tasks) and the success rate\n"
    << "set tmargin at screen 0.47\n"
    << "set bmargin at screen 0.08\n"
    << "set key at screen 0.995, screen 0.47 right top box\n"
    << "unset logscale y2\n"
    << "set format y2 '%g'\n"
    << "set ylabel 'tasks'\n"
    << "set y2label 'success rate'\n"
    << "set y2range [0:1.05]\n"
    << "set yrange [0:*]\n"
    << "set xlabel 'generation'\n"
    << "plot 'generations.csv' using " << x << ":" << col(active) << " with steps lw 2 lc rgb '#ff7f0e' title 'active tasks'";
  if (sampled) s << ", \\\n     '' using " << x << ":" << col(sampled) << " with steps lw 1.5 lc rgb '#8c564b' title 'sampled tasks'";
  if (success)
    s << ", \\\n     '' using " << x << ":" << col(success) << " axes x1y2 with " << style
      << " lw 1.5 lc rgb '#17becf' title 'success rate (right)'";
  s << "\nunset multiplot\n";

  if (rows == 0) {
    r.message = csv + " has no generations yet";
    return r;
  }
  GnuplotFigure fig{outDir + "/learning_curve", s.str()};
  fig.width = 1100;
  fig.height = 800;
  return renderGnuplot(fig);
}

}  // namespace romrl::learn
