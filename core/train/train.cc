#include "core/train/train.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <numeric>

#include "core/engine/engine.h"
#include "core/engine/episode_run.h"
#include "core/engine/metrics.h"
#include "core/nn/cam_forward.h"
#include "core/nn/score_kernel.h"
#include "core/policy/cam.h"
#include "core/policy/decompose.h"
#include "core/policy/learned.h"
#include "core/policy/method.h"
#include "core/train/param_io.h"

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
      for (int c = 0; c < A; ++c)
        at[static_cast<size_t>(c) * kScoreBlock + j] = cand[static_cast<size_t>(lo + j) * A + c];
    }
    project_actions(m.field_wa.data(), H, A, at.data(), n, u.data());
    score_block(z.data(), u.data(), m.field_w2.data(), m.field_b2, H, n, phi.data() + lo);
  }
}

std::string scene_text(const SceneParams& s) {
  return s.setting + ": " + std::to_string(s.agents) + " agents, side " + std::to_string(s.size) +
         ", density " + exact_text(s.density) + (s.random_density ? " (random)" : "") +
         ", min obstacles " + std::to_string(s.min_obstacles) + ", goal distance " +
         std::to_string(s.min_dist) + ".." + std::to_string(s.max_dist);
}

}  // namespace

std::vector<std::pair<std::string, std::string>> config_fingerprint(const TrainConfig& c) {
  std::vector<std::pair<std::string, std::string>> f = {
      {"env", c.env},
      {"scene", scene_text(c.scene)},
      {"hidden", std::to_string(c.hidden)},
      {"layers", std::to_string(c.layers)},
      {"seed", std::to_string(c.seed)},
      {"max_steps", std::to_string(c.max_steps)},
      {"candidates", std::to_string(c.candidates)},
      {"explore", exact_text(c.explore)},
      {"update_every", std::to_string(c.update_every)},
      {"updates", std::to_string(c.updates)},
      {"batch", std::to_string(c.batch)},
      {"buffer", std::to_string(c.buffer)},
      {"lr", exact_text(c.lr)},
      {"weight_decay", exact_text(c.weight_decay)},
      {"clip", exact_text(c.clip)},
      {"gamma_free", exact_text(c.cam.loss.gamma_free)},
      {"gamma_danger", exact_text(c.cam.loss.gamma_danger)},
      {"gamma_pair", exact_text(c.cam.loss.gamma_pair)},
      {"lambda", exact_text(c.cam.loss.lambda)},
      {"threshold", exact_text(c.threshold)},
      {"validate_every", std::to_string(c.validate_every)},
      {"validation_scenes", std::to_string(c.validation_scenes)},
      {"validation_scene", scene_text(c.validation_scene)},
      {"validation_max_steps", std::to_string(c.validation_max_steps)},
      {"plateau_patience", std::to_string(c.plateau_patience)},
      {"plateau_factor", exact_text(c.plateau_factor)},
      {"min_lr", exact_text(c.min_lr)}};
  // the learned baselines came later: a CAM run's fingerprint does not name its method
  if (const LearnedMethod* l = c.method->learned()) {
    f.emplace_back("method", l->name());
    for (const TrainKey& key : train_keys()) {
      if (std::string(key.method) != l->name()) continue;
      const std::string value = train_key_text(c, key.name);
      if (!key.fingerprint_at_default && value == train_key_text(TrainConfig{}, key.name)) continue;
      f.emplace_back(key.name, value);
    }
  }
  // recovery labels came later: runs without them keep their fingerprint
  if (c.cam.recovery) f.emplace_back("recovery", "true");
  if (c.cam.applied_actions) f.emplace_back("applied_actions", "true");
  // and the env's preferred action among the candidates
  if (c.preferred_candidate) f.emplace_back("preferred_candidate", "true");
  // and the selection by safety and success
  if (c.select != Selection::kSafety) f.emplace_back("select", selection_name(c.select));
  // and other robot descriptions
  if (!c.robot_description.empty()) f.emplace_back("urdf", c.robot_description);
  // so did obstacle-free validation scenes
  if (c.validation_free_scenes > 0)
    f.emplace_back("validation_free_scenes", std::to_string(c.validation_free_scenes));
  // and initial weights from a file
  if (!c.init_file.empty()) f.emplace_back("init", c.init_file);
  // and agents that ignore phi
  if (c.cam.greedy_agents > 0) f.emplace_back("greedy_agents", exact_text(c.cam.greedy_agents));
  // and scenes of a second setting
  if (c.cam.mix_every > 0) {
    f.emplace_back("mix_scene", scene_text(c.cam.mix_scene));
    f.emplace_back("mix_every", std::to_string(c.cam.mix_every));
    if (c.cam.mix_greedy_agents >= 0)
      f.emplace_back("mix_greedy_agents", exact_text(c.cam.mix_greedy_agents));
  }
  return f;
}

