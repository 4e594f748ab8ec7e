// `camx bench`: performance figures measured in one run, as ratios against baselines.
#pragma once

#include <optional>
#include <string>

namespace camx::cli {

struct BenchArgs {
  std::optional<std::string> model;  // default: camx's Car model, else the reference one
  bool json = false;
  bool quick = false;  // fewer steps and sizes, for a smoke test
  int threads = 0;     // 0: all cores
};

int run_bench(const BenchArgs& args);

}  // namespace camx::cli
