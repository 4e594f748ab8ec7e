// MACBF-GNN, the learned baseline trained as a barrier function (the pieces landed so far).
#pragma once

#include <vector>

#include "core/env.h"
#include "core/graph.h"

namespace camx {

// The next state's edges with the edge set held fixed: every edge of a graph recomputed from
// the agents' states after one differentiable step under `actions`, and the Jacobians of each
// edge's features with respect to its receiver's and (agent edges) its sender's action.
struct NextEdges {
  int edge_dim = 0, action_dim = 0;
  std::vector<float> feature;  // (n_edges x E)
  std::vector<float> d_receiver, d_sender;  // (n_edges x E x A) each; d_sender zero but for agent edges
};

// g: an env's graph of ep, goal edges included or not (a goal edge keeps its goal). False when
// the env has no differentiable step.
bool next_edges(const Env& env, const Episode& ep, const SwarmGraph& g, const float* actions,
                NextEdges& out);

// dL/d(next features) (n_edges x E) => dL/d(actions) (n_agents x A), added into d_actions
void next_edges_backward(const SwarmGraph& g, const NextEdges& ne, const float* d_feature,
                         float* d_actions);

}  // namespace camx
