// The learned baselines' model files (DDPG-GNN: actor and critic; MACBF-GNN: actor and barrier):
// both networks under `actor.` and `critic.` / `barrier.` in a safetensors file whose metadata
// names the method, the env and the sizes; the actor's deterministic action for evaluation.
#pragma once

#include <algorithm>
#include <map>
#include <string>

#include "core/base/env.h"
#include "core/base/graph.h"
#include "core/base/result.h"
#include "core/io/safetensors.h"
#include "core/nn/baseline_net.h"
#include "core/policy/learned.h"

namespace camx {

struct BaselineModel {
  const LearnedMethod* method = nullptr;  // ddpg, macbf or gcbfplus
  std::string env;
  int hidden = 0, layers = 0, edge_dim = 0, action_dim = 0;
  RlNetParams<float> actor;   // the policy: A outputs (DDPG: tanh-squashed)
  RlNetParams<float> critic;  // DDPG: Q(x, a), one output; MACBF, GCBF+: the barrier h(x)
  // > 0: the action is clip(nominal + residual x the actor's output), the actor a residual on
  // the nominal controller; 0: the clipped output. The method's (LearnedMethod::residual_scale)
  // unless the file's metadata 'residual' says otherwise (a DDPG-GNN run's `residual` key).
  float residual = 0;
  std::map<std::string, std::string> metadata;
  // the second network's name in files and messages: "critic" or "barrier"
  const char* second() const { return method->second_network(); }
};

// random networks of the method's shapes (seeded; the actor and the second network drawn apart)
BaselineModel make_random_baseline(const LearnedMethod& method, const EnvSpec& spec, int hidden,
                                   int layers, uint64_t seed);

TensorFile baseline_model_to_tensors(const BaselineModel& m);
// every key, dtype and shape against the metadata (method, env, hidden, layers, edge_dim,
// action_dim, residual when given), finite weights, no key outside the networks; errors name
// the file and key
Result<BaselineModel> baseline_model_from_tensors(const TensorFile& f, const std::string& path);
Result<BaselineModel> load_baseline_model(const std::string& path);

// "was trained for env 'drone' (edge_dim 20, action_dim 4), not for 'car' (...)", or a method
// that is not the model's
Status baseline_fits(const BaselineModel& m, const Method& method, const EnvSpec& spec);

// the action of an actor's output y for a nominal action u: clip(u + residual y) for a residual
// actor (residual > 0), else clip(y)
inline float actor_action(float y, float u, float residual) {
  return std::clamp(residual > 0 ? u + residual * y : y, -1.0f, 1.0f);
}

// The actor's actions of agents first .. first + n - 1 of graph g (the env's graph without goal
// edges), clipped to [-1, 1] => actions (n x A). A residual method adds the agents' nominal
// actions: `nominal` (n x A) when the caller has them, else computed here.
void baseline_actions(const Env& env, const BaselineModel& m, const Episode& ep,
                      const SwarmGraph& g, int first, int n, float* actions,
                      const float* nominal = nullptr);

}  // namespace camx
