// One run per output directory. A run that writes a directory (an evaluation's --out, a sweep,
// a training run, a merge) holds an exclusive lock on DIR/.camx-lock for as long as it writes;
// a second run is refused naming the directory and the process that holds it. The lock is the
// kernel's (flock): it goes with the process, so a run killed by kill -9 leaves nothing to clean
// up, and a requeued cluster task takes it again.
#pragma once

#include <string>

#include "core/base/result.h"

namespace camx {

class DirLock {
 public:
  // creates dir when absent, then locks it; `what` names the run in the message ("camx train")
  static Result<DirLock> acquire(const std::string& dir, const std::string& what);
  DirLock(DirLock&& o) noexcept;
  DirLock& operator=(DirLock&&) = delete;
  ~DirLock();  // releases the lock (the file stays: removing it would race a third run)

 private:
  explicit DirLock(int fd) : fd_(fd) {}
  int fd_ = -1;
};

// the lock file of a directory
std::string dir_lock_file(const std::string& dir);

}  // namespace camx
