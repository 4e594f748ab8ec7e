// Training MACBF-GNN (the learned baseline trained as a control barrier function): episodes of
// the actor without noise, every state into a danger or a free buffer, after each episode
// iterations of the MACBF loss on a batch of each, updating the barrier for `alternate`
// episodes and then the actor for as many; validation, checkpoints and resume as the CAM's
// trainer.
#pragma once

#include <deque>
#include <map>
#include <memory>
#include <optional>

#include "core/baseline_model.h"
#include "core/macbf.h"
#include "core/train.h"
#include "core/train_loss.h"

namespace camx {

// one row of a MACBF run's train_log.csv (after an episode and its updates)
struct MacbfLogRow {
  int episode = 0;
  MacbfTerms loss;          // mean over the iterations
  bool barrier = true;      // which network learned
  double lr = 0;
  double unsafe_rate = 0;   // the episode's agent-states in danger
  double success_rate = 0;
  size_t free = 0, danger = 0;  // buffer sizes
  std::optional<Validation> validation;
};

// one state in a buffer: the agents and goals of a state of training episode `scene` (its
// obstacles are the scene's), the reference actions and the danger flags
struct MacbfState {
  int scene = 0, n_agents = 0;
  std::vector<float> state, goal;  // as Episode::state, Episode::goal
  std::vector<float> reference;    // (n_agents x A)
  std::vector<uint8_t> danger;     // (n_agents)
};

using RlAdam = AdamOf<RlNetParams<float>>;

// the potential-field actions the learned baselines explore with and MACBF imitates: the
// obstacles only, distances clipped at 0.1, 2000 candidates of (case seed, agent, step)
void reference_actions(const Env& env, const Episode& ep, const SwarmGraph& g, uint64_t case_seed,
                       int step, float* actions);

class MacbfTrainer {
 public:
  MacbfTrainer(const Env& env, const TrainConfig& cfg);
  MacbfLogRow round();
  bool done() const { return episode_ >= cfg_.episodes; }
  int episode() const { return episode_; }
  const BaselineModel& model() const { return model_; }
  BaselineModel best_model() const;
  const std::optional<Validation>& best_validation() const { return best_; }
  Validation validate() const;
  TensorFile state() const;
  Status restore(const TensorFile& state, const std::string& path);

 private:
  // the training scene of an episode (its obstacles are shared by the buffers' states)
  std::shared_ptr<const Episode> scene(int episode) const;
  // one stored state as the loss's sample
  MacbfSample sample_of(const MacbfState& s) const;

  const Env& env_;
  TrainConfig cfg_;
  BaselineModel model_;
  RlAdam adam_actor_, adam_barrier_;
  std::deque<MacbfState> free_, danger_;
  mutable std::map<int, std::shared_ptr<const Episode>> scenes_;
  ReduceOnPlateau plateau_;
  int episode_ = 0;
  std::optional<Validation> best_;
  BaselineModel best_model_;
};

}  // namespace camx
