#pragma once
// Landscapes of one model and comparisons of two (A against B, e.g. learned against LIP),
// per plane: the cost-ratio map H_A/H_B on the cells both can do, the cells A gains and
// loses, the viable-region sizes and their change, as CSV, Markdown and heat maps.
//
// Heat maps follow the paper's scheme: cells viable for both are coloured by the ratio
// from blue (20 % cheaper or better) to red (no improvement), cells where A costs more in
// dark red; green = viable for A only (gained), orange = for B only (lost), grey = neither.
// Each figure is STEM.csv + STEM.gp + STEM.png through renderGnuplot.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "romrl/core/gnuplot.hpp"
#include "romrl/eval/cells_csv.hpp"

namespace romrl::eval {

enum class CellKind { Both, Gained, Lost, Neither };

constexpr const char* toString(CellKind k) noexcept {
  switch (k) {
    case CellKind::Both: return "both";
    case CellKind::Gained: return "gained";
    case CellKind::Lost: return "lost";
    case CellKind::Neither: return "neither";
  }
  return "?";
}

struct CellPair {
  CellTask task;
  bool viableA = false, viableB = false;
  double costA = NAN, costB = NAN;
  double ratio = NAN;  // H_A / H_B when both are viable
  CellKind kind = CellKind::Neither;
};

struct PlaneComparison {
  Plane plane = Plane::StrideTurning;
  std::vector<CellPair> cells;  // the cells present in both landscapes, in A's order
  int viableA = 0, viableB = 0, both = 0, gained = 0, lost = 0, neither = 0;
  int onlyInA = 0, onlyInB = 0;  // cells evaluated for one model only (left out)
  double regionChangePct = NAN;  // 100 (viableA − viableB) / viableB
  double meanRatio = NAN, minRatio = NAN, maxRatio = NAN;  // over the cells both can do
  CellTask minRatioTask{};
};

// The task part of a cell's key (plane and task, 6 significant digits).
inline std::string taskKey(const CellTask& t) {
  return std::string(toString(t.plane)) + '|' + fmt6(t.stride) + '|' + fmt6(t.turning) + '|' + fmt6(t.incline);
}

inline PlaneComparison comparePlane(Plane plane, const std::vector<CellResult>& a, const std::vector<CellResult>& b) {
  PlaneComparison pc;
  pc.plane = plane;
  std::map<std::string, const CellResult*> bk;
  for (const CellResult& c : b)
    if (c.task.plane == plane) bk[taskKey(c.task)] = &c;
  std::set<std::string> matched;
  double sum = 0.0;
  for (const CellResult& ca : a) {
    if (ca.task.plane != plane) continue;
    const auto it = bk.find(taskKey(ca.task));
    if (it == bk.end()) {
      ++pc.onlyInA;
      continue;
    }
    matched.insert(it->first);
    const CellResult& cb = *it->second;
    CellPair p;
    p.task = ca.task;
    p.viableA = ca.viable;
    p.viableB = cb.viable;
    p.costA = ca.cost;
    p.costB = cb.cost;
    pc.viableA += p.viableA;
    pc.viableB += p.viableB;
    if (p.viableA && p.viableB) {
      p.kind = CellKind::Both;
      p.ratio = p.costA / p.costB;
      ++pc.both;
      sum += p.ratio;
      if (!(p.ratio >= pc.minRatio)) {
        pc.minRatio = p.ratio;
        pc.minRatioTask = p.task;
      }
      if (!(p.ratio <= pc.maxRatio)) pc.maxRatio = p.ratio;
    } else if (p.viableA) {
      p.kind = CellKind::Gained;
      ++pc.gained;
    } else if (p.viableB) {
      p.kind = CellKind::Lost;
      ++pc.lost;
    } else {
      ++pc.neither;
    }
    pc.cells.push_back(p);
  }
  for (const auto& [k, c] : bk)
    if (!matched.count(k)) ++pc.onlyInB;
  if (pc.both > 0) pc.meanRatio = sum / pc.both;
  if (pc.viableB > 0) pc.regionChangePct = 100.0 * (pc.viableA - pc.viableB) / pc.viableB;
  return pc;
}

// The planes present in either landscape, stride-turning first.
inline std::vector<PlaneComparison> compareLandscapes(const std::vector<CellResult>& a, const std::vector<CellResult>& b) {
  std::vector<PlaneComparison> out;
  for (Plane p : {Plane::StrideTurning, Plane::StrideIncline}) {
    const auto has = [p](const std::vector<CellResult>& v) {
      return std::any_of(v.begin(), v.end(), [p](const CellResult& c) { return c.task.plane == p; });
    };
    if (has(a) || has(b)) out.push_back(comparePlane(p, a, b));
  }
  return out;
}

// The cells of one θ (by hash) and plane set from a cells file; empty hash = all.
inline std::vector<CellResult> cellsOf(const std::vector<CellResult>& all, const std::string& hash) {
  std::vector<CellResult> out;
  for (const CellResult& c : all)
    if (hash.empty() || c.thetaHash == hash) out.push_back(c);
  return out;
}

namespace detail {

inline double planeY(const CellTask& t, Plane p) { return p == Plane::StrideTurning ? t.turning : t.incline; }
inline const char* planeYLabel(Plane p) {
  return p == Plane::StrideTurning ? "turning rate (rad/s)" : "ground incline (rad, + = downhill)";
}

// Half the smallest spacing of a set of grid values (a cell's half width).
inline double halfSpacing(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end(), [](double x, double y) { return std::abs(x - y) < 1e-9; }), v.end());
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < v.size(); ++i) d = std::min(d, v[i] - v[i - 1]);
  return std::isfinite(d) ? d / 2 : 0.05;
}

