// `camx eval`: evaluate a CAM (or a baseline) on generated scenes, write episodes.csv and
// summary.csv.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace camx::cli {

struct EvalArgs {
  std::optional<std::string> scenario;  // YAML file; flags override its keys
  std::optional<std::string> env, setting, model, out, method;
  std::optional<int> agents, obstacles, size, cases, candidates, max_steps, threads;
  std::optional<double> density;
  std::optional<uint64_t> seed;
  bool quiet = false;
};

// returns the process exit code: 0 done, 2 bad input (nothing run), 1 a failure while writing
int run_eval(const EvalArgs& args);

}  // namespace camx::cli
