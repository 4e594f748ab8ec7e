// B episodes of one env stepped together, for callers that choose the actions themselves (the
// Python module's vector env): scenes of a setting drawn from case seeds, actions in; the next
// states, every agent's graph, the task's per-agent rewards and flags out. The slots step in
// parallel on the engine's workers; results do not depend on the thread count.
//
// Episodes restart as Gymnasium's vector envs do by default (next-step autoreset): a slot whose
// episode ended (terminated: the task says so, every agent at its goal; truncated: the step
// limit) starts its next episode at the following step(), ignoring that step's actions.
#pragma once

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

struct VectorEnvConfig {
  SceneParams scene;           // every slot's scene distribution (scene.agents agents each)
  int batch = 1;               // B
  int max_steps = 512;         // an episode is truncated after this many steps
  int threads = 0;             // 0: all cores
  const Task* task = nullptr;  // null: the setting's (task_of_setting)
  bool autoreset = true;       // false: step() on an ended episode is an error
};

class VectorEnv {
 public:
  // sizes are checked by the caller (batch >= 1, scene.agents >= 1)
  VectorEnv(const Env& env, const VectorEnvConfig& config);
  ~VectorEnv();
  VectorEnv(VectorEnv&&) noexcept;

  // B fresh episodes: slot b runs case seed seed + b, its next episodes seed + b + B,
  // seed + b + 2B, ...; an error names the case seed whose scene cannot be drawn
  Status reset(uint64_t seed);
  // the same with the given scenes (B of them, N agents each) instead of drawn ones; the slots'
  // next episodes are drawn as after reset(seed)
  Status reset(uint64_t seed, std::vector<Episode> scenes);
  // actions (B x N x A) => the next state of every slot (or its next episode); before a reset:
  // an error. features false: the graphs are left without their edge features (graph(b).features
  // false) for a caller that writes them into its own arrays (Env::write_features);
  // policy_actions and phi add them when they need them
  Status step(const float* actions, bool features = true);
  // the engine's choice of a method for the current states (B x N x A), as `camx eval` makes
  // it at the same case seed and step (model: the CAM methods'; null for the others)
  void policy_actions(const CamModel* model, const PolicyConfig& policy, float* actions);
  // the composed phi of n given actions (B x N x n x A) at the current states => out (B x N x n)
  void phi(const CamModel& model, const Method& method, const DecomposeLimits& limits,
           const float* actions, int n, float* out);

  int batch() const { return config_.batch; }
  int agents() const { return config_.scene.agents; }
  const Env& env() const { return env_; }
  bool started() const { return started_; }

  // slot b's current state and graph (its features left out after step(actions, false))
  const Episode& episode(int b) const;
  // the same episode, alive as long as the pointer is (its slot moves on at the next restart)
  std::shared_ptr<const Episode> shared_episode(int b) const;
  const SwarmGraph& graph(int b) const;
  // slot b at its current state: flags and rewards (N each), steps taken, its case seed
  const uint8_t* danger(int b) const;
  const uint8_t* at_goal(int b) const;
  const float* reward(int b) const;
  int steps(int b) const;
  uint64_t case_seed(int b) const;
  // the episode ended at this state (reported once; the next step() starts the next one)
  bool terminated(int b) const;
  bool truncated(int b) const;
  // the state is the first of an episode started by the last step() (or reset())
  bool restarted(int b) const;
  // the metrics of slot b's episode so far (its final ones when it has ended)
  EpisodeMetrics metrics(int b) const;

  // f(b) for every slot on the engine's workers (for callers that copy the slots' data)
  void for_each_slot(const std::function<void(int)>& f) const;

 private:
  struct Slot;
  Status start(Slot& s, int b, Episode* given = nullptr, bool features = true);
  void observe(Slot& s, bool features);
  void complete_graphs();

  const Env& env_;
  VectorEnvConfig config_;
  const Task* task_ = nullptr;
  uint64_t seed_ = 0;
  bool started_ = false;
  std::vector<std::unique_ptr<Slot>> slots_;   // (B)
  std::vector<PolicyScratch> policy_scratch_;  // (workers)
  std::vector<PhiScratch> phi_scratch_;        // (workers)
};

}  // namespace camx
