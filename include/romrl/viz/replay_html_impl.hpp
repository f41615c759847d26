#pragma once
// Definitions of replayHtml / writeReplayHtml (included by replay_html.hpp).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "romrl/viz/replay_page.hpp"

namespace romrl::viz {

namespace detail {

inline std::string base64(const void* data, std::size_t n) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* p = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((n + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < n; i += 3) {
    const std::uint32_t v = (std::uint32_t(p[i]) << 16) | (std::uint32_t(p[i + 1]) << 8) | p[i + 2];
    for (int s = 18; s >= 0; s -= 6) out.push_back(kAlphabet[(v >> s) & 63]);
  }
  if (i < n) {
    std::uint32_t v = std::uint32_t(p[i]) << 16;
    if (i + 1 < n) v |= std::uint32_t(p[i + 1]) << 8;
    out.push_back(kAlphabet[(v >> 18) & 63]);
    out.push_back(kAlphabet[(v >> 12) & 63]);
    out.push_back(i + 1 < n ? kAlphabet[(v >> 6) & 63] : '=');
    out.push_back('=');
  }
  return out;
}

// Little-endian byte streams, whatever the host's order.
struct Bytes {
  std::vector<unsigned char> b;
  void i16(double x) {
    // Non-finite values (a diverged rollout) become 0 rather than undefined casts.
    const double r = std::isfinite(x) ? std::clamp(std::round(x), -32767.0, 32767.0) : 0.0;
    const auto v = static_cast<std::uint16_t>(static_cast<std::int16_t>(r));
    b.push_back(static_cast<unsigned char>(v & 0xff));
    b.push_back(static_cast<unsigned char>(v >> 8));
  }
  void f32(double x) {
    const float f = std::isfinite(x) ? static_cast<float>(x) : 0.0f;
    std::uint32_t v;
    std::memcpy(&v, &f, 4);
    for (int s = 0; s < 32; s += 8) b.push_back(static_cast<unsigned char>((v >> s) & 0xff));
  }
  std::string str() const { return base64(b.data(), b.size()); }
};

inline void jsonString(std::string& out, const std::string& s) {
  out.push_back('"');
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') {
      out.push_back('\\');
      out.push_back(static_cast<char>(c));
    } else if (c < 0x20 || c == '<' || c == '>' || c == '&') {  // also keeps "</script>" out
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out.push_back(static_cast<char>(c));
    }
  }
  out.push_back('"');
}
inline void jsonNumber(std::string& out, double x, const char* format = "%.6g") {
  char buf[32];
  std::snprintf(buf, sizeof buf, format, std::isfinite(x) ? x : 0.0);
  out += buf;
}
template <class V>
void jsonVec(std::string& out, const V& v, int n) {
  out.push_back('[');
  for (int k = 0; k < n; ++k) {
    if (k) out.push_back(',');
    jsonNumber(out, static_cast<double>(v[k]));
  }
  out.push_back(']');
}


// Throws std::invalid_argument for a recording replayHtml cannot draw.
inline void checkRecording(const Recording& r) {
  const int F = r.frames(), NB = r.bodies(), NC = static_cast<int>(r.contacts.size());
  if (F == 0) throw std::invalid_argument("replayHtml: the recording has no frames");
  if (r.pose.size() != std::size_t(F) * NB * 7 || r.com.size() != std::size_t(F) * 3 ||
      r.touching.size() != std::size_t(F) * NC)
    throw std::invalid_argument("replayHtml: the recording's frame arrays have inconsistent sizes");
  if (r.followBody < 0 || r.followBody >= NB) throw std::invalid_argument("replayHtml: followBody out of range");
  for (const Shape& s : r.shapes)
    if (s.body < 0 || s.body >= NB) throw std::invalid_argument("replayHtml: a shape's body index is out of range");
  for (const ContactPointDef& c : r.contacts)
    if (c.body < 0 || c.body >= NB) throw std::invalid_argument("replayHtml: a contact point's body index is out of range");
  for (const Rod& d : r.rods)
    if (d.bodyA < 0 || d.bodyA >= NB || d.bodyB < 0 || d.bodyB >= NB)
      throw std::invalid_argument("replayHtml: a rod's body index is out of range");
}

// The bodies something is drawn on (only they travel): `used` lists them in order, and
// slot[b] is body b's index among them (−1: not drawn).
struct DrawnBodies {
  std::vector<int> slot, used;
};
inline DrawnBodies drawnBodies(const Recording& r) {
  const int NB = r.bodies();
  std::vector<int> slot(std::size_t(NB), -1), used;
  auto use = [&](int b) {
    if (slot[std::size_t(b)] < 0) slot[std::size_t(b)] = 0;
  };
  for (const Shape& s : r.shapes) use(s.body);
  for (const ContactPointDef& c : r.contacts) use(c.body);
  for (const Rod& d : r.rods) {
    use(d.bodyA);
    use(d.bodyB);
  }
  use(r.followBody);
  for (int b = 0; b < NB; ++b)
    if (slot[std::size_t(b)] >= 0) {
      slot[std::size_t(b)] = static_cast<int>(used.size());
      used.push_back(b);
    }
  return {std::move(slot), std::move(used)};
}

