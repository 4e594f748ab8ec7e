// An evaluation planned: a scenario file's keys with the flags over them, checked against the
// world they name, the model loaded, nothing run. One plan for any world: its EvalWorld, made
// once by plan_eval, is a swarm env's (the engine's EvalConfig) or a single-agent world's (its
// run options), and runs the evaluation and the landscape maps of its kind.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cli/run/hooks.h"
#include "core/base/env.h"
#include "core/engine/engine.h"
#include "core/io/scenario.h"
#include "core/nn/cam_model.h"
#include "core/nn/mlp_cam.h"
#include "core/policy/baseline_model.h"
#include "core/train/single_cam.h"
#include "render/swarm_view.h"

namespace camx::run {

struct EvalPlan;
struct EvalOutcome;       // eval_run.h
struct LandscapeRequest;  // landscape_run.h
struct SwarmEval;

// What a plan evaluates, whichever kind of world it is.
class EvalWorld {
 public:
  virtual ~EvalWorld() = default;
  // the model file the run reads ("" for a method without one)
  virtual const std::string& model_file() const = 0;
  // the episodes => outcome, and the files in plan.out (eval_run.cc, single_run.cc)
  virtual RunStatus run(const EvalPlan& plan, const RunHooks& hooks,
                        EvalOutcome& outcome) const = 0;
  // the landscape maps at the request's case and step (landscape_run.cc, single_run.cc)
  virtual RunStatus maps(const LandscapeRequest& request, const EvalPlan& plan,
                         const RunHooks& hooks, std::string& report) = 0;
  // the swarm env's evaluation, else null
  virtual SwarmEval* swarm() { return nullptr; }
  const SwarmEval* swarm() const { return const_cast<EvalWorld*>(this)->swarm(); }
};

// the most cases of an evaluation (the scenes of a Python VectorEnv too)
inline constexpr int kMaxCases = 1000000;

// what an evaluation is told: a scenario file, flags over its keys, the video's frames
struct EvalRequest {
  std::optional<std::string> scenario;  // YAML file; flags override its keys
  EvalOptions flags;
  render::FrameOptions frames;  // of the video
};

// a swarm env's evaluation: the env, the loaded model, the engine's config
struct SwarmEval : EvalWorld {
  const Env* env = nullptr;
  std::shared_ptr<const Env> owned_env;           // an env built for this run (a robot description)
  std::string setting, method, model;             // model: the file ("" for methods without one)
  CamModel cam;                                   // the CAM methods' model
  std::string threshold_source;  // how cam.threshold was chosen, when the model has several
  std::shared_ptr<const BaselineModel> baseline;  // the learned baselines' (config.policy.baseline)
  bool needs_model = false;  // the method reads a model file (a CAM or a baseline's)
  EvalConfig config;
  // the engine's CAM argument: the model for the CAM methods, else null
  const CamModel* cam_model() const { return config.policy.method->uses_cam() ? &cam : nullptr; }

  const std::string& model_file() const override { return model; }
  RunStatus run(const EvalPlan& plan, const RunHooks& hooks, EvalOutcome& outcome) const override;
  RunStatus maps(const LandscapeRequest& request, const EvalPlan& plan, const RunHooks& hooks,
                 std::string& report) override;
  SwarmEval* swarm() override { return this; }
};

// a single-agent world's evaluation
struct SingleEval : EvalWorld {
  const SingleWorld* world = nullptr;
  std::string model_path;
  MlpCam model;
  SingleRunOptions options;
  int cases = 100, threads = 0;

  const std::string& model_file() const override { return model_path; }
  RunStatus run(const EvalPlan& plan, const RunHooks& hooks, EvalOutcome& outcome) const override;
  RunStatus maps(const LandscapeRequest& request, const EvalPlan& plan, const RunHooks& hooks,
                 std::string& report) override;
};

struct EvalPlan {
  std::string env_name, out, video;
  int video_case = 0;
  render::FrameOptions frames;
  std::vector<std::string> warnings;  // about a robot description
  std::shared_ptr<EvalWorld> world;   // what is evaluated
  // the swarm env's evaluation, else null (a single-agent world)
  SwarmEval* swarm() { return world->swarm(); }
  const SwarmEval* swarm() const { return std::as_const(*world).swarm(); }
};

// the swarm env's evaluation of a plan, or an error naming `what` a single-agent world lacks
// ("an episode trace", ...)
Result<const SwarmEval*> swarm_of(const EvalPlan& plan, const std::string& what);

// scenarios/models/NAME under the first of the roots that has it ("." the working directory),
// else under the first root
std::string shipped_model_file(const std::string& name, const std::vector<std::string>& roots);

// a shipped model file, found from any working directory: the roots ".", then the source tree
// camx was built from (a copy in the working directory wins)
std::string shipped_model_file(const std::string& name);

// the scenario file's keys with the flags over them (nothing checked beyond the file's syntax)
Result<EvalOptions> merged_options(const EvalRequest& request);

// The engine's memory estimate of a run (core/engine.h) plus `extra` bytes against the memory
// limit (core/memory.h); workers as cfg.threads says
Status check_run_memory(const Env& env, const EvalConfig& cfg, int scenes_held, int traces,
                        uint64_t extra = 0);

// the buffers of drawing frames of these options (the image, the GL target, the encoder's)
uint64_t frame_bytes(const render::FrameOptions& o);

// defaults (the env's) <- scenario file <- flags, every value checked and the model loaded;
// nothing is run or written
Result<EvalPlan> plan_eval(const EvalRequest& request);

}  // namespace camx::run
