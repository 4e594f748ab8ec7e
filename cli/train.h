// `camx train CONFIG.yaml --out DIR [--resume]`: train a CAM with Algorithm 1.
#pragma once

#include <optional>
#include <string>

namespace camx::cli {

struct TrainArgs {
  std::string config;
  std::string out;
  std::optional<int> episodes, threads;  // override the config's
  bool resume = false;                   // continue the run in `out` from its last checkpoint
  bool force = false;                    // start over in an `out` that holds a run
  bool quiet = false;
};

int run_train(const TrainArgs& args);

}  // namespace camx::cli
