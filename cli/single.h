// The single-agent worlds (point, dubins-single) through the usual subcommands: `camx train`
// with an MLP CAM, `camx eval` with the forward-invariance statistics, `camx landscape` drawing
// the max-phi / min-phi / admissible-fraction maps.
#pragma once

#include <string>

#include "cli/eval.h"
#include "cli/landscape.h"
#include "cli/train.h"
#include "core/single_cam.h"

namespace camx::cli {

// the single-agent world an eval invocation (flags over its scenario file) names, or nullptr
// (also when the file cannot be read: the swarm path reports that)
const SingleWorld* single_world_of(const EvalArgs& args);

// a single-agent evaluation checked and ready to run
struct SinglePlan {
  const SingleWorld* world = nullptr;
  std::string model_path, out;
  MlpCam model;
  SingleRunOptions options;
  int cases = 100, threads = 0;
};
Result<SinglePlan> plan_single(const EvalArgs& args, const SingleWorld& world);

int run_single_train(const TrainArgs& args, const TrainConfig& cfg, const SingleWorld& world);
int run_single_eval(const EvalArgs& args, const SingleWorld& world);
int run_single_maps(const LandscapeArgs& args, const SingleWorld& world);

}  // namespace camx::cli