struct Frame {
  double dx = 0.05, dy = 0.05, x0 = 0, x1 = 1, y0 = 0, y1 = 1;
};

template <class Cells>
Frame frameOf(const Cells& cells, Plane plane) {
  std::vector<double> xs, ys;
  for (const auto& c : cells) {
    xs.push_back(c.task.stride);
    ys.push_back(planeY(c.task, plane));
  }
  Frame f;
  f.dx = halfSpacing(xs);
  f.dy = halfSpacing(ys);
  if (!xs.empty()) {
    f.x0 = *std::min_element(xs.begin(), xs.end()) - f.dx;
    f.x1 = *std::max_element(xs.begin(), xs.end()) + f.dx;
    f.y0 = *std::min_element(ys.begin(), ys.end()) - f.dy;
    f.y1 = *std::max_element(ys.begin(), ys.end()) + f.dy;
  }
  return f;
}

inline std::string num(double v, const char* f = "%.6g") {
  if (std::isnan(v)) return "nan";
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

inline std::string frameScript(const Frame& f, Plane plane, const std::string& title) {
  std::ostringstream s;
  s << "set datafile separator ','\n"
    << "set title \"" << title << "\" noenhanced\n"
    << "set xlabel 'stride length (m)'\nset ylabel '" << planeYLabel(plane) << "'\n"
    << "set xrange [" << f.x0 << ":" << f.x1 << "]\nset yrange [" << f.y0 << ":" << f.y1 << "]\n"
    << "set style fill solid 1.0 noborder\nset key outside bottom center horizontal\nset tics out\n";
  return s.str();
}

}  // namespace detail

// STEM.csv (one row per cell) + the ratio heat map STEM.png.
inline PlotResult plotComparison(const PlaneComparison& pc, const std::string& stem, const std::string& nameA = "A",
                                 const std::string& nameB = "B") {
  namespace fs = std::filesystem;
  const std::string csv = stem + ".csv";
  {
    std::ofstream out(csv);
    out << "x,y,dx,dy,kind_code,ratio,cost_a,cost_b,stride,turning,incline,kind\n";
    const detail::Frame f = detail::frameOf(pc.cells, pc.plane);
    for (const CellPair& p : pc.cells)
      out << p.task.stride << ',' << detail::planeY(p.task, pc.plane) << ',' << f.dx << ',' << f.dy << ','
          << static_cast<int>(p.kind) << ',' << detail::num(p.ratio) << ',' << detail::num(p.costA) << ','
          << detail::num(p.costB) << ',' << p.task.stride << ',' << p.task.turning << ',' << p.task.incline << ','
          << toString(p.kind) << '\n';
  }
  const detail::Frame f = detail::frameOf(pc.cells, pc.plane);
  const double lo = std::isfinite(pc.minRatio) ? std::min(0.8, std::floor(pc.minRatio * 20.0) / 20.0) : 0.8;
  const std::string file = "'" + fs::path(csv).filename().string() + "'";
  GnuplotFigure fig;
  fig.stem = stem;
  fig.width = 900;
  fig.height = 650;
  std::ostringstream s;
  s << detail::frameScript(f, pc.plane,
                           "cost ratio " + nameA + " / " + nameB + ", " + toString(pc.plane) + " (region " +
                               detail::num(pc.regionChangePct, "%+.1f") + " %)")
    << "set palette defined (0 'blue', 1 'red')\nset cbrange [" << lo << ":1]\nset cblabel 'H_A / H_B'\n"
    << "plot " << file << " using 1:($5==0 && $6<=1 ? $2 : NaN):3:4:6 with boxxyerror lc palette notitle, \\\n"
    << "  " << file << " using 1:($5==0 && $6>1 ? $2 : NaN):3:4 with boxxyerror lc rgb '#7f0000' title 'A costs more', \\\n"
    << "  " << file << " using 1:($5==1 ? $2 : NaN):3:4 with boxxyerror lc rgb '#2ca02c' title 'gained by A', \\\n"
    << "  " << file << " using 1:($5==2 ? $2 : NaN):3:4 with boxxyerror lc rgb '#ff8c00' title 'lost by A', \\\n"
    << "  " << file << " using 1:($5==3 ? $2 : NaN):3:4 with boxxyerror lc rgb '#b0b0b0' title 'neither'\n";
  fig.script = s.str();
  return renderGnuplot(fig);
}

