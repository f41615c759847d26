#pragma once
// Named Cassie figures that the URDF cannot express; everything else (masses, frames,
// limits, damping) lives in data/cassie/cassie.urdf. Sources: docs/robot.md.
#include <array>
#include <string_view>

namespace romrl::cassie {

// Leaf springs (passive revolute joints, rest angle 0).
inline constexpr double kKneeSpringStiffness = 1500.0;  // N·m/rad, joint knee_joint_*
inline constexpr double kHeelSpringStiffness = 1250.0;  // N·m/rad, joint ankle_spring_joint_*

// Achilles rod closing each leg's four-bar: distance between a thigh point and a
// heel-spring point stays at kAchillesLength.
inline constexpr double kAchillesLength = 0.5012;                                 // m
inline constexpr std::array<double, 3> kRodOnThighLeft{0.0, 0.0, 0.045};          // thigh_left
inline constexpr std::array<double, 3> kRodOnThighRight{0.0, 0.0, -0.045};        // thigh_right
inline constexpr std::array<double, 3> kRodOnHeelSpring{0.11877, -0.01, 0.0};     // heel_spring_*

// Foot contact points (line foot) in the toe_* frames.
inline constexpr std::array<double, 3> kToeFront{-0.0457, 0.112, 0.0};
inline constexpr std::array<double, 3> kToeRear{0.088, 0.0, 0.0};
inline constexpr std::array<double, 3> kToeMid{0.02115, 0.056, 0.0};  // mean of the two

// The 10 motors in actuator order, with gear ratio, rotor inertia on the motor side,
// reflected inertia J·N² on the joint side and the joint-side torque limit
// (motor-side limit × N).
struct Motor {
  std::string_view joint;
  double gear;
  double reflectedInertia;  // kg·m²
  double torqueLimit;       // N·m, joint side
};
inline constexpr std::array<Motor, 10> kMotors{{
    {"hip_roll_left", 25.0, 0.038125, 112.5},   {"hip_roll_right", 25.0, 0.038125, 112.5},
    {"hip_yaw_left", 25.0, 0.038125, 112.5},    {"hip_yaw_right", 25.0, 0.038125, 112.5},
    {"hip_pitch_left", 16.0, 0.09344, 195.2},   {"hip_pitch_right", 16.0, 0.09344, 195.2},
    {"knee_left", 16.0, 0.09344, 195.2},        {"knee_right", 16.0, 0.09344, 195.2},
    {"toe_left", 50.0, 0.01225, 45.0},          {"toe_right", 50.0, 0.01225, 45.0},
}};

// Passive spring joints (welded in the fixed-spring variant).
inline constexpr std::array<std::string_view, 4> kSpringJoints{"knee_joint_left", "knee_joint_right",
                                                               "ankle_spring_joint_left",
                                                               "ankle_spring_joint_right"};

// Nominal standing pelvis height above the ground (paper, pelvis-height task).
inline constexpr double kNominalPelvisHeight = 0.85;  // m

// Ground friction of the reference simulator: 0.8 on flat ground, 1.5 on any incline.
inline constexpr double kFrictionFlat = 0.8;
inline constexpr double kFrictionIncline = 1.5;

}  // namespace romrl::cassie
