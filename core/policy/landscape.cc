#include "core/policy/landscape.h"

#include <algorithm>
#include <limits>

#include "core/base/rng.h"
#include "core/nn/cam_forward.h"
#include "core/nn/score_kernel.h"

namespace camx {

namespace {

struct Encoded {
  std::vector<float> z;  // (S x H) head projections of the agent's subgraphs
  int subgraphs = 0, edges = 0;
};

// the agent's graph at ep => z of each subgraph
void encode_agent(const Env& env, const CamModel& model, const Episode& ep,
                  const LandscapeSpec& spec, SwarmGraph& graph, EnvScratch& scratch,
                  EncoderScratch& enc, Encoded& out) {
  env.build_graph(ep, graph, scratch);
  const int a = spec.agent, off = graph.offset[a], n = graph.edges_of(a);
  Subgraphs subs;
  if (spec.decompose) {
    std::vector<int> tmp;
    Stream rng(spec.case_seed, 0, a, spec.step, StreamPurpose::kDecompose);
    DecomposeLimits limits = spec.limits;
    limits.one_agent_each = limits.one_agent_each || env.spec().one_agent_per_subgraph;
    decompose_random(graph.type.data() + off, n, limits, rng, subs, tmp);
  } else {
    decompose_none(n, subs);
  }
  const int H = model.hidden, S = subs.count;
  std::vector<float> h(static_cast<size_t>(S) * H);
  out.z.resize(static_cast<size_t>(S) * H);
  encode_subgraphs(model, graph.feature.data() + static_cast<size_t>(off) * graph.edge_dim,
                   graph.type.data() + off, n, subs, enc, h.data());
  project_head(model, h.data(), S, out.z.data());
  out.subgraphs = S;
  out.edges = n;
}

// actions (n x A) => min over subgraphs of phi (n)
void score_min(const CamModel& model, const Encoded& e, const float* actions, int n, float* phi) {
  const int H = model.hidden, A = model.action_dim;
  std::vector<float> at(static_cast<size_t>(A) * kScoreBlock),
      u(static_cast<size_t>(H) * kScoreBlock), block(kScoreBlock);
  for (int b0 = 0; b0 < n; b0 += kScoreBlock) {
    const int m = std::min(kScoreBlock, n - b0);
    std::fill(at.begin(), at.end(), 0.0f);
    for (int j = 0; j < m; ++j)
      for (int d = 0; d < A; ++d)
        at[static_cast<size_t>(d) * kScoreBlock + j] = actions[static_cast<size_t>(b0 + j) * A + d];
    project_actions(model.field_wa.data(), H, A, at.data(), m, u.data());
    for (int j = 0; j < m; ++j) phi[b0 + j] = std::numeric_limits<float>::infinity();
    for (int s = 0; s < e.subgraphs; ++s) {
      score_block(e.z.data() + static_cast<size_t>(s) * H, u.data(), model.field_w2.data(),
                  model.field_b2, H, m, block.data());
      for (int j = 0; j < m; ++j) phi[b0 + j] = std::min(phi[b0 + j], block[j]);
    }
  }
}

}  // namespace

Result<Landscape> cam_landscape(const Env& env, const CamModel& model, const Episode& ep,
                                const LandscapeSpec& spec) {
  const int A = env.spec().action_dim, N = ep.n_agents;
  if (spec.agent < 0 || spec.agent >= N)
    return Error{"agent " + std::to_string(spec.agent) + " is not in the scene (0 .. " +
                 std::to_string(N - 1) + ")"};
  if (spec.nx < 2 || spec.ny < 2 || spec.nx > 2001 || spec.ny > 2001)
    return Error{"the grid must have 2 .. 2001 points per axis, got " + std::to_string(spec.nx) +
                 " x " + std::to_string(spec.ny)};
  for (const LandscapeAxis* ax : {&spec.x, &spec.y}) {
    const int limit = ax->action ? A : ep.state_dim;
    if (ax->index < 0 || ax->index >= limit)
      return Error{"axis '" + ax->name + "' is not " +
                   (ax->action ? "an action dimension" : "a state variable") + " of env '" +
                   env.spec().name + "'"};
    if (!(ax->hi > ax->lo)) return Error{"axis '" + ax->name + "' needs lo < hi"};
  }
  if (spec.x.action == spec.y.action && spec.x.index == spec.y.index)
    return Error{"the two axes are the same ('" + spec.x.name + "')"};
  if (static_cast<int>(spec.action.size()) != A)
    return Error{"the fixed action must have " + std::to_string(A) + " values"};

  Landscape L;
  L.nx = spec.nx;
  L.ny = spec.ny;
  for (int i = 0; i < L.nx; ++i)
    L.xs.push_back(spec.x.lo + (spec.x.hi - spec.x.lo) * i / (L.nx - 1));
  for (int j = 0; j < L.ny; ++j)
    L.ys.push_back(spec.y.lo + (spec.y.hi - spec.y.lo) * j / (L.ny - 1));
  L.phi.assign(static_cast<size_t>(L.nx) * L.ny, 0.0f);

  SwarmGraph graph;
  EnvScratch scratch;
  EncoderScratch enc;
  Encoded e;
  Episode moved = ep;
  const int a = spec.agent;
  auto set_state = [&](const LandscapeAxis& ax, float v) {
    if (!ax.action) moved.var(ax.index)[a] = ep.var(ax.index)[a] + v;
  };
  encode_agent(env, model, ep, spec, graph, scratch, enc, e);
  L.subgraphs = e.subgraphs;
  L.edges = e.edges;

  // rows share the agent's encoding when x is an action; a state axis re-encodes per value
  std::vector<float> actions(static_cast<size_t>(L.nx) * A);
  for (int j = 0; j < L.ny; ++j) {
    const bool row_state = !spec.y.action;
    if (row_state && spec.x.action) {
      moved.state = ep.state;
      set_state(spec.y, L.ys[j]);
      encode_agent(env, model, moved, spec, graph, scratch, enc, e);
    }
    for (int i = 0; i < L.nx; ++i) {
      float* act = actions.data() + static_cast<size_t>(i) * A;
      std::copy(spec.action.begin(), spec.action.end(), act);
      if (spec.x.action) act[spec.x.index] = L.xs[i];
      if (spec.y.action) act[spec.y.index] = L.ys[j];
    }
    if (spec.x.action) {
      score_min(model, e, actions.data(), L.nx, L.phi.data() + static_cast<size_t>(j) * L.nx);
    } else {
      // x is a state variable: one encoding per cell
      for (int i = 0; i < L.nx; ++i) {
        moved.state = ep.state;
        set_state(spec.x, L.xs[i]);
        set_state(spec.y, L.ys[j]);
        encode_agent(env, model, moved, spec, graph, scratch, enc, e);
        score_min(model, e, actions.data() + static_cast<size_t>(i) * A, 1,
                  L.phi.data() + static_cast<size_t>(j) * L.nx + i);
      }
    }
  }
  const auto [mn, mx] = std::minmax_element(L.phi.begin(), L.phi.end());
  L.min = *mn;
  L.max = *mx;
  return L;
}

}  // namespace camx
