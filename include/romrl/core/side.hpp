#pragma once
// Left or right: the one left/right type of the library (a foot, a stance, a leg's rod).
// The robot, the ROM's embedding, the planner's modes and the gait state machine all use
// it, so a stance never needs converting between layers.
#include <cstdint>

namespace romrl {

enum class Side : std::uint8_t { Left = 0, Right = 1 };

/// 0 for Left, 1 for Right: the index of per-side arrays.
constexpr int sideIndex(Side s) noexcept { return static_cast<int>(s); }
/// The side of a per-side array index: 0 is Left, anything else Right.
constexpr Side sideAt(int i) noexcept { return i == 0 ? Side::Left : Side::Right; }
constexpr Side opposite(Side s) noexcept { return s == Side::Left ? Side::Right : Side::Left; }
/// +1 for Left, −1 for Right: the mirror that writes a right-stance quantity "as left
/// stance" (y ↦ lateralSign·y).
constexpr double lateralSign(Side s) noexcept { return s == Side::Left ? 1.0 : -1.0; }
constexpr const char* toString(Side s) noexcept { return s == Side::Left ? "left" : "right"; }

}  // namespace romrl
