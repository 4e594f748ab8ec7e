// `camx eval`: evaluate a CAM (or a baseline) on generated scenes, write episodes.csv and
// summary.csv.
#pragma once

#include <optional>
#include <string>

#include "core/cam_model.h"
#include "core/engine.h"
#include "core/env.h"
#include "core/scenario.h"
#include "render/swarm_view.h"

namespace camx::cli {

struct EvalArgs {
  std::optional<std::string> scenario;  // YAML file; flags override its keys
  EvalOptions flags;
  render::FrameOptions frames;  // of the video
  bool quiet = false;
};

// An evaluation checked and ready to run: the env, the loaded model, the engine's config.
struct EvalPlan {
  std::string env_name, setting, method, model, out, video;
  int video_case = 0;
  const Env* env = nullptr;
  std::shared_ptr<const Env> owned_env;  // an env built for this run (ur5 with --urdf)
  CamModel cam;
  bool needs_model = false;
  EvalConfig config;
};

// the scenario file's keys with the flags over them (nothing checked beyond the file's syntax)
Result<EvalOptions> merged_options(const EvalArgs& args);

// defaults <- scenario file <- flags, every value checked and the model loaded; nothing is run
// or written
Result<EvalPlan> plan_eval(const EvalArgs& args);

// runs case k of a plan (case seed seed + k) recording every state
Result<render::TraceFile> record_case(const EvalPlan& plan, int k);

// returns the process exit code: 0 done, 2 bad input (nothing run), 1 a failure while writing
int run_eval(const EvalArgs& args);

// the UR5 description a run draws (null for the other envs)
std::shared_ptr<const Robot> plan_robot(const EvalPlan& plan);

// a robot description from --urdf and --package-path (':'-separated), its warnings on stderr
Result<std::shared_ptr<const Robot>> load_arm(const std::string& urdf,
                                               const std::string& package_path,
                                               const std::string& who);

}  // namespace camx::cli
