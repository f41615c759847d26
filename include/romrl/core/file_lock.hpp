#pragma once
// Durable file writes and an advisory lock on an output folder (POSIX; elsewhere the
// lock always succeeds and fsync is skipped).
//
//   FileLock lock(dir + "/.lock");  // flock(LOCK_EX | LOCK_NB); records this PID in the file
//   if (!lock.held()) … lock.holder() names the PID that holds it
//
// The kernel drops the lock when its holder exits, however it exits (SIGKILL included), so
// a stale lock file never blocks a resume.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#if __has_include(<fcntl.h>) && __has_include(<sys/file.h>) && __has_include(<unistd.h>)
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>
#define ROMRL_HAVE_POSIX_FILES 1
#endif

namespace romrl {

class FileLock {
 public:
  explicit FileLock(std::string path) : path_(std::move(path)) {
#ifdef ROMRL_HAVE_POSIX_FILES
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw std::runtime_error("cannot open the lock file " + path_ + ": " + std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      char buf[32] = {};
      const ssize_t n = ::pread(fd_, buf, sizeof buf - 1, 0);
      holder_ = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : "?";
      while (!holder_.empty() && (holder_.back() == '\n' || holder_.back() == ' ')) holder_.pop_back();
      ::close(fd_);
      fd_ = -1;
      return;
    }
    const std::string pid = std::to_string(::getpid()) + "\n";
    if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
      // The lock holds without the PID in it; only the message of a second process suffers.
    }
#endif
    held_ = true;
  }
  ~FileLock() {
#ifdef ROMRL_HAVE_POSIX_FILES
    if (fd_ >= 0) ::close(fd_);  // releases the lock; the file stays (removing it would race a new holder)
#endif
  }
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;

  bool held() const noexcept { return held_; }
  const std::string& holder() const noexcept { return holder_; }  // the other holder's PID, when !held()
  const std::string& path() const noexcept { return path_; }

 private:
  std::string path_, holder_;
  bool held_ = false;
#ifdef ROMRL_HAVE_POSIX_FILES
  int fd_ = -1;
#endif
};

namespace files {

// fflush + fsync of an open stdio file: its data is on the disk when this returns true.
inline bool sync(std::FILE* f) {
  if (std::fflush(f) != 0) return false;
#ifdef ROMRL_HAVE_POSIX_FILES
  if (::fsync(::fileno(f)) != 0) return false;
#endif
  return true;
}

// fsync of a folder, so that the renames and new files in it survive a power loss.
inline void syncDirectory(const std::string& dir) {
#ifdef ROMRL_HAVE_POSIX_FILES
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd >= 0) {
    (void)::fsync(fd);
    ::close(fd);
  }
#else
  (void)dir;
#endif
}

// Appends `text` and syncs it to the disk. Throws std::runtime_error naming the file and
// the reason (a full disk included); the bytes already there are left as they were.
inline void appendDurably(const std::string& path, const std::string& text) {
  std::FILE* f = std::fopen(path.c_str(), "ab");
  if (!f) throw std::runtime_error("cannot append to " + path + ": " + std::strerror(errno));
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size() && sync(f);
  const int err = errno;
  if (std::fclose(f) != 0 || !ok) throw std::runtime_error("cannot write " + path + ": " + std::strerror(err));
}

// Replaces `path` with `text` atomically and durably: a temporary file in the same folder,
// synced, then renamed over it. On failure the old file is untouched and the error says why.
inline void writeDurably(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw std::runtime_error("cannot write " + tmp + ": " + std::strerror(errno));
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size() && sync(f);
  const int err = errno;
  if (std::fclose(f) != 0 || !ok) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write " + path + ": " + std::strerror(err));
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot rename " + tmp + " to " + path + ": " + ec.message());
  }
}

}  // namespace files
}  // namespace romrl
