#pragma once
// What the fuzz targets share: a per-process scratch file or folder for the readers that
// take a path, and a check that stops the run (a crash the fuzzer reports, and a failure
// of the replay test) when a reader breaks one of its promises.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace romrl::fuzz {

// /dev/shm when there is one (no disk traffic per input), else the temporary folder; the
// name holds the PID, so two fuzzers or a fuzzer and the replay test never share a file.
inline std::string scratchPath(const std::string& name) {
  std::error_code ec;
  const std::filesystem::path shm("/dev/shm");
  const std::filesystem::path dir = std::filesystem::is_directory(shm, ec) ? shm : std::filesystem::temp_directory_path();
  return (dir / ("romrl_fuzz_" + std::to_string(::getpid()) + "_" + name)).string();
}

inline void writeBytes(const std::string& path, const std::uint8_t* data, std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) {
    std::fprintf(stderr, "fuzz: cannot write %s\n", path.c_str());
    std::abort();
  }
}

// A broken promise of the reader under test: report and abort.
inline void require(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "fuzz: broken invariant: %s\n", what);
    std::abort();
  }
}

// ROMRL_FUZZ_VERBOSE=1 in the environment: the targets say what each input did (a
// reader's error message, a resumed generation), for looking at single inputs.
inline bool verbose() {
  static const bool v = std::getenv("ROMRL_FUZZ_VERBOSE") != nullptr;
  return v;
}
inline void note(const std::string& what) {
  if (verbose()) std::fprintf(stderr, "fuzz: %s\n", what.c_str());
}

// Removes a scratch file or folder when the process exits normally (the fuzzer's own exit
// paths and the replay's end).
struct ScratchCleanup {
  std::string path;
  ~ScratchCleanup() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

}  // namespace romrl::fuzz
