#include "core/baselines/ddpg.h"

#include <cmath>

namespace camx {

void goal_distances(const EnvSpec& spec, const Episode& ep, std::vector<float>& out) {
  out.assign(ep.n_agents, 0.0f);
  for (int i = 0; i < ep.n_agents; ++i) {
    float d2 = 0.0f;
    for (int d = 0; d < spec.pos_dim; ++d) {
      const float v = ep.goal_dim(d)[i] - ep.var(d)[i];
      d2 += v * v;
    }
    out[i] = std::sqrt(d2);
  }
}

void ddpg_rewards(int n, const uint8_t* with_agent, const uint8_t* with_obstacle,
                  const float* dist_before, const float* dist_after, bool all_done, float* reward) {
  for (int i = 0; i < n; ++i) {
    reward[i] = -0.1f + 10.0f * (dist_before[i] - dist_after[i]) - (with_agent[i] ? 10.0f : 0.0f) -
                (with_obstacle[i] ? 10.0f : 0.0f) + (all_done ? 10.0f : 0.0f);
  }
}

}  // namespace camx
