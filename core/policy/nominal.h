// The nominal controller of the learned CBF methods (GCBF+): each agent's goal-seeking action
// with no regard for the others, from the env's preference.
#pragma once

#include <vector>

#include "core/base/env.h"

namespace camx {

// Agent i's nominal action (A values in [-1, 1]): the env's preferred action where the env
// knows it in closed form (Env::preferred_action: car, drone, ur5), else the lowest preference
// cost on a fixed lattice of the box (ties to the first point), the same for every call.
void nominal_action(const Env& env, const Episode& ep, int agent, float* out);

// every agent's nominal action => (N x A)
std::vector<float> nominal_actions(const Env& env, const Episode& ep);

// points per dimension of that lattice for an action dimension (201, 41, 13, then 7)
int nominal_lattice_points(int action_dim);

}  // namespace camx
