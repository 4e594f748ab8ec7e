// Training data of Algorithm 1 (SPEC section 7): labelled transitions, relabelling through
// backpropagation, bounded replay buffers and the mini-batches drawn from them.
#pragma once

#include <cstdint>
#include <deque>
#include <vector>

#include "core/base/result.h"
#include "core/base/rng.h"
#include "core/io/safetensors.h"
#include "core/nn/cam_backprop.h"
#include "core/train/ring.h"

namespace camx {

// One agent's state-action sample: its incoming graph at x_t and the action taken.
struct GraphSample {
  std::vector<float> feature;  // (n_edges x E)
  std::vector<uint8_t> type;   // (n_edges)
  std::vector<float> action;   // (A)
};

// One agent's steps of one episode, in order: sample t is (x_t, a_t).
struct AgentTrajectory {
  std::vector<GraphSample> samples;
  std::vector<uint8_t> danger;    // label of transition t: the next state x_{t+1} is in danger
  std::vector<uint8_t> feasible;  // some candidate at x_t was admissible
};

// The label of transition x_t -> x_{t+1}, 1 for danger: x_{t+1} is in danger. With recovery
// labels (a camx option, off in SPEC section 7), a transition from a danger state to one with a
// strictly lower total penetration (Env::penetration) is free: the agent is getting out.
inline uint8_t transition_label(bool next_danger, bool recovery, float depth_now,
                                float depth_next) {
  if (!next_danger) return 0;
  return recovery && depth_now > 0.0f && depth_next < depth_now ? 0 : 1;
}

// Relabelling through backpropagation, walking backwards: when the transition out of x_t is
// danger and x_t had no admissible candidate, the transition into x_t becomes danger too;
// this chains. Returns how many transitions were relabelled.
int relabel(AgentTrajectory& traj);
// the same on bare labels (danger and feasible of equal length)
int relabel(std::vector<uint8_t>& danger, const std::vector<uint8_t>& feasible);

// A bounded first-in first-out store of samples; the oldest are dropped when full.
using ReplayBuffer = Ring<GraphSample>;

// Pairs of consecutive free samples (x_t, a_t) -> (x_{t+1}, a_{t+1}), bounded the same way.
class PairBuffer {
 public:
  explicit PairBuffer(size_t capacity) : now_(capacity), next_(capacity) {}
  void push(GraphSample now, GraphSample next);
  size_t size() const { return now_.size(); }
  const GraphSample& now(size_t i) const { return now_.at(i); }
  const GraphSample& next(size_t i) const { return next_.at(i); }
  ReplayBuffer& now_buffer() { return now_; }
  ReplayBuffer& next_buffer() { return next_; }
  const ReplayBuffer& now_buffer() const { return now_; }
  const ReplayBuffer& next_buffer() const { return next_; }

 private:
  ReplayBuffer now_, next_;
};

// A buffer's samples in order as tensors `prefix.offset` (I64, n + 1 edge offsets),
// `prefix.feature` (F32, edges x E), `prefix.type` (I64, edges) and `prefix.action` (F32, n x A).
void put_buffer(TensorFile& file, const std::string& prefix, const ReplayBuffer& buffer,
                int edge_dim, int action_dim);
// The inverse: refills `buffer` (oldest first); a missing or inconsistent tensor is an error
// naming the file and key.
Status get_buffer(const TensorFile& file, const std::string& path, const std::string& prefix,
                  int edge_dim, int action_dim, ReplayBuffer& buffer);

// the samples picked (indices into a buffer) => one GraphBatch
GraphBatch make_graph_batch(const std::vector<const GraphSample*>& samples, int edge_dim,
                            int action_dim);

// up to n indices drawn uniformly with replacement from [0, size)
std::vector<size_t> draw_indices(size_t size, int n, Stream& rng);

}  // namespace camx
