// TaskGrid ids and neighbours, Curriculum growth, N_γ, sampling and checkpoints.
#include <catch2/catch.hpp>

#include <cmath>
#include <set>
#include <vector>

#include "romrl/learn/curriculum.hpp"
#include "romrl/optim/checkpoint.hpp"

using namespace romrl;
using namespace romrl::learn;

namespace {

std::vector<int> ids(std::initializer_list<int> v) { return std::vector<int>(v); }

TaskGrid uniqueGrid() {
  TaskGridAxes a;
  a.sharedTasksTwice = false;
  return TaskGrid(a);
}

std::vector<char> save(Curriculum& c) {
  optim::checkpoint::Writer w;
  c.serialize(w);
  return w.bytes();
}

void load(Curriculum& c, const std::vector<char>& bytes) {
  optim::checkpoint::Reader r(bytes.data(), bytes.size(), "test");
  c.serialize(r);
}

}  // namespace

TEST_CASE("TaskGrid: the paper's grid has 176 ids, 72 + 104, in the documented order", "[learn][grid]") {
  const TaskGrid g;
  REQUIRE(g.strideCount() == 8);
  REQUIRE(g.inclineCount() == 13);
  REQUIRE(g.turningCount() == 9);
  REQUIRE(g.size() == 176);
  REQUIRE(g.zeroTurningIndex() == 4);
  REQUIRE(g.zeroInclineIndex() == 6);

  int turningPlane = 0, inclinePlane = 0;
  for (int id = 0; id < g.size(); ++id) {
    const GridTask& t = g.at(id);
    if (t.plane == TaskPlane::StrideTurning) {
      ++turningPlane;
      CHECK(id < 72);
      CHECK(t.incline == 0.0);
    } else {
      ++inclinePlane;
      CHECK(id >= 72);
      CHECK(t.turning == 0.0);
    }
  }
  CHECK(turningPlane == 72);
  CHECK(inclinePlane == 104);

  // Corners and the straight flat rows.
  CHECK(g.at(0).stride == Approx(-0.1));
  CHECK(g.at(0).turning == Approx(-1.8));
  CHECK(g.at(71).stride == Approx(0.6));
  CHECK(g.at(71).turning == Approx(1.8));
  CHECK(g.at(72).plane == TaskPlane::StrideIncline);
  CHECK(g.at(72).incline == Approx(-0.6));
  CHECK(g.at(175).incline == Approx(0.6));
  CHECK(g.at(175).stride == Approx(0.6));
  for (int s = 0; s < 8; ++s) {
    CHECK(g.at(32 + s).straightFlat);
    CHECK(g.at(120 + s).straightFlat);
    CHECK(g.twin(32 + s) == 120 + s);
    CHECK(g.twin(120 + s) == 32 + s);
  }
  CHECK(g.twin(0) == -1);
  CHECK(g.at(35).stride == Approx(0.2));
  CHECK(g.at(44).turning == Approx(0.45));
  CHECK(g.at(136).incline == Approx(0.2));  // 72 + 8·8: incline index 8

  // Every id is found again from its indices.
  for (int id = 0; id < g.size(); ++id) {
    const GridTask& t = g.at(id);
    CHECK(g.find(t.plane, t.strideIndex, t.inclineIndex, t.turningIndex) == id);
  }
  CHECK(g.find(TaskPlane::StrideTurning, 0, 5, 4) == -1);  // incline ≠ 0 is not in this plane
  CHECK(g.find(TaskPlane::StrideIncline, 0, 6, 3) == -1);  // turning ≠ 0 is not in this plane
  CHECK(g.find(TaskPlane::StrideTurning, 8, 6, 4) == -1);

  const WalkingTask p = g.task(136 + 3);
  CHECK(p.strideLength == Approx(0.2));
  CHECK(p.groundIncline == Approx(0.2));
  CHECK(p.turningRate == 0.0);
  CHECK(p.comHeight == WalkingTask{}.comHeight);
  CHECK(p.yawOffset == 0.0);
  CHECK_THROWS_AS(g.at(176), std::out_of_range);
  CHECK_THROWS_AS(g.at(-1), std::out_of_range);
}

