#include "core/macbf.h"

#include <algorithm>

namespace camx {

bool next_edges(const Env& env, const Episode& ep, const SwarmGraph& g, const float* actions,
                NextEdges& out) {
  const EnvSpec& spec = env.spec();
  const int N = ep.n_agents, S = spec.state_dim, A = spec.action_dim, E = spec.edge_dim;
  // every agent's next state and d(next)/d(action)
  std::vector<float> next(static_cast<size_t>(N) * S), jac(static_cast<size_t>(N) * S * A);
  std::vector<float> state(S);
  for (int i = 0; i < N; ++i) {
    for (int v = 0; v < S; ++v) state[v] = ep.var(v)[i];
    if (!env.step_agent(state.data(), actions + static_cast<size_t>(i) * A,
                        next.data() + static_cast<size_t>(i) * S, jac.data() + static_cast<size_t>(i) * S * A))
      return false;
  }
  const int n_edges = g.offset[N];
  out.edge_dim = E;
  out.action_dim = A;
  out.feature.assign(static_cast<size_t>(n_edges) * E, 0.0f);
  out.d_receiver.assign(static_cast<size_t>(n_edges) * E * A, 0.0f);
  out.d_sender.assign(static_cast<size_t>(n_edges) * E * A, 0.0f);
  std::vector<float> dr(static_cast<size_t>(E) * S), ds(static_cast<size_t>(E) * S);
  const float* ox = ep.obstacle_x();
  const float* oy = ep.obstacle_y();
  for (int i = 0; i < N; ++i) {
    const float* ri = next.data() + static_cast<size_t>(i) * S;
    const float* ji = jac.data() + static_cast<size_t>(i) * S * A;
    for (int e = g.offset[i]; e < g.offset[i + 1]; ++e) {
      const EdgeType type = static_cast<EdgeType>(g.type[e]);
      const int j = g.source[e];
      float fixed[3] = {0, 0, 0};  // an obstacle's position or the goal
      const float* sender = fixed;
      if (type == kAgentEdge) {
        sender = next.data() + static_cast<size_t>(j) * S;
      } else if (type == kObstacleEdge) {
        fixed[0] = ox[j], fixed[1] = oy[j];
      } else {
        for (int d = 0; d < spec.pos_dim; ++d) fixed[d] = ep.goal_dim(d)[i];
      }
      env.edge_features(type, ri, sender, out.feature.data() + static_cast<size_t>(e) * E, dr.data(),
                        type == kAgentEdge ? ds.data() : nullptr);
      // chain rule: (E x S) (S x A)
      float* fr = out.d_receiver.data() + static_cast<size_t>(e) * E * A;
      float* fs = out.d_sender.data() + static_cast<size_t>(e) * E * A;
      const float* jj = jac.data() + static_cast<size_t>(j) * S * A;
      for (int k = 0; k < E; ++k) {
        for (int v = 0; v < S; ++v) {
          const float a = dr[static_cast<size_t>(k) * S + v];
          const float b = type == kAgentEdge ? ds[static_cast<size_t>(k) * S + v] : 0.0f;
          for (int c = 0; c < A; ++c) {
            fr[k * A + c] += a * ji[v * A + c];
            if (type == kAgentEdge) fs[k * A + c] += b * jj[v * A + c];
          }
        }
      }
    }
  }
  return true;
}

void next_edges_backward(const SwarmGraph& g, const NextEdges& ne, const float* d_feature,
                         float* d_actions) {
  const int E = ne.edge_dim, A = ne.action_dim;
  for (int i = 0; i < g.n_agents; ++i) {
    for (int e = g.offset[i]; e < g.offset[i + 1]; ++e) {
      const float* df = d_feature + static_cast<size_t>(e) * E;
      const float* fr = ne.d_receiver.data() + static_cast<size_t>(e) * E * A;
      const float* fs = ne.d_sender.data() + static_cast<size_t>(e) * E * A;
      float* ai = d_actions + static_cast<size_t>(i) * A;
      float* aj = g.type[e] == kAgentEdge ? d_actions + static_cast<size_t>(g.source[e]) * A : nullptr;
      for (int k = 0; k < E; ++k) {
        for (int c = 0; c < A; ++c) {
          ai[c] += df[k] * fr[k * A + c];
          if (aj) aj[c] += df[k] * fs[k * A + c];
        }
      }
    }
  }
}

}  // namespace camx
