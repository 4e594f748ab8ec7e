#include "core/policy.h"

#include <algorithm>
#include <cassert>
#include <cstring>
#include <numeric>

namespace camx {

const char* method_name(Method m) {
  switch (m) {
    case Method::kCam: return "cam";
    case Method::kCamNoDecomp: return "cam-nodecomp";
    case Method::kGreedy: return "greedy";
  }
  return "?";
}

Result<Method> parse_method(const std::string& name) {
  for (Method m : {Method::kCam, Method::kCamNoDecomp, Method::kGreedy}) {
    if (name == method_name(m)) return m;
  }
  return Error{"unknown method '" + name + "' (expected cam, cam-nodecomp or greedy)"};
}

void sample_candidates(uint64_t case_seed, int agent, int step, int n, int action_dim,
                       float* out) {
  Stream rng(case_seed, 0, agent, step, StreamPurpose::kCandidates);
  for (int i = 0; i < n * action_dim; ++i) out[i] = rng.uniform(-1.0f, 1.0f);
}

namespace {

// composed phi of one candidate, stopping at the first subgraph that refuses it when asked
float composed_phi(const CamModel& model, const float* z, int n_sub, const float* u,
                   std::vector<int>& sub_order, bool stop_at_refusal, float tau) {
  const int H = model.hidden;
  float phi_min = 0.0f;
  for (int t = 0; t < n_sub; ++t) {
    const int g = sub_order[t];
    const float phi = score_row(model, z + static_cast<size_t>(g) * H, u);
    phi_min = t == 0 ? phi : std::min(phi_min, phi);
    if (stop_at_refusal && !(phi > tau)) {
      // the refusing subgraph goes first for the next candidate (a pure speed heuristic)
      std::rotate(sub_order.begin(), sub_order.begin() + t, sub_order.begin() + t + 1);
      return phi_min;
    }
  }
  return phi_min;
}

}  // namespace

ActionChoice select_action(const Env& env, const CamModel* model, const PolicyConfig& cfg,
                           const Episode& ep, const SwarmGraph& graph, int agent,
                           uint64_t case_seed, int step, PolicyScratch& s, float* action) {
  const int A = env.spec().action_dim;
  const int nc = cfg.candidates;
  assert(nc >= 1);
  s.cand.resize(static_cast<size_t>(nc) * A);
  s.cost.resize(nc);
  sample_candidates(case_seed, agent, step, nc, A, s.cand.data());
  env.preference(ep, agent, s.cand.data(), nc, s.cost.data());
  const auto better = [&](int a, int b) {
    return s.cost[a] < s.cost[b] || (s.cost[a] == s.cost[b] && a < b);
  };

  ActionChoice choice;
  auto finish = [&](int idx) {
    choice.candidate = idx;
    std::memcpy(action, s.cand.data() + static_cast<size_t>(idx) * A, sizeof(float) * A);
    return choice;
  };

  if (cfg.method == Method::kGreedy) {
    int best = 0;
    for (int j = 1; j < nc; ++j) best = better(j, best) ? j : best;
    choice.admissible = true;
    return finish(best);
  }

  assert(model != nullptr && model->action_dim == A);
  const int H = model->hidden;
  const int off = graph.offset[agent];
  const int n_edges = graph.edges_of(agent);
  const float* feature = graph.feature.data() + static_cast<size_t>(off) * graph.edge_dim;
  const uint8_t* type = graph.type.data() + off;
  if (cfg.method == Method::kCam) {
    Stream rng(case_seed, 0, agent, step, StreamPurpose::kDecompose);
    decompose_random(type, n_edges, cfg.limits, rng, s.subgraphs, s.decompose_scratch);
  } else {
    decompose_none(n_edges, s.subgraphs);
  }
  const int S = s.subgraphs.count;
  choice.subgraphs = S;
  s.h.resize(static_cast<size_t>(S) * H);
  s.z.resize(static_cast<size_t>(S) * H);
  s.u.resize(H);
  encode_subgraphs(*model, feature, type, n_edges, s.subgraphs, s.encoder, s.h.data());
  project_head(*model, s.h.data(), S, s.z.data());
  s.sub_order.resize(S);
  std::iota(s.sub_order.begin(), s.sub_order.end(), 0);
  const float tau = model->threshold;

  if (cfg.early_exit) {
    // best preference first, in blocks: only the blocks reached are ordered
    constexpr int kBlock = 32;
    s.order.resize(nc);
    std::iota(s.order.begin(), s.order.end(), 0);
    for (int lo = 0; lo < nc; lo += kBlock) {
      const int hi = std::min(lo + kBlock, nc);
      if (hi < nc) std::nth_element(s.order.begin() + lo, s.order.begin() + hi, s.order.end(), better);
      std::sort(s.order.begin() + lo, s.order.begin() + hi, better);
      for (int t = lo; t < hi; ++t) {
        const int j = s.order[t];
        project_action(*model, s.cand.data() + static_cast<size_t>(j) * A, s.u.data());
        const float phi = composed_phi(*model, s.z.data(), S, s.u.data(), s.sub_order, true, tau);
        if (phi > tau) {
          choice.admissible = true;
          choice.phi = phi;
          return finish(j);
        }
      }
    }
  }

  // full evaluation: the admissible candidate with the lowest cost, else the highest phi
  int best_adm = -1, best_phi = -1;
  float best_phi_value = 0.0f, adm_phi = 0.0f;
  for (int j = 0; j < nc; ++j) {
    project_action(*model, s.cand.data() + static_cast<size_t>(j) * A, s.u.data());
    const float phi = composed_phi(*model, s.z.data(), S, s.u.data(), s.sub_order, false, tau);
    if (phi > tau && (best_adm < 0 || better(j, best_adm))) {
      best_adm = j;
      adm_phi = phi;
    }
    if (best_phi < 0 || phi > best_phi_value) {
      best_phi = j;
      best_phi_value = phi;
    }
  }
  if (best_adm >= 0) {
    choice.admissible = true;
    choice.phi = adm_phi;
    return finish(best_adm);
  }
  choice.phi = best_phi_value;
  return finish(best_phi);
}

}  // namespace camx
