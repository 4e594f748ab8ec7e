#include "envs/planar.h"

#include <algorithm>
#include <cmath>

namespace camx {

namespace {

// every hazard (another agent, an obstacle) within spec.danger_dist of agent i => f(squared
// distance, whether it is an agent); agents by 3-D distance when z is given, obstacles in the
// plane. The agent grid must be built.
template <class F>
void for_each_hazard(const EnvSpec& spec, const Episode& ep, const float* x, const float* y,
                     const float* z, int i, const EnvScratch& s, F&& f) {
  const float* ox = ep.obstacle_x();
  const float* oy = ep.obstacle_y();
  const float d2 = spec.danger_dist * spec.danger_dist;
  s.agent_grid.for_each_near(x[i], y[i], [&](int j) {
    const float dx = x[j] - x[i], dy = y[j] - y[i], dz = z ? z[j] - z[i] : 0.0f;
    const float r2 = dx * dx + dy * dy + dz * dz;
    if (j != i && r2 < d2) f(r2, true);
  });
  ep.obstacle_grid.for_each_near(x[i], y[i], [&](int j) {
    const float dx = ox[j] - x[i], dy = oy[j] - y[i];
    const float r2 = dx * dx + dy * dy;
    if (r2 < d2) f(r2, false);
  });
}

}  // namespace

void build_planar_topology(const EnvSpec& spec, const Episode& ep, const float* x, const float* y,
                           const float* z, SwarmGraph& g, EnvScratch& s) {
  const int N = ep.n_agents;
  const float* ox = ep.obstacle_x();
  const float* oy = ep.obstacle_y();
  const float r2 = spec.radius * spec.radius;
  s.agent_grid.build(x, y, N, spec.radius);
  g.n_agents = N;
  g.edge_dim = spec.edge_dim;
  g.features = false;
  g.offset.assign(N + 1, 0);
  g.source.clear();
  g.type.clear();
  auto add = [&](EdgeType type) {
    std::sort(s.neighbours.begin(), s.neighbours.end());
    g.source.insert(g.source.end(), s.neighbours.begin(), s.neighbours.end());
    g.type.insert(g.type.end(), s.neighbours.size(), type);
  };
  for (int i = 0; i < N; ++i) {
    s.neighbours.clear();
    s.agent_grid.for_each_near(x[i], y[i], [&](int j) {
      const float dx = x[j] - x[i], dy = y[j] - y[i], dz = z ? z[j] - z[i] : 0.0f;
      if (j != i && dx * dx + dy * dy + dz * dz < r2) s.neighbours.push_back(j);
    });
    add(kAgentEdge);
    s.neighbours.clear();
    ep.obstacle_grid.for_each_near(x[i], y[i], [&](int j) {
      const float dx = ox[j] - x[i], dy = oy[j] - y[i];
      if (dx * dx + dy * dy < r2) s.neighbours.push_back(j);
    });
    add(kObstacleEdge);
    g.offset[i + 1] = static_cast<int>(g.source.size());
  }
  g.n_edges = g.offset[N];
}

void check_planar(const EnvSpec& spec, const Episode& ep, const float* x, const float* y,
                  const float* z, uint8_t* danger, uint8_t* at_goal, EnvScratch& s) {
  const float g2 = spec.goal_dist * spec.goal_dist;
  s.agent_grid.build(x, y, ep.n_agents, spec.radius);
  for (int i = 0; i < ep.n_agents; ++i) {
    bool hit = false;
    for_each_hazard(spec, ep, x, y, z, i, s, [&](float, bool) { hit = true; });
    danger[i] = hit ? 1 : 0;
    const float gx = x[i] - ep.goal_dim(0)[i], gy = y[i] - ep.goal_dim(1)[i];
    const float gz = z ? z[i] - ep.goal_dim(2)[i] : 0.0f;
    at_goal[i] = gx * gx + gy * gy + gz * gz < g2 ? 1 : 0;
  }
}

void penetration_planar(const EnvSpec& spec, const Episode& ep, const float* x, const float* y,
                        const float* z, float* depth, EnvScratch& s) {
  s.agent_grid.build(x, y, ep.n_agents, spec.radius);
  for (int i = 0; i < ep.n_agents; ++i) {
    float sum = 0.0f;
    for_each_hazard(spec, ep, x, y, z, i, s,
                    [&](float r2, bool) { sum += spec.danger_dist - std::sqrt(r2); });
    depth[i] = sum;
  }
}

void contacts_planar(const EnvSpec& spec, const Episode& ep, const float* x, const float* y,
                     const float* z, uint8_t* with_agent, uint8_t* with_obstacle, EnvScratch& s) {
  s.agent_grid.build(x, y, ep.n_agents, spec.radius);
  for (int i = 0; i < ep.n_agents; ++i) {
    with_agent[i] = with_obstacle[i] = 0;
    for_each_hazard(spec, ep, x, y, z, i, s,
                    [&](float, bool agent) { (agent ? with_agent : with_obstacle)[i] = 1; });
  }
}

}  // namespace camx
