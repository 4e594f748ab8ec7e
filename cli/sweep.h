// `camx sweep FILE --out DIR [--shard i/n]`, `camx check FILE`, `camx merge DIR... --out DIR`.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace camx::cli {

struct SweepArgs {
  std::string file;
  std::optional<std::string> out;  // else the file's `out`
  int shard = 1, shards = 1;       // run the jobs j with j % shards == shard - 1
  std::optional<int> threads;      // else the file's (results do not depend on it)
  bool force = false;              // move results of another scenario version aside
  bool quiet = false;
};

int run_sweep(const SweepArgs& args);
int run_check(const std::string& file);
int run_merge(const std::vector<std::string>& dirs, const std::string& out);

}  // namespace camx::cli
