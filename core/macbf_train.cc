#include "core/macbf_train.h"

#include <algorithm>
#include <numeric>

#include "core/engine.h"
#include "core/metrics.h"
#include "core/param_io.h"
#include "core/replay.h"

namespace camx {

void reference_actions(const Env& env, const Episode& ep, const SwarmGraph& g, uint64_t case_seed,
                       int step, float* actions) {
  PolicyConfig pf;
  pf.method = Method::kPotentialField;
  pf.candidates = 2000;
  pf.field_agents = false;
  pf.field_min_distance = 0.1f;
  PolicyScratch scratch;
  select_actions(env, nullptr, pf, ep, g, 0, ep.n_agents, case_seed, step, scratch, actions);
}

namespace {

uint64_t case_seed_of(const TrainConfig& cfg, int episode) {
  return Stream(cfg.seed, static_cast<uint64_t>(episode), 0, 0, StreamPurpose::kScene).next();
}

// the states of a buffer as tensors prefix.scene, .agents (I64, n), .state, .goal, .reference
// (F32, concatenated) and .danger (I64, concatenated)
void put_states(TensorFile& f, const std::string& prefix, const std::deque<MacbfState>& buf) {
  Tensor scene{"I64", {static_cast<int64_t>(buf.size())}, {}, {}}, agents = scene;
  Tensor state{"F32", {0}, {}, {}}, goal = state, ref = state;
  Tensor danger{"I64", {0}, {}, {}};
  for (const MacbfState& s : buf) {
    scene.ints.push_back(s.scene);
    agents.ints.push_back(s.n_agents);
    state.data.insert(state.data.end(), s.state.begin(), s.state.end());
    goal.data.insert(goal.data.end(), s.goal.begin(), s.goal.end());
    ref.data.insert(ref.data.end(), s.reference.begin(), s.reference.end());
    danger.ints.insert(danger.ints.end(), s.danger.begin(), s.danger.end());
  }
  state.shape = {static_cast<int64_t>(state.data.size())};
  goal.shape = {static_cast<int64_t>(goal.data.size())};
  ref.shape = {static_cast<int64_t>(ref.data.size())};
  danger.shape = {static_cast<int64_t>(danger.ints.size())};
  f.tensors[prefix + ".scene"] = std::move(scene);
  f.tensors[prefix + ".agents"] = std::move(agents);
  f.tensors[prefix + ".state"] = std::move(state);
  f.tensors[prefix + ".goal"] = std::move(goal);
  f.tensors[prefix + ".reference"] = std::move(ref);
  f.tensors[prefix + ".danger"] = std::move(danger);
}

Status get_states(const TensorFile& f, const std::string& path, const std::string& prefix,
                  const EnvSpec& spec, int episodes, std::deque<MacbfState>& out) {
  const char* keys[] = {".scene", ".agents", ".state", ".goal", ".reference", ".danger"};
  const Tensor* t[6];
  for (int k = 0; k < 6; ++k) {
    auto it = f.tensors.find(prefix + keys[k]);
    const bool ints = k < 2 || k == 5;
    if (it == f.tensors.end() || it->second.dtype != (ints ? "I64" : "F32"))
      return Error{path + ": key '" + prefix + keys[k] + "' is missing or not " + (ints ? "I64" : "F32")};
    t[k] = &it->second;
  }
  const size_t n = t[0]->ints.size();
  if (t[1]->ints.size() != n) return Error{path + ": key '" + prefix + ".agents': expected " + std::to_string(n) + " values"};
  const int S = spec.state_dim, P = spec.pos_dim, A = spec.action_dim;
  size_t agents = 0;
  for (size_t i = 0; i < n; ++i) {
    const int64_t a = t[1]->ints[i], sc = t[0]->ints[i];
    if (a <= 0 || a > 100000 || sc < 0 || sc >= episodes)
      return Error{path + ": key '" + prefix + ".agents' / '.scene': sample " + std::to_string(i) + " is out of range"};
    agents += static_cast<size_t>(a);
  }
  if (t[2]->data.size() != agents * S || t[3]->data.size() != agents * P ||
      t[4]->data.size() != agents * A || t[5]->ints.size() != agents)
    return Error{path + ": key '" + prefix + ".state': the arrays do not match the agent counts"};
  out.clear();
  size_t at = 0;
  for (size_t i = 0; i < n; ++i) {
    MacbfState s;
    s.scene = static_cast<int>(t[0]->ints[i]);
    s.n_agents = static_cast<int>(t[1]->ints[i]);
    const size_t na = static_cast<size_t>(s.n_agents);
    s.state.assign(t[2]->data.begin() + at * S, t[2]->data.begin() + (at + na) * S);
    s.goal.assign(t[3]->data.begin() + at * P, t[3]->data.begin() + (at + na) * P);
    s.reference.assign(t[4]->data.begin() + at * A, t[4]->data.begin() + (at + na) * A);
    for (size_t j = 0; j < na; ++j) s.danger.push_back(t[5]->ints[at + j] != 0);
    at += na;
    out.push_back(std::move(s));
  }
  return Ok{};
}

void push_bounded(std::deque<MacbfState>& buf, MacbfState s, size_t capacity) {
  buf.push_back(std::move(s));
  while (buf.size() > capacity) buf.pop_front();
}

}  // namespace

MacbfTrainer::MacbfTrainer(const Env& env, const TrainConfig& cfg)
    : env_(env),
      cfg_(cfg),
      model_(make_random_baseline(Method::kMacbf, env.spec(), cfg.hidden, cfg.layers, cfg.seed)),
      adam_actor_(model_.actor, cfg.lr, cfg.weight_decay),
      adam_barrier_(model_.critic, cfg.lr, cfg.weight_decay),
      plateau_(cfg.plateau_factor, cfg.plateau_patience, cfg.min_lr),
      best_model_(model_) {}

std::shared_ptr<const Episode> MacbfTrainer::scene(int episode) const {
  auto it = scenes_.find(episode);
  return it == scenes_.end() ? nullptr : it->second;
}

MacbfSample MacbfTrainer::sample_of(const MacbfState& s) const {
  MacbfSample out;
  out.ep = *scene(s.scene);
  out.ep.state = s.state;
  out.ep.goal = s.goal;
  out.reference = s.reference;
  out.danger = s.danger;
  SwarmGraph g;
  EnvScratch scratch;
  env_.build_graph(out.ep, g, scratch);
  add_goal_edges(env_, out.ep, g, out.graph);
  return out;
}

BaselineModel MacbfTrainer::best_model() const { return best_ ? best_model_ : model_; }

Validation MacbfTrainer::validate() const {
  EvalConfig ec;
  ec.scene = cfg_.validation_scene.agents > 0 ? cfg_.validation_scene : cfg_.scene;
  ec.policy.method = Method::kMacbf;
  ec.policy.baseline = &model_;
  ec.cases = cfg_.validation_scenes;
  ec.seed = Stream(cfg_.seed, 0, 0, 0, StreamPurpose::kValidation).next();
  ec.max_steps = cfg_.validation_max_steps;
  ec.threads = cfg_.threads;
  ec.task = &task_of_setting(ec.scene.setting);
  Validation v;
  v.episode = episode_;
  auto results = run_episodes(env_, nullptr, ec);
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

MacbfLogRow MacbfTrainer::round() {
  const EnvSpec& spec = env_.spec();
  const int A = spec.action_dim;
  const int e = episode_;
  MacbfLogRow row;
  // one episode of the actor without noise: every state into a buffer
  const uint64_t case_seed = case_seed_of(cfg_, e);
  auto made = env_.make_scene(cfg_.scene, case_seed);
  if (made) {
    Episode& ep = *made;
    scenes_[e] = std::make_shared<const Episode>(ep);
    const int N = ep.n_agents;
    std::vector<uint8_t> danger(N), at_goal(N);
    std::vector<float> act(static_cast<size_t>(N) * A), ref(act.size());
    SwarmGraph g;
    EnvScratch es;
    EpisodeTally tally(N);
    env_.check(ep, danger.data(), at_goal.data(), es);
    bool done_all = tally.observe(danger.data(), at_goal.data());
    int64_t states = 0, in_danger = 0;
    for (int t = 0; t < cfg_.max_steps && !done_all; ++t) {
      env_.build_graph(ep, g, es);
      baseline_actions(env_, model_, ep, g, 0, N, act.data());
      reference_actions(env_, ep, g, case_seed, t, ref.data());
      MacbfState s{e, N, ep.state, ep.goal, ref, danger};
      const bool any = std::any_of(danger.begin(), danger.end(), [](uint8_t d) { return d != 0; });
      push_bounded(any ? danger_ : free_, std::move(s), cfg_.buffer);
      env_.step(ep, act.data());
      env_.check(ep, danger.data(), at_goal.data(), es);
      done_all = tally.observe(danger.data(), at_goal.data());
      states += N;
      in_danger += std::count(danger.begin(), danger.end(), 1);
    }
    row.unsafe_rate = states > 0 ? static_cast<double>(in_danger) / states : 0.0;
    row.success_rate = tally.finish().success_rate;
  }
  ++episode_;
  // iterations on batches of both buffers, one network learning
  row.barrier = (e / cfg_.alternate) % 2 == 0;
  for (int u = 0; u < cfg_.updates; ++u) {
    Stream rng(cfg_.seed, static_cast<uint64_t>(e), static_cast<uint64_t>(u), 0, StreamPurpose::kTrain);
    std::vector<const MacbfState*> picked;
    for (size_t i : draw_indices(free_.size(), cfg_.batch, rng)) picked.push_back(&free_[i]);
    for (size_t i : draw_indices(danger_.size(), cfg_.batch, rng)) picked.push_back(&danger_[i]);
    if (picked.empty()) break;
    std::vector<MacbfSample> samples(picked.size());
    parallel_indices(static_cast<int>(picked.size()), cfg_.threads,
                     [&](int i) { samples[i] = sample_of(*picked[i]); });
    std::vector<const MacbfSample*> batch;
    for (const MacbfSample& s : samples) batch.push_back(&s);
    RlNetParams<float> grad = row.barrier ? model_.critic.zeros_like() : model_.actor.zeros_like();
    const MacbfTerms t = macbf_loss(env_, model_.critic, model_.actor, batch,
                                    row.barrier ? &grad : nullptr, row.barrier ? nullptr : &grad,
                                    cfg_.threads);
    clip_grad_norm(grad, cfg_.clip);
    if (row.barrier)
      adam_barrier_.step(model_.critic, grad);
    else
      adam_actor_.step(model_.actor, grad);
    row.loss.safe += t.safe / cfg_.updates;
    row.loss.danger += t.danger / cfg_.updates;
    row.loss.deriv += t.deriv / cfg_.updates;
    row.loss.reference += t.reference / cfg_.updates;
  }
  row.episode = episode_;
  row.lr = adam_actor_.lr();
  row.free = free_.size();
  row.danger = danger_.size();
  if (episode_ % cfg_.validate_every == 0 || done()) {
    Validation v = validate();
    v.best = better_than(v, best_);
    if (v.best) {
      best_ = v;
      best_model_ = model_;
    }
    // the plateau watches collisions + 100 (1 - success), as the reference's
    const double lr = plateau_.step(v.collisions + 100.0 * (1.0 - v.success_rate), adam_actor_.lr());
    adam_actor_.set_lr(lr);
    adam_barrier_.set_lr(lr);
    row.validation = v;
  }
  return row;
}

TensorFile MacbfTrainer::state() const {
  TensorFile f;
  put_state_header(f, "camx-macbf-state-1", cfg_);
  f.metadata["episode"] = std::to_string(episode_);
  f.metadata["adam.steps"] = std::to_string(adam_actor_.steps());
  f.metadata["adam.barrier_steps"] = std::to_string(adam_barrier_.steps());
  f.metadata["adam.lr"] = exact_text(adam_actor_.lr());
  put_plateau(f, plateau_);
  put_params(f, "actor", model_.actor);
  put_params(f, "barrier", model_.critic);
  put_params(f, "adam_actor.m", adam_actor_.first_moment());
  put_params(f, "adam_actor.v", adam_actor_.second_moment());
  put_params(f, "adam_barrier.m", adam_barrier_.first_moment());
  put_params(f, "adam_barrier.v", adam_barrier_.second_moment());
  put_best(f, best_);
  if (best_) {
    put_params(f, "best.actor", best_model_.actor);
    put_params(f, "best.barrier", best_model_.critic);
  }
  put_states(f, "free", free_);
  put_states(f, "danger", danger_);
  return f;
}

Status MacbfTrainer::restore(const TensorFile& f, const std::string& path) {
  if (auto st = check_state_header(f, path, "camx-macbf-state-1", config_fingerprint(cfg_)); !st)
    return st;
  StateMeta meta(f, path);
  const int64_t episode = meta.integer("episode");
  const int64_t steps = meta.integer("adam.steps"), bsteps = meta.integer("adam.barrier_steps");
  const double lr = meta.real("adam.lr");
  const ReduceOnPlateau::State ps = get_plateau(meta);
  const std::optional<Validation> best = get_best(meta);
  if (!meta.error().empty()) return Error{meta.error()};
  if (episode > cfg_.episodes)
    return Error{path + ": metadata 'episode': " + std::to_string(episode) + " is past the run's " +
                 std::to_string(cfg_.episodes) + " episodes"};
  BaselineModel model = model_, best_model = model_;
  RlAdam aa = adam_actor_, ab = adam_barrier_;
  const std::pair<const char*, RlNetParams<float>*> nets[] = {
      {"actor", &model.actor},
      {"barrier", &model.critic},
      {"adam_actor.m", &aa.first_moment()},
      {"adam_actor.v", &aa.second_moment()},
      {"adam_barrier.m", &ab.first_moment()},
      {"adam_barrier.v", &ab.second_moment()}};
  for (auto [prefix, dst] : nets)
    if (auto st = get_params(f, path, prefix, *dst); !st) return st;
  if (best) {
    if (auto st = get_params(f, path, "best.actor", best_model.actor); !st) return st;
    if (auto st = get_params(f, path, "best.barrier", best_model.critic); !st) return st;
  }
  std::deque<MacbfState> free, danger;
  const int seen = static_cast<int>(episode);
  if (auto st = get_states(f, path, "free", env_.spec(), seen, free); !st) return st;
  if (auto st = get_states(f, path, "danger", env_.spec(), seen, danger); !st) return st;
  // the scenes the buffers' states come from (pure functions of the seed and episode)
  std::map<int, std::shared_ptr<const Episode>> scenes;
  for (const auto* buf : {&free, &danger}) {
    for (const MacbfState& s : *buf) {
      if (scenes.count(s.scene)) continue;
      auto ep = env_.make_scene(cfg_.scene, case_seed_of(cfg_, s.scene));
      if (!ep) return Error{path + ": the scene of episode " + std::to_string(s.scene) + " cannot be made: " + ep.error().message};
      if (ep->n_agents != s.n_agents)
        return Error{path + ": a state of episode " + std::to_string(s.scene) + " has " + std::to_string(s.n_agents) + " agents, its scene " + std::to_string(ep->n_agents)};
      scenes[s.scene] = std::make_shared<const Episode>(std::move(*ep));
    }
  }
  // all read: commit
  aa.set_steps(steps);
  ab.set_steps(bsteps);
  aa.set_lr(lr);
  ab.set_lr(lr);
  model_ = std::move(model);
  adam_actor_ = std::move(aa);
  adam_barrier_ = std::move(ab);
  plateau_.restore(ps);
  best_ = best;
  best_model_ = best ? std::move(best_model) : model_;
  free_ = std::move(free);
  danger_ = std::move(danger);
  scenes_ = std::move(scenes);
  episode_ = seen;
  return Ok{};
}

}  // namespace camx
