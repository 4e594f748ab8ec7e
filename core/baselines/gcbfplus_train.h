// Training GCBF+: episodes of the current policy (the nominal action plus its residual, without
// noise), every state labelled by the nominal controller's look-ahead (unsafe) and by
// `safe_labels` (safe), at the episode's end, into a buffer of all states and, when some agent
// is unsafe, one of unsafe states; after each episode `updates`
// iterations of the GCBF+ loss on a batch of each, both networks learning at once; the CBF-QP
// targets from a target barrier averaged towards the barrier (tau 0.5) after each episode;
// validation, checkpoints and resume as the other baselines'.
#pragma once

#include "core/baselines/baseline_train.h"
#include "core/baselines/gcbfplus.h"

namespace camx {

// one row of a GCBF+ run's train_log.csv (after an episode and its updates)
struct GcbfLogRow {
  int episode = 0;
  GcbfTerms loss;  // mean over the iterations
  double lr = 0;
  double unsafe_rate = 0;   // the episode's agent-states in danger
  double labelled = 0;      // the episode's agent-states labelled unsafe by the look-ahead
  double success_rate = 0;
  size_t all = 0, unsafe = 0;  // buffer sizes
  std::optional<Validation> validation;
};

class GcbfTrainer : public BaselineTrainer {
 public:
  GcbfTrainer(const Env& env, const TrainConfig& cfg);
  GcbfLogRow round();
  const char* arch() const override { return "gcbfplus"; }
  std::string log_header() const override;
  RoundReport next_round() override;
  TensorFile state() const override;
  Status restore(const TensorFile& state, const std::string& path) override;
  const RlNetParams<float>& target() const { return target_; }
  GcbfLossParams loss_params() const;

 private:
  // one episode of the policy from ep (episode e) into the buffers, its figures into row
  void collect(int e, Episode ep, GcbfLogRow& row);
  // a stored state (rows: the nominal action, then the GcbfLabel) as the loss's sample
  GcbfSample sample_of(const StoredState& s) const;

  Ring<StoredState> all_, unsafe_;
  RlNetParams<float> target_;  // the barrier the CBF-QP targets are computed with
};

}  // namespace camx