// The single-model landscape of one plane: cost of the viable cells, the others by why.
inline PlotResult plotLandscape(const std::vector<CellResult>& all, Plane plane, const std::string& stem,
                                const std::string& name = "theta") {
  namespace fs = std::filesystem;
  std::vector<CellResult> cells;
  for (const CellResult& c : all)
    if (c.task.plane == plane) cells.push_back(c);
  const detail::Frame f = detail::frameOf(cells, plane);
  const std::string csv = stem + ".csv";
  int viable = 0;
  {
    std::ofstream out(csv);
    out << "x,y,dx,dy,kind_code,cost,stride,turning,incline,kind\n";
    for (const CellResult& c : cells) {
      // 0 viable, 1 walked but not viable (not periodic or off task), 2 fell or diverged
      const int k = c.viable ? 0 : c.outcome == Outcome::Running ? 1 : 2;
      viable += k == 0;
      out << c.task.stride << ',' << detail::planeY(c.task, plane) << ',' << f.dx << ',' << f.dy << ',' << k << ','
          << detail::num(c.cost) << ',' << c.task.stride << ',' << c.task.turning << ',' << c.task.incline << ','
          << (k == 0 ? "viable" : k == 1 ? "walked-not-viable" : "fell") << '\n';
    }
  }
  const std::string file = "'" + fs::path(csv).filename().string() + "'";
  GnuplotFigure fig;
  fig.stem = stem;
  fig.width = 900;
  fig.height = 650;
  std::ostringstream s;
  s << detail::frameScript(f, plane, "cost H (N^2m^2/s), " + name + ", " + toString(plane) + ": " +
                                         std::to_string(viable) + " of " + std::to_string(cells.size()) + " cells viable")
    << "set palette defined (0 '#440154', 0.5 '#21918c', 1 '#fde725')\nset cblabel 'H (N^2m^2 per s)'\n"
    << "plot " << file << " using 1:($5==0 ? $2 : NaN):3:4:6 with boxxyerror lc palette notitle, \\\n"
    << "  " << file << " using 1:($5==1 ? $2 : NaN):3:4 with boxxyerror lc rgb '#c8c8c8' title 'walked, not viable', \\\n"
    << "  " << file << " using 1:($5==2 ? $2 : NaN):3:4 with boxxyerror lc rgb '#505050' title 'fell or diverged'\n";
  fig.script = s.str();
  return renderGnuplot(fig);
}

// One row per plane: the numbers of the Markdown table.
inline bool writeComparisonSummaryCsv(const std::string& path, const std::vector<PlaneComparison>& v) {
  std::ofstream out(path);
  if (!out) return false;
  out << "plane,cells,viable_a,viable_b,both,gained,lost,neither,region_change_pct,mean_ratio,min_ratio,min_ratio_stride,"
         "min_ratio_turning,min_ratio_incline,max_ratio\n";
  for (const PlaneComparison& p : v)
    out << toString(p.plane) << ',' << p.cells.size() << ',' << p.viableA << ',' << p.viableB << ',' << p.both << ','
        << p.gained << ',' << p.lost << ',' << p.neither << ',' << detail::num(p.regionChangePct) << ','
        << detail::num(p.meanRatio) << ',' << detail::num(p.minRatio) << ',' << p.minRatioTask.stride << ','
        << p.minRatioTask.turning << ',' << p.minRatioTask.incline << ',' << detail::num(p.maxRatio) << '\n';
  return static_cast<bool>(out);
}

