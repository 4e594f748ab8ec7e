// Graph building and checks shared by the planar swarm envs (car, dynamic Dubins): neighbours
// within the observation radius in the plane, edge features written by the env.
#pragma once

#include <algorithm>
#include <cassert>

#include "core/base/env.h"

namespace camx {

// Every agent's incoming edges from agents and obstacles within spec.radius (strict), sorted by
// type then sender, without their features (g.features false). With z, agents are neighbours by
// 3-D distance (obstacles are vertical cylinders: distance in the plane).
void build_planar_topology(const EnvSpec& spec, const Episode& ep, const float* x, const float* y,
                           const float* z, SwarmGraph& g, EnvScratch& s);

// The features of g's edges at ep's state into out (n_edges x E): edge(type, receiver's state,
// sender (an agent's state, an obstacle's position), out) writes the E features of one edge.
template <class Edge>
void write_planar_features(const EnvSpec& spec, const Episode& ep, const SwarmGraph& g, float* out,
                           Edge edge) {
  constexpr int kMaxState = 16;
  const int S = spec.state_dim, E = spec.edge_dim;
  assert(S <= kMaxState);
  const float* ox = ep.obstacle_x();
  const float* oy = ep.obstacle_y();
  float r[kMaxState], t[kMaxState];
  for (int i = 0; i < g.n_agents; ++i) {
    for (int v = 0; v < S; ++v) r[v] = ep.var(v)[i];
    for (int e = g.offset[i]; e < g.offset[i + 1]; ++e) {
      const int j = g.source[e];
      const EdgeType type = static_cast<EdgeType>(g.type[e]);
      if (type == kAgentEdge) {
        for (int v = 0; v < S; ++v) t[v] = ep.var(v)[j];
      } else {
        t[0] = ox[j];
        t[1] = oy[j];
      }
      edge(type, r, t, out + static_cast<size_t>(e) * E);
    }
  }
}

// with_agent / with_obstacle: check_planar's danger split by what is within spec.danger_dist
void contacts_planar(const EnvSpec& spec, const Episode& ep, const float* x, const float* y,
                     const float* z, uint8_t* with_agent, uint8_t* with_obstacle, EnvScratch& s);

// The position part of an edge (every swarm env's layout): f[k] = s[k] - r[k] for k < dims,
// clipped to +-6 on goal edges, and its rows of the Jacobians (E x S; row `row` + k) when asked
// for: -1 to the receiver's position (0 where the clip holds), +1 to a sending agent's.
inline void edge_offset(EdgeType type, const float* r, const float* s, int dims, int S, int row,
                        float* f, float* dr, float* ds) {
  for (int k = 0; k < dims; ++k) {
    const float d = s[k] - r[k];
    const bool held = type == kGoalEdge && (d < -6.0f || d > 6.0f);
    f[row + k] = type == kGoalEdge ? std::clamp(d, -6.0f, 6.0f) : d;
    if (dr && !held) dr[(row + k) * S + k] = -1.0f;
    if (ds && type == kAgentEdge) ds[(row + k) * S + k] = 1.0f;
  }
}

// The planar envs' edge layout (car, dynamic Dubins), from explicit states (position first):
// agent edge [1, 0, 0, own_j, own_i, p_j - p_i], obstacle edge [0, 1, 0, own_i, o - p_i, 0...],
// goal edge [0, 0, 1, own_i, g - p_i clipped to +-6, 0...] (E floats); own(state, out, d_out)
// writes a state's n own features and, when d_out is given, their Jacobian (n x S). The edge
// Jacobians (E x S) with respect to the receiver r and the sending agent s when asked for.
template <class Own>
void planar_edge(int E, int S, int n, Own own, EdgeType type, const float* r, const float* s,
                 float* f, float* dr, float* ds) {
  std::fill(f, f + E, 0.0f);
  if (dr) std::fill(dr, dr + E * S, 0.0f);
  if (ds) std::fill(ds, ds + E * S, 0.0f);
  f[type] = 1.0f;
  const bool agent = type == kAgentEdge;
  const int self = agent ? 3 + n : 3, pos = self + n;
  if (agent) own(s, f + 3, ds ? ds + 3 * S : nullptr);
  own(r, f + self, dr ? dr + self * S : nullptr);
  edge_offset(type, r, s, 2, S, pos, f, dr, ds);
}

// danger: within spec.danger_dist of another agent or an obstacle; at_goal: within
// spec.goal_dist of the goal (both strict; with z, agents and goals by 3-D distance, obstacles
// in the plane)
void check_planar(const EnvSpec& spec, const Episode& ep, const float* x, const float* y,
                  const float* z, uint8_t* danger, uint8_t* at_goal, EnvScratch& s);

// depth: each agent's total penetration, the sum over the hazards of check_planar's danger of
// (spec.danger_dist - distance); 0 out of danger
void penetration_planar(const EnvSpec& spec, const Episode& ep, const float* x, const float* y,
                        const float* z, float* depth, EnvScratch& s);

}  // namespace camx
