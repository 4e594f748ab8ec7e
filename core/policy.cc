#include "core/policy.h"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>

#include "core/baseline_model.h"
#include "core/scenario.h"

namespace camx {

const char* method_name(Method m) {
  switch (m) {
    case Method::kCam:
      return "cam";
    case Method::kCamNoDecomp:
      return "cam-nodecomp";
    case Method::kGreedy:
      return "greedy";
    case Method::kPotentialField:
      return "potential-field";
    case Method::kDdpg:
      return "ddpg";
    case Method::kMacbf:
      return "macbf";
  }
  return "?";
}

Result<Method> parse_method(const std::string& name) {
  for (Method m : kMethods) {
    if (name == method_name(m)) return m;
  }
  return Error{"unknown method '" + name + "' (expected " + kMethodNames + ")"};
}

Status method_applies(Method m, const EnvSpec& spec) {
  if (m == Method::kPotentialField && !spec.positions_as_state)
    return Error{"the potential-field baseline works on positions; the " + spec.name +
                 " env's state is " + spec.state_kind + " (use greedy or a CAM)"};
  if ((m == Method::kDdpg || m == Method::kMacbf) && !spec.learned_baselines)
    return Error{std::string("the learned baseline ") + method_name(m) +
                 " needs goal edges and a "
                 "differentiable step, which the " +
                 spec.name +
                 " env does not have (car, "
                 "dubins and drone do)"};
  return Ok{};
}

Status method_applies(Method m, const EnvSpec& spec, int agents) {
  if (auto st = method_applies(m, spec); !st) return st;
  if (uses_model(m) && agents < spec.cam_min_agents)
    return Error{"a CAM needs at least " + std::to_string(spec.cam_min_agents) + " agents in the " +
                 spec.name + " env, got " + std::to_string(agents) + ": an agent sees its own " +
                 spec.state_kind +
                 " only through its edges to the other agents, so alone its graph is empty and "
                 "phi the same for all of its states (greedy runs with " +
                 std::to_string(agents) + ")"};
  return Ok{};
}

Status model_fits_env(const CamModel& m, const EnvSpec& spec) {
  return dims_fit_env(m.env, m.edge_dim, m.action_dim, spec);
}

Status dims_fit_env(const std::string& env, int edge_dim, int action_dim, const EnvSpec& spec) {
  if (env == spec.name && edge_dim == spec.edge_dim && action_dim == spec.action_dim) return Ok{};
  return Error{"was trained for env '" + env + "' (edge_dim " + std::to_string(edge_dim) +
               ", action_dim " + std::to_string(action_dim) + "), not for '" + spec.name +
               "' (edge_dim " + std::to_string(spec.edge_dim) + ", action_dim " +
               std::to_string(spec.action_dim) + ")"};
}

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

namespace {

// One agent's preference costs: the env's estimates (each within +-err of the exact cost)
// where it has them, made exact where a choice depends on them. A cost left estimated is
// provably not one the choice depends on, so every choice is the one the exact costs give.
struct LazyCosts {
  const Env& env;
  const Episode& ep;
  int agent, A, nc;
  const float* cand;   // (nc x A)
  float* cost;         // (nc)
  const float* err;    // (nc)
  uint8_t& estimated;  // 0: every cost exact
};

// the exact costs of the candidates s.window => s.window_cost
void make_window_exact(const LazyCosts& l, PolicyScratch& s) {
  const int m = static_cast<int>(s.window.size());
  s.window_cand.resize(static_cast<size_t>(m) * l.A);
  s.window_cost.resize(m);
  for (int k = 0; k < m; ++k)
    std::memcpy(s.window_cand.data() + static_cast<size_t>(k) * l.A,
                l.cand + static_cast<size_t>(s.window[k]) * l.A, sizeof(float) * l.A);
  l.env.preference(l.ep, l.agent, s.window_cand.data(), m, s.window_cost.data());
}

// s.window = the candidates whose lower bound (value - err) is at most limit, made exact
void make_exact_below(const LazyCosts& l, float limit, PolicyScratch& s) {
  s.window.clear();
  for (int j = 0; j < l.nc; ++j)
    if (l.cost[j] - l.err[j] <= limit) s.window.push_back(j);
  make_window_exact(l, s);
  for (size_t k = 0; k < s.window.size(); ++k) l.cost[s.window[k]] = s.window_cost[k];
}

void make_all_exact(const LazyCosts& l) {
  if (!l.estimated) return;
  l.env.preference(l.ep, l.agent, l.cand, l.nc, l.cost);
  l.estimated = 0;
}

// The lowest cost: a candidate whose lower bound is above the lowest upper bound cannot have it.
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

// one agent's candidates (nc x A) and costs (nc), its subgraphs' head rows z (S x H)
struct AgentView {
  const float* cand;
  const float* cost;
  const float* z;
  int S;
  const LazyCosts* lazy;  // made exact past the first block
};

// cand positions idx[0..n) => composed phi (n) over the agent's subgraphs; with tau given,
// stops as soon as no candidate of the block is admissible on the subgraphs so far and
// returns false (the refusing subgraph goes first next time, a pure speed heuristic)
bool score_candidates(const CamModel& m, const AgentView& v, const int* idx, int n,
                      const float* tau, PolicyScratch& s) {
  const int H = m.hidden, A = m.action_dim;
  // the block's actions, transposed (A x kScoreBlock), zero past n
  std::fill(s.ablock.begin(), s.ablock.end(), 0.0f);
  for (int j = 0; j < n; ++j) {
    for (int c = 0; c < A; ++c) {
      s.ablock[static_cast<size_t>(c) * kScoreBlock + j] =
          v.cand[static_cast<size_t>(idx[j]) * A + c];
    }
  }
  project_actions(m.field_wa.data(), H, A, s.ablock.data(), n, s.u.data());
  std::fill(s.phi_min.begin(), s.phi_min.begin() + n, std::numeric_limits<float>::infinity());
  for (int t = 0; t < v.S; ++t) {
    const int g = s.sub_order[t];
    score_block(v.z + static_cast<size_t>(g) * H, s.u.data(), m.field_w2.data(), m.field_b2, H, n,
                s.phi.data());
    int alive = 0;
    for (int j = 0; j < n; ++j) {
      s.phi_min[j] = std::min(s.phi_min[j], s.phi[j]);
      alive += s.phi_min[j] > (tau ? *tau : 0.0f);
    }
    if (tau && alive == 0) {
      std::rotate(s.sub_order.begin(), s.sub_order.begin() + t, s.sub_order.begin() + t + 1);
      return false;
    }
  }
  return true;
}

// a cost and an index => a key whose integer order is the (cost, index) order
uint64_t order_key(float cost, int index) {
  uint32_t b = std::bit_cast<uint32_t>(cost);
  b = (b & 0x80000000u) ? ~b : (b | 0x80000000u);
  return (static_cast<uint64_t>(b) << 32) | static_cast<uint32_t>(index);
}

// the indices of the (up to) kScoreBlock smallest keys above *after (all keys when after is
// null), in ascending key order => out; returns how many. One pass: a key enters the sorted
// buffer only when it beats the buffer's largest.
int smallest_block(const uint64_t* keys, int n, const uint64_t* after, int* out) {
  uint64_t buf[kScoreBlock];
  int count = 0;
  for (int j = 0; j < n; ++j) {
    const uint64_t k = keys[j];
    if (after && k <= *after) continue;
    if (count == kScoreBlock && k >= buf[kScoreBlock - 1]) continue;
    int p = count < kScoreBlock ? count++ : kScoreBlock - 1;
    while (p > 0 && buf[p - 1] > k) {
      buf[p] = buf[p - 1];
      --p;
    }
    buf[p] = k;
  }
  for (int i = 0; i < count; ++i) out[i] = static_cast<int>(buf[i] & 0xffffffffu);
  return count;
}

ActionChoice choose(const CamModel& m, const PolicyConfig& cfg, const AgentView& v,
                    PolicyScratch& s) {
  const int nc = cfg.candidates;
  const float tau = m.threshold;
  const auto better = [&](int a, int b) {
    return v.cost[a] < v.cost[b] || (v.cost[a] == v.cost[b] && a < b);
  };
  ActionChoice c;
  c.subgraphs = v.S;
  s.sub_order.resize(v.S);
  std::iota(s.sub_order.begin(), s.sub_order.end(), 0);
  s.order.resize(nc);

  if (cfg.early_exit) {
    // best preference first. The first block is the kScoreBlock smallest (cost, index) keys,
    // found in one pass; most agents stop there. Past it, the remaining keys are ordered in
    // blocks of doubling size (selection, then a sort of the block only).
    s.keys.resize(nc);
    for (int j = 0; j < nc; ++j) s.keys[j] = order_key(v.cost[j], j);
    s.bound.resize(nc);
    auto try_block = [&](int n) {
      const bool complete = score_candidates(m, v, s.order.data(), n, &tau, s);
      for (int j = 0; j < n; ++j) s.bound[s.order[j]] = s.phi_min[j];
      if (!complete) return false;
      for (int j = 0; j < n; ++j) {
        if (s.phi_min[j] > tau) {
          c.candidate = s.order[j];
          c.admissible = true;
          c.phi = s.phi_min[j];
          return true;
        }
      }
      return false;
    };
    const int n0 = smallest_block(s.keys.data(), nc, nullptr, s.order.data());
    if (try_block(n0)) return c;
    if (v.lazy->estimated) {
      make_all_exact(*v.lazy);
      for (int j = 0; j < nc; ++j) s.keys[j] = order_key(v.cost[j], j);
    }
    // the rest in exact (cost, index) order: a counting sort into buckets of cost ranges
    // (a monotone bucket function keeps buckets in cost order), each bucket sorted only when
    // the scan reaches it
    const uint64_t after = s.keys[s.order[n0 - 1]];
    const Eigen::Map<const Eigen::ArrayXf> costs(v.cost, nc);
    const float lo = costs.minCoeff(), hi = costs.maxCoeff();
    const int nb = std::clamp(nc / 8, 1, 4096);
    const float scale = hi > lo ? nb / (hi - lo) : 0.0f;
    auto bucket = [&](float cost) {
      const float f = (cost - lo) * scale;
      return f >= 0.0f ? (f < nb ? static_cast<int>(f) : nb - 1) : 0;
    };
    s.bucket_start.assign(nb + 1, 0);
    for (int j = 0; j < nc; ++j) {
      if (s.keys[j] > after) ++s.bucket_start[bucket(v.cost[j]) + 1];
    }
    for (int b = 0; b < nb; ++b) s.bucket_start[b + 1] += s.bucket_start[b];
    const int rest = s.bucket_start[nb];
    s.sorted.resize(rest);
    s.cursor.assign(s.bucket_start.begin(), s.bucket_start.end() - 1);
    for (int j = 0; j < nc; ++j) {
      if (s.keys[j] > after) s.sorted[s.cursor[bucket(v.cost[j])]++] = s.keys[j];
    }
    uint64_t* k = s.sorted.data();
    int next_bucket = 0;
    for (int pos = 0; pos < rest; pos += kScoreBlock) {
      const int n = std::min(kScoreBlock, rest - pos);
      while (next_bucket < nb && s.bucket_start[next_bucket] < pos + n) {
        std::sort(k + s.bucket_start[next_bucket], k + s.bucket_start[next_bucket + 1]);
        ++next_bucket;
      }
      for (int j = 0; j < n; ++j) s.order[j] = static_cast<int>(k[pos + j] & 0xffffffffu);
      if (try_block(n)) return c;
    }
    // No candidate is admissible: the argmax of the composed phi, ties to the lower index.
    // Each candidate's partial min from the pass above bounds its composed phi from above, so
    // candidates are scored exactly in decreasing bound order until the bound falls below the
    // best exact score.
    for (int j = 0; j < nc; ++j) s.keys[j] = order_key(-s.bound[j], j);
    float best = 0.0f;
    int best_idx = -1;
    uint64_t last = 0;
    for (bool first = true;; first = false) {
      const int n = smallest_block(s.keys.data(), nc, first ? nullptr : &last, s.order.data());
      if (n == 0 || (best_idx >= 0 && s.bound[s.order[0]] < best)) break;
      score_candidates(m, v, s.order.data(), n, nullptr, s);
      for (int j = 0; j < n; ++j) {
        const int idx = s.order[j];
        const float phi = s.phi_min[j];
        if (best_idx < 0 || phi > best || (phi == best && idx < best_idx)) {
          best = phi;
          best_idx = idx;
        }
      }
      last = order_key(-s.bound[s.order[n - 1]], s.order[n - 1]);
    }
    c.candidate = best_idx;
    c.phi = best;
    return c;
  }

  // full evaluation: the admissible candidate with the lowest cost, else the highest phi
  make_all_exact(*v.lazy);
  std::iota(s.order.begin(), s.order.end(), 0);
  int best_adm = -1, best_phi = -1;
  float adm_phi = 0.0f, max_phi = 0.0f;
  for (int lo = 0; lo < nc; lo += kScoreBlock) {
    const int n = std::min(kScoreBlock, nc - lo);
    score_candidates(m, v, s.order.data() + lo, n, nullptr, s);
    for (int j = 0; j < n; ++j) {
      const int idx = lo + j;
      const float phi = s.phi_min[j];
      if (phi > tau && (best_adm < 0 || better(idx, best_adm))) {
        best_adm = idx;
        adm_phi = phi;
      }
      if (best_phi < 0 || phi > max_phi) {
        best_phi = idx;
        max_phi = phi;
      }
    }
  }
  c.admissible = best_adm >= 0;
  c.candidate = c.admissible ? best_adm : best_phi;
  c.phi = c.admissible ? adm_phi : max_phi;
  return c;
}

// the subgraphs of one agent's graph a CAM method scores at (case seed, agent, step)
void decompose_agent(const Env& env, Method method, const DecomposeLimits& limits,
                     const SwarmGraph& graph, int agent, uint64_t case_seed, int step,
                     Subgraphs& out, std::vector<int>& scratch) {
  if (method == Method::kCam) {
    Stream rng(case_seed, 0, agent, step, StreamPurpose::kDecompose);
    DecomposeLimits l = limits;
    l.one_agent_each = l.one_agent_each || env.spec().one_agent_per_subgraph;
    decompose_random(graph.type.data() + graph.offset[agent], graph.edges_of(agent), l, rng, out,
                     scratch);
  } else {
    decompose_none(graph.edges_of(agent), out);
  }
}

}  // namespace

void agent_phi(const Env& env, const CamModel& model, Method method, const DecomposeLimits& limits,
               const SwarmGraph& graph, int agent, uint64_t case_seed, int step,
               const float* actions, int n, PhiScratch& s, float* out) {
  Subgraphs sg;
  std::vector<int> scratch;
  decompose_agent(env, method, limits, graph, agent, case_seed, step, sg, scratch);
  const int off = graph.offset[agent];
  subgraphs_phi(model, graph.feature.data() + static_cast<size_t>(off) * graph.edge_dim,
                graph.type.data() + off, graph.edges_of(agent), sg, actions, n, s, out);
}

void select_actions(const Env& env, const CamModel* model, const PolicyConfig& cfg,
                    const Episode& ep, const SwarmGraph& graph, int first, int n,
                    uint64_t case_seed, int step, PolicyScratch& s, float* actions,
                    ActionChoice* choices) {
  const int A = env.spec().action_dim;
  if (is_baseline(cfg.method)) {
    assert(cfg.baseline != nullptr && cfg.baseline->action_dim == A);
    baseline_actions(env, *cfg.baseline, ep, graph, first, n, actions);
    if (choices)
      for (int b = 0; b < n; ++b) choices[b] = ActionChoice{-1, true, 0, 0.0f};
    return;
  }
  const int nc = cfg.candidates;
  assert(nc >= 1 && n >= 1);
  s.cand.resize(static_cast<size_t>(n) * nc * A);
  s.cost.resize(static_cast<size_t>(n) * nc);
  s.cost_err.resize(static_cast<size_t>(n) * nc);
  s.estimated.resize(n);
  for (int b = 0; b < n; ++b) {
    float* cand = s.cand.data() + static_cast<size_t>(b) * nc * A;
    float* cost = s.cost.data() + static_cast<size_t>(b) * nc;
    make_candidates(env, ep, cfg.preferred_candidate, case_seed, first + b, step, nc, cand);
    s.estimated[b] = env.preference_estimate(ep, first + b, cand, nc, cost,
                                             s.cost_err.data() + static_cast<size_t>(b) * nc);
    if (!s.estimated[b]) env.preference(ep, first + b, cand, nc, cost);
  }
  auto lazy = [&](int b) {
    return LazyCosts{env,
                     ep,
                     first + b,
                     A,
                     nc,
                     s.cand.data() + static_cast<size_t>(b) * nc * A,
                     s.cost.data() + static_cast<size_t>(b) * nc,
                     s.cost_err.data() + static_cast<size_t>(b) * nc,
                     s.estimated[b]};
  };
  auto emit = [&](int b, const ActionChoice& c) {
    std::memcpy(actions + static_cast<size_t>(b) * A,
                s.cand.data() + (static_cast<size_t>(b) * nc + c.candidate) * A, sizeof(float) * A);
    if (choices) choices[b] = c;
  };

  if (cfg.method == Method::kPotentialField) {
    // the reference's non-learned baseline: 0.03 x the preference cost plus
    // 0.1 (1/d - 1/D)^2 for every neighbour (agent or obstacle; obstacles only without
    // field_agents) within D of the next position, d at least field_min_distance
    const int P = env.spec().pos_dim;
    const float D = env.spec().field_radius;
    const int obstacle_rows =
        ep.n_obstacles > 0 ? static_cast<int>(ep.obstacle.size()) / ep.n_obstacles : 0;
    // edge e's neighbour when the field counts it: its position in q, and how many of the
    // position's dimensions the distance uses (an obstacle has fewer rows than the position
    // when it is a vertical cylinder); 0 when the field ignores it
    auto neighbour = [&](int e, float* q) {
      const int src = graph.source[e];
      const bool agent = graph.type[e] == kAgentEdge;
      if (agent && !cfg.field_agents) return 0;
      const int dims = agent ? P : std::min(P, obstacle_rows);
      for (int d = 0; d < dims; ++d)
        q[d] = agent ? ep.var(d)[src] : ep.obstacle[static_cast<size_t>(d) * ep.n_obstacles + src];
      return dims;
    };
    // agent i's field terms at the next positions pos (m x P) added to cost (m), in edge order
    auto add_field = [&](int i, const float* pos, int m, float* cost) {
      for (int e = graph.offset[i]; e < graph.offset[i + 1]; ++e) {
        float q[8] = {0, 0, 0, 0, 0, 0, 0, 0};  // P <= 8 (checked by the planners)
        const int dims = neighbour(e, q);
        if (dims == 0) continue;
        for (int j = 0; j < m; ++j) {
          float d2 = 0;
          for (int d = 0; d < dims; ++d) {
            const float v = pos[static_cast<size_t>(j) * P + d] - q[d];
            d2 += v * v;
          }
          if (d2 < D * D) {
            const float w = 1.0f / std::max(std::sqrt(d2), cfg.field_min_distance) - 1.0f / D;
            cost[j] += 0.1f * w * w;
          }
        }
      }
    };
    // false: no neighbour of agent i is within D of any position it can reach in one step (its
    // current distance minus the env's step reach, in double with room for the float distances
    // of add_field), so every field term is zero and the next positions are not needed
    auto field_in_reach = [&](int i) {
      const double reach = env.step_reach(ep, i);
      if (!(reach < std::numeric_limits<float>::max())) return true;
      const double far = (D + reach) * (1 + 1e-5) + 1e-5;
      for (int e = graph.offset[i]; e < graph.offset[i + 1]; ++e) {
        float q[8];
        const int dims = neighbour(e, q);
        if (dims == 0) continue;
        double d2 = 0;
        for (int d = 0; d < dims; ++d)
          d2 += (double(ep.var(d)[i]) - q[d]) * (double(ep.var(d)[i]) - q[d]);
        if (!(d2 > far * far)) return true;
      }
      return false;
    };
    s.next_pos.resize(static_cast<size_t>(nc) * P);
    for (int b = 0; b < n; ++b) {
      const int i = first + b;
      float* cost = s.cost.data() + static_cast<size_t>(b) * nc;
      const bool field = field_in_reach(i);
      if (field)
        env.next_positions(ep, i, s.cand.data() + static_cast<size_t>(b) * nc * A, nc,
                           s.next_pos.data());
      for (int j = 0; j < nc; ++j) cost[j] *= 0.03f;
      if (field) add_field(i, s.next_pos.data(), nc, cost);
      if (!s.estimated[b]) continue;
      // A total from an estimated cost is off by at most 0.03 err from the multiplication plus
      // 2^-23 of the largest partial sum for each of its K + 1 roundings (the terms are
      // positive: the partial sums are at most the total). B below is that with a factor 3 to
      // spare. A candidate whose total's lower bound is above the lowest upper bound cannot
      // have the lowest exact total; the others are made exact.
      const float* err = s.cost_err.data() + static_cast<size_t>(b) * nc;
      const float per_rounding = (graph.offset[i + 1] - graph.offset[i] + 1) * 0x1p-23f;
      auto B = [&](int j) {
        return 3.0f * (0.0301f * err[j] + per_rounding * (1.01f * cost[j] + 0.0301f * err[j]));
      };
      float upper = std::numeric_limits<float>::infinity();
      for (int j = 0; j < nc; ++j) upper = std::min(upper, cost[j] + B(j));
      s.window.clear();
      for (int j = 0; j < nc; ++j)
        if (cost[j] - B(j) <= upper) s.window.push_back(j);
      make_window_exact(lazy(b), s);
      const int m = static_cast<int>(s.window.size());
      s.window_pos.resize(static_cast<size_t>(m) * P);
      for (int k = 0; k < m; ++k) {
        s.window_cost[k] *= 0.03f;
        if (field)
          std::memcpy(s.window_pos.data() + static_cast<size_t>(k) * P,
                      s.next_pos.data() + static_cast<size_t>(s.window[k]) * P, sizeof(float) * P);
      }
      if (field) add_field(i, s.window_pos.data(), m, s.window_cost.data());
      for (int k = 0; k < m; ++k) cost[s.window[k]] = s.window_cost[k];
    }
  }
  if (cfg.method == Method::kGreedy) {
    for (int b = 0; b < n; ++b) make_min_exact(lazy(b), s);
  }
  if (cfg.method == Method::kGreedy || cfg.method == Method::kPotentialField) {
    for (int b = 0; b < n; ++b) {
      const float* cost = s.cost.data() + static_cast<size_t>(b) * nc;
      ActionChoice c;
      c.candidate = static_cast<int>(std::min_element(cost, cost + nc) - cost);
      c.admissible = true;
      emit(b, c);
    }
    return;
  }

  assert(model != nullptr && model->action_dim == A);
  const int H = model->hidden;
  // every agent's subgraphs, edge indices relative to the block's first edge
  const int base = graph.offset[first];
  s.subgraphs.clear();
  s.agent_sub.assign(n + 1, 0);
  for (int b = 0; b < n; ++b) {
    const int agent = first + b;
    const int off = graph.offset[agent];
    decompose_agent(env, cfg.method, cfg.limits, graph, agent, case_seed, step, s.one,
                    s.decompose_scratch);
    append_subgraphs(s.subgraphs, s.one, off - base);
    s.agent_sub[b + 1] = s.subgraphs.count;
  }
  const int S = s.subgraphs.count;
  s.h.resize(static_cast<size_t>(S) * H);
  s.z.resize(static_cast<size_t>(S) * H);
  s.ablock.resize(static_cast<size_t>(kScoreBlock) * A);
  s.u.resize(static_cast<size_t>(H) * kScoreBlock);
  s.phi.resize(kScoreBlock);
  s.phi_min.resize(kScoreBlock);
  encode_subgraphs(*model, graph.feature.data() + static_cast<size_t>(base) * graph.edge_dim,
                   graph.type.data() + base, graph.offset[first + n] - base, s.subgraphs, s.encoder,
                   s.h.data());
  project_head(*model, s.h.data(), S, s.z.data());
  for (int b = 0; b < n; ++b) {
    const LazyCosts costs = lazy(b);
    if (cfg.early_exit) make_first_block_exact(costs, s);
    const AgentView v{s.cand.data() + static_cast<size_t>(b) * nc * A,
                      s.cost.data() + static_cast<size_t>(b) * nc,
                      s.z.data() + static_cast<size_t>(s.agent_sub[b]) * H,
                      s.agent_sub[b + 1] - s.agent_sub[b], &costs};
    emit(b, choose(*model, cfg, v, s));
  }
}

ActionChoice select_action(const Env& env, const CamModel* model, const PolicyConfig& cfg,
                           const Episode& ep, const SwarmGraph& graph, int agent,
                           uint64_t case_seed, int step, PolicyScratch& s, float* action) {
  ActionChoice c;
  select_actions(env, model, cfg, ep, graph, agent, 1, case_seed, step, s, action, &c);
  return c;
}

}  // namespace camx
