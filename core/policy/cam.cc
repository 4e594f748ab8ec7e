#include "core/policy/cam.h"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>

#include "core/base/rng.h"

namespace camx {

namespace {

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

// scores the candidates s.order[0..n) on every subgraph (stopping early when none is
// admissible); the partial mins bound their composed phi (s.bound); true with c set when one of
// them is admissible, the first in s.order's order
bool try_block(const CamModel& m, const AgentView& v, int n, PolicyScratch& s, ActionChoice& c) {
  const float tau = m.threshold;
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
}

// the candidates whose keys are above `after` in exact (cost, index) order, a block at a time,
// until one is admissible: a counting sort into buckets of cost ranges (a monotone bucket
// function keeps buckets in cost order), each bucket sorted only when the scan reaches it
bool try_rest(const CamModel& m, const AgentView& v, int nc, uint64_t after, PolicyScratch& s,
              ActionChoice& c) {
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
    if (try_block(m, v, n, s, c)) return true;
  }
  return false;
}

// No candidate is admissible: the argmax of the composed phi, ties to the lower index. Each
// candidate's partial min from the pass before (s.bound) bounds its composed phi from above, so
// candidates are scored exactly in decreasing bound order until the bound falls below the best
// exact score.
void argmax_by_bounds(const CamModel& m, const AgentView& v, int nc, PolicyScratch& s,
                      ActionChoice& c) {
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
}

// best preference first. The first block is the kScoreBlock smallest (cost, index) keys, found
// in one pass; most agents stop there. Past it, the rest in exact cost order, then the argmax.
void choose_early(const CamModel& m, const AgentView& v, int nc, PolicyScratch& s,
                  ActionChoice& c) {
  s.keys.resize(nc);
  for (int j = 0; j < nc; ++j) s.keys[j] = order_key(v.cost[j], j);
  s.bound.resize(nc);
  const int n0 = smallest_block(s.keys.data(), nc, nullptr, s.order.data());
  if (try_block(m, v, n0, s, c)) return;
  if (v.lazy->estimated) {
    make_all_exact(*v.lazy);
    for (int j = 0; j < nc; ++j) s.keys[j] = order_key(v.cost[j], j);
  }
  if (try_rest(m, v, nc, s.keys[s.order[n0 - 1]], s, c)) return;
  argmax_by_bounds(m, v, nc, s, c);
}

// full evaluation: the admissible candidate with the lowest cost, else the highest phi
void choose_full(const CamModel& m, const AgentView& v, int nc, PolicyScratch& s, ActionChoice& c) {
  const float tau = m.threshold;
  const auto better = [&](int a, int b) {
    return v.cost[a] < v.cost[b] || (v.cost[a] == v.cost[b] && a < b);
  };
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
}

ActionChoice choose(const CamModel& m, const PolicyConfig& cfg, const AgentView& v,
                    PolicyScratch& s) {
  const int nc = cfg.candidates;
  ActionChoice c;
  c.subgraphs = v.S;
  s.sub_order.resize(v.S);
  std::iota(s.sub_order.begin(), s.sub_order.end(), 0);
  s.order.resize(nc);
  if (cfg.early_exit)
    choose_early(m, v, nc, s, c);
  else
    choose_full(m, v, nc, s, c);
  return c;
}

// the subgraphs of one agent's graph a CAM method scores at (case seed, agent, step)
void decompose_agent(const Env& env, bool decompose, const DecomposeLimits& limits,
                     const SwarmGraph& graph, int agent, uint64_t case_seed, int step,
                     Subgraphs& out, std::vector<int>& scratch) {
  if (decompose) {
    Stream rng(case_seed, 0, agent, step, StreamPurpose::kDecompose);
    DecomposeLimits l = limits;
    l.one_agent_each = l.one_agent_each || env.spec().one_agent_per_subgraph;
    decompose_random(graph.type.data() + graph.offset[agent], graph.edges_of(agent), l, rng, out,
                     scratch);
  } else {
    decompose_none(graph.edges_of(agent), out);
  }
}

class CamMethod final : public Method {
 public:
  explicit CamMethod(bool decompose) : decompose_(decompose) {}
  const char* name() const override { return decompose_ ? "cam" : "cam-nodecomp"; }
  const char* help() const override {
    return decompose_ ? "a CAM on random small subgraphs, scores composed by min (SPEC section 3)"
                      : "a CAM on the whole graph as one subgraph";
  }
  ModelKind model_kind() const override { return ModelKind::kCam; }
  bool decomposes() const override { return decompose_; }
  void act(const ActInput& in, int first, int n, PolicyScratch& s, float* actions,
           ActionChoice* choices) const override;

 private:
  bool decompose_;
};

// candidates => encoder over every subgraph of the block => the choice of each agent
void CamMethod::act(const ActInput& in, int first, int n, PolicyScratch& s, float* actions,
                    ActionChoice* choices) const {
  const Env& env = in.env;
  const PolicyConfig& cfg = in.config;
  const SwarmGraph& graph = in.graph;
  const int A = env.spec().action_dim, nc = cfg.candidates;
  assert(nc >= 1 && n >= 1);
  const CamModel* model = in.cam;
  draw_candidates(env, in.ep, cfg.preferred_candidate, in.case_seed, in.step, nc, first, n, s);
  assert(model != nullptr && model->action_dim == A);
  const int H = model->hidden;
  // every agent's subgraphs, edge indices relative to the block's first edge
  const int base = graph.offset[first];
  s.subgraphs.clear();
  s.agent_sub.assign(n + 1, 0);
  for (int b = 0; b < n; ++b) {
    const int agent = first + b;
    const int off = graph.offset[agent];
    decompose_agent(env, decompose_, cfg.limits, graph, agent, in.case_seed, in.step, s.one,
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
    const LazyCosts costs = lazy_costs(env, in.ep, nc, first, b, s);
    if (cfg.early_exit) make_first_block_exact(costs, s);
    const AgentView v{s.cand.data() + static_cast<size_t>(b) * nc * A,
                      s.cost.data() + static_cast<size_t>(b) * nc,
                      s.z.data() + static_cast<size_t>(s.agent_sub[b]) * H,
                      s.agent_sub[b + 1] - s.agent_sub[b], &costs};
    emit_choice(A, nc, b, choose(*model, cfg, v, s), s, actions, choices);
  }
}

}  // namespace

const Method& cam_method() {
  static const CamMethod m(true);
  return m;
}

const Method& cam_nodecomp_method() {
  static const CamMethod m(false);
  return m;
}

void agent_phi(const Env& env, const CamModel& model, bool decompose, const DecomposeLimits& limits,
               const SwarmGraph& graph, int agent, uint64_t case_seed, int step,
               const float* actions, int n, PhiScratch& s, float* out) {
  Subgraphs sg;
  std::vector<int> scratch;
  decompose_agent(env, decompose, limits, graph, agent, case_seed, step, sg, scratch);
  const int off = graph.offset[agent];
  subgraphs_phi(model, graph.feature.data() + static_cast<size_t>(off) * graph.edge_dim,
                graph.type.data() + off, graph.edges_of(agent), sg, actions, n, s, out);
}

}  // namespace camx
