#pragma once
// What a replay shows, as plain data: the bodies' shapes (in body frames), the bodies'
// world poses per frame, the contact points, the controller's plan overlay and the task.
// Filled by RolloutRecorder (rollout_recorder.hpp) or by hand; written to a
// self-contained HTML page by writeReplayHtml (replay_html.hpp). Eigen only: no Simbody.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace romrl::viz {

// One drawn solid, rigidly attached to a body, in that body's frame.
struct Shape {
  enum class Kind { Capsule, Box };
  Kind kind = Kind::Capsule;
  int body = 0;  // index into Recording::bodyNames
  // Capsule: the segment a–b and the radius. Box: centre a, half extents `half`, orientation `rotation`.
  Eigen::Vector3f a = Eigen::Vector3f::Zero(), b = Eigen::Vector3f::Zero();
  float radius = 0.02f;
  Eigen::Vector3f half = Eigen::Vector3f::Constant(0.05f);
  Eigen::Quaternionf rotation = Eigen::Quaternionf::Identity();
  std::uint32_t colour = 0x8c96a0;  // 0xRRGGBB
};

// A point of a body that can touch the ground (drawn as a dot, filled while touching).
struct ContactPointDef {
  int body = 0;
  Eigen::Vector3f point = Eigen::Vector3f::Zero();  // in the body frame
  std::string name;
};

// A rod between two bodies (a four-bar's closure, e.g. Cassie's achilles rods): drawn as
// a capsule from a point of body A to a point of body B, each in its body's frame.
struct Rod {
  int bodyA = 0, bodyB = 0;  // indices into Recording::bodyNames
  Eigen::Vector3f a = Eigen::Vector3f::Zero(), b = Eigen::Vector3f::Zero();
  float radius = 0.008f;
  std::uint32_t colour = 0x5b6470;
};

// The controller's plan at one time: where the feet will land and the planned CoM path.
struct PlanOverlay {
  double time = 0.0;                          // s: shown from this frame time on
  std::vector<Eigen::Vector3f> footsteps;     // world
  std::vector<Eigen::Vector3f> com;           // world polyline over the plan's horizon
};

struct Recording {
  std::vector<std::string> bodyNames;
  std::vector<Shape> shapes;
  std::vector<ContactPointDef> contacts;
  std::vector<Rod> rods;
  int followBody = 0;                 // the body the camera follows (the pelvis)
  double incline = 0.0;               // rad: the ground plane, normal (sin i, 0, cos i) through the origin
  std::string title = "romrl replay";
  std::vector<std::pair<std::string, std::string>> info;  // shown as "key value" lines (task, outcome, …)

  // Frames: time, then per body position (x, y, z) and quaternion (w, x, y, z), then the
  // CoM and one touching flag per contact point.
  std::vector<double> time;
  std::vector<float> pose;            // frames × bodies × 7
  std::vector<float> com;             // frames × 3
  std::vector<std::uint8_t> touching; // frames × contacts
  std::vector<PlanOverlay> plans;     // in time order

  int frames() const noexcept { return static_cast<int>(time.size()); }
  int bodies() const noexcept { return static_cast<int>(bodyNames.size()); }
  double duration() const noexcept { return time.empty() ? 0.0 : time.back() - time.front(); }
};

}  // namespace romrl::viz