// The 16-bit position grid: the centre of every recorded position (drawn bodies and CoM)
// and the step that spans the largest half-range in ±32000.
struct PositionGrid {
  double offset[3];
  double scale;
};
inline PositionGrid positionGrid(const Recording& r, const std::vector<int>& used) {
  const int F = r.frames(), NB = r.bodies();
  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) lo[k] = std::numeric_limits<double>::infinity(), hi[k] = -lo[k];
  auto extend = [&](const float* p) {
    for (int k = 0; k < 3; ++k)
      if (std::isfinite(p[k])) lo[k] = std::min(lo[k], double(p[k])), hi[k] = std::max(hi[k], double(p[k]));
  };
  for (int f = 0; f < F; ++f) {
    for (int b : used) extend(&r.pose[(std::size_t(f) * NB + b) * 7]);
    extend(&r.com[std::size_t(f) * 3]);
  }
  double offset[3], half = 1e-3;
  for (int k = 0; k < 3; ++k) {
    if (!(lo[k] <= hi[k])) lo[k] = hi[k] = 0.0;
    offset[k] = 0.5 * (lo[k] + hi[k]);
    half = std::max(half, 0.5 * (hi[k] - lo[k]));
  }
  PositionGrid g{};
  for (int k = 0; k < 3; ++k) g.offset[k] = offset[k];
  g.scale = half / 32000.0;
  return g;
}

// The frames as the page's base64 streams.
struct FrameStreams {
  Bytes time, pos, quat, com, plans;
  std::vector<unsigned char> touch;
};
inline FrameStreams encodeFrames(const Recording& r, const std::vector<int>& used, const PositionGrid& g) {
  const int F = r.frames(), NB = r.bodies();
  const double* offset = g.offset;
  const double scale = g.scale;
  FrameStreams st;
  Bytes &time = st.time, &pos = st.pos, &quat = st.quat, &com = st.com, &plans = st.plans;
  st.touch.assign(r.touching.begin(), r.touching.end());
  for (int f = 0; f < F; ++f) {
    time.f32(r.time[std::size_t(f)]);
    for (int b : used) {
      const float* p = &r.pose[(std::size_t(f) * NB + b) * 7];
      for (int k = 0; k < 3; ++k) pos.i16((p[k] - offset[k]) / scale);
      for (int k = 3; k < 7; ++k) quat.i16(p[k] * 32767.0);
    }
    for (int k = 0; k < 3; ++k) com.i16((r.com[std::size_t(f) * 3 + k] - offset[k]) / scale);
  }
  for (const PlanOverlay& pl : r.plans) {
    plans.f32(pl.time);
    plans.f32(double(pl.footsteps.size()));
    plans.f32(double(pl.com.size()));
    for (const auto& p : pl.footsteps) plans.f32(p.x()), plans.f32(p.y()), plans.f32(p.z());
    for (const auto& p : pl.com) plans.f32(p.x()), plans.f32(p.y()), plans.f32(p.z());
  }
  return st;
}

// The metadata's parts, each appended to m. The body indices are the page's slots.
inline void jsonInfo(std::string& m, const Recording& r) {
  m += "{\"title\":";
  jsonString(m, r.title);
  m += ",\"info\":[";
  for (std::size_t i = 0; i < r.info.size(); ++i) {
    if (i) m += ',';
    m += '[';
    jsonString(m, r.info[i].first);
    m += ',';
    jsonString(m, r.info[i].second);
    m += ']';
  }
  m += "]";
}

inline void jsonShapes(std::string& m, const Recording& r, const std::vector<int>& slot) {
  m += ",\"shapes\":[";
  for (std::size_t i = 0; i < r.shapes.size(); ++i) {
    const Shape& s = r.shapes[i];
    if (i) m += ',';
    m += "{\"k\":" + std::to_string(s.kind == Shape::Kind::Box ? 1 : 0) + ",\"b\":" + std::to_string(slot[std::size_t(s.body)]);
    m += ",\"a\":";
    jsonVec(m, s.a, 3);
    m += ",\"e\":";
    jsonVec(m, s.b, 3);
    m += ",\"r\":";
    jsonNumber(m, s.radius);
    m += ",\"h\":";
    jsonVec(m, s.half, 3);
    const float q[4] = {s.rotation.w(), s.rotation.x(), s.rotation.y(), s.rotation.z()};
    m += ",\"q\":";
    jsonVec(m, q, 4);
    m += ",\"c\":" + std::to_string(s.colour & 0xffffffu) + "}";
  }
  m += "]";
}

