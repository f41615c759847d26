// Replays: the recorder on a real walk (Simbody + NLopt + OSC, 1 s), the page's data,
// bad input, and (hidden case [.browser], ctest test_viz_browser) the page in headless
// Chromium: its self-report and a screenshot that shows a scene, not a blank canvas.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <regex>
#include <sstream>
#include <string>

#include <unistd.h>

#include "romrl/env.hpp"
#include "romrl/rom.hpp"
#include "romrl/viz/replay.hpp"
#include "support/cassie_models.hpp"
#include "viz/png_check.hpp"

using namespace romrl;
namespace fs = std::filesystem;

namespace {

using romrl::testing::springed;
using romrl::testing::fixedSpring;

using Rom = LipMonomial2;
using Loop = WalkingLoop<RomPlanner<Rom>>;

WalkingTask walkTask() {
  WalkingTask t;
  t.comHeight = 0.8;  // m: the pelvis stays above 0.8 m (checked below)
  t.strideLength = 0.15;
  t.turningRate = 0.2;
  t.groundIncline = 0.05;
  return t;
}

struct Walked {
  WalkResult result;
  viz::Recording recording;
};

// One real 1 s walk, recorded through the WalkingLoop observer (once per process).
const Walked& walked() {
  static const Walked w = [] {
    WalkOptions o;
    o.duration = 1.0;
    RomPlanner<Rom> planner(ReducedOrderModel<Rom>{}, walkingPlannerOptions(o.controller));
    Loop loop(springed(), fixedSpring(), planner, o);
    viz::RolloutRecorder<Cassie> rec(springed());
    const WalkingTask task = walkTask();
    rec.setTask(task, comHeightOf(task, springed()));
    rec.setTitle("test walk");
    Walked out;
    out.result = loop.run(task, ReducedOrderModel<Rom>::lipTheta(), nullptr, rec);
    out.recording = rec.recording();
    return out;
  }();
  return w;
}

// ctest runs the test in its build folder (build/tests/viz), where the page and the
// screenshot stay for a look.
fs::path outDir() { return fs::current_path(); }

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string field(const std::string& html, const std::string& key) {  // a "key":"…" string of the page's data
  const std::string k = "\"" + key + "\":\"";
  const auto a = html.find(k);
  if (a == std::string::npos) return {};
  const auto b = html.find('"', a + k.size());
  return html.substr(a + k.size(), b - a - k.size());
}
double number(const std::string& html, const std::string& key) {
  std::smatch m;
  if (!std::regex_search(html, m, std::regex("\"" + key + "\":\\[?(-?[0-9.eE+-]+)"))) return NAN;
  return std::stod(m[1]);
}
std::vector<unsigned char> unbase64(const std::string& s) {
  std::vector<unsigned char> out;
  std::uint32_t acc = 0;
  int bits = 0;
  for (char c : s) {
    int v = c >= 'A' && c <= 'Z' ? c - 'A' : c >= 'a' && c <= 'z' ? c - 'a' + 26 : c >= '0' && c <= '9' ? c - '0' + 52
          : c == '+' ? 62 : c == '/' ? 63 : -1;
    if (v < 0) continue;
    acc = (acc << 6) | std::uint32_t(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<unsigned char>((acc >> bits) & 0xff));
    }
  }
  return out;
}

// Chromium: $ROMRL_CHROMIUM, else the first of these names on PATH.
std::string findChromium() {
  if (const char* c = std::getenv("ROMRL_CHROMIUM"); c && *c) return c;
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  std::string dir;
  while (std::getline(dirs, dir, ':'))
    for (const char* name : {"chromium", "chromium-browser", "google-chrome"}) {
      std::error_code ec;
      const fs::path p = fs::path(dir) / name;
      if (fs::is_regular_file(p, ec) && access(p.c_str(), X_OK) == 0) return p.string();
    }
  return {};
}

}  // namespace