void put_state_header(TensorFile& f, const std::string& format, const TrainConfig& cfg) {
  for (const auto& [key, value] : config_fingerprint(cfg)) f.metadata["config." + key] = value;
  f.metadata["format"] = format;
}

void put_plateau(TensorFile& f, const ReduceOnPlateau& plateau) {
  const ReduceOnPlateau::State ps = plateau.state();
  f.metadata["plateau.best"] = exact_text(ps.best);
  f.metadata["plateau.has_best"] = ps.has_best ? "1" : "0";
  f.metadata["plateau.bad"] = std::to_string(ps.bad);
}

ReduceOnPlateau::State get_plateau(StateMeta& meta) {
  return {meta.real("plateau.best"), meta.integer("plateau.has_best") != 0,
          static_cast<int>(meta.integer("plateau.bad"))};
}

void put_best(TensorFile& f, const std::optional<Validation>& best) {
  if (!best) return;
  f.metadata["best.episode"] = std::to_string(best->episode);
  f.metadata["best.unsafe_rate"] = exact_text(best->unsafe_rate);
  f.metadata["best.success_rate"] = exact_text(best->success_rate);
  f.metadata["best.reward"] = exact_text(best->reward);
  f.metadata["best.collisions"] = exact_text(best->collisions);
}

std::optional<Validation> get_best(StateMeta& meta) {
  if (!meta.get("best.episode")) return std::nullopt;
  Validation v{static_cast<int>(meta.integer("best.episode")),
               meta.real("best.unsafe_rate"),
               meta.real("best.success_rate"),
               meta.real("best.reward"),
               true,
               0.0};
  // (states written before the collisions were kept have none)
  if (meta.get("best.collisions")) v.collisions = meta.real("best.collisions");
  return v;
}

double selection_score(const Validation& v, Selection s) {
  return s == Selection::kSafety ? v.unsafe_rate : v.unsafe_rate + (1.0 - v.success_rate);
}

bool better_than(const Validation& v, const std::optional<Validation>& best, Selection s) {
  if (!best) return true;
  const double a = selection_score(v, s), b = selection_score(*best, s);
  return a < b || (a == b && v.reward > best->reward);
}

int choose_candidate(const float* phi, const float* cost, int nc, float tau, double explore,
                     Stream& rng, std::vector<int>& admissible) {
  admissible.clear();
  for (int j = 0; j < nc; ++j) {
    if (phi[j] > tau) admissible.push_back(j);
  }
  const bool random = rng.uniform_double() < explore;
  if (!admissible.empty()) {
    return random ? admissible[rng.below(static_cast<uint32_t>(admissible.size()))]
                  : *std::min_element(admissible.begin(), admissible.end(), [&](int a, int b) {
                      return cost[a] < cost[b] || (cost[a] == cost[b] && a < b);
                    });
  }
  return random ? static_cast<int>(rng.below(static_cast<uint32_t>(nc)))
                : static_cast<int>(std::max_element(phi, phi + nc) - phi);
}

namespace {

// whether a training episode's scene comes from the mix_setting
bool mix_episode(const TrainConfig& cfg, int episode) {
  return cfg.cam.mix_every > 0 && episode % cfg.cam.mix_every == cfg.cam.mix_every - 1;
}

}  // namespace

const SceneParams& training_scene(const TrainConfig& cfg, int episode) {
  return mix_episode(cfg, episode) ? cfg.cam.mix_scene : cfg.scene;
}