TEST_CASE("TaskGrid: without duplicates the grid has 168 unique tasks", "[learn][grid]") {
  const TaskGrid g = uniqueGrid();
  REQUIRE(g.size() == 8 * 9 + 8 * 13 - 8);
  std::set<std::tuple<double, double, double>> seen;
  for (int id = 0; id < g.size(); ++id) {
    const GridTask& t = g.at(id);
    seen.insert({t.stride, t.incline, t.turning});
    CHECK((t.incline == 0.0 || t.turning == 0.0));
  }
  CHECK(seen.size() == 168u);
  // The incline-0 row is left out of the second plane: incline index 7 starts at 72 + 6·8.
  CHECK(g.at(119).incline == Approx(-0.1));
  CHECK(g.at(120).incline == Approx(0.1));
  CHECK(g.find(TaskPlane::StrideIncline, 2, 6, 4) == 34);
  CHECK(g.twin(34) == -1);
}

TEST_CASE("TaskGrid: neighbours at the edges and in both planes", "[learn][grid]") {
  const TaskGrid g;
  CHECK(g.neighbours(0) == ids({1, 8}));          // stride −0.1, turning −1.8: a corner
  CHECK(g.neighbours(71) == ids({63, 70}));       // stride 0.6, turning 1.8
  CHECK(g.neighbours(35) == ids({27, 34, 36, 43}));  // stride 0.2 straight: turning ±0.45
  CHECK(g.neighbours(72) == ids({73, 80}));       // stride −0.1, incline −0.6
  CHECK(g.neighbours(175) == ids({167, 174}));
  // The two copies of a straight flat task keep to their own plane.
  CHECK(g.neighbours(32) == ids({24, 33, 40}));
  CHECK(g.neighbours(120) == ids({112, 121, 128}));
  CHECK(g.neighbours(127) == ids({119, 126, 135}));

  const TaskGrid u = uniqueGrid();
  // One straight flat task: turning and incline neighbours.
  CHECK(u.neighbours(32) == ids({24, 33, 40, 112, 120}));
  CHECK(u.neighbours(112) == ids({32, 104, 113}));  // incline −0.1 → back to the shared row
  CHECK(u.neighbours(120) == ids({32, 121, 128}));  // incline +0.1
}

TEST_CASE("TaskGrid: configurable axes, checked", "[learn][grid]") {
  TaskGridAxes a;
  a.stride = {0.0, 0.2};
  a.incline = {-0.1, 0.0, 0.1};
  a.turning = {0.0, 0.5};
  const TaskGrid g(a);
  CHECK(g.size() == 2 * 2 + 2 * 3);
  CHECK(g.neighbours(0) == ids({1, 2, }));  // stride 0 turning 0 in plane 1: stride +1, turning +1
  // An axis without 0: the other plane lies off it (index −1, value 0), no task is straight
  // flat; without duplicates the planes must meet, so it is refused.
  a.turning = {-0.5, 0.5};
  const TaskGrid off(a);
  CHECK(off.size() == 2 * 2 + 2 * 3);
  CHECK(off.zeroTurningIndex() == -1);
  for (int id = 4; id < off.size(); ++id) {
    CHECK(off.at(id).turningIndex == -1);
    CHECK(off.at(id).turning == 0.0);
    CHECK_FALSE(off.at(id).straightFlat);
    CHECK(off.find(TaskPlane::StrideIncline, off.at(id).strideIndex, off.at(id).inclineIndex, -1) == id);
    CHECK(off.twin(id) == -1);
  }
  a.sharedTasksTwice = false;
  CHECK_THROWS_AS(TaskGrid(a), std::invalid_argument);
  a.sharedTasksTwice = true;
  a.turning = {0.5, 0.0};
  CHECK_THROWS_AS(TaskGrid(a), std::invalid_argument);
  a.turning = {};
  CHECK_THROWS_AS(TaskGrid(a), std::invalid_argument);
}