TEST_CASE("recorder: a real walk at 100 frames per simulated second, with contacts and plans", "[viz]") {
  const Walked& w = walked();
  INFO(w.result.message);
  REQUIRE(w.result.walked());
  const viz::Recording& r = w.recording;
  // The observer runs every 1 ms tick; frames are kept every 10 ms.
  CHECK(r.frames() == 100);
  CHECK(r.duration() == Approx(0.99).margin(1e-6));
  CHECK(r.frames() / std::max(r.duration(), 1e-9) >= 60.0);
  REQUIRE(r.bodies() == springed().nBodies());
  CHECK(r.pose.size() == std::size_t(r.frames()) * r.bodies() * 7);
  CHECK(r.bodyNames[std::size_t(r.followBody)] == "pelvis");
  CHECK(r.incline == walkTask().groundIncline);
  // Shapes from the URDF: capsules along both legs, inertia boxes, the two feet.
  int boxes = 0, capsules = 0;
  for (const auto& s : r.shapes) (s.kind == viz::Shape::Kind::Box ? boxes : capsules)++;
  CHECK(boxes == 3);      // the pelvis and both thighs (≥ 2 kg)
  CHECK(capsules >= 16);
  // The achilles rods: thigh to heel spring on each leg, kept at the rod's length by the
  // simulated closure, in every frame's poses.
  REQUIRE(r.rods.size() == 2);
  for (const viz::Rod& rod : r.rods) {
    CHECK(r.bodyNames[std::size_t(rod.bodyA)].rfind("thigh_", 0) == 0);
    CHECK(r.bodyNames[std::size_t(rod.bodyB)].rfind("heel_spring_", 0) == 0);
    for (int f = 0; f < r.frames(); f += 7) {
      auto world = [&](int b, const Eigen::Vector3f& p) {
        const float* x = &r.pose[(std::size_t(f) * r.bodies() + std::size_t(b)) * 7];
        const Eigen::Quaternionf q(x[3], x[4], x[5], x[6]);
        return Eigen::Vector3f(Eigen::Vector3f(x[0], x[1], x[2]) + q * p);
      };
      CHECK((world(rod.bodyA, rod.a) - world(rod.bodyB, rod.b)).norm() == Approx(cassie::kAchillesLength).margin(2e-3));
    }
  }
  // The pelvis is up; a frame's poses are the model's kinematics.
  const int pelvis = r.followBody;
  for (int f = 0; f < r.frames(); ++f) CHECK(r.pose[(std::size_t(f) * r.bodies() + pelvis) * 7 + 2] > 0.8f);
  // Four toe contact points; both feet down at the start, one lifted during a single support.
  REQUIRE(r.contacts.size() == 4);
  auto down = [&](int f, int c) { return r.touching[std::size_t(f) * 4 + std::size_t(c)] != 0; };
  CHECK((down(0, 0) || down(0, 1)));
  CHECK((down(0, 2) || down(0, 3)));
  int oneFootFrames = 0;
  for (int f = 0; f < r.frames(); ++f) {
    const bool l = down(f, 0) || down(f, 1), rr = down(f, 2) || down(f, 3);
    oneFootFrames += l != rr;
  }
  CHECK(oneFootFrames >= 20);
  // The plan overlay: a new plan every 50 ms (20 Hz), footsteps near the robot.
  CHECK(r.plans.size() >= 15);
  for (const auto& p : r.plans) {
    REQUIRE(p.footsteps.size() == 2);
    CHECK(p.com.size() == 32);
    const Eigen::Vector3f pel = Eigen::Map<const Eigen::Vector3f>(&r.pose[std::size_t(pelvis) * 7]);
    CHECK((p.footsteps[0] - pel).head<2>().norm() < 1.0f);
    CHECK(std::abs(p.com.front().z() - pel.z()) < 0.3f);
  }
}

