#include "core/train.h"

#include <algorithm>
#include <cstring>
#include <numeric>

#include "core/cam_net.h"
#include "core/decompose.h"
#include "core/engine.h"
#include "core/metrics.h"
#include "core/policy.h"
#include "core/score_kernel.h"

namespace camx {

namespace {

// buffers of score_all, kept for a whole rollout
struct ScoreScratch {
  EncoderScratch enc;
  Subgraphs full;
  std::vector<float> h, z;   // (H)
  std::vector<float> at, u;  // (A x kScoreBlock), (H x kScoreBlock)
};

// composed phi of every candidate (nc x A) on one agent's full graph => phi (nc)
void score_all(const CamModel& m, const float* feature, const uint8_t* type, int n_edges,
               const float* cand, int nc, ScoreScratch& sc, std::vector<float>& phi) {
  const int H = m.hidden, A = m.action_dim;
  decompose_none(n_edges, sc.full);
  sc.h.resize(H);
  sc.z.resize(H);
  sc.at.resize(static_cast<size_t>(A) * kScoreBlock);
  sc.u.resize(static_cast<size_t>(H) * kScoreBlock);
  std::vector<float>&h = sc.h, &z = sc.z, &at = sc.at, &u = sc.u;
  encode_subgraphs(m, feature, type, n_edges, sc.full, sc.enc, h.data());
  project_head(m, h.data(), 1, z.data());
  phi.resize(nc);
  for (int lo = 0; lo < nc; lo += kScoreBlock) {
    const int n = std::min(kScoreBlock, nc - lo);
    std::fill(at.begin(), at.end(), 0.0f);
    for (int j = 0; j < n; ++j) {
      for (int c = 0; c < A; ++c) at[static_cast<size_t>(c) * kScoreBlock + j] = cand[static_cast<size_t>(lo + j) * A + c];
    }
    project_actions(m.field_wa.data(), H, A, at.data(), n, u.data());
    score_block(z.data(), u.data(), m.field_w2.data(), m.field_b2, H, n, phi.data() + lo);
  }
}

}  // namespace

std::vector<AgentTrajectory> rollout(const Env& env, const CamModel& m, const TrainConfig& cfg,
                                     int episode, RolloutStats& st) {
  const EnvSpec& spec = env.spec();
  const int A = spec.action_dim, E = spec.edge_dim, nc = cfg.candidates;
  const uint64_t case_seed = Stream(cfg.seed, static_cast<uint64_t>(episode), 0, 0, StreamPurpose::kScene).next();
  auto scene = env.make_scene(cfg.scene, case_seed);
  if (!scene) return {};
  Episode& ep = *scene;
  const int N = ep.n_agents;
  std::vector<AgentTrajectory> traj(N);
  std::vector<float> actions(static_cast<size_t>(N) * A), cand(static_cast<size_t>(nc) * A), cost(nc), phi;
  std::vector<uint8_t> danger(N), at_goal(N);
  std::vector<int> admissible;
  SwarmGraph g;
  EnvScratch es;
  ScoreScratch score_scratch;
  EpisodeTally tally(N);
  env.check(ep, danger.data(), at_goal.data(), es);
  bool done = tally.observe(danger.data(), at_goal.data());
  st = RolloutStats{};
  st.agents = N;
  const float tau = m.threshold;
  for (int t = 0; t < cfg.max_steps && !done; ++t) {
    env.build_graph(ep, g, es);
    for (int i = 0; i < N; ++i) {
      const int off = g.offset[i], n = g.edges_of(i);
      sample_candidates(case_seed, i, t, nc, A, cand.data());
      env.preference(ep, i, cand.data(), nc, cost.data());
      score_all(m, g.feature.data() + static_cast<size_t>(off) * E, g.type.data() + off, n, cand.data(), nc, score_scratch, phi);
      admissible.clear();
      for (int j = 0; j < nc; ++j) {
        if (phi[j] > tau) admissible.push_back(j);
      }
      Stream rng(case_seed, 0, i, t, StreamPurpose::kExplore);
      const bool explore = rng.uniform_double() < cfg.explore;
      int pick;
      if (!admissible.empty()) {
        pick = explore ? admissible[rng.below(static_cast<uint32_t>(admissible.size()))]
                       : *std::min_element(admissible.begin(), admissible.end(), [&](int a, int b) {
                           return cost[a] < cost[b] || (cost[a] == cost[b] && a < b);
                         });
      } else {
        pick = explore ? static_cast<int>(rng.below(static_cast<uint32_t>(nc)))
                       : static_cast<int>(std::max_element(phi.begin(), phi.end()) - phi.begin());
      }
      std::memcpy(actions.data() + static_cast<size_t>(i) * A, cand.data() + static_cast<size_t>(pick) * A, sizeof(float) * A);
      GraphSample s;
      s.feature.assign(g.feature.begin() + static_cast<size_t>(off) * E, g.feature.begin() + static_cast<size_t>(off + n) * E);
      s.type.assign(g.type.begin() + off, g.type.begin() + off + n);
      s.action.assign(cand.begin() + static_cast<size_t>(pick) * A, cand.begin() + static_cast<size_t>(pick + 1) * A);
      traj[i].samples.push_back(std::move(s));
      traj[i].feasible.push_back(admissible.empty() ? 0 : 1);
      st.feasible += admissible.empty() ? 0 : 1;
    }
    env.step(ep, actions.data());
    env.check(ep, danger.data(), at_goal.data(), es);
    done = tally.observe(danger.data(), at_goal.data());
    // label of each transition: the next state is in danger
    for (int i = 0; i < N; ++i) {
      traj[i].danger.push_back(danger[i]);
      st.danger += danger[i];
    }
    ++st.steps;
  }
  for (auto& tr : traj) {
    st.transitions += static_cast<int64_t>(tr.danger.size());
    if (std::find(tr.danger.begin(), tr.danger.end(), 1) != tr.danger.end()) st.relabelled += relabel(tr);
  }
  st.successes = tally.finish().successes;
  return traj;
}

Trainer::Trainer(const Env& env, const TrainConfig& cfg)
    : env_(env),
      cfg_(cfg),
      model_(make_random_cam_model(cfg.hidden, cfg.layers, env.spec().edge_dim, env.spec().action_dim,
                                   cfg.seed, env.spec().name, 0.0f)),
      params_(params_of(model_)),
      adam_(params_, cfg.lr, cfg.weight_decay),
      free_(cfg.buffer),
      danger_(cfg.buffer),
      pairs_(cfg.buffer) {}

TrainLogRow Trainer::round() {
  const int M = std::min(cfg_.update_every, cfg_.episodes - episode_);
  std::vector<std::vector<AgentTrajectory>> trajs(M);
  std::vector<RolloutStats> stats(M);
  // rollouts => labelled trajectories (episodes in parallel, the model fixed during a round)
  parallel_indices(M, cfg_.threads, [&](int k) { trajs[k] = rollout(env_, model_, cfg_, episode_ + k, stats[k]); });
  TrainLogRow row;
  int64_t danger = 0, transitions = 0, feasible = 0, successes = 0, agents = 0;
  for (int k = 0; k < M; ++k) {
    danger += stats[k].danger;
    transitions += stats[k].transitions;
    feasible += stats[k].feasible;
    successes += stats[k].successes;
    agents += stats[k].agents;
    row.relabelled += stats[k].relabelled;
    // trajectories => replay buffers, in episode order
    for (AgentTrajectory& tr : trajs[k]) {
      const int n = static_cast<int>(tr.samples.size());
      for (int t = 0; t < n; ++t) {
        if (t + 1 < n && !tr.danger[t] && !tr.danger[t + 1]) pairs_.push(tr.samples[t], tr.samples[t + 1]);
        (tr.danger[t] ? danger_ : free_).push(std::move(tr.samples[t]));
      }
    }
  }
  episode_ += M;
  // updates of the three-term loss on mini-batches of each buffer
  const int E = env_.spec().edge_dim, A = env_.spec().action_dim;
  for (int u = 0; u < cfg_.updates; ++u) {
    Stream rng(cfg_.seed, static_cast<uint64_t>(round_), static_cast<uint64_t>(u), 0, StreamPurpose::kTrain);
    std::vector<const GraphSample*> f, d, pn, px;
    for (size_t i : draw_indices(free_.size(), cfg_.batch, rng)) f.push_back(&free_.at(i));
    for (size_t i : draw_indices(danger_.size(), cfg_.batch, rng)) d.push_back(&danger_.at(i));
    for (size_t i : draw_indices(pairs_.size(), cfg_.batch, rng)) {
      pn.push_back(&pairs_.now(i));
      px.push_back(&pairs_.next(i));
    }
    LossBatch lb{make_graph_batch(f, E, A), make_graph_batch(d, E, A), make_graph_batch(pn, E, A),
                 make_graph_batch(px, E, A)};
    CamParams<float> grad = params_.zeros_like();
    const LossTerms t = cam_loss(params_, lb, cfg_.loss, grad, cfg_.threads);
    clip_grad_norm(grad, cfg_.clip);
    adam_.step(params_, grad);
    row.loss.free += t.free / cfg_.updates;
    row.loss.danger += t.danger / cfg_.updates;
    row.loss.pair += t.pair / cfg_.updates;
  }
  set_params(model_, params_);
  ++round_;
  row.episode = episode_;
  row.lr = adam_.lr();
  row.unsafe_rate = transitions > 0 ? static_cast<double>(danger) / transitions : 0.0;
  row.success_rate = agents > 0 ? static_cast<double>(successes) / agents : 0.0;
  row.admissible_ratio = transitions > 0 ? static_cast<double>(feasible) / transitions : 0.0;
  return row;
}

}  // namespace camx
