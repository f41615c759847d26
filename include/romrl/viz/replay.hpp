#pragma once
// romrl viz: replays of rollouts as self-contained HTML pages. RolloutRecorder samples a
// simulated robot (and the controller's plan) into a Recording; writeReplayHtml writes it
// as one HTML file that plays in any browser. The URDF shapes need urdfdom (romrl::sim).
#include "romrl/viz/recording.hpp"
#include "romrl/viz/replay_html.hpp"
#include "romrl/viz/rollout_recorder.hpp"
#include "romrl/viz/urdf_geometry.hpp"
