// Graph building and checks shared by the planar swarm envs (car, dynamic Dubins): neighbours
// within the observation radius in the plane, edge features written by the env.
#pragma once

#include <algorithm>

#include "core/env.h"

namespace camx {

// Every agent's incoming edges from agents and obstacles within spec.radius (strict), sorted by
// type then sender; agent_edge(i, j, out) and obstacle_edge(i, j, out) write the E features of
// the edge j -> i. With z, agents are neighbours by 3-D distance (obstacles are vertical
// cylinders: distance in the plane).
template <class AgentEdge, class ObstacleEdge>
void build_planar_graph(const EnvSpec& spec, const Episode& ep, const float* x, const float* y,
                        const float* z, SwarmGraph& g, EnvScratch& s, AgentEdge agent_edge,
                        ObstacleEdge obstacle_edge) {
  const int N = ep.n_agents, E = spec.edge_dim;
  const float* ox = ep.obstacle_x();
  const float* oy = ep.obstacle_y();
  const float r2 = spec.radius * spec.radius;
  s.agent_grid.build(x, y, N, spec.radius);
  g.n_agents = N;
  g.edge_dim = E;
  g.offset.assign(N + 1, 0);
  g.source.clear();
  g.type.clear();
  g.feature.clear();
  auto add = [&](int j, EdgeType type) {
    g.source.push_back(j);
    g.type.push_back(type);
    g.feature.resize(g.feature.size() + E, 0.0f);
    return g.feature.data() + g.feature.size() - E;
  };
  for (int i = 0; i < N; ++i) {
    s.neighbours.clear();
    s.agent_grid.for_each_near(x[i], y[i], [&](int j) {
      const float dx = x[j] - x[i], dy = y[j] - y[i], dz = z ? z[j] - z[i] : 0.0f;
      if (j != i && dx * dx + dy * dy + dz * dz < r2) s.neighbours.push_back(j);
    });
    std::sort(s.neighbours.begin(), s.neighbours.end());
    for (int j : s.neighbours) agent_edge(i, j, add(j, kAgentEdge));
    s.neighbours.clear();
    ep.obstacle_grid.for_each_near(x[i], y[i], [&](int j) {
      const float dx = ox[j] - x[i], dy = oy[j] - y[i];
      if (dx * dx + dy * dy < r2) s.neighbours.push_back(j);
    });
    std::sort(s.neighbours.begin(), s.neighbours.end());
    for (int j : s.neighbours) obstacle_edge(i, j, add(j, kObstacleEdge));
    g.offset[i + 1] = static_cast<int>(g.source.size());
  }
  g.n_edges = g.offset[N];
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
