// Training DDPG-GNN (the learned baseline trained by reward): episodes of the potential field
// (the first warm-up episodes) or the actor with Gaussian noise, ending at any collision, when
// every agent is at its goal or at max_steps; every transition into a FIFO replay; every
// update_every episodes `updates` TD3-smoothed updates of the critic and then the actor on
// mini-batches of states, Polyak-averaged target networks; validation, checkpoints and resume
// as the CAM's trainer.
#pragma once

#include "core/baselines/baseline_train.h"

namespace camx {

struct DdpgTerms {
  double critic = 0, actor = 0;  // (Q - y)^2; -Q + 0.1 ||a||^2
  double total() const { return critic + actor; }
};

// one row of a DDPG run's train_log.csv (after a round of episodes and updates)
struct DdpgLogRow {
  int episode = 0;
  DdpgTerms loss;  // mean over the round's updates
  double lr = 0;
  double unsafe_rate = 0;  // the round's agents that collided
  double success_rate = 0;
  double reward = 0;       // mean over the round's episodes of the per-agent return
  bool warmup = false;     // the round explored with the potential field
  size_t transitions = 0;  // in the replay
  std::optional<Validation> validation;
};

// the reference's hyper-parameters that are no config keys
struct DdpgConstants {
  static constexpr double kDiscount = 0.95, kPolyak = 0.995;
  static constexpr double kTargetNoise = 0.2, kTargetClip = 0.5;
  static constexpr double kActionPenalty = 0.1;
};

// a residual actor's actions from its outputs y (G x A) in place: clip(nominal + residual y);
// unchanged for residual 0
void ddpg_actor_actions(const std::vector<float>& nominal, float residual, MatT<float>& y);

// The actor's objective on a batch (now: its states, the actions to be replaced) with outputs y
// (G x A): -mean Q(x, pi(x)) + 0.1 mean ||y||^2 through `critic`, pi(x) the actions of y (above)
// => its value and d/dy (through the clip: 0 where it binds); the passes timed on `clock`
double ddpg_actor_objective(const RlNetParams<float>& critic, const GraphBatch& now,
                            const MatT<float>& y, const std::vector<float>& nominal,
                            float residual, MatT<float>& dy, PhaseClock& clock);

class DdpgTrainer : public BaselineTrainer {
 public:
  DdpgTrainer(const Env& env, const TrainConfig& cfg);
  DdpgLogRow round();
  const char* arch() const override { return "ddpg-gnn"; }
  std::string log_header() const override;
  RoundReport next_round() override;
  TensorFile state() const override;
  Status restore(const TensorFile& state, const std::string& path) override;

  // one update on the given transitions (rows: actions, rewards, the finished flag) => the
  // losses; public for tests
  DdpgTerms update(const std::vector<const StoredState*>& batch, uint64_t noise_seed);

 private:
  struct Rollout {
    std::vector<StoredState> transitions;
    bool collided = false;
    int agents = 0, collided_agents = 0, successes = 0;
    double reward = 0;
  };
  Rollout rollout(int episode, const Episode& start) const;
  // a batch's states and next states as graphs, its actions, rewards and finished flags
  struct Batch {
    GraphBatch now, next;
    std::vector<float> reward, finished;
    std::vector<float> nominal, nominal_next;  // (G x A) a residual actor's nominal actions
  };
  Batch batch_of(const std::vector<const StoredState*>& batch) const;
  // Q'(x', pi'(x') + clipped noise) of the target networks, the noisy actions into next
  MatT<float> target_values(GraphBatch& next, const std::vector<float>& nominal,
                            uint64_t noise_seed) const;

  RlNetParams<float> target_actor_, target_critic_;
  Ring<StoredState> replay_;
  int round_ = 0;
};

}  // namespace camx
