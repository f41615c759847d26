#pragma once
// The process's resident memory, for the training logs (a run of days must stay flat).
// Linux reads /proc/self/status (VmRSS, VmHWM); elsewhere getrusage gives the peak only.
// Both return 0 where the figure is unavailable.
#include <cstdint>
#include <cstdio>
#include <cstring>
#if __has_include(<sys/resource.h>)
#include <sys/resource.h>
#define ROMRL_HAVE_GETRUSAGE 1
#endif

namespace romrl {

namespace memory_detail {
// The value in kB of one "Key:   1234 kB" line of /proc/self/status, or 0.
inline std::uint64_t procStatusKb(const char* key) {
  std::FILE* f = std::fopen("/proc/self/status", "r");
  if (!f) return 0;
  char line[256];
  std::uint64_t kb = 0;
  const std::size_t n = std::strlen(key);
  while (std::fgets(line, sizeof line, f))
    if (std::strncmp(line, key, n) == 0 && line[n] == ':') {
      unsigned long long v = 0;
      if (std::sscanf(line + n + 1, "%llu", &v) == 1) kb = v;
      break;
    }
  std::fclose(f);
  return kb;
}
}  // namespace memory_detail

// Resident set size now, in bytes.
inline std::uint64_t currentRssBytes() { return memory_detail::procStatusKb("VmRSS") * 1024; }

// The largest resident set size so far, in bytes.
inline std::uint64_t peakRssBytes() {
  if (const std::uint64_t kb = memory_detail::procStatusKb("VmHWM")) return kb * 1024;
#ifdef ROMRL_HAVE_GETRUSAGE
  rusage u{};
  if (::getrusage(RUSAGE_SELF, &u) == 0) return static_cast<std::uint64_t>(u.ru_maxrss) * 1024;  // kB on Linux
#endif
  return 0;
}

}  // namespace romrl