// Largest viable stride per incline (the paper: at −0.2 rad 0.20 → 0.37 m); NaN = none.
inline std::map<std::string, double> maxViableStrideByIncline(const std::vector<CellResult>& cells) {
  std::map<std::string, double> m;
  for (const CellResult& c : cells) {
    if (c.task.plane != Plane::StrideIncline) continue;
    double& v = m.try_emplace(fmt6(c.task.incline), NAN).first->second;
    if (c.viable && !(v >= c.task.stride)) v = c.task.stride;
  }
  return m;
}

// Markdown: one landscape's numbers per plane.
inline std::string landscapeMarkdown(const std::vector<CellResult>& cells, const std::string& name) {
  std::ostringstream s;
  s << "### " << name << "\n\n| plane | cells | walked | periodic | viable | mean H | min H |"
    << " not periodic: stride / side step / pelvis height / yaw / too few steps |\n|---|---|---|---|---|---|---|---|\n";
  for (Plane p : {Plane::StrideTurning, Plane::StrideIncline}) {
    int n = 0, walked = 0, periodic = 0, viable = 0, why[6] = {0, 0, 0, 0, 0, 0};
    double sum = 0.0, mn = NAN;
    for (const CellResult& c : cells) {
      if (c.task.plane != p) continue;
      ++n;
      walked += c.outcome == Outcome::Running;
      periodic += c.periodic();
      if (c.outcome == Outcome::Running) ++why[static_cast<int>(c.check)];
      if (c.viable) {
        ++viable;
        sum += c.cost;
        if (!(c.cost >= mn)) mn = c.cost;
      }
    }
    if (n == 0) continue;
    s << "| " << toString(p) << " | " << n << " | " << walked << " | " << periodic << " | " << viable << " | "
      << detail::num(viable ? sum / viable : NAN, "%.0f") << " | " << detail::num(mn, "%.0f") << " | "
      << why[static_cast<int>(GaitCheck::Stride)] << " / " << why[static_cast<int>(GaitCheck::SideStep)] << " / "
      << why[static_cast<int>(GaitCheck::PelvisHeight)] << " / " << why[static_cast<int>(GaitCheck::Yaw)] << " / "
      << why[static_cast<int>(GaitCheck::TooFewSteps)] << " |\n";
  }
  return s.str();
}

// Markdown: the comparison table, and the largest viable stride per incline.
inline std::string comparisonMarkdown(const std::vector<PlaneComparison>& v, const std::vector<CellResult>& a,
                                      const std::vector<CellResult>& b, const std::string& nameA, const std::string& nameB) {
  std::ostringstream s;
  s << "### " << nameA << " (A) against " << nameB << " (B)\n\n"
    << "| plane | cells | viable A | viable B | region change | both | gained by A | lost by A | mean H_A/H_B | "
       "min H_A/H_B (at stride, turning, incline) | max H_A/H_B |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const PlaneComparison& p : v) {
    s << "| " << toString(p.plane) << " | " << p.cells.size() << " | " << p.viableA << " | " << p.viableB << " | "
      << detail::num(p.regionChangePct, "%+.1f") << " % | " << p.both << " | " << p.gained << " | " << p.lost << " | "
      << detail::num(p.meanRatio, "%.3f") << " | " << detail::num(p.minRatio, "%.3f");
    if (std::isfinite(p.minRatio))
      s << " (" << fmt6(p.minRatioTask.stride) << " m, " << fmt6(p.minRatioTask.turning) << " rad/s, "
        << fmt6(p.minRatioTask.incline) << " rad)";
    s << " | " << detail::num(p.maxRatio, "%.3f") << " |\n";
    if (p.onlyInA || p.onlyInB)
      s << "\n(" << p.onlyInA << " cells evaluated for A only, " << p.onlyInB << " for B only: left out)\n\n";
  }
  const auto ma = maxViableStrideByIncline(a), mb = maxViableStrideByIncline(b);
  if (!ma.empty()) {
    s << "\nLargest viable stride per incline (m; - = none):\n\n| incline (rad) | A | B |\n|---|---|---|\n";
    std::vector<std::pair<double, std::string>> keys;
    for (const auto& [k, x] : ma) keys.emplace_back(std::strtod(k.c_str(), nullptr), k);
    std::sort(keys.begin(), keys.end());
    for (const auto& [d, k] : keys) {
      const double xb = mb.count(k) ? mb.at(k) : NAN;
      s << "| " << k << " | " << (std::isnan(ma.at(k)) ? "-" : fmt6(ma.at(k))) << " | " << (std::isnan(xb) ? "-" : fmt6(xb))
        << " |\n";
    }
  }
  return s.str();
}

}  // namespace romrl::eval