namespace {

// the agents that ignore phi in a training episode (a stream of their own: the others' draws
// unchanged)
std::vector<uint8_t> greedy_agents(const TrainConfig& cfg, int episode, uint64_t case_seed, int N) {
  std::vector<uint8_t> greedy(N, 0);
  const double p_greedy = mix_episode(cfg, episode) && cfg.cam.mix_greedy_agents >= 0
                              ? cfg.cam.mix_greedy_agents
                              : cfg.cam.greedy_agents;
  if (p_greedy > 0)
    for (int i = 0; i < N; ++i)
      greedy[i] = Stream(case_seed, 1, i, 0, StreamPurpose::kExplore).uniform_double() < p_greedy;
  return greedy;
}

}  // namespace

std::vector<AgentTrajectory> rollout(const Env& env, const CamModel& m, const TrainConfig& cfg,
                                     int episode, RolloutStats& st) {
  const EnvSpec& spec = env.spec();
  const int A = spec.action_dim, E = spec.edge_dim, nc = cfg.candidates;
  const uint64_t case_seed =
      Stream(cfg.seed, static_cast<uint64_t>(episode), 0, 0, StreamPurpose::kScene).next();
  const SceneParams& sp = training_scene(cfg, episode);
  auto scene = env.make_scene(sp, case_seed);
  if (!scene) return {};
  Episode& ep = *scene;
  const int N = ep.n_agents;
  std::vector<AgentTrajectory> traj(N);
  std::vector<float> cand(static_cast<size_t>(nc) * A), cost(nc), phi;
  std::vector<float> depth(N, 0.0f), depth_next(N, 0.0f);
  std::vector<int> admissible;
  ScoreScratch score_scratch;
  // the setting's task moves the goals (the chasing game's targets) as in the engine
  EpisodeRun run(env, task_of_setting(sp.setting), ep);
  if (cfg.cam.recovery) env.penetration(ep, depth.data(), run.scratch());
  st = RolloutStats{};
  st.agents = N;
  const float tau = m.threshold;
  const std::vector<uint8_t> greedy = greedy_agents(cfg, episode, case_seed, N);
  // every agent's choice by phi (explored), its graph and feasibility recorded
  auto act = [&](const SwarmGraph& g, const Episode& e, float* actions) {
    const int t = run.steps();
    for (int i = 0; i < N; ++i) {
      const int off = g.offset[i], n = g.edges_of(i);
      make_candidates(env, e, cfg.preferred_candidate, case_seed, i, t, nc, cand.data());
      env.preference(e, i, cand.data(), nc, cost.data());
      score_all(m, g.feature.data() + static_cast<size_t>(off) * E, g.type.data() + off, n,
                cand.data(), nc, score_scratch, phi);
      Stream rng(case_seed, 0, i, t, StreamPurpose::kExplore);
      int pick = choose_candidate(phi.data(), cost.data(), nc, tau, cfg.explore, rng, admissible);
      if (greedy[i])
        pick = static_cast<int>(std::min_element(cost.begin(), cost.end()) - cost.begin());
      std::memcpy(actions + static_cast<size_t>(i) * A, cand.data() + static_cast<size_t>(pick) * A,
                  sizeof(float) * A);
      GraphSample s;
      s.feature.assign(g.feature.begin() + static_cast<size_t>(off) * E,
                       g.feature.begin() + static_cast<size_t>(off + n) * E);
      s.type.assign(g.type.begin() + off, g.type.begin() + off + n);
      traj[i].samples.push_back(std::move(s));
      traj[i].feasible.push_back(admissible.empty() ? 0 : 1);
      st.feasible += admissible.empty() ? 0 : 1;
    }
    // each transition records the action as chosen or, with applied_actions, as the env applies
    // it (an arm at its goal holds still: zero rates)
    if (cfg.cam.applied_actions) env.applied_actions(e, actions);
    for (int i = 0; i < N; ++i)
      traj[i].samples.back().action.assign(actions + static_cast<size_t>(i) * A,
                                           actions + static_cast<size_t>(i + 1) * A);
  };
  while (run.steps() < cfg.max_steps && !run.done()) {
    run.step(act);
    // label of each transition: the next state is in danger (unless a recovery)
    if (cfg.cam.recovery) env.penetration(ep, depth_next.data(), run.scratch());
    for (int i = 0; i < N; ++i) {
      traj[i].danger.push_back(
          transition_label(run.danger()[i], cfg.cam.recovery, depth[i], depth_next[i]));
      st.danger += run.danger()[i];
    }
    depth.swap(depth_next);
    ++st.steps;
  }
  for (auto& tr : traj) {
    st.transitions += static_cast<int64_t>(tr.danger.size());
    if (std::find(tr.danger.begin(), tr.danger.end(), 1) != tr.danger.end())
      st.relabelled += relabel(tr);
  }
  st.successes = run.task().finish(st.steps).successes;
  return traj;
}