TEST_CASE("replay page: self-contained, compact, the data decodes to the recording", "[viz]") {
  const viz::Recording& r = walked().recording;
  const fs::path file = outDir() / "replay_test.html";
  viz::writeReplayHtml(file.string(), r);
  const std::string html = slurp(file);
  REQUIRE(html.size() == fs::file_size(file));
  // 1 s of walk: a 10 s walk stays under 2 MB when this is under 200 kB.
  CHECK(html.size() < 200000);
  CHECK(html.size() > 20000);
  for (const char* bad : {"http://", "https://", "<script src", "<link", "@import", "<iframe"}) CHECK(html.find(bad) == std::string::npos);
  CHECK(html.find("\"frames\":100,") != std::string::npos);
  CHECK(html.find("id=\"status\"") != std::string::npos);
  // The Int16 positions come back within the grid step.
  const double scale = number(html, "scale");
  REQUIRE(scale > 0.0);
  CHECK(scale < 1e-4);
  std::smatch m;
  REQUIRE(std::regex_search(html, m, std::regex("\"offset\":\\[([^,]+),([^,]+),([^\\]]+)\\]")));
  const double off[3] = {std::stod(m[1]), std::stod(m[2]), std::stod(m[3])};
  const std::vector<unsigned char> pos = unbase64(field(html, "pos"));
  const std::vector<unsigned char> time = unbase64(field(html, "time"));
  CHECK(time.size() == 4u * 100u);
  // The page carries the bodies that have shapes, contact points or the camera: the pelvis is one.
  std::smatch bm;
  REQUIRE(std::regex_search(html, bm, std::regex("\"bodies\":\\[([^\\]]*)\\]")));
  const std::string names = bm[1];
  const int nb = int(std::count(names.begin(), names.end(), ',')) + 1;
  CHECK(nb < r.bodies());  // the crank and plantar-rod point masses carry nothing
  REQUIRE(pos.size() == std::size_t(100) * nb * 3 * 2);
  const int slot = int(number(html, "follow"));
  double worst = 0.0;
  for (int f = 0; f < 100; ++f)
    for (int k = 0; k < 3; ++k) {
      const std::size_t i = (std::size_t(f) * nb + slot) * 3 + k;
      const auto v = static_cast<std::int16_t>(pos[2 * i] | (pos[2 * i + 1] << 8));
      const double x = off[k] + scale * v;
      worst = std::max(worst, std::abs(x - r.pose[(std::size_t(f) * r.bodies() + r.followBody) * 7 + k]));
    }
  CHECK(worst <= 0.51 * scale + 1e-6);
  // Quoting: text with markup cannot end the data's script element.
  viz::Recording odd = r;
  odd.title = "</script><b>\"x\"";
  const std::string h2 = viz::replayHtml(odd);
  CHECK(h2.find("</script><b>") == std::string::npos);
  CHECK(h2.find("\\u003c/script\\u003e\\u003cb\\u003e\\\"x\\\"") != std::string::npos);
}

TEST_CASE("replay: bad input gives clear errors", "[viz]") {
  viz::Recording empty;
  CHECK_THROWS_AS(viz::replayHtml(empty), std::invalid_argument);
  viz::Recording broken = walked().recording;
  REQUIRE_FALSE(broken.pose.empty());
  broken.pose.pop_back();
  CHECK_THROWS_AS(viz::replayHtml(broken), std::invalid_argument);
  CHECK_THROWS_AS(viz::writeReplayHtml("/nonexistent-dir/x.html", walked().recording), std::runtime_error);
  viz::RecorderOptions o;
  o.fps = 0.0;
  CHECK_THROWS_AS(viz::RolloutRecorder<Cassie>(springed(), o), std::invalid_argument);
  viz::Shape s;
  s.body = 1000;
  CHECK_THROWS_AS(viz::RolloutRecorder<Cassie>(springed(), std::vector<viz::Shape>{s}), std::invalid_argument);
  CHECK_THROWS_AS(viz::urdfShapes("/nonexistent.urdf", springed()), std::runtime_error);
  // Times that go backwards are refused; a non-finite state becomes zeros on the page.
  viz::RolloutRecorder<Cassie> rec(springed());
  auto d = springed().makeData();
  CHECK(rec.record(0.5, d));
  CHECK_FALSE(rec.record(0.505, d));
  CHECK(rec.record(0.51, d));
  CHECK_THROWS_AS(rec.record(0.2, d), std::invalid_argument);
  rec.recording().pose[0] = std::nanf("");
  CHECK_NOTHROW(viz::replayHtml(rec.recording()));
}

