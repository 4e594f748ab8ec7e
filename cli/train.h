// `camx train CONFIG.yaml --out DIR`: train a CAM with Algorithm 1.
#pragma once

#include <optional>
#include <string>

namespace camx::cli {

struct TrainArgs {
  std::string config;
  std::string out;
  std::optional<int> episodes, threads;  // override the config's
  bool quiet = false;
};

int run_train(const TrainArgs& args);

}  // namespace camx::cli
