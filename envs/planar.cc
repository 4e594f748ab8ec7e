#include "envs/planar.h"

namespace camx {

void check_planar(const EnvSpec& spec, const Episode& ep, const float* x, const float* y,
                  const float* z, uint8_t* danger, uint8_t* at_goal, EnvScratch& s) {
  const int N = ep.n_agents;
  const float* ox = ep.obstacle_x();
  const float* oy = ep.obstacle_y();
  const float d2 = spec.danger_dist * spec.danger_dist;
  const float g2 = spec.goal_dist * spec.goal_dist;
  s.agent_grid.build(x, y, N, spec.radius);
  for (int i = 0; i < N; ++i) {
    bool hit = false;
    s.agent_grid.for_each_near(x[i], y[i], [&](int j) {
      const float dx = x[j] - x[i], dy = y[j] - y[i], dz = z ? z[j] - z[i] : 0.0f;
      hit = hit || (j != i && dx * dx + dy * dy + dz * dz < d2);
    });
    ep.obstacle_grid.for_each_near(x[i], y[i], [&](int j) {
      const float dx = ox[j] - x[i], dy = oy[j] - y[i];
      hit = hit || dx * dx + dy * dy < d2;
    });
    danger[i] = hit ? 1 : 0;
    const float gx = x[i] - ep.goal_dim(0)[i], gy = y[i] - ep.goal_dim(1)[i];
    const float gz = z ? z[i] - ep.goal_dim(2)[i] : 0.0f;
    at_goal[i] = gx * gx + gy * gy + gz * gz < g2 ? 1 : 0;
  }
}

}  // namespace camx
