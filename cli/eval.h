// `camx eval`: evaluate a CAM (or a baseline) on generated scenes, write episodes.csv and
// summary.csv.
#pragma once

#include <optional>
#include <string>

#include "core/scenario.h"

namespace camx::cli {

struct EvalArgs {
  std::optional<std::string> scenario;  // YAML file; flags override its keys
  EvalOptions flags;
  bool quiet = false;
};

// returns the process exit code: 0 done, 2 bad input (nothing run), 1 a failure while writing
int run_eval(const EvalArgs& args);

}  // namespace camx::cli
