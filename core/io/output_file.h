// How camx writes files. Whole files go through a temporary file beside them and a rename, so a
// reader never sees half a file and a failed write (a full disk, a lost mount) leaves neither a
// torn file nor the temporary behind. Append-only files of lines (a sweep's episodes.csv, a
// training log) take whole lines only: a line that cannot be written completely is cut back off,
// so the file still ends with its last complete line. Every error names the file and the
// system's reason ("No space left on device").
//
// Durability (as SQLite's): a published file's bytes are fsynced before its rename, and its
// directory after it, so after a power loss the path holds the old file or the whole new one,
// never an empty or short one. Appended lines are synced where a reader relies on them
// (LineAppender::sync, before a training checkpoint names the log's episode).
#pragma once

#include <string>
#include <string_view>

#include "core/base/result.h"

namespace camx {

class AtomicFile {
 public:
  // opens PATH.tmp for writing (truncated)
  static Result<AtomicFile> create(const std::string& path);
  AtomicFile(AtomicFile&& o) noexcept;
  AtomicFile& operator=(AtomicFile&&) = delete;
  ~AtomicFile();  // removes the temporary file unless committed

  Status write(const void* data, size_t n);
  // closes the temporary file and renames it onto the path
  Status commit();

 private:
  AtomicFile(std::string path, int fd) : path_(std::move(path)), fd_(fd) {}
  void discard();
  std::string path_;
  int fd_ = -1;
};

// the whole file at once, atomically
Status write_file_atomic(const std::string& path, std::string_view bytes);

// A temporary file that another writer made (a PNG, an MP4) published as AtomicFile::commit
// does: its bytes synced, renamed onto path, the directory synced; on failure it is removed.
Status publish_file(const std::string& tmp, const std::string& path);

// fsync of a directory (a rename or a created file in it made durable)
Status sync_directory(const std::string& dir);

class LineAppender {
 public:
  // opens PATH for appending (created when absent)
  static Result<LineAppender> open(const std::string& path);
  LineAppender(LineAppender&& o) noexcept;
  LineAppender& operator=(LineAppender&&) = delete;
  ~LineAppender();

  // writes the text (one or more whole lines) completely, or cuts the file back to where it was
  // and says why
  Status append(std::string_view text);
  // the lines appended so far made durable (fsync)
  Status sync();

 private:
  LineAppender(std::string path, int fd) : path_(std::move(path)), fd_(fd) {}
  std::string path_;
  int fd_ = -1;
};

}  // namespace camx