inline void jsonContactsAndRods(std::string& m, const Recording& r, const std::vector<int>& slot) {
  m += ",\"contacts\":[";
  for (std::size_t i = 0; i < r.contacts.size(); ++i) {
    const ContactPointDef& c = r.contacts[i];
    if (i) m += ',';
    m += "{\"b\":" + std::to_string(slot[std::size_t(c.body)]) + ",\"p\":";
    jsonVec(m, c.point, 3);
    m += ",\"n\":";
    jsonString(m, c.name);
    m += '}';
  }
  m += "],\"rods\":[";
  for (std::size_t i = 0; i < r.rods.size(); ++i) {
    const Rod& d = r.rods[i];
    if (i) m += ',';
    m += "{\"ba\":" + std::to_string(slot[std::size_t(d.bodyA)]) + ",\"bb\":" + std::to_string(slot[std::size_t(d.bodyB)]);
    m += ",\"a\":";
    jsonVec(m, d.a, 3);
    m += ",\"e\":";
    jsonVec(m, d.b, 3);
    m += ",\"r\":";
    jsonNumber(m, d.radius);
    m += ",\"c\":" + std::to_string(d.colour & 0xffffffu) + "}";
  }
  m += "]";
}

inline void jsonView(std::string& m, const ReplayOptions& o) {
  m += ",\"view\":{\"autoplay\":" + std::string(o.autoplay ? "true" : "false");
  m += ",\"follow\":" + std::string(o.follow ? "true" : "false");
  m += ",\"plan\":" + std::string(o.showPlan ? "true" : "false") + ",\"speed\":";
  jsonNumber(m, o.speed);
  m += ",\"az\":";
  jsonNumber(m, o.azimuth);
  m += ",\"el\":";
  jsonNumber(m, o.elevation);
  m += ",\"dist\":";
  jsonNumber(m, o.distance);
  m += "}";
}

// The page's metadata (JSON): what is drawn, the grid, the view and the streams.
inline std::string replayMeta(const Recording& r, const ReplayOptions& o, const DrawnBodies& d, const PositionGrid& g,
                              const FrameStreams& st) {
  const std::vector<int>& slot = d.slot;
  std::string m;
  jsonInfo(m, r);
  m += ",\"bodies\":[";
  for (std::size_t i = 0; i < d.used.size(); ++i) {
    if (i) m += ',';
    jsonString(m, r.bodyNames[std::size_t(d.used[i])]);
  }
  m += "],\"follow\":" + std::to_string(slot[std::size_t(r.followBody)]);
  m += ",\"frames\":" + std::to_string(r.frames()) + ",\"incline\":";
  jsonNumber(m, r.incline, "%.9g");
  m += ",\"scale\":";
  jsonNumber(m, g.scale, "%.9g");
  m += ",\"offset\":[";
  for (int k = 0; k < 3; ++k) {
    if (k) m += ',';
    jsonNumber(m, g.offset[k], "%.9g");
  }
  m += "]";
  jsonShapes(m, r, slot);
  jsonContactsAndRods(m, r, slot);
  m += ",\"planCount\":" + std::to_string(r.plans.size());
  jsonView(m, o);
  m += ",\"time\":\"" + st.time.str() + "\",\"pos\":\"" + st.pos.str() + "\",\"quat\":\"" + st.quat.str() +
       "\",\"com\":\"" + st.com.str() + "\",\"touch\":\"" + base64(st.touch.data(), st.touch.size()) +
       "\",\"plans\":\"" + st.plans.str() + "\"}";
  return m;
}

}  // namespace detail

inline std::string replayHtml(const Recording& r, const ReplayOptions& o) {
  detail::checkRecording(r);
  const detail::DrawnBodies drawn = detail::drawnBodies(r);
  const detail::PositionGrid grid = detail::positionGrid(r, drawn.used);
  const detail::FrameStreams streams = detail::encodeFrames(r, drawn.used, grid);
  std::string html = detail::kReplayHead;
  html += "<script id=\"meta\" type=\"application/json\">";
  html += detail::replayMeta(r, o, drawn, grid, streams);
  html += "</script>\n";
  html += detail::kReplayScript;
  return html;
}

inline void writeReplayHtml(const std::string& path, const Recording& recording, const ReplayOptions& options) {
  const std::string html = replayHtml(recording, options);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error("writeReplayHtml: cannot open " + path + " for writing");
  out.write(html.data(), static_cast<std::streamsize>(html.size()));
  out.close();
  if (!out) throw std::runtime_error("writeReplayHtml: writing " + path + " failed");
}

}  // namespace romrl::viz
