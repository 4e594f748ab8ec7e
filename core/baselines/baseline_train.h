// What the learned baselines' trainers share (MACBF-GNN, DDPG-GNN): the model being trained,
// the training scenes that buffered states refer to, validation of the actor on fixed scenes
// with the best checkpoint, the plateau scheduler on collisions + 100 (1 - success) as the
// reference's, and the pieces of their state files.
#pragma once

#include <map>
#include <memory>
#include <optional>

#include "core/policy/baseline_model.h"
#include "core/train/ring.h"
#include "core/train/train.h"
#include "core/train/train_loss.h"

namespace camx {

using RlAdam = AdamOf<RlNetParams<float>>;

// the potential-field actions the learned baselines explore with and MACBF imitates: the
// obstacles only, distances clipped at 0.1, 2000 candidates of (case seed, agent, step)
void reference_actions(const Env& env, const Episode& ep, const SwarmGraph& g, uint64_t case_seed,
                       int step, float* actions);

// the case seed of training episode k
uint64_t training_case_seed(const TrainConfig& cfg, int episode);

// a state of a training episode without its obstacles (those are the scene's): the agents and
// goals of one step, with what a trainer keeps of it in `rows` (n_agents rows of `width` floats
// each: actions, rewards, flags) and `next` (the state after the step, when kept)
struct StoredState {
  int scene = 0, n_agents = 0;
  std::vector<float> state, goal, rows, next;
};

class BaselineTrainer : public Trainer {
 public:
  // residual: the actor's scale on the nominal action (BaselineModel::residual)
  BaselineTrainer(const Env& env, const TrainConfig& cfg, const LearnedMethod& method,
                  float residual);
  bool done() const override { return episode_ >= cfg_.episodes; }
  int episode() const override { return episode_; }
  std::optional<ValidationSummary> best_summary() const override;
  TensorFile best_model_file() const override;
  TensorFile last_model_file() const override;
  const BaselineModel& model() const { return model_; }
  BaselineModel best_model() const { return best_ ? best_model_ : model_; }
  const std::optional<Validation>& best_validation() const { return best_; }
  // the actor on the fixed validation scenes (a pure function of the weights)
  Validation validate() const;

 protected:
  // the scene of a training episode, made once (states in the buffers refer to it)
  const Episode& scene(int episode);
  // a stored state as an episode (its scene's obstacles) and its graph with goal edges
  void episode_of(const StoredState& s, bool next, Episode& ep, SwarmGraph& graph) const;
  // a validation when the episode count reaches a multiple of validate_every (or the end):
  // the best kept, the learning rate of both optimisers set by the plateau
  std::optional<Validation> maybe_validate();

  // state file pieces: the configuration, counters, networks, optimisers, scheduler and best
  // validation; a buffer of stored states
  TensorFile common_state(const std::string& format) const;
  void put_states(TensorFile& f, const std::string& prefix, const Ring<StoredState>& buf) const;
  // what a restore reads before it changes anything
  struct Staged {
    int episode = 0;
    BaselineModel model, best_model;
    RlAdam actor, critic;
    ReduceOnPlateau::State plateau;
    std::optional<Validation> best;
    std::map<int, std::shared_ptr<const Episode>> scenes;
  };
  Result<Staged> read_common(const TensorFile& f, const std::string& path,
                             const std::string& format) const;
  // a buffer of states of rows of `width` floats (and next states when `next`) from episodes
  // before the staged one; their scenes are remade into staged.scenes
  Status read_states(const TensorFile& f, const std::string& path, const std::string& prefix,
                     int width, bool next, Staged& staged, Ring<StoredState>& out) const;
  void commit(Staged&& staged);

  const Env& env_;
  TrainConfig cfg_;
  const LearnedMethod& method_;
  BaselineModel model_;
  RlAdam adam_actor_, adam_critic_;  // the critic's: DDPG's Q, MACBF's barrier
  std::map<int, std::shared_ptr<const Episode>> scenes_;
  ReduceOnPlateau plateau_;
  int episode_ = 0;
  std::optional<Validation> best_;
  BaselineModel best_model_;
};

}  // namespace camx
