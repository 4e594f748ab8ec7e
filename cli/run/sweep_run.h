// `camx sweep`, `camx check`, `camx merge` as library calls: a sweep file's episodes run into
// OUT/episodes.csv with a manifest, resumable after any interruption, shardable into n
// deterministic parts whose directories merge into the same bytes as one unsharded run.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "cli/run/hooks.h"
#include "cli/run/output.h"

namespace camx::run {

struct SweepRequest {
  std::string file;
  std::optional<std::string> out;  // else the file's `out`
  int shard = 1, shards = 1;       // run the jobs j with j % shards == shard - 1
  std::optional<int> threads;      // else the file's (results do not depend on it)
  bool force = false;              // move results of another scenario version aside
  // run again the episodes of the models whose files changed since they ran (their rows moved
  // aside, every other row kept); without it such a directory is refused
  bool rerun_changed = false;
};

// runs the request's missing episodes; stops (kInterrupted, every finished row kept) when
// hooks.progress->stop is set. When the run finishes, `episodes` (if given) holds the rows of
// episodes.csv as written: those of earlier sessions and this one's.
RunStatus run_sweep(const SweepRequest& request, const RunHooks& hooks, std::string& report,
                    Table* episodes = nullptr);
// the file read and checked, its models loaded and every scene generated; nothing run
RunStatus check_sweep(const std::string& file, std::string& report);
// shard directories of one sweep => one directory; the report says which episodes are still
// missing (by shard); with `complete` a merge that misses any fails and writes nothing
RunStatus merge_sweeps(const std::vector<std::string>& dirs, const std::string& out, bool complete,
                       std::string& report);

}  // namespace camx::run
