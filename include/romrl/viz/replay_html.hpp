#pragma once
// writeReplayHtml: a viz::Recording as ONE self-contained HTML page (no network, no
// external scripts) that plays the rollout in 3D in any browser: play/pause, speed,
// scrub, orbit (drag) / zoom (wheel) / pan (right- or shift-drag) camera, follow the
// pelvis, the plan overlay on or off, task and time as text. docs/replay.md has the
// controls and the URL fragment options.
//
// The frames travel compactly, base64 in the page: positions as Int16 on a grid fitted to
// the recording's extent (≈ 0.03 mm for a 2 m walk, 0.15 mm for 10 m), unit quaternions
// as Int16 (1/32767), times as Float32, touching flags as bytes; bodies that carry no
// shape, contact point or camera are left out. A 10 s walk at 100 frames/s is ≈ 0.5 MB.
#include <string>

#include "romrl/viz/recording.hpp"

namespace romrl::viz {

struct ReplayOptions {
  bool autoplay = true;
  double speed = 1.0;       // one of 0.1, 0.25, 0.5, 1, 2, 4
  bool follow = true;       // the camera follows Recording::followBody
  bool showPlan = true;     // planned footsteps, planned CoM and the CoM trail
  double azimuth = -2.0;    // rad: camera direction from the target, about +z from +x
  double elevation = 0.32;  // rad above the horizontal
  double distance = 3.0;    // m
};

// The page as a string. Throws std::invalid_argument for a recording without frames or
// with arrays of inconsistent sizes.
inline std::string replayHtml(const Recording& recording, const ReplayOptions& options = {});
// Writes replayHtml(recording, options) to `path`. Throws std::runtime_error when the
// file cannot be written (and std::invalid_argument as replayHtml).
inline void writeReplayHtml(const std::string& path, const Recording& recording, const ReplayOptions& options = {});

namespace detail {
inline std::string base64(const void* data, std::size_t n);
}

}  // namespace romrl::viz

#include "romrl/viz/replay_html_impl.hpp"
