#include "core/policy/nominal.h"

#include <limits>
#include <vector>

namespace camx {

int nominal_lattice_points(int action_dim) {
  return action_dim <= 1 ? 201 : action_dim == 2 ? 41 : action_dim == 3 ? 13 : 7;
}

void nominal_action(const Env& env, const Episode& ep, int agent, float* out) {
  if (env.preferred_action(ep, agent, out)) return;
  const int A = env.spec().action_dim, k = nominal_lattice_points(A);
  int n = 1;
  for (int d = 0; d < A; ++d) n *= k;
  std::vector<float> cand(static_cast<size_t>(n) * A), cost(n);
  for (int j = 0; j < n; ++j) {
    for (int d = 0, rest = j; d < A; ++d, rest /= k)
      cand[static_cast<size_t>(j) * A + d] = -1.0f + 2.0f * static_cast<float>(rest % k) / (k - 1);
  }
  env.preference(ep, agent, cand.data(), n, cost.data());
  int best = 0;
  float lowest = std::numeric_limits<float>::infinity();
  for (int j = 0; j < n; ++j)
    if (cost[j] < lowest) lowest = cost[j], best = j;
  for (int d = 0; d < A; ++d) out[d] = cand[static_cast<size_t>(best) * A + d];
}

std::vector<float> nominal_actions(const Env& env, const Episode& ep) {
  const int A = env.spec().action_dim;
  std::vector<float> u(static_cast<size_t>(ep.n_agents) * A);
  for (int i = 0; i < ep.n_agents; ++i)
    nominal_action(env, ep, i, u.data() + static_cast<size_t>(i) * A);
  return u;
}

}  // namespace camx
