// GCBF+ (the field's learned graph-CBF method) in camx: its labels by look-ahead, and its
// losses on camx's GNN body with the env's exact differentiable step.
#pragma once

#include <vector>

#include "core/base/env.h"
#include "core/base/graph.h"
#include "core/nn/baseline_net.h"

namespace camx {

// The look-ahead labels of a state: agent i is unsafe when, with every agent on its nominal
// action (core/policy/nominal.h), it is in a collision now or within `horizon` steps => (N).
// `nominal`: the agents' nominal actions at ep (N x A) when the caller has them; `now`: set to the
// agents' danger at ep itself when given.
std::vector<uint8_t> lookahead_unsafe(const Env& env, const Episode& ep, int horizon,
                                      const std::vector<float>* nominal = nullptr,
                                      std::vector<uint8_t>* now = nullptr);

// an agent's label in a stored state
enum GcbfLabel : uint8_t { kGcbfSafe = 0, kGcbfUnsafe = 1, kGcbfUnlabelled = 2 };

// The labels of an episode's states under `safe_labels: rollout` (the paper's code): agent i of
// state t stays unsafe when labelled so; it is safe when danger[t'][i] is 0 for every
// t <= t' <= t + horizon within the episode, and unlabelled otherwise. labels, danger: one
// (N) vector per state, in order.
void rollout_safe_labels(std::vector<std::vector<uint8_t>>& labels,
                         const std::vector<std::vector<uint8_t>>& danger, int horizon);

// One stored state of the GCBF+ buffers.
struct GcbfSample {
  Episode ep;                  // the state (agents, goals, obstacles)
  SwarmGraph graph;            // its graph, goal edges included
  std::vector<float> nominal;  // (N x A) every agent's nominal action
  std::vector<uint8_t> label;  // (N) each agent's GcbfLabel
};

// The paper's constants (eps its margins, alpha its class-K function alpha h) and the weights.
// h-dot is the barrier's change over one step divided by the time a step counts for (dt).
struct GcbfLossParams {
  float eps = 0.02f, alpha = 1.0f, dt = 0.1f;
  float qp_alpha = 1.0f;  // the class-K rate of the CBF-QP's condition
  float residual = 2.0f;  // the policy's action: clip(nominal + residual x tanh output)
  double action_coef = 1e-4, h_dot_coef = 0.2;
};

struct GcbfTerms {
  double unsafe = 0, safe = 0, h_dot = 0, action = 0;  // each term's mean, unweighted
  double sum = 0;  // unsafe + safe + h_dot_coef h_dot + action_coef action
  double total() const { return sum; }
  GcbfTerms& operator+=(const GcbfTerms& o) {
    unsafe += o.unsafe, safe += o.safe, h_dot += o.h_dot, action += o.action, sum += o.sum;
    slack += o.slack;
    return *this;
  }
  double slack = 0;  // mean slack of the CBF-QPs (how often their condition was relaxed)
};

// Agent i's CBF-QP action of a state under a barrier (GCBF+ uses the target barrier): the action
// nearest the nominal one with h-dot + qp_alpha h >= 0, h(x') linearised in agent i's action
// about every agent's nominal action (the others held at theirs), relaxed by a slack priced as
// the paper's QP (w = 10, p = 1000) => (N x A); slack (N) when given.
std::vector<float> cbf_qp_actions(const Env& env, const RlNetParams<float>& barrier,
                                  const GcbfSample& s, const GcbfLossParams& p,
                                  std::vector<float>* slack = nullptr);

// GCBF+'s loss over a batch: mean over unsafe agents relu(h + eps) + mean over safe ones
// relu(eps - h) + h_dot_coef x mean over agents relu(eps - h-dot - alpha h), h-dot from one step
// of the policy's actions through the env's differentiable step with the edge set held (for an
// unlabelled agent this term teaches the policy only, as the paper's code), +
// action_coef x mean over agents |nominal + residual pi(x) - u_qp|^2, u_qp the CBF-QP action of
// `target`. Gradients added into grad_cbf / grad_actor when given. Samples are processed in fixed
// chunks on up to `threads` workers (0: all); the result does not depend on the thread count.
GcbfTerms gcbfplus_loss(const Env& env, const RlNetParams<float>& cbf,
                        const RlNetParams<float>& target, const RlNetParams<float>& actor,
                        const std::vector<const GcbfSample*>& batch, const GcbfLossParams& p,
                        RlNetParams<float>* grad_cbf, RlNetParams<float>* grad_actor,
                        int threads = 1);

}  // namespace camx
