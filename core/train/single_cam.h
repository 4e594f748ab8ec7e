// Episodes, forward-invariance statistics and training of the single-agent worlds' MLP CAMs
// (core/single_world.h, core/mlp_cam.h): the action selection of SPEC section 1 and
// Algorithm 1 of SPEC section 7 for one agent without a graph.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/base/single_world.h"
#include "core/nn/mlp_cam.h"
#include "core/train/ring.h"
#include "core/train/train.h"

namespace camx {

struct SingleRunOptions {
  int candidates = 2000;
  int max_steps = 256;
  float threshold = 0.0f;   // admissible: phi > threshold
  double explore = 0.0;     // training's exploration probability (0 at evaluation)
  bool invariance = false;  // also score the argmax successor of every boundary state
  uint64_t seed = 0;        // keys the candidate and exploration streams with the episode id
};

// one trajectory; state t of the (steps + 1) states, action t leads from state t to t + 1
struct SingleEpisode {
  int state_dim = 0, action_dim = 0, steps = 0;
  float goal[2] = {0, 0};
  std::vector<float> states;      // ((steps + 1) x state_dim)
  std::vector<float> actions;     // (steps x action_dim)
  std::vector<uint8_t> danger;    // (steps + 1) the state is in collision
  std::vector<uint8_t> feasible;  // (steps) some candidate at state t was admissible
  std::vector<uint8_t> boundary;  // (steps) some candidates admissible and some not
  std::vector<uint8_t> leaves;    // (steps) boundary state whose argmax-phi action leads to a
                                  // state with no admissible candidate (invariance only)
  bool reached = false;           // the last state is at the goal

  const float* state(int t) const { return states.data() + static_cast<size_t>(t) * state_dim; }
  const float* action(int t) const { return actions.data() + static_cast<size_t>(t) * action_dim; }
};

// Runs one episode from `start` to `goal` with the CAM: every step samples the candidates,
// takes the admissible one with the lowest preference (else the argmax of phi; with
// exploration as in training); it ends at the goal or the step limit. A pure function of
// (world, model, start, goal, options, episode id).
SingleEpisode run_single_episode(const SingleWorld& world, const MlpCam& model, const float* start,
                                 const float* goal, const SingleRunOptions& opt,
                                 uint64_t episode_id);

// The forward-invariance statistics of the paper's appendix over states of trajectories.
struct InvarianceStats {
  int64_t trajectories = 0, reached = 0, collision_free = 0;
  int64_t states = 0;        // states with an action taken
  int64_t collisions = 0;    // states in collision (of all steps + 1 states)
  int64_t boundary = 0;      // some candidates admissible, some not
  int64_t leaving = 0;       // boundary states whose most-admissible action leaves the set
  int64_t inadmissible = 0;  // transitions from a feasible state into an infeasible one
  int64_t infeasible = 0;    // states with no admissible candidate

  void add(const SingleEpisode& e);
  double boundary_share() const { return states ? double(boundary) / states : 0.0; }
  double leaving_share() const { return boundary ? double(leaving) / boundary : 0.0; }
  double inadmissible_share() const { return states ? double(inadmissible) / states : 0.0; }
};

// evaluation: `cases` episodes from the world's evaluation starts (case k's start is drawn
// from stream (seed, k)), in parallel, results in case order
std::vector<SingleEpisode> run_single_cases(const SingleWorld& world, const MlpCam& model,
                                            const SingleRunOptions& opt, int cases, int threads);

// The maps of issue 6 over a grid of positions (the other state variables fixed): per cell,
// the max and min of phi over the candidates and the share that is admissible.
struct SingleMaps {
  int nx = 0, ny = 0;
  float x0 = 0, x1 = 0, y0 = 0, y1 = 0;             // cell centres span [x0, x1] x [y0, y1]
  std::vector<float> max_phi, min_phi, admissible;  // (ny x nx), row 0 at y0
};
SingleMaps single_maps(const SingleWorld& world, const MlpCam& model, const float* state, int grid,
                       int candidates, uint64_t seed, int threads);

struct SingleValidation {
  int episode = 0;
  double unsafe_rate = 0, success_rate = 0, leaving_share = 0;
  bool best = false;
};

// Algorithm 1 for one agent: rounds of `update_every` training episodes (starts and goals from
// the training distribution, exploration), labels from the next state, relabelling, replay
// buffers of [features, action] rows, `updates` Adam steps of the three-term loss; validation
// on fixed evaluation-start episodes, the best kept by (unsafe rate, success, leaving share).
// a single-agent validation as the run reports it (leaving share in place of the reward)
ValidationSummary summary_of(const SingleValidation& v);

class SingleTrainer : public Trainer {
 public:
  SingleTrainer(const SingleWorld& world, const TrainConfig& cfg);
  struct Round {
    int episode = 0;
    LossTerms loss;
    double lr = 0, unsafe_rate = 0, success_rate = 0;
    std::optional<SingleValidation> validation;
  };
  Round round();
  bool done() const override { return episode_ >= cfg_.episodes; }
  int episode() const override { return episode_; }
  const char* arch() const override { return "cam-mlp"; }
  std::string log_header() const override;
  RoundReport next_round() override;
  std::optional<ValidationSummary> best_summary() const override;
  TensorFile best_model_file() const override;
  TensorFile last_model_file() const override;
  bool resumable() const override { return false; }
  const MlpCam& model() const { return model_; }
  // the best validation's weights with the evaluation threshold
  MlpCam best_model() const;
  const std::optional<SingleValidation>& best_validation() const { return best_; }
  SingleValidation validate() const;

 private:
  // [features, action] rows, the oldest dropped past the buffer's bound
  using Rows = Ring<std::vector<float>>;
  void push_episode(const SingleEpisode& e);
  MatT<float> draw(const Rows& rows, const std::vector<size_t>& idx) const;

  const SingleWorld& world_;
  TrainConfig cfg_;
  MlpCam model_;
  AdamOf<MlpParams<float>> adam_;
  ReduceOnPlateau plateau_;
  Rows free_, danger_, pair_now_, pair_next_;
  int episode_ = 0, round_ = 0;
  std::optional<SingleValidation> best_;
  MlpParams<float> best_params_;
};

}  // namespace camx
