// The learned baselines' networks (DDPG-GNN's actor and critic, MACBF-GNN's barrier and actor):
// the CAM's message-passing body over the agent's graph with a third edge type, the one
// goal -> agent edge, then a head MLP on h (actors, barrier) or on [h, a] (the critic), with
// tanh on the outputs for the DDPG actor. Reverse mode to the parameters, to the head's action
// input (the actor's loss goes through the critic) and to the edge features (MACBF's one-step
// loss goes through the next state's edges).
#pragma once

#include "core/base/env.h"
#include "core/base/graph.h"
#include "core/nn/gnn_backprop.h"

namespace camx {

inline constexpr int kRlEdgeTypes = 3;  // agent, obstacle, goal (EdgeType)

template <class T>
struct RlNetParams : GnnParams<T>, ParamSet<RlNetParams<T>> {
  int action_in = 0;    // A when the head reads the action (the critic), else 0
  int out = 0;          // outputs per graph
  bool squash = false;  // tanh on the outputs
  bool pool = false;    // the head also reads the max of h over the graph's group (its state)
  Mlp2T<T> head;        // (hidden [+ hidden] + action_in) -> hidden -> out

  int head_in() const { return this->hidden * (pool ? 2 : 1) + action_in; }

  // the arrays in the flat parameter layout: the body's, then the head's
  template <class P, class F>
  static void visit(P& p, F& f) {
    GnnParams<T>::visit_body(p, f);
    GnnParams<T>::visit_mlp(p.head, f);
  }
};

template <class T>
RlNetParams<T> cast_rl_net(const RlNetParams<float>& p);

// random weights (U(+-1/sqrt(fan_in)), as the CAM's)
RlNetParams<float> make_random_rl_net(int hidden, int layers, int edge_dim, int action_in, int out,
                                      bool squash, uint64_t seed, bool pool = false);

template <class T>
struct RlTape {
  GnnTape<T> body;
  MatT<T> in, pre;             // head input [h, pool, a] (G x head_in) and hidden pre-activation
  std::vector<int> pool_from;  // (G x H) with pooling: the graph whose h gave each pooled value
  MatT<T> y;                   // (G x out) the outputs (after tanh when squashed)
};

// The forward pass over a batch (one graph per agent, batch.action read when the head takes it).
template <class T>
RlTape<T> rl_record(const RlNetParams<T>& p, const GraphBatch& batch);

// outputs only (G x out)
template <class T>
MatT<T> rl_forward(const RlNetParams<T>& p, const GraphBatch& batch);

// From dL/dy (G x out): parameter gradients added into grad (unless it is null: only the
// inputs' gradients are then computed, and only as far back as they need); dL/d(action)
// (G x action_in) and dL/d(edge features) (N x E) when asked for.
template <class T>
void rl_backward(const RlNetParams<T>& p, const RlTape<T>& tape, const MatT<T>& dy,
                 RlNetParams<T>* grad, MatT<T>* daction = nullptr, MatT<T>* dfeature = nullptr);
template <class T>
void rl_backward(const RlNetParams<T>& p, const RlTape<T>& tape, const MatT<T>& dy,
                 RlNetParams<T>& grad, MatT<T>* daction = nullptr, MatT<T>* dfeature = nullptr) {
  rl_backward(p, tape, dy, &grad, daction, dfeature);
}

// The baselines' input: every agent's graph of `g` with its goal edge appended (last); false
// when the env has no goal edges.
bool add_goal_edges(const Env& env, const Episode& ep, const SwarmGraph& g, SwarmGraph& out);

// Appends every agent's graph of `g` (goal edges included) to `b` as one group (one state),
// the edge dimension taken from g.
void append_state(GraphBatch& b, const SwarmGraph& g);

// The graphs of agents first .. first + n - 1 of `g` (the env's graph, without goal edges), each
// with its goal edge appended, as a batch for the networks (the env must have goal edges).
GraphBatch goal_batch(const Env& env, const Episode& ep, const SwarmGraph& g, int first, int n);

}  // namespace camx
