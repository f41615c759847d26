// renderLearningCurve on a small hand-written generations.csv.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "romrl/learn/learning_curve.hpp"

namespace fs = std::filesystem;

namespace {

fs::path freshDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("romrl_learning_curve_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

TEST_CASE("renderLearningCurve: script (and PNG with gnuplot) from generations.csv", "[learn][figure]") {
  const fs::path dir = freshDir("ok");
  {
    std::ofstream csv(dir / "generations.csv");
    csv << "generation,best_return,mean_return,median_return,sigma,active_tasks,sampled_tasks,success_rate,rollouts,"
           "seconds\n";
    // 61 generations: returns rise, σ shrinks, the curriculum grows at 30 and 60.
    for (int g = 1; g <= 61; ++g) {
      const int active = g < 30 ? 8 : g < 60 ? 11 : 16;
      csv << g << ',' << 150.0 + g << ',' << 120.0 + 0.9 * g << ',' << 125.0 + 0.8 * g << ',' << 1e-3 * std::pow(0.97, g)
          << ',' << active << ',' << 3 << ',' << std::min(1.0, 0.3 + 0.01 * g) << ',' << 51 << ',' << 0.5 * g << '\n';
    }
  }
  const romrl::PlotResult r = romrl::learn::renderLearningCurve(dir.string());
  REQUIRE(r.scriptWritten);
  CHECK(r.scriptPath == (dir / "learning_curve.gp").string());
  const std::string script = slurp(r.scriptPath);
  CHECK(script.find("'generations.csv' using 1:2") != std::string::npos);  // best return
  CHECK(script.find("using 1:5 axes x1y2") != std::string::npos);          // σ on the right axis
  CHECK(script.find("set logscale y2") != std::string::npos);
  CHECK(script.find("using 1:6 with steps") != std::string::npos);         // active tasks
  CHECK(script.find("using 1:8 axes x1y2") != std::string::npos);          // success rate
  if (romrl::gnuplotAvailable()) {
    INFO(r.message);
    REQUIRE(r.rendered);
    const std::string png = slurp(r.pngPath);
    REQUIRE(png.size() > 1000u);
    CHECK(png.compare(0, 8, std::string("\x89PNG\r\n\x1a\n", 8)) == 0);
  } else {
    CHECK_FALSE(r.rendered);
    CHECK(r.message.find("gnuplot") != std::string::npos);
  }
}

TEST_CASE("renderLearningCurve: columns found by name, bad inputs explained", "[learn][figure]") {
  const fs::path dir = freshDir("bad");
  // No file.
  romrl::PlotResult r = romrl::learn::renderLearningCurve(dir.string());
  CHECK_FALSE(r.scriptWritten);
  CHECK(r.message.find("cannot read") != std::string::npos);

  // A missing column.
  {
    std::ofstream csv(dir / "generations.csv");
    csv << "generation,best_return,mean_return,sigma,active_tasks\n1,2,3,0.001,8\n";
  }
  r = romrl::learn::renderLearningCurve(dir.string());
  CHECK_FALSE(r.scriptWritten);
  CHECK(r.message.find("median_return") != std::string::npos);

  // Header only: nothing to draw yet.
  {
    std::ofstream csv(dir / "generations.csv");
    csv << "generation,best_return,mean_return,median_return,sigma,active_tasks\n";
  }
  r = romrl::learn::renderLearningCurve(dir.string());
  CHECK_FALSE(r.rendered);
  CHECK(r.message.find("no generations") != std::string::npos);

  // Reordered columns, optional ones absent.
  {
    std::ofstream csv(dir / "generations.csv");
    csv << "sigma,generation,active_tasks,median_return,mean_return,best_return\n0.001,1,8,1,1,2\n0.0009,2,8,1.5,1.2,2.5\n";
  }
  r = romrl::learn::renderLearningCurve(dir.string());
  REQUIRE(r.scriptWritten);
  const std::string script = slurp(r.scriptPath);
  CHECK(script.find("using 2:6 with") != std::string::npos);
  CHECK(script.find("using 2:1 axes x1y2") != std::string::npos);
  CHECK(script.find("success rate (right)") == std::string::npos);
  if (romrl::gnuplotAvailable()) CHECK(r.rendered);
}
