// `camx train` as a library call: a training config checked into one TrainConfig, then the run
// with its log, checkpoints and resume protocol (swarm envs) or its log and models (single-agent
// worlds).
#pragma once

#include <optional>
#include <string>

#include "cli/run/hooks.h"
#include "core/train/train.h"
#include "envs/registry.h"

namespace camx::run {

struct TrainRequest {
  std::string config;                    // the YAML file
  std::string out;                       // the run's directory
  std::optional<int> episodes, threads;  // override the config's
  bool resume = false;                   // continue the run in `out` from its last checkpoint
  bool force = false;                    // start over in an `out` that holds a run
};

struct TrainPlan {
  TrainRequest request;
  const World* world = nullptr;    // a swarm env or a single-agent world
  std::shared_ptr<const Env> env;  // the swarm env trained, with the config's robot description
  TrainConfig config;
  std::vector<std::string> warnings;  // about the inputs (a robot description's)
};

// reads and checks the config (every key's range, the env, the validation scenes)
Result<TrainPlan> plan_train(const TrainRequest& request);

// runs it; the log row of every round goes to out/train_log.csv, validations write
// model.safetensors (best), checkpoint.safetensors (latest) and state.safetensors (resume)
RunStatus run_train(const TrainPlan& plan, const RunHooks& hooks, std::string& report);

// "episodes 400/14000  5.9 episodes/s  unsafe ...  ETA 2306s"
std::string train_progress_text(int episode, int episodes, double rate, double unsafe,
                                double success, double loss, double lr);

}  // namespace camx::run
