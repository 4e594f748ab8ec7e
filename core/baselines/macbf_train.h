// Training MACBF-GNN (the learned baseline trained as a control barrier function): episodes of
// the actor without noise, every state into a danger or a free buffer, after each episode
// iterations of the MACBF loss on a batch of each, updating the barrier for `alternate`
// episodes and then the actor for as many; validation, checkpoints and resume as the CAM's
// trainer.
#pragma once

#include "core/baselines/baseline_train.h"
#include "core/baselines/macbf.h"

namespace camx {

// one row of a MACBF run's train_log.csv (after an episode and its updates)
struct MacbfLogRow {
  int episode = 0;
  MacbfTerms loss;      // mean over the iterations
  bool barrier = true;  // which network learned
  double lr = 0;
  double unsafe_rate = 0;  // the episode's agent-states in danger
  double success_rate = 0;
  size_t free = 0, danger = 0;  // buffer sizes
  std::optional<Validation> validation;
};

class MacbfTrainer : public BaselineTrainer {
 public:
  MacbfTrainer(const Env& env, const TrainConfig& cfg);
  MacbfLogRow round();
  const char* arch() const override { return "macbf-gnn"; }
  std::string log_header() const override;
  RoundReport next_round() override;
  TensorFile state() const override;
  Status restore(const TensorFile& state, const std::string& path) override;

 private:
  // a stored state (rows: the reference action, then the danger flag) as the loss's sample
  MacbfSample sample_of(const StoredState& s) const;

  Ring<StoredState> free_, danger_;
};

}  // namespace camx