namespace {

// the config's initial weights (its metadata dropped, threshold 0 as the rollouts use them), or
// random ones from the seed
CamModel initial_model(const Env& env, const TrainConfig& cfg) {
  if (!cfg.cam.init)
    return make_random_cam_model(cfg.hidden, cfg.layers, env.spec().edge_dim, env.spec().action_dim,
                                 cfg.seed, env.spec().name, 0.0f);
  CamModel m = *cfg.cam.init;
  m.metadata.clear();
  m.threshold = 0.0f;
  return m;
}

}  // namespace

CamTrainer::CamTrainer(const Env& env, const TrainConfig& cfg)
    : env_(env),
      cfg_(cfg),
      model_(initial_model(env, cfg)),
      params_(params_of(model_)),
      adam_(params_, cfg.lr, cfg.weight_decay),
      free_(cfg.buffer),
      danger_(cfg.buffer),
      pairs_(cfg.buffer),
      plateau_(cfg.plateau_factor, cfg.plateau_patience, cfg.min_lr),
      best_params_(params_) {}

CamModel CamTrainer::best_model() const {
  CamModel m = model_;
  if (best_) set_params(m, best_params_);
  m.threshold = cfg_.threshold;
  return m;
}

EvalConfig validation_config(const TrainConfig& cfg, const Method& method) {
  EvalConfig ec;
  ec.scene = cfg.validation_scene.agents > 0 ? cfg.validation_scene : cfg.scene;
  ec.policy.method = &method;
  ec.policy.candidates = cfg.candidates;
  ec.policy.preferred_candidate = cfg.preferred_candidate;
  ec.cases = cfg.validation_scenes;
  ec.seed = Stream(cfg.seed, 0, 0, 0, StreamPurpose::kValidation).next();
  ec.max_steps = cfg.validation_max_steps;
  ec.threads = cfg.threads;
  ec.task = &task_of_setting(ec.scene.setting);
  return ec;
}

Validation validation_of(Result<std::vector<EpisodeResult>> results, int episode) {
  Validation v;
  v.episode = episode;
  // training-distribution scenes always exist (their parameters are checked when the config
  // is read): a scene that cannot be generated counts as unsafe
  if (!results || results->empty()) {
    v.unsafe_rate = 1.0;
    return v;
  }
  const double n = static_cast<double>(results->size());
  for (const EpisodeResult& r : *results) {
    v.unsafe_rate += (1.0 - r.metrics.safety_rate) / n;
    v.success_rate += r.metrics.success_rate / n;
    v.reward += r.metrics.reward / n;
    v.collisions += static_cast<double>(r.metrics.collisions) / n;
  }
  return v;
}

Validation CamTrainer::validate() const {
  CamModel m = model_;
  m.threshold = cfg_.threshold;
  const EvalConfig ec = validation_config(cfg_, cam_method());
  auto results = run_episodes(env_, &m, ec);
  if (results && cfg_.validation_free_scenes > 0) {
    // the first scenes once more, their obstacles removed (the same starts and goals)
    EvalConfig free = ec;
    free.cases = cfg_.validation_free_scenes;
    free.scene.density = 0.0;
    free.scene.random_density = false;
    free.scene.min_obstacles = -1;
    auto more = run_episodes(env_, &m, free);
    if (more)
      results->insert(results->end(), more->begin(), more->end());
    else
      results = more.error();
  }
  return validation_of(std::move(results), episode_);
}

