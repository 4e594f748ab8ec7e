#include "core/baselines/gcbfplus.h"

#include <algorithm>

#include "core/baselines/cbf_qp.h"
#include "core/baselines/macbf.h"
#include "core/baselines/state_chunks.h"
#include "core/policy/nominal.h"

namespace camx {

std::vector<uint8_t> lookahead_unsafe(const Env& env, const Episode& ep, int horizon,
                                      const std::vector<float>* nominal,
                                      std::vector<uint8_t>* now) {
  const int N = ep.n_agents;
  std::vector<uint8_t> unsafe(N, 0), danger(N), at_goal(N);
  Episode run = ep;
  EnvScratch scratch;
  for (int t = 0;; ++t) {
    env.check(run, danger.data(), at_goal.data(), scratch);
    for (int i = 0; i < N; ++i) unsafe[i] |= danger[i];
    if (t == 0 && now) *now = danger;
    if (t == horizon) break;
    const std::vector<float> u = t == 0 && nominal ? *nominal : nominal_actions(env, run);
    env.step(run, u.data());
  }
  return unsafe;
}

void rollout_safe_labels(std::vector<std::vector<uint8_t>>& labels,
                         const std::vector<std::vector<uint8_t>>& danger, int horizon) {
  const int T = static_cast<int>(danger.size());
  if (T == 0) return;
  const size_t N = danger[0].size();
  // free[i]: states from t on (t included) that keep agent i out of danger, capped at horizon + 1
  std::vector<int> free(N, 0);
  for (int t = T - 1; t >= 0; --t) {
    for (size_t i = 0; i < N; ++i) {
      free[i] = danger[t][i] ? 0 : std::min(free[i] + 1, horizon + 1);
      if (labels[t][i] == kGcbfUnsafe) continue;
      // safe when every state of t .. t + horizon the episode has is free
      const bool safe = free[i] == std::min(horizon + 1, T - t);
      labels[t][i] = safe ? kGcbfSafe : kGcbfUnlabelled;
    }
  }
}

namespace {

constexpr float kSlackWeight = 10.0f, kSlackPrice = 1000.0f;

// agent i's own action gradient of its barrier value at the next state: the edges of its graph
// through their receiver's Jacobian (dfeature: dh_i / d(features of graph i's edges))
void own_gradient(const SwarmGraph& g, const NextEdges& ne, const float* dfeature, int i,
                  float* out) {
  const int E = ne.edge_dim, A = ne.action_dim;
  std::fill(out, out + A, 0.0f);
  for (int e = g.offset[i]; e < g.offset[i + 1]; ++e) {
    const float* df = dfeature + static_cast<size_t>(e) * E;
    const float* fr = ne.d_receiver.data() + static_cast<size_t>(e) * E * A;
    for (int k = 0; k < E; ++k)
      for (int c = 0; c < A; ++c) out[c] += df[k] * fr[k * A + c];
  }
}

struct Counts {
  int safe = 0, unsafe = 0, all = 0;
};

}  // namespace

std::vector<float> cbf_qp_actions(const Env& env, const RlNetParams<float>& barrier,
                                  const GcbfSample& s, const GcbfLossParams& p,
                                  std::vector<float>* slack) {
  const int A = env.spec().action_dim, N = s.ep.n_agents;
  const GraphBatch now = agent_graphs(s.graph);
  const MatT<float> h = rl_forward(barrier, now);
  NextEdges ne;
  std::vector<float> out = s.nominal;
  if (slack) slack->assign(N, 0.0f);
  if (!next_edges(env, s.ep, s.graph, s.nominal.data(), ne)) return out;
  GraphBatch next = now;
  next.feature = ne.feature;
  const RlTape<float> tape = rl_record(barrier, next);
  MatT<float> dfeat;
  const MatT<float> ones = MatT<float>::Ones(N, 1);
  rl_backward(barrier, tape, ones, static_cast<RlNetParams<float>*>(nullptr),
              static_cast<MatT<float>*>(nullptr), &dfeat);
  std::vector<float> g(A);
  for (int i = 0; i < N; ++i) {
    own_gradient(s.graph, ne, dfeat.data(), i, g.data());
    CbfQp qp;
    qp.nominal.assign(s.nominal.begin() + static_cast<size_t>(i) * A,
                      s.nominal.begin() + static_cast<size_t>(i + 1) * A);
    qp.slack_weight = kSlackWeight;
    qp.slack_price = kSlackPrice;
    // (h(x'(u0)) + g . (u - u0) - h) / dt + qp_alpha h >= -r
    double gu0 = 0;
    for (int c = 0; c < A; ++c) {
      qp.gradient.push_back(g[c] / p.dt);
      gu0 += static_cast<double>(qp.gradient[c]) * qp.nominal[c];
    }
    qp.bound = static_cast<float>(gu0 - (tape.y(i, 0) - h(i, 0)) / p.dt - p.qp_alpha * h(i, 0));
    const CbfQpSolution sol = solve_cbf_qp(qp);
    std::copy(sol.action.begin(), sol.action.end(), out.begin() + static_cast<size_t>(i) * A);
    if (slack) (*slack)[i] = sol.slack;
  }
  return out;
}

namespace {

// the terms of samples lo .. hi - 1 (divided by the whole batch's counts), the gradients added
// into gc (the barrier's, when given) and ga (the actor's, when given)
GcbfTerms chunk_loss(const Env& env, const RlNetParams<float>& cbf,
                     const RlNetParams<float>& target, const RlNetParams<float>& actor,
                     const std::vector<const GcbfSample*>& batch, size_t lo, size_t hi,
                     const Counts& n, const GcbfLossParams& p, RlNetParams<float>* gc,
                     RlNetParams<float>* ga) {
  const int A = env.spec().action_dim;
  GcbfTerms t;
  const StateChunk c = state_chunk(batch, lo, hi);
  const int G = c.now.n_graphs;
  const RlTape<float> hb = rl_record(cbf, c.now);
  const RlTape<float> pa = rl_record(actor, c.now);
  // the policy's actions (before and after the box) and the QP's
  std::vector<float> raw(static_cast<size_t>(G) * A), act(raw.size()), qp(raw.size());
  for (size_t k = lo; k < hi; ++k) {
    const GcbfSample& s = *batch[k];
    std::vector<float> slack;
    const std::vector<float> u = cbf_qp_actions(env, target, s, p, &slack);
    const size_t at = static_cast<size_t>(c.graph0[k - lo]) * A;
    std::copy(u.begin(), u.end(), qp.begin() + at);
    for (float r : slack) t.slack += r / n.all;
    for (int a = 0; a < s.ep.n_agents; ++a) {
      for (int d = 0; d < A; ++d) {
        const size_t j = at + static_cast<size_t>(a) * A + d;
        raw[j] = s.nominal[static_cast<size_t>(a) * A + d] + p.residual * pa.y(c.graph0[k - lo] + a, d);
        act[j] = std::clamp(raw[j], -1.0f, 1.0f);
      }
    }
  }
  // x': every sample's edges after one step of the policy's actions
  std::vector<NextEdges> ne;
  GraphBatch next;
  if (!step_chunk(env, batch, lo, hi, c, act.data(), ne, next)) return t;
  const RlTape<float> hn = rl_record(cbf, next);
  // dhn: h(x')'s gradient of every agent; dhn_w: of the labelled ones, which alone teach the
  // barrier's weights through the h-dot term
  MatT<float> dh = MatT<float>::Zero(G, 1), dhn = MatT<float>::Zero(G, 1),
              dhn_w = MatT<float>::Zero(G, 1), dpi = MatT<float>::Zero(G, A);
  bool unlabelled = false;
  const float hd = static_cast<float>(p.h_dot_coef), ac = static_cast<float>(p.action_coef);
  for (size_t k = lo; k < hi; ++k) {
    const GcbfSample& s = *batch[k];
    for (int a = 0; a < s.ep.n_agents; ++a) {
      const int i = c.graph0[k - lo] + a;
      const float h = hb.y(i, 0), h2 = hn.y(i, 0);
      const uint8_t label = s.label[a];
      if (label == kGcbfUnsafe) {
        if (h + p.eps > 0) t.unsafe += (h + p.eps) / n.unsafe, dh(i, 0) += 1.0f / n.unsafe;
      } else if (label == kGcbfSafe && p.eps - h > 0) {
        t.safe += (p.eps - h) / n.safe, dh(i, 0) -= 1.0f / n.safe;
      }
      unlabelled |= label == kGcbfUnlabelled;
      const float v = p.eps - (h2 - h) / p.dt - p.alpha * h;
      if (v > 0) {
        t.h_dot += v / n.all;
        dhn(i, 0) -= hd / (p.dt * n.all);
        if (label != kGcbfUnlabelled) {
          dhn_w(i, 0) = dhn(i, 0);
          dh(i, 0) += hd * (1.0f / p.dt - p.alpha) / n.all;
        }
      }
      for (int d = 0; d < A; ++d) {
        const size_t j = static_cast<size_t>(i) * A + d;
        const float r = raw[j] - qp[j];
        t.action += r * r / n.all;
        dpi(i, d) += ac * 2.0f * r * p.residual / n.all;
      }
    }
  }
  t.sum = t.unsafe + t.safe + p.h_dot_coef * t.h_dot + p.action_coef * t.action;
  if (gc) rl_backward(cbf, hb, dh, *gc);
  MatT<float> dfeat;
  if (!unlabelled) {
    if (gc || ga)
      rl_backward(cbf, hn, dhn, gc, static_cast<MatT<float>*>(nullptr), ga ? &dfeat : nullptr);
  } else {
    if (gc) rl_backward(cbf, hn, dhn_w, *gc);
    if (ga)
      rl_backward(cbf, hn, dhn, static_cast<RlNetParams<float>*>(nullptr),
                  static_cast<MatT<float>*>(nullptr), &dfeat);
  }
  if (ga) {
    // h(x') -> x' edges -> the executed actions (zero where the box clips) -> pi
    const std::vector<float> dact = chunk_action_gradient(batch, lo, hi, c, ne, dfeat, A);
    for (int i = 0; i < G; ++i) {
      for (int d = 0; d < A; ++d) {
        const size_t j = static_cast<size_t>(i) * A + d;
        if (raw[j] > -1.0f && raw[j] < 1.0f) dpi(i, d) += p.residual * dact[j];
      }
    }
    rl_backward(actor, pa, dpi, *ga);
  }
  return t;
}

}  // namespace

GcbfTerms gcbfplus_loss(const Env& env, const RlNetParams<float>& cbf,
                        const RlNetParams<float>& target, const RlNetParams<float>& actor,
                        const std::vector<const GcbfSample*>& batch, const GcbfLossParams& p,
                        RlNetParams<float>* grad_cbf, RlNetParams<float>* grad_actor,
                        int threads) {
  Counts n;
  for (const GcbfSample* s : batch) {
    for (uint8_t l : s->label) {
      if (l == kGcbfUnsafe) ++n.unsafe;
      if (l == kGcbfSafe) ++n.safe;
    }
    n.all += s->ep.n_agents;
  }
  return sum_chunks<GcbfTerms>(
      batch.size(), threads, cbf, grad_cbf, actor, grad_actor,
      [&](size_t lo, size_t hi, RlNetParams<float>* gc, RlNetParams<float>* ga) {
        return chunk_loss(env, cbf, target, actor, batch, lo, hi, n, p, gc, ga);
      });
}

}  // namespace camx