TEST_CASE("TaskGrid: axis values are exact", "[learn][grid]") {
  // The double nearest to each decimal value, not lo + k·step.
  CHECK(exactAxis(-0.1, 0.6, 8) == std::vector<double>{-0.1, 0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6});
  CHECK(exactAxis(-1.8, 1.8, 9) == std::vector<double>{-1.8, -1.35, -0.9, -0.45, 0.0, 0.45, 0.9, 1.35, 1.8});
  const std::vector<double> incline = exactAxis(-0.6, 0.6, 13);
  for (int k = 0; k < 13; ++k) CHECK(incline[static_cast<std::size_t>(k)] == (k - 6) / 10.0);
  CHECK(-0.1 + 3 * 0.1 != 0.2);  // what the former lo + k·step gave
  CHECK_FALSE(std::signbit(incline[6]));  // +0
  // The evaluation grid: symmetric to the bit, 0 where the count is odd, none where even.
  const TaskGridAxes e = TaskGridAxes::paperEvaluation();
  REQUIRE(e.stride.size() == 25u);
  REQUIRE(e.incline.size() == 35u);
  REQUIRE(e.turning.size() == 30u);
  CHECK(e.stride.front() == -0.2);
  CHECK(e.stride[8] == 0.1);  // −0.2 + 8 · 0.0375
  CHECK(e.stride.back() == 0.7);
  for (std::size_t i = 0; i < 35; ++i) CHECK(e.incline[i] == -e.incline[34 - i]);
  for (std::size_t i = 0; i < 30; ++i) CHECK(e.turning[i] == -e.turning[29 - i]);
  CHECK(e.incline[17] == 0.0);
  const TaskGrid eg(e);
  CHECK(eg.size() == 25 * 30 + 25 * 35);
  CHECK(eg.zeroTurningIndex() == -1);
  CHECK(eg.zeroInclineIndex() == 17);
  // The evaluation's order: stride outermost.
  const std::vector<int> st = eg.planeStrideMajor(TaskPlane::StrideTurning);
  REQUIRE(st.size() == 750u);
  CHECK(eg.at(st[1]).stride == -0.2);
  CHECK(eg.at(st[1]).turning == e.turning[1]);
  CHECK(eg.at(st[30]).stride == e.stride[1]);
  const std::vector<int> si = eg.planeStrideMajor(TaskPlane::StrideIncline);
  REQUIRE(si.size() == 875u);
  CHECK(eg.at(si[36]).incline == e.incline[1]);
  CHECK(eg.at(si[36]).stride == e.stride[1]);
  // The three coordinates on a walking task, the rest kept.
  WalkingTask base;
  base.comHeight = 0.7;
  base.yawOffset = 0.35;
  const WalkingTask p = TaskGrid{}.task(35, base);
  CHECK(p.strideLength == 0.2);
  CHECK(p.comHeight == 0.7);
  CHECK(p.yawOffset == 0.35);
  // Out of range: refused.
  CHECK_THROWS_AS(exactAxis(0.0, 1.0, 0), std::invalid_argument);
  CHECK_THROWS_AS(exactAxis(0.0, NAN, 3), std::invalid_argument);
  CHECK_THROWS_AS(exactAxis(-1e3, 1.0, 3), std::invalid_argument);
}

TEST_CASE("Curriculum: initial set, N_gamma and growth on a synthetic success pattern", "[learn][curriculum]") {
  Curriculum c;
  REQUIRE(c.active() == ids({32, 33, 34, 35, 120, 121, 122, 123}));  // stride −0.1…0.2 straight flat, both copies
  REQUIRE(c.tasksPerGeneration() == 3);

  // Window 1 (generations 1…30): only stride 0.2 straight (id 35) ever succeeds.
  for (int gen = 1; gen <= 30; ++gen) {
    c.record(33, false);
    c.record(35, gen == 7);
    c.record(120, false);
    const int added = c.endGeneration();
    if (gen < 30) {
      REQUIRE(added == 0);
      REQUIRE(c.activeCount() == 8);
    } else {
      CHECK(added == 3);
    }
  }
  CHECK(c.generation() == 30);
  CHECK(c.active() == ids({27, 32, 33, 34, 35, 36, 43, 120, 121, 122, 123}));
  CHECK(c.tasksPerGeneration() == 3);
  CHECK_FALSE(c.succeededInWindow(35));  // the window was cleared

  // Window 2: stride −0.1 straight in the incline plane (120) and stride 0.2 at turning
  // +0.45 (43) succeed; 35 fails throughout, so its success in window 1 does not count again.
  for (int gen = 31; gen <= 60; ++gen) {
    c.record(35, false);
    c.record(120, gen == 60);
    c.record(43, gen == 31);
    c.endGeneration();
  }
  CHECK(c.active() == ids({27, 32, 33, 34, 35, 36, 42, 43, 44, 51, 112, 120, 121, 122, 123, 128}));
  CHECK(c.tasksPerGeneration() == 3);

  // No success: no growth.
  for (int gen = 61; gen <= 90; ++gen) c.endGeneration();
  CHECK(c.activeCount() == 16);

  CHECK_THROWS_AS(c.record(0, true), std::invalid_argument);  // not active
  CHECK_THROWS_AS(c.record(500, true), std::out_of_range);
}

