#pragma once
// The single source of the version: CMake parses these three lines.
#define ROMRL_VERSION_MAJOR 0
#define ROMRL_VERSION_MINOR 4
#define ROMRL_VERSION_PATCH 0

namespace romrl {
inline constexpr int kVersionMajor = ROMRL_VERSION_MAJOR;
inline constexpr int kVersionMinor = ROMRL_VERSION_MINOR;
inline constexpr int kVersionPatch = ROMRL_VERSION_PATCH;
inline constexpr const char* kVersionString = "0.4.0";
static_assert(ROMRL_VERSION_MAJOR == 0 && ROMRL_VERSION_MINOR == 4 && ROMRL_VERSION_PATCH == 0,
              "keep kVersionString in step with the version macros");
}  // namespace romrl
