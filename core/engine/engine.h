// The batch engine: runs the episodes of an evaluation in parallel (episodes and, within a
// step, agents) with TBB. Results do not depend on the thread count.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "core/base/env.h"
#include "core/base/result.h"
#include "core/engine/metrics.h"
#include "core/engine/task.h"
#include "core/nn/cam_model.h"
#include "core/policy/method.h"

namespace camx {

struct EvalConfig {
  SceneParams scene;
  PolicyConfig policy;
  int cases = 100;
  uint64_t seed = 0;  // case k runs with case seed (seed + k)
  int max_steps = 512;
  int threads = 0;      // 0: all cores
  bool record = false;  // keep every state of each episode (EpisodeResult::trace)
  // what the agents are after: how goals move, the metrics, when an episode ends (null:
  // navigation; task_of_setting(scene.setting) gives the setting's)
  const Task* task = nullptr;
};

// Every state of one episode (for rendering): the scene, then per state the agents' variables
// and flags. State t is the one after t steps; the last is the final state.
struct EpisodeTrace {
  int n_agents = 0, n_obstacles = 0, state_dim = 0, pos_dim = 0;
  float map_size = 0;
  std::vector<float> goal;               // (pos_dim x n_agents)
  std::vector<float> obstacle;           // as Episode::obstacle
  std::vector<float> state;              // (states x state_dim x n_agents)
  std::vector<uint8_t> danger, at_goal;  // (states x n_agents)
  bool chase = false;                    // goals are the chased agents (the goal rows are not used)
  std::vector<int> slot;                 // as Episode::slot (UR5: each arm's base)
  int states() const { return n_agents > 0 ? static_cast<int>(danger.size()) / n_agents : 0; }
};

// An estimate of the memory of running cfg's episodes with `workers` workers: the scenes held at
// once (run_episodes holds all of its cases, run_cases one per worker), what the workers draw,
// the graphs and candidates they score, and `traces` recorded episodes of cfg.max_steps steps
struct EngineMemory {
  uint64_t scenes = 0, workers = 0, traces = 0;
  uint64_t total() const;
  std::string text() const;  // "scenes 1.2 GiB, workers 30 MiB, traces 0 bytes"
};
EngineMemory engine_memory(const Env& env, const EvalConfig& cfg, int scenes_held, int workers,
                           int traces);

struct EpisodeResult {
  uint64_t case_seed = 0;
  int agents = 0;
  int obstacles = 0;
  int steps = 0;
  EpisodeMetrics metrics;
  double wall_seconds = 0;
  std::shared_ptr<const EpisodeTrace> trace;  // with EvalConfig::record
};

// counters the caller may read from another thread while the engine runs, and a stop flag it
// may set: episodes in flight then end within one step and are not reported
struct EngineProgress {
  std::atomic<int64_t> agent_steps{0};
  std::atomic<int> cases_done{0};
  std::atomic<bool> stop{false};
};

// Generates every scene first (a scene that cannot be generated is an error before any episode
// runs), then runs all episodes. Results are in case order.
Result<std::vector<EpisodeResult>> run_episodes(const Env& env, const CamModel* model,
                                                const EvalConfig& config,
                                                EngineProgress* progress = nullptr);

// Runs given scenes (scene k with case seed first_case_seed + k); results in scene order.
std::vector<EpisodeResult> run_scenes(const Env& env, const CamModel* model,
                                      const EvalConfig& config, std::vector<Episode> scenes,
                                      uint64_t first_case_seed, EngineProgress* progress = nullptr);

// Runs the episodes of the given case seeds (each scene generated when its episode starts) and
// calls done(k, result) as episode k of the list finishes, from the worker that ran it, one
// call at a time. Returns an error naming the case when a scene cannot be generated (episodes
// already reported stay reported); stops early, without error, when progress->stop is set.
Status run_cases(const Env& env, const CamModel* model, const EvalConfig& config,
                 const std::vector<uint64_t>& case_seeds,
                 const std::function<void(size_t, const EpisodeResult&)>& done,
                 EngineProgress* progress = nullptr);

// f(i) for i in [0, n) on up to `threads` workers (0: all cores); for benchmarks and tools that
// need plain data parallelism outside the engine.
void parallel_indices(int n, int threads, const std::function<void(int)>& f);
// the same with the worker index (< worker_slots(threads)) for per-worker scratch
void parallel_workers(int n, int threads, const std::function<void(int i, int worker)>& f);
int worker_slots(int threads);

// One episode from a given scene, on the calling thread's arena (agents still in parallel).
EpisodeResult run_episode(const Env& env, const CamModel* model, const EvalConfig& config,
                          Episode ep, uint64_t case_seed, EngineProgress* progress = nullptr);

}  // namespace camx