TrainLogRow CamTrainer::round() {
  const int M = std::min(cfg_.update_every, cfg_.episodes - episode_);
  std::vector<std::vector<AgentTrajectory>> trajs(M);
  std::vector<RolloutStats> stats(M);
  // rollouts => labelled trajectories (episodes in parallel, the model fixed during a round)
  clock_.time("rollout", [&] {
    parallel_indices(M, cfg_.threads, [&](int k) {
      trajs[k] = rollout(env_, model_, cfg_, episode_ + k, stats[k]);
    });
  });
  TrainLogRow row;
  int64_t danger = 0, transitions = 0, feasible = 0, successes = 0, agents = 0;
  for (int k = 0; k < M; ++k) {
    danger += stats[k].danger;
    transitions += stats[k].transitions;
    feasible += stats[k].feasible;
    successes += stats[k].successes;
    agents += stats[k].agents;
    row.relabelled += stats[k].relabelled;
  }
  // trajectories => replay buffers, in episode order
  clock_.time("buffers", [&] {
    for (std::vector<AgentTrajectory>& episode : trajs)
      for (AgentTrajectory& tr : episode) {
        const int n = static_cast<int>(tr.samples.size());
        for (int t = 0; t < n; ++t) {
          if (t + 1 < n && !tr.danger[t] && !tr.danger[t + 1])
            pairs_.push(tr.samples[t], tr.samples[t + 1]);
          (tr.danger[t] ? danger_ : free_).push(std::move(tr.samples[t]));
        }
      }
  });
  episode_ += M;
  // updates of the three-term loss on mini-batches of each buffer
  const int E = env_.spec().edge_dim, A = env_.spec().action_dim;
  for (int u = 0; u < cfg_.updates; ++u) {
    Stream rng(cfg_.seed, static_cast<uint64_t>(round_), static_cast<uint64_t>(u), 0,
               StreamPurpose::kTrain);
    const LossBatch lb = clock_.time("batches", [&] {
      std::vector<const GraphSample*> f, d, pn, px;
      for (size_t i : draw_indices(free_.size(), cfg_.batch, rng)) f.push_back(&free_.at(i));
      for (size_t i : draw_indices(danger_.size(), cfg_.batch, rng)) d.push_back(&danger_.at(i));
      for (size_t i : draw_indices(pairs_.size(), cfg_.batch, rng)) {
        pn.push_back(&pairs_.now(i));
        px.push_back(&pairs_.next(i));
      }
      return LossBatch{make_graph_batch(f, E, A), make_graph_batch(d, E, A),
                       make_graph_batch(pn, E, A), make_graph_batch(px, E, A)};
    });
    CamParams<float> grad = params_.zeros_like();
    const LossTerms t = cam_loss(params_, lb, cfg_.cam.loss, grad, cfg_.threads, &clock_);
    clock_.time("optimiser", [&] {
      clip_grad_norm(grad, cfg_.clip);
      adam_.step(params_, grad);
    });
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
  if (episode_ / cfg_.validate_every > (episode_ - M) / cfg_.validate_every || done()) {
    Validation v = clock_.time("validation", [&] { return validate(); });
    v.best = better_than(v, best_, cfg_.select);
    if (v.best) {
      best_ = v;
      best_params_ = params_;
    }
    adam_.set_lr(plateau_.step(selection_score(v, cfg_.select), adam_.lr()));
    row.validation = v;
  }
  return row;
}

TensorFile CamTrainer::state() const {
  TensorFile f;
  put_state_header(f, "camx-train-state-1", cfg_);
  f.metadata["episode"] = std::to_string(episode_);
  f.metadata["round"] = std::to_string(round_);
  f.metadata["adam.steps"] = std::to_string(adam_.steps());
  f.metadata["adam.lr"] = exact_text(adam_.lr());
  put_plateau(f, plateau_);
  put_params(f, "params", params_);
  put_params(f, "adam.m", adam_.first_moment());
  put_params(f, "adam.v", adam_.second_moment());
  put_best(f, best_);
  if (best_) put_params(f, "best", best_params_);
  const int E = env_.spec().edge_dim, A = env_.spec().action_dim;
  put_buffer(f, "free", free_, E, A);
  put_buffer(f, "danger", danger_, E, A);
  put_buffer(f, "pairs.now", pairs_.now_buffer(), E, A);
  put_buffer(f, "pairs.next", pairs_.next_buffer(), E, A);
  return f;
}

Status CamTrainer::restore(const TensorFile& f, const std::string& path) {
  if (auto st = check_state_header(f, path, "camx-train-state-1", config_fingerprint(cfg_)); !st)
    return st;
  StateMeta meta(f, path);
  auto integer = [&](const std::string& key) { return meta.integer(key); };
  auto real = [&](const std::string& key) { return meta.real(key); };
  const int64_t episode = integer("episode"), round = integer("round"),
                steps = integer("adam.steps");
  const double lr = real("adam.lr");
  const ReduceOnPlateau::State ps = get_plateau(meta);
  const std::optional<Validation> best = get_best(meta);
  if (!meta.error().empty()) return Error{meta.error()};
  CamParams<float> params = params_, m = params_, v = params_, best_params = params_;
  for (auto [prefix, dst] : {std::pair{"params", &params}, {"adam.m", &m}, {"adam.v", &v}}) {
    if (auto st = get_params(f, path, prefix, *dst); !st) return st;
  }
  if (best) {
    if (auto st = get_params(f, path, "best", best_params); !st) return st;
  }
  const int E = env_.spec().edge_dim, A = env_.spec().action_dim;
  ReplayBuffer free(cfg_.buffer), danger(cfg_.buffer);
  PairBuffer pairs(cfg_.buffer);
  for (auto [prefix, dst] : {std::pair{"free", &free},
                             {"danger", &danger},
                             {"pairs.now", &pairs.now_buffer()},
                             {"pairs.next", &pairs.next_buffer()}}) {
    if (auto st = get_buffer(f, path, prefix, E, A, *dst); !st) return st;
  }
  if (pairs.now_buffer().size() != pairs.next_buffer().size()) {
    return Error{path + ": key 'pairs.next.offset': expected as many samples as 'pairs.now'"};
  }
  // all read: commit
  params_ = std::move(params);
  adam_.first_moment() = std::move(m);
  adam_.second_moment() = std::move(v);
  adam_.set_steps(steps);
  adam_.set_lr(lr);
  plateau_.restore(ps);
  best_ = best;
  best_params_ = best ? std::move(best_params) : params_;
  free_ = std::move(free);
  danger_ = std::move(danger);
  pairs_ = std::move(pairs);
  episode_ = static_cast<int>(episode);
  round_ = static_cast<int>(round);
  set_params(model_, params_);
  return Ok{};
}

}  // namespace camx

