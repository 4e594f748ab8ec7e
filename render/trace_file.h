// Episode trace files (format camx-trace-1, JSON): the scene and every state of one episode,
// written by sweeps and `camx eval --video`, read by `camx render`.
#pragma once

#include <string>

#include "core/base/result.h"
#include "core/engine/engine.h"

namespace camx::render {

struct TraceInfo {
  std::string env, setting, method, model;
  int point = -1;  // grid point of a sweep, -1 outside sweeps
  int case_index = 0;
  uint64_t case_seed = 0;
  EpisodeMetrics metrics;
};

struct TraceFile {
  TraceInfo info;
  EpisodeTrace trace;
};

// the JSON text of a trace (one line)
std::string trace_json(const TraceInfo& info, const EpisodeTrace& trace);

// Reads and checks a trace file; errors name the file and the key.
Result<TraceFile> read_trace(const std::string& path);

}  // namespace camx::render