TEST_CASE("Curriculum: N_gamma = max(3, floor(rho |Gamma_d|)) up to the full grid", "[learn][curriculum]") {
  for (bool twice : {true, false}) {
    TaskGridAxes a;
    a.sharedTasksTwice = twice;
    Curriculum c{TaskGrid(a)};
    std::vector<int> counts{c.activeCount()};
    for (int window = 0; window < 30 && c.activeCount() < c.grid().size(); ++window) {
      for (int gen = 0; gen < 30; ++gen) {
        for (int id : c.active()) c.record(id, true);
        c.endGeneration();
      }
      counts.push_back(c.activeCount());
    }
    REQUIRE(c.activeCount() == c.grid().size());
    CHECK(c.tasksPerGeneration() == (twice ? 17 : 16));  // ⌊0.1·176⌋, ⌊0.1·168⌋
    for (std::size_t i = 1; i < counts.size(); ++i) CHECK(counts[i] > counts[i - 1]);
  }
  // Hand values of the formula through the options.
  CurriculumOptions o;
  o.samplingRatio = 0.5;
  CHECK(Curriculum(TaskGrid{}, o).tasksPerGeneration() == 4);  // ⌊0.5·8⌋
  o.samplingRatio = 0.1;
  o.minTasks = 10;
  CHECK(Curriculum(TaskGrid{}, o).tasksPerGeneration() == 8);  // never more than |Γ_d|
  o = {};
  o.initial.strideMax = 0.65;  // stride −0.1…0.6 straight, both copies: 16 → max(3, 1)
  CHECK(Curriculum(TaskGrid{}, o).tasksPerGeneration() == 3);
  o.initial = {-1, 1, -1, 1, -2, 2};  // everything: 176
  CHECK(Curriculum(TaskGrid{}, o).activeCount() == 176);
  o.initial.strideMin = 0.9;
  CHECK_THROWS_AS(Curriculum(TaskGrid{}, o), std::invalid_argument);
  o = {};
  o.growthPeriod = 0;
  CHECK_THROWS_AS(Curriculum(TaskGrid{}, o), std::invalid_argument);
}

TEST_CASE("Curriculum: sampling is deterministic, distinct and covers the active set", "[learn][curriculum]") {
  CurriculumOptions o;
  o.initial = {-1, 1, -1, 1, -2, 2};
  const Curriculum c(TaskGrid{}, o);
  REQUIRE(c.tasksPerGeneration() == 17);
  Rng a(42, 3), b(42, 3);
  std::set<int> covered;
  for (int k = 0; k < 200; ++k) {
    const std::vector<int> x = c.sample(a), y = c.sample(b);
    REQUIRE(x == y);
    REQUIRE(x.size() == 17u);
    const std::set<int> distinct(x.begin(), x.end());
    REQUIRE(distinct.size() == x.size());
    for (int id : x) REQUIRE(c.isActive(id));
    covered.insert(x.begin(), x.end());
  }
  CHECK(covered.size() == 176u);
  CHECK(a == b);
  Rng d(43, 3);
  CHECK(Curriculum(TaskGrid{}, o).sample(d) != c.sample(a));

  // N_γ = |Γ_d| gives a permutation.
  CurriculumOptions all;
  all.minTasks = 100;
  const Curriculum p(TaskGrid{}, all);
  Rng r(1);
  std::vector<int> s = p.sample(r);
  std::sort(s.begin(), s.end());
  CHECK(s == p.active());
}

