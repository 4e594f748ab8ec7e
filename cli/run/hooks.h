// How a run of the run library talks to whoever started it: notes for the user, a live view of
// the engine's counters, frames drawn, and the exit status. The library prints nothing; the
// command line (cli/) turns these into stderr lines and exit codes, a test into assertions.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "core/engine/engine.h"

namespace camx::run {

// process exit codes of a run
enum Exit : int { kDone = 0, kFailed = 1, kBadInput = 2, kInterrupted = 130 };

// the end of a run: kDone, or a code and the message naming the file, key or flag
struct RunStatus {
  int code = kDone;
  std::string message;
  bool ok() const { return code == kDone; }
};
inline RunStatus bad_input(std::string message) { return {kBadInput, std::move(message)}; }
inline RunStatus failed(std::string message) { return {kFailed, std::move(message)}; }

struct RunHooks {
  // a line for the user (what runs, what was written, what was repaired)
  std::function<void(const std::string&)> note;
  // a warning (shown even when notes are not)
  std::function<void(const std::string&)> warning;
  // a live view of the engine's counters while `total` episodes (or cases) run; it ends when
  // the returned handle is released
  std::function<std::shared_ptr<void>(const EngineProgress&, int64_t total,
                                      const std::string& unit)>
      watch;
  // frames drawn of a video: (done, total)
  std::function<void(int, int)> frames;
  // a status line redrawn in place (training): its text, and whether the line ends there
  std::function<void(const std::string&, bool)> status;
  // the engine's counters and stop flag, owned by the caller (a signal handler may set stop);
  // null: the run keeps its own
  EngineProgress* progress = nullptr;

  void say(const std::string& s) const {
    if (note) note(s);
  }
  void warn(const std::string& s) const {
    if (warning) warning(s);
  }
  std::shared_ptr<void> watching(const EngineProgress& p, int64_t total,
                                 const std::string& unit) const {
    return watch ? watch(p, total, unit) : nullptr;
  }
};

}  // namespace camx::run
