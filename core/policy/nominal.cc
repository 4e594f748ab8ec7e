#include "core/policy/nominal.h"

#include <algorithm>
#include <vector>

#include "core/policy/candidates.h"

namespace camx {

int nominal_lattice_points(int action_dim) {
  return action_dim <= 1 ? 201 : action_dim == 2 ? 41 : action_dim == 3 ? 13 : 7;
}

namespace {

// one thread's lattice of the box (built once per action dimension) and its cost buffers
struct NominalScratch {
  int A = 0, n = 0;
  std::vector<float> cand, cost, err;
  uint8_t estimated = 0;
  PolicyScratch window;
};

NominalScratch& lattice(int A) {
  thread_local NominalScratch s;
  if (s.A == A) return s;
  const int k = nominal_lattice_points(A);
  s.A = A, s.n = 1;
  for (int d = 0; d < A; ++d) s.n *= k;
  s.cand.resize(static_cast<size_t>(s.n) * A);
  s.cost.resize(s.n);
  s.err.resize(s.n);
  for (int j = 0; j < s.n; ++j) {
    for (int d = 0, rest = j; d < A; ++d, rest /= k)
      s.cand[static_cast<size_t>(j) * A + d] =
          -1.0f + 2.0f * static_cast<float>(rest % k) / (k - 1);
  }
  return s;
}

}  // namespace

// The env's cheap estimate where it has one, then the costs that could be the lowest made exact
// (make_min_exact): the same point as the exact costs everywhere, ties to the first.
void nominal_action(const Env& env, const Episode& ep, int agent, float* out) {
  if (env.preferred_action(ep, agent, out)) return;
  const int A = env.spec().action_dim;
  NominalScratch& s = lattice(A);
  s.estimated = env.preference_estimate(ep, agent, s.cand.data(), s.n, s.cost.data(), s.err.data());
  if (s.estimated)
    make_min_exact(
        LazyCosts{env, ep, agent, A, s.n, s.cand.data(), s.cost.data(), s.err.data(), s.estimated},
        s.window);
  else
    env.preference(ep, agent, s.cand.data(), s.n, s.cost.data());
  const int best =
      static_cast<int>(std::min_element(s.cost.begin(), s.cost.end()) - s.cost.begin());
  std::copy_n(s.cand.begin() + static_cast<size_t>(best) * A, A, out);
}

std::vector<float> nominal_actions(const Env& env, const Episode& ep) {
  const int A = env.spec().action_dim;
  std::vector<float> u(static_cast<size_t>(ep.n_agents) * A);
  for (int i = 0; i < ep.n_agents; ++i)
    nominal_action(env, ep, i, u.data() + static_cast<size_t>(i) * A);
  return u;
}

}  // namespace camx
