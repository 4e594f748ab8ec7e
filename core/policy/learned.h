// The learned baselines' common shape (DDPG-GNN, MACBF-GNN, GCBF+): an actor network on the
// graph with goal edges whose clipped output (GCBF+, and a DDPG-GNN model trained with key
// residual: on top of the nominal action) is the action, and a second network trained beside it
// (DDPG: the critic Q(x, a); MACBF and GCBF+: the barrier h(x)), both in a model file of their
// own.
#pragma once

#include "core/policy/method.h"

namespace camx {

class LearnedMethod : public Method {
 public:
  ModelKind model_kind() const override { return ModelKind::kBaseline; }
  const LearnedMethod* learned() const override { return this; }
  Status applies(const EnvSpec& spec) const override;
  void act(const ActInput& in, int first, int n, PolicyScratch& s, float* actions,
           ActionChoice* choices) const override;

  // the second network's name in files and messages: "critic" or "barrier"
  virtual const char* second_network() const = 0;
  // the networks' shapes: whether the actor squashes its output (tanh), whether the second
  // network reads the action and pools over the agents of its state
  virtual bool actor_squashes() const = 0;
  virtual bool second_reads_action() const = 0;
  virtual bool second_pools() const = 0;
  // > 0: the actor's output is a residual on the nominal controller (core/policy/nominal.h),
  // the action clip(nominal + scale x output) (GCBF+: 2); 0: the action is the clipped output.
  // A model's own (BaselineModel::residual) starts here and may differ (DDPG's key residual).
  virtual float residual_scale() const { return 0.0f; }
};

// the learned baseline of a name (ddpg, macbf, gcbfplus), else null
const LearnedMethod* find_learned_method(const std::string& name);

// "ddpg, macbf or gcbfplus": the learned baselines' names, for messages
const std::string& learned_method_names();

}  // namespace camx