TEST_CASE("replay page in headless Chromium: loads every frame, no script errors, draws a scene", "[.browser]") {
  const std::string chromium = findChromium();
  if (chromium.empty()) {
    std::cout << "chromium not found (PATH or $ROMRL_CHROMIUM): skipped\n";
    std::exit(77);  // ctest SKIP_RETURN_CODE
  }
  const viz::Recording& r = walked().recording;
  const fs::path dir = outDir();
  const fs::path page = dir / "replay_browser.html", png = dir / "replay_browser.png", dom = dir / "replay_browser.dom";
  const fs::path profile = dir / "chromium-profile";
  viz::writeReplayHtml(page.string(), r);
  fs::remove(png);
  const std::string common = "timeout 120 \"" + chromium + "\" --headless --no-sandbox --disable-gpu --hide-scrollbars "
                             "--no-first-run --user-data-dir=\"" + profile.string() + "\" --window-size=960,600 ";
  const std::string url = "file://" + fs::absolute(page).string();
  // 1. The DOM after 2 s of (virtual) play.
  const std::string cmd1 = common + "--virtual-time-budget=2000 --dump-dom \"" + url + "\" > \"" + dom.string() + "\" 2>/dev/null";
  INFO(cmd1);
  REQUIRE(std::system(cmd1.c_str()) == 0);
  const std::string out = slurp(dom);
  std::smatch m;
  INFO(out.substr(0, 400));
  REQUIRE(std::regex_search(out, m, std::regex("id=\"status\">([^<]*)<")));
  CHECK(m[1].str() == "ok frames=" + std::to_string(r.frames()) + " errors=0");
  // 2. A screenshot, paused mid-walk.
  const std::string cmd2 = common + "--virtual-time-budget=1000 --screenshot=\"" + png.string() + "\" \"" + url +
                           "#t=0.62&paused\" >/dev/null 2>&1";
  INFO(cmd2);
  REQUIRE(std::system(cmd2.c_str()) == 0);
  REQUIRE(fs::exists(png));
  const test::Image img = test::readPng(png.string());
  CHECK(img.width == 960);
  CHECK(img.height == 600);
  std::map<std::uint32_t, long> count;
  long blue = 0, orange = 0;
  const long n = long(img.width) * img.height;
  for (long p = 0; p < n; ++p) {
    const int R = img.rgb[std::size_t(p) * 3], G = img.rgb[std::size_t(p) * 3 + 1], B = img.rgb[std::size_t(p) * 3 + 2];
    ++count[std::uint32_t(R << 16 | G << 8 | B)];
    blue += B > 80 && R < 0.45 * B && G < 0.75 * B;    // the left leg
    orange += R > 80 && G < 0.7 * R && B < 0.45 * R;   // the right leg (the footsteps are yellow)
  }
  long top = 0;
  for (const auto& [c, k] : count) top = std::max(top, k);
  INFO("colours " << count.size() << ", most common " << top << " of " << n << ", blue " << blue << ", orange " << orange);
  CHECK(count.size() > 200);   // not a blank or one-colour canvas
  CHECK(top < n / 2);
  CHECK(blue > 300);           // both legs are on screen
  CHECK(orange > 300);
}
