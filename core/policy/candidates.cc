#include "core/policy/candidates.h"

#include <algorithm>
#include <cstring>
#include <limits>

#include "core/base/rng.h"

namespace camx {

void sample_candidates(uint64_t case_seed, int agent, int step, int n, int action_dim, float* out) {
  Stream rng(case_seed, 0, agent, step, StreamPurpose::kCandidates);
  for (int i = 0; i < n * action_dim; ++i) out[i] = rng.uniform(-1.0f, 1.0f);
}

void make_candidates(const Env& env, const Episode& ep, bool preferred, uint64_t case_seed,
                     int agent, int step, int n, float* out) {
  const int A = env.spec().action_dim;
  sample_candidates(case_seed, agent, step, n, A, out);
  if (preferred) env.preferred_action(ep, agent, out + static_cast<size_t>(n - 1) * A);
}

void draw_candidates(const Env& env, const Episode& ep, bool preferred, uint64_t case_seed,
                     int step, int nc, int first, int n, PolicyScratch& s) {
  const int A = env.spec().action_dim;
  s.cand.resize(static_cast<size_t>(n) * nc * A);
  s.cost.resize(static_cast<size_t>(n) * nc);
  s.cost_err.resize(static_cast<size_t>(n) * nc);
  s.estimated.resize(n);
  for (int b = 0; b < n; ++b) {
    float* cand = s.cand.data() + static_cast<size_t>(b) * nc * A;
    float* cost = s.cost.data() + static_cast<size_t>(b) * nc;
    make_candidates(env, ep, preferred, case_seed, first + b, step, nc, cand);
    s.estimated[b] = env.preference_estimate(ep, first + b, cand, nc, cost,
                                             s.cost_err.data() + static_cast<size_t>(b) * nc);
    if (!s.estimated[b]) env.preference(ep, first + b, cand, nc, cost);
  }
}

LazyCosts lazy_costs(const Env& env, const Episode& ep, int nc, int first, int b,
                     PolicyScratch& s) {
  const int A = env.spec().action_dim;
  return LazyCosts{env,
                   ep,
                   first + b,
                   A,
                   nc,
                   s.cand.data() + static_cast<size_t>(b) * nc * A,
                   s.cost.data() + static_cast<size_t>(b) * nc,
                   s.cost_err.data() + static_cast<size_t>(b) * nc,
                   s.estimated[b]};
}

void make_window_exact(const LazyCosts& l, PolicyScratch& s) {
  const int m = static_cast<int>(s.window.size());
  s.window_cand.resize(static_cast<size_t>(m) * l.A);
  s.window_cost.resize(m);
  for (int k = 0; k < m; ++k)
    std::memcpy(s.window_cand.data() + static_cast<size_t>(k) * l.A,
                l.cand + static_cast<size_t>(s.window[k]) * l.A, sizeof(float) * l.A);
  l.env.preference(l.ep, l.agent, s.window_cand.data(), m, s.window_cost.data());
}

namespace {

// s.window = the candidates whose lower bound (value - err) is at most limit, made exact
void make_exact_below(const LazyCosts& l, float limit, PolicyScratch& s) {
  s.window.clear();
  for (int j = 0; j < l.nc; ++j)
    if (l.cost[j] - l.err[j] <= limit) s.window.push_back(j);
  make_window_exact(l, s);
  for (size_t k = 0; k < s.window.size(); ++k) l.cost[s.window[k]] = s.window_cost[k];
}

}  // namespace

void make_all_exact(const LazyCosts& l) {
  if (!l.estimated) return;
  l.env.preference(l.ep, l.agent, l.cand, l.nc, l.cost);
  l.estimated = 0;
}

void make_min_exact(const LazyCosts& l, PolicyScratch& s) {
  if (!l.estimated) return;
  float upper = std::numeric_limits<float>::infinity();
  for (int j = 0; j < l.nc; ++j) upper = std::min(upper, l.cost[j] + l.err[j]);
  make_exact_below(l, upper, s);
}

// The kScoreBlock lowest (cost, index) keys: with U the kScoreBlock-th lowest upper bound, a
// candidate whose lower bound is above U is above kScoreBlock exact costs, and so is its estimate.
void make_first_block_exact(const LazyCosts& l, PolicyScratch& s) {
  if (!l.estimated) return;
  if (l.nc <= kScoreBlock) return make_all_exact(l);
  // the kScoreBlock lowest upper bounds, sorted (a value enters only when it beats the largest)
  float low[kScoreBlock];
  std::fill(low, low + kScoreBlock, std::numeric_limits<float>::infinity());
  for (int j = 0; j < l.nc; ++j) {
    const float c = l.cost[j] + l.err[j];
    if (!(c < low[kScoreBlock - 1])) continue;
    int p = kScoreBlock - 1;
    for (; p > 0 && low[p - 1] > c; --p) low[p] = low[p - 1];
    low[p] = c;
  }
  make_exact_below(l, low[kScoreBlock - 1], s);
}

void emit_choice(int A, int nc, int b, const ActionChoice& c, const PolicyScratch& s,
                 float* actions, ActionChoice* choices) {
  std::memcpy(actions + static_cast<size_t>(b) * A,
              s.cand.data() + (static_cast<size_t>(b) * nc + c.candidate) * A, sizeof(float) * A);
  if (choices) choices[b] = c;
}

void emit_lowest_costs(int A, int nc, int n, const PolicyScratch& s, float* actions,
                       ActionChoice* choices) {
  for (int b = 0; b < n; ++b) {
    const float* cost = s.cost.data() + static_cast<size_t>(b) * nc;
    ActionChoice c;
    c.candidate = static_cast<int>(std::min_element(cost, cost + nc) - cost);
    c.admissible = true;
    emit_choice(A, nc, b, c, s, actions, choices);
  }
}

}  // namespace camx
