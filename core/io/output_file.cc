#include "core/io/output_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace camx {

namespace {

std::string reason() { return std::strerror(errno); }

// every byte or the errno of the first failed write
bool write_all(int fd, const char* p, size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    if (w == 0) {
      errno = EIO;
      return false;
    }
    p += w;
    n -= static_cast<size_t>(w);
  }
  return true;
}

std::string tmp_of(const std::string& path) { return path + ".tmp"; }

std::string parent_of(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

// tmp (synced) renamed onto path, then the directory synced
Status rename_durably(const std::string& tmp, const std::string& path) {
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = reason();
    ::unlink(tmp.c_str());
    return Error{"cannot write " + path + ": cannot rename " + tmp + " onto it: " + why};
  }
  if (Status st = sync_directory(parent_of(path)); !st)
    return Error{"cannot write " + path + ": " + st.error().message};
  return Ok{};
}

}  // namespace

Status sync_directory(const std::string& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return Error{"cannot sync the directory " + dir + ": " + reason()};
  const bool ok = ::fsync(fd) == 0;
  const std::string why = ok ? "" : reason();
  ::close(fd);
  if (!ok) return Error{"cannot sync the directory " + dir + ": " + why};
  return Ok{};
}

Status publish_file(const std::string& tmp, const std::string& path) {
  const int fd = ::open(tmp.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return Error{"cannot write " + path + ": cannot reopen " + tmp + ": " + reason()};
  const bool synced = ::fsync(fd) == 0;
  const std::string why = synced ? "" : reason();
  ::close(fd);
  if (!synced) {
    ::unlink(tmp.c_str());
    return Error{"cannot write " + path + ": " + why + " (nothing written)"};
  }
  return rename_durably(tmp, path);
}

Result<AtomicFile> AtomicFile::create(const std::string& path) {
  const std::string tmp = tmp_of(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return Error{"cannot write " + path + ": cannot create " + tmp + ": " + reason()};
  return AtomicFile(path, fd);
}

AtomicFile::AtomicFile(AtomicFile&& o) noexcept : path_(std::move(o.path_)), fd_(o.fd_) {
  o.fd_ = -1;
}

AtomicFile::~AtomicFile() { discard(); }

void AtomicFile::discard() {
  if (fd_ < 0) return;
  ::close(fd_);
  ::unlink(tmp_of(path_).c_str());
  fd_ = -1;
}

Status AtomicFile::write(const void* data, size_t n) {
  if (fd_ < 0) return Error{"cannot write " + path_ + ": the file is already closed"};
  if (!write_all(fd_, static_cast<const char*>(data), n)) {
    const std::string why = reason();
    discard();
    return Error{"cannot write " + path_ + ": " + why + " (nothing written; the previous file, " +
                 "if any, is unchanged)"};
  }
  return Ok{};
}

Status AtomicFile::commit() {
  if (fd_ < 0) return Error{"cannot write " + path_ + ": the file is already closed"};
  const int fd = fd_;
  fd_ = -1;
  const std::string tmp = tmp_of(path_);
  const bool synced = ::fsync(fd) == 0;
  const std::string sync_why = synced ? "" : reason();
  if (::close(fd) != 0 || !synced) {
    const std::string why = synced ? reason() : sync_why;
    ::unlink(tmp.c_str());
    return Error{"cannot write " + path_ + ": " + why + " (nothing written)"};
  }
  return rename_durably(tmp, path_);
}

Status write_file_atomic(const std::string& path, std::string_view bytes) {
  auto f = AtomicFile::create(path);
  if (!f) return f.error();
  if (Status st = f->write(bytes.data(), bytes.size()); !st) return st;
  return f->commit();
}

Result<LineAppender> LineAppender::open(const std::string& path) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) return Error{"cannot append to " + path + ": " + reason()};
  return LineAppender(path, fd);
}

LineAppender::LineAppender(LineAppender&& o) noexcept : path_(std::move(o.path_)), fd_(o.fd_) {
  o.fd_ = -1;
}

LineAppender::~LineAppender() {
  if (fd_ >= 0) ::close(fd_);
}

Status LineAppender::sync() {
  if (fd_ < 0) return Error{"cannot sync " + path_ + ": the file is closed"};
  if (::fsync(fd_) != 0) return Error{"cannot sync " + path_ + ": " + reason()};
  return Ok{};
}

Status LineAppender::append(std::string_view text) {
  if (fd_ < 0) return Error{"cannot append to " + path_ + ": the file is closed"};
  struct stat st {};
  if (::fstat(fd_, &st) != 0) return Error{"cannot append to " + path_ + ": " + reason()};
  if (write_all(fd_, text.data(), text.size())) return Ok{};
  const std::string why = reason();
  // a torn line would be the file's last: cut it back off
  const bool cut = ::ftruncate(fd_, st.st_size) == 0;
  return Error{"cannot append to " + path_ + ": " + why +
               (cut ? " (the file keeps every line written before)"
                    : " (a partial last line may remain; the next run cuts it off)")};
}

}  // namespace camx
