#include "core/io/dir_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

namespace camx {

std::string dir_lock_file(const std::string& dir) {
  return (std::filesystem::path(dir) / ".camx-lock").string();
}

Result<DirLock> DirLock::acquire(const std::string& dir, const std::string& what) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return Error{"cannot create the output directory " + dir + ": " + ec.message()};
  const std::string file = dir_lock_file(dir);
  const int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) return Error{"cannot lock " + dir + ": cannot open " + file + ": " + strerror(errno)};
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    // the holder wrote its pid when it took the lock
    char buf[32] = {};
    const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
    ::close(fd);
    if (err != EWOULDBLOCK) return Error{"cannot lock " + dir + ": " + file + ": " + strerror(err)};
    std::string pid = n > 0 ? std::string(buf, static_cast<size_t>(n)) : "";
    while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
    return Error{dir + " is in use by another camx run (process " +
                 (pid.empty() ? std::string("unknown") : pid) +
                 "): one run writes a directory at a time; wait for it to finish or choose " +
                 "another output directory"};
  }
  const std::string me = std::to_string(::getpid()) + " " + what + "\n";
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, me.data(), me.size(), 0) < 0) {
    // the lock holds without the note of who holds it
  }
  return DirLock(fd);
}

DirLock::DirLock(DirLock&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }

DirLock::~DirLock() {
  if (fd_ >= 0) ::close(fd_);
}

}  // namespace camx