namespace camx {

ValidationSummary summary_of(const Validation& v) {
  ValidationSummary s;
  s.episode = v.episode;
  s.unsafe_rate = v.unsafe_rate;
  s.success_rate = v.success_rate;
  s.reward = v.reward;
  s.best = v.best;
  return s;
}

std::string validation_cells(const std::optional<Validation>& v, bool collisions) {
  char line[160];
  if (!v) return collisions ? ",,,,\n" : ",,,\n";
  if (collisions)
    std::snprintf(line, sizeof line, "%.6f,%.6f,%.6f,%.3f,%d\n", v->unsafe_rate, v->success_rate,
                  v->reward, v->collisions, v->best ? 1 : 0);
  else
    std::snprintf(line, sizeof line, "%.6f,%.6f,%.6f,%d\n", v->unsafe_rate, v->success_rate,
                  v->reward, v->best ? 1 : 0);
  return line;
}

std::string CamTrainer::log_header() const {
  return "episode,loss_free,loss_danger,loss_pair,loss,lr,unsafe_rate,success_rate,relabelled,"
         "admissible_ratio,val_unsafe_rate,val_success_rate,val_reward,val_best\n";
}

RoundReport CamTrainer::next_round() {
  const TrainLogRow r = round();
  char line[320];
  std::snprintf(line, sizeof line, "%d,%.6f,%.6f,%.6f,%.6f,%.3g,%.6f,%.6f,%lld,%.6f,", r.episode,
                r.loss.free, r.loss.danger, r.loss.pair, r.loss.total(), r.lr, r.unsafe_rate,
                r.success_rate, static_cast<long long>(r.relabelled), r.admissible_ratio);
  return report_of(r, line + validation_cells(r.validation, false));
}

std::optional<ValidationSummary> CamTrainer::best_summary() const {
  if (!best_) return std::nullopt;
  return summary_of(*best_);
}

TensorFile CamTrainer::best_model_file() const { return cam_model_to_tensors(best_model()); }

TensorFile CamTrainer::last_model_file() const {
  CamModel m = model_;
  m.threshold = cfg_.threshold;
  return cam_model_to_tensors(m);
}

}  // namespace camx
