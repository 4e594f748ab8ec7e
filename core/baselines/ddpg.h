// DDPG-GNN, the learned baseline trained by reward (the pieces landed so far).
#pragma once

#include <cstdint>
#include <vector>

#include "core/base/env.h"

namespace camx {

// each agent's distance from its position to its goal (pos_dim axes)
void goal_distances(const EnvSpec& spec, const Episode& ep, std::vector<float>& out);

// The reference's reward of each of n agents for one step: -10 for a contact with another
// agent, -10 for one with an obstacle (Env::contacts after the step), +10 x (d_t - d_{t+1}) of
// its distance to its goal, +10 when every agent is at its goal after the step, -0.1.
void ddpg_rewards(int n, const uint8_t* with_agent, const uint8_t* with_obstacle,
                  const float* dist_before, const float* dist_after, bool all_done, float* reward);

}  // namespace camx