TEST_CASE("Curriculum: serialize round-trips bit for bit and continues identically", "[learn][curriculum]") {
  Curriculum c;
  Rng rng(7);
  auto step = [&](Curriculum& cur, int gen) {
    for (int id : cur.active()) cur.record(id, (id + gen) % 5 == 0);
    cur.endGeneration();
  };
  for (int gen = 1; gen <= 45; ++gen) step(c, gen);  // one growth, half of the next window
  REQUIRE(c.activeCount() > 8);
  bool anyWindow = false;
  for (int id : c.active()) anyWindow = anyWindow || c.succeededInWindow(id);
  REQUIRE(anyWindow);

  const std::vector<char> bytes = save(c);
  Curriculum d;
  load(d, bytes);
  CHECK(save(d) == bytes);
  CHECK(d.generation() == 45);
  CHECK(d.active() == c.active());
  for (int gen = 46; gen <= 95; ++gen) {
    step(c, gen);
    step(d, gen);
  }
  CHECK(d.active() == c.active());
  CHECK(save(d) == save(c));
  Rng r1(9), r2(9);
  CHECK(c.sample(r1) == d.sample(r2));

  // Through the checkpoint file format as a trainer would store it.
  const std::string path = "curriculum_test.ckpt";
  optim::checkpoint::Header h{};
  h.formatVersion = 1;
  h.scalarBytes = 8;
  optim::checkpoint::writeFile(path, h, bytes);
  std::vector<char> payload;
  optim::checkpoint::readFile(path, 1, 8, payload);
  CHECK(payload == bytes);
  std::remove(path.c_str());

  // A run started before the axes were exact (lo + k·step, e.g. 0.20000000000000004) goes
  // on with its own values: a resume reproduces it to the bit.
  {
    auto legacy = [](double lo, double step, int n) {
      std::vector<double> v;
      for (int k = 0; k < n; ++k) {
        const double x = lo + k * step;
        v.push_back(std::abs(x) < 1e-12 ? 0.0 : x);
      }
      return v;
    };
    const TaskGridAxes old{legacy(-0.1, 0.1, 8), legacy(-0.6, 0.1, 13), legacy(-1.8, 0.45, 9), true};
    REQUIRE(old.stride != TaskGridAxes{}.stride);
    Curriculum before{TaskGrid(old)};
    for (int gen = 1; gen <= 35; ++gen) step(before, gen);
    const std::vector<char> oldBytes = save(before);
    Curriculum resumed;  // the current, exact grid
    load(resumed, oldBytes);
    CHECK(resumed.grid().axes().stride == old.stride);
    CHECK(resumed.grid().at(35).stride == -0.1 + 3 * 0.1);
    CHECK(resumed.active() == before.active());
    CHECK(save(resumed) == oldBytes);
    // Values off by more than rounding are another grid.
    TaskGridAxes shifted = old;
    shifted.stride[3] += 1e-6;
    Curriculum s{TaskGrid(shifted)};
    CHECK_THROWS_AS(load(s, save(resumed)), optim::CheckpointError);
  }

  // Another grid, a truncated or a corrupted payload: a clear error.
  Curriculum other{uniqueGrid()};
  CHECK_THROWS_AS(load(other, bytes), optim::CheckpointError);
  std::vector<char> cut(bytes.begin(), bytes.end() - 3);
  Curriculum e;
  CHECK_THROWS_AS(load(e, cut), optim::CheckpointError);
  std::vector<char> bad = bytes;
  bad[bad.size() - 1] = 7;  // a window flag that is neither 0 nor 1
  CHECK_THROWS_AS(load(e, bad), optim::CheckpointError);
}

TEST_CASE("curriculum options: validate() says what is wrong, the curriculum refuses them", "[learn]") {
  CHECK(CurriculumOptions{}.validate().empty());
  CurriculumOptions o;
  o.growthPeriod = 0;
  CHECK(o.validate().find("growthPeriod") != std::string::npos);
  CHECK_THROWS_AS(Curriculum(TaskGrid{}, o), std::invalid_argument);
  o = {};
  o.samplingRatio = NAN;
  CHECK(o.validate().find("samplingRatio") != std::string::npos);
  o = {};
  o.minTasks = 0;
  CHECK(o.validate().find("minTasks") != std::string::npos);
  CHECK_THROWS_AS(Curriculum(TaskGrid{}, o), std::invalid_argument);
}
