#pragma once
// Binary checkpoint files: a fixed header (magic, format version, endianness tag, scalar
// size, dimension, payload size, FNV-1a checksum) and a payload written by one serialize()
// routine that both saving and loading walk, so the two can never disagree on the layout.
// Files are written to a temporary name and renamed, so a run killed while writing leaves
// the previous checkpoint intact.
#include <Eigen/Core>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>
#if __has_include(<unistd.h>)
#include <unistd.h>
#define ROMRL_HAVE_FSYNC 1
#endif

#include "romrl/core/rng.hpp"

namespace romrl::optim {

// Thrown by every load function for a missing, truncated, corrupt, foreign or incompatible file.
class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace checkpoint {

inline constexpr char kMagic[8] = {'R', 'O', 'M', 'R', 'L', 'C', 'M', 'A'};
inline constexpr std::uint32_t kEndianTag = 0x01020304u;

struct Header {
  char magic[8];
  std::uint32_t formatVersion;
  std::uint32_t endianTag;
  std::uint32_t scalarBytes;
  std::int32_t compiledDimension;  // -1 for Eigen::Dynamic
  std::uint64_t dimension;
  std::uint64_t payloadBytes;
  std::uint64_t checksum;
};

inline std::uint64_t fnv1a(const char* data, std::size_t size) noexcept {
  std::uint64_t h = 0xCBF29CE484222325ULL;
  for (std::size_t i = 0; i < size; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 0x100000001B3ULL;
  }
  return h;
}

// Appends raw values to a byte buffer.
class Writer {
 public:
  static constexpr bool kLoading = false;
  template <class T>
    requires std::is_arithmetic_v<T>
  void operator()(T& v) { raw(&v, sizeof(T)); }
  template <class T>
    requires std::is_enum_v<T>
  void operator()(T& v) { auto u = static_cast<std::underlying_type_t<T>>(v); (*this)(u); }
  template <class Derived>
  void operator()(Eigen::PlainObjectBase<Derived>& m) {
    std::uint64_t r = static_cast<std::uint64_t>(m.rows()), c = static_cast<std::uint64_t>(m.cols());
    (*this)(r);
    (*this)(c);
    raw(m.data(), sizeof(typename Derived::Scalar) * static_cast<std::size_t>(m.size()));
  }
  template <class T>
  void operator()(std::vector<T>& v) {
    std::uint64_t n = v.size();
    (*this)(n);
    for (auto& e : v) (*this)(e);
  }
  template <class T>
  void operator()(std::optional<T>& v) {
    bool has = v.has_value();
    (*this)(has);
    if (has) (*this)(*v);
  }
  void operator()(RngState& s) {
    for (auto& w : s.words) (*this)(w);
    (*this)(s.spareNormal);
    (*this)(s.hasSpare);
  }
  const std::vector<char>& bytes() const noexcept { return buf_; }

 private:
  void raw(const void* p, std::size_t n) {
    const char* c = static_cast<const char*>(p);
    buf_.insert(buf_.end(), c, c + n);
  }
  std::vector<char> buf_;
};

// Reads the same values back with bounds checks; every failure is a CheckpointError.
class Reader {
 public:
  static constexpr bool kLoading = true;
  Reader(const char* data, std::size_t size, std::string source) : data_(data), size_(size), source_(std::move(source)) {}
  template <class T>
    requires std::is_arithmetic_v<T>
  void operator()(T& v) { raw(&v, sizeof(T)); }
  template <class T>
    requires std::is_enum_v<T>
  void operator()(T& v) { std::underlying_type_t<T> u{}; (*this)(u); v = static_cast<T>(u); }
  template <class Derived>
  void operator()(Eigen::PlainObjectBase<Derived>& m) {
    std::uint64_t r = 0, c = 0;
    (*this)(r);
    (*this)(c);
    constexpr int RowsAt = Derived::RowsAtCompileTime, ColsAt = Derived::ColsAtCompileTime;
    if ((RowsAt != Eigen::Dynamic && r != static_cast<std::uint64_t>(RowsAt)) ||
        (ColsAt != Eigen::Dynamic && c != static_cast<std::uint64_t>(ColsAt)) || r > (1u << 20) || c > (1u << 20) ||
        r * c * sizeof(typename Derived::Scalar) > remaining())
      fail("a matrix has an impossible size");
    m.resize(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c));
    raw(m.data(), sizeof(typename Derived::Scalar) * static_cast<std::size_t>(m.size()));
  }
  template <class T>
  void operator()(std::vector<T>& v) {
    std::uint64_t n = 0;
    (*this)(n);
    if (n > remaining()) fail("a list has an impossible length");
    v.resize(static_cast<std::size_t>(n));
    for (auto& e : v) (*this)(e);
  }
  template <class T>
  void operator()(std::optional<T>& v) {
    bool has = false;
    (*this)(has);
    if (has) {
      T t{};
      (*this)(t);
      v = t;
    } else {
      v.reset();
    }
  }
  // xoshiro256** never leaves the all-zero state (it would draw 0 forever, and a normal
  // draw loop forever), and a kept normal draw is a number.
  void operator()(RngState& s) {
    for (auto& w : s.words) (*this)(w);
    (*this)(s.spareNormal);
    (*this)(s.hasSpare);
    if (s.words[0] == 0 && s.words[1] == 0 && s.words[2] == 0 && s.words[3] == 0)
      fail("the random generator's state is all zero");
    if (s.hasSpare && !std::isfinite(s.spareNormal)) fail("the random generator's kept normal draw is not finite");
  }
  void operator()(bool& b) {
    unsigned char c = 0;
    raw(&c, 1);
    if (c > 1) fail("a flag is neither 0 nor 1");
    b = c != 0;
  }
  std::size_t remaining() const noexcept { return size_ - pos_; }
  [[noreturn]] void fail(const std::string& what) const {
    throw CheckpointError("romrl checkpoint '" + source_ + "': malformed payload (" + what + ")");
  }

