// Pieces shared by the camx subcommands: atomic file writes, the progress line, number formats.
#pragma once

#include <atomic>
#include <chrono>
#include <filesystem>
#include <functional>
#include <string>
#include <thread>

#include "core/engine.h"

namespace camx::cli {

// writes text to path through a temporary file and a rename, so a reader never sees half a
// file; false (and err) on failure
bool write_atomic(const std::filesystem::path& path, const std::string& text, std::string& err);

// 1h02m, 3m05s, 42s
std::string human_time(double seconds);

// "%.6f"
std::string fmt6(double v);

// progress(done, total) of frames for long renders: "<who>: frame 37/121" on stderr, redrawn in
// place on a terminal, at every tenth otherwise; nothing when quiet
std::function<void(int, int)> frame_progress(const std::string& who, bool quiet);

// The progress line on stderr: episodes done / total, agent-steps/s, elapsed, ETA; redrawn in
// place on a terminal, every 10 s otherwise.
class ProgressLine {
 public:
  ProgressLine(const EngineProgress& p, int64_t total, bool enabled, std::string unit = "cases");
  ~ProgressLine() { stop(); }
  void stop();

 private:
  void loop();
  void print(bool final);

  const EngineProgress& p_;
  int64_t total_;
  bool enabled_, tty_;
  std::string unit_;
  std::atomic<bool> done_{false};
  std::thread thread_;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
};

}  // namespace camx::cli
