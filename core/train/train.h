// Training a CAM (Algorithm 1 of the paper with the reference's choices, SPEC section 7):
// rollouts of training-distribution scenes with exploration, labels from the next state,
// relabelling, replay buffers, and rounds of updates of the three-term loss.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/base/env.h"
#include "core/base/rng.h"
#include "core/engine/engine.h"
#include "core/nn/cam_model.h"
#include "core/policy/method.h"
#include "core/train/param_io.h"
#include "core/train/replay.h"
#include "core/train/train_config.h"
#include "core/train/train_loss.h"
#include "core/train/trainer.h"

namespace camx {

// the configuration values a run's state depends on, as (key, value) pairs (all but episodes
// and threads)
std::vector<std::pair<std::string, std::string>> config_fingerprint(const TrainConfig& cfg);

// the evaluation policy on the fixed validation scenes
struct Validation {
  int episode = 0;
  double unsafe_rate = 0;   // 1 - mean safety rate
  double success_rate = 0;  // mean
  double reward = 0;        // mean
  bool best = false;        // the best so far: lowest unsafe rate, ties to the higher reward
  double collisions = 0;    // mean (agent, state) pairs in danger per episode
};

// the engine's config of a validation of `method` on the config's fixed scenes, and its
// results as a Validation (an error counts as unsafe)
EvalConfig validation_config(const TrainConfig& cfg, const Method& method);
Validation validation_of(Result<std::vector<EpisodeResult>> results, int episode);

// What every trainer's state file holds alike: the format and configuration, the plateau
// scheduler's memory, the best validation; and the rule that makes a validation the best.
void put_state_header(TensorFile& f, const std::string& format, const TrainConfig& cfg);
void put_plateau(TensorFile& f, const ReduceOnPlateau& plateau);
ReduceOnPlateau::State get_plateau(StateMeta& meta);
void put_best(TensorFile& f, const std::optional<Validation>& best);
std::optional<Validation> get_best(StateMeta& meta);
// a validation's measure under a selection (lower is better)
double selection_score(const Validation& v, Selection s);
// the lowest selection score, ties to the higher reward
bool better_than(const Validation& v, const std::optional<Validation>& best,
                 Selection s = Selection::kSafety);

// one training episode's outcome
struct RolloutStats {
  int agents = 0, steps = 0;
  int64_t danger = 0;  // transitions labelled danger before relabelling
  int64_t relabelled = 0;
  int64_t transitions = 0;
  int64_t feasible = 0;  // states with some admissible candidate
  int successes = 0;
};

// one row of train_log.csv, after a round of updates
struct TrainLogRow {
  int episode = 0;
  LossTerms loss;  // mean over the round's updates
  double lr = 0;
  double unsafe_rate = 0;  // the round's episodes: danger transitions / transitions
  double success_rate = 0;
  int64_t relabelled = 0;
  double admissible_ratio = 0;           // feasible states / states
  std::optional<Validation> validation;  // when the round ended with one
};

// The action choice of a training rollout (SPEC section 7) among nc scored candidates: with
// probability `explore` a random admissible one (phi > tau), else the admissible one with the
// lowest cost (ties to the lower index); when none is admissible, with probability `explore` a
// random one, else the argmax of phi. `admissible` is filled with the admissible indices.
int choose_candidate(const float* phi, const float* cost, int nc, float tau, double explore,
                     Stream& rng, std::vector<int>& admissible);

// the distribution of a training episode's scene
const SceneParams& training_scene(const TrainConfig& cfg, int episode);

// Rolls out one training episode with the given model (full graphs, exploration) and returns
// every agent's trajectory, labelled and relabelled. Pure function of (model, config, episode).
std::vector<AgentTrajectory> rollout(const Env& env, const CamModel& model, const TrainConfig& cfg,
                                     int episode, RolloutStats& stats);

// a Validation as the run reports it
ValidationSummary summary_of(const Validation& v);
// a round's row of any trainer (its episode, rates, loss terms, lr and validation) with its
// train_log.csv row, as the run reports it
template <class Row>
RoundReport report_of(const Row& r, std::string log_row) {
  RoundReport rep{r.episode, r.unsafe_rate,      r.success_rate, r.loss.total(),
                  r.lr,      std::move(log_row), std::nullopt};
  if (r.validation) rep.validation = summary_of(*r.validation);
  return rep;
}
// a validation's cells of a train_log.csv row (with the mean collisions: the baselines'), or
// empty cells, '\n'-terminated
std::string validation_cells(const std::optional<Validation>& v, bool collisions);

class CamTrainer : public Trainer {
 public:
  CamTrainer(const Env& env, const TrainConfig& cfg);
  // runs the next round: update_every episodes in parallel, then the updates, then a
  // validation when the round reaches a multiple of validate_every (or the last episode)
  TrainLogRow round();
  bool done() const override { return episode_ >= cfg_.episodes; }
  int episode() const override { return episode_; }
  const char* arch() const override { return "cam-gnn"; }
  std::string log_header() const override;
  RoundReport next_round() override;
  std::optional<ValidationSummary> best_summary() const override;
  TensorFile best_model_file() const override;
  TensorFile last_model_file() const override;
  // the current weights (threshold 0, as the rollouts use them)
  const CamModel& model() const { return model_; }
  // the weights of the best validation so far (the current ones before any), with the
  // evaluation threshold
  CamModel best_model() const;
  const std::optional<Validation>& best_validation() const { return best_; }
  // runs the current weights on the validation scenes (a pure function of the weights)
  Validation validate() const;

  // everything a resumed run needs to continue exactly: weights, optimiser and scheduler,
  // replay buffers, counters, the best checkpoint, and the configuration it depends on
  TensorFile state() const override;
  // the inverse; a state written with another configuration (or damaged) is an error naming
  // the file and key, and leaves the trainer as it was
  Status restore(const TensorFile& state, const std::string& path) override;

 private:
  const Env& env_;
  TrainConfig cfg_;
  CamModel model_;
  CamParams<float> params_;
  Adam adam_;
  ReplayBuffer free_, danger_;
  PairBuffer pairs_;
  ReduceOnPlateau plateau_;
  int episode_ = 0;
  int round_ = 0;
  std::optional<Validation> best_;
  CamParams<float> best_params_;
};

}  // namespace camx