 private:
  void raw(void* p, std::size_t n) {
    if (n > remaining()) fail("ends early");
    if (n == 0) return;  // an empty matrix: no bytes, and its data() may be null (memcpy's is UB)
    std::memcpy(p, data_ + pos_, n);
    pos_ += n;
  }
  const char* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
  std::string source_;
};

// Writes header + payload to `path` atomically (temporary file in the same folder, then rename).
// `magic` tells one kind of file from another (default: a CMA-ES state).
inline void writeFile(const std::string& path, Header header, const std::vector<char>& payload,
                      const char (&magic)[8] = kMagic) {
  std::memcpy(header.magic, magic, sizeof kMagic);
  header.endianTag = kEndianTag;
  header.payloadBytes = payload.size();
  header.checksum = fnv1a(payload.data(), payload.size());
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw CheckpointError("romrl checkpoint '" + path + "': cannot open '" + tmp + "' for writing: " + std::strerror(errno));
  bool ok = std::fwrite(&header, sizeof header, 1, f) == 1;
  ok = ok && (payload.empty() || std::fwrite(payload.data(), payload.size(), 1, f) == 1);
  ok = ok && std::fflush(f) == 0;
#ifdef ROMRL_HAVE_FSYNC
  ok = ok && ::fsync(::fileno(f)) == 0;  // the data must be on disk before the rename makes it current
#endif
  ok = (std::fclose(f) == 0) && ok;
  if (!ok) {
    std::remove(tmp.c_str());
    throw CheckpointError("romrl checkpoint '" + path + "': writing failed");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw CheckpointError("romrl checkpoint '" + path + "': rename failed: " + ec.message());
  }
}

// Reads and validates a file; returns the header and fills `payload`. Format versions
// oldestVersion … expectedVersion are accepted (0 = only expectedVersion); the caller reads
// the payload by the header's formatVersion.
inline Header readFile(const std::string& path, std::uint32_t expectedVersion, std::uint32_t scalarBytes,
                       std::vector<char>& payload, const char (&magic)[8] = kMagic, const char* kind = "CMA-ES",
                       std::uint32_t oldestVersion = 0) {
  if (oldestVersion == 0) oldestVersion = expectedVersion;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw CheckpointError("romrl checkpoint '" + path + "': cannot open: " + std::strerror(errno));
  std::vector<char> all;
  char chunk[65536];
  std::size_t got;
  while ((got = std::fread(chunk, 1, sizeof chunk, f)) > 0) all.insert(all.end(), chunk, chunk + got);
  const bool readError = std::ferror(f) != 0;
  std::fclose(f);
  if (readError) throw CheckpointError("romrl checkpoint '" + path + "': read error");
  Header h{};
  if (all.size() < sizeof(char[8]) || std::memcmp(all.data(), magic, sizeof kMagic) != 0)
    throw CheckpointError("romrl checkpoint '" + path + "': not a romrl " + kind + " checkpoint (bad magic)");
  if (all.size() < sizeof h) throw CheckpointError("romrl checkpoint '" + path + "': truncated header");
  std::memcpy(&h, all.data(), sizeof h);
  if (h.endianTag != kEndianTag)
    throw CheckpointError("romrl checkpoint '" + path + "': written on a machine of other byte order");
  if (h.formatVersion < oldestVersion || h.formatVersion > expectedVersion)
    throw CheckpointError("romrl checkpoint '" + path + "': format version " + std::to_string(h.formatVersion) +
                          " is not supported (this build reads version" +
                          (oldestVersion == expectedVersion ? " " + std::to_string(expectedVersion)
                                                            : "s " + std::to_string(oldestVersion) + " to " +
                                                                  std::to_string(expectedVersion)) +
                          ")");
  if (h.scalarBytes != scalarBytes)
    throw CheckpointError("romrl checkpoint '" + path + "': written with a " + std::to_string(h.scalarBytes) +
                          "-byte scalar, loading needs " + std::to_string(scalarBytes));
  const std::size_t body = all.size() - sizeof h;
  if (body < h.payloadBytes)
    throw CheckpointError("romrl checkpoint '" + path + "': truncated (" + std::to_string(body) + " of " +
                          std::to_string(h.payloadBytes) + " payload bytes)");
  if (body > h.payloadBytes) throw CheckpointError("romrl checkpoint '" + path + "': trailing bytes after the payload");
  payload.assign(all.begin() + static_cast<std::ptrdiff_t>(sizeof h), all.end());
  if (fnv1a(payload.data(), payload.size()) != h.checksum)
    throw CheckpointError("romrl checkpoint '" + path + "': corrupt (checksum mismatch)");
  return h;
}

}  // namespace checkpoint
}  // namespace romrl::optim
