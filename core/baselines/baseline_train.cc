#include "core/baselines/baseline_train.h"

#include "core/engine/engine.h"
#include "core/engine/task.h"
#include "core/policy/potential_field.h"
#include "core/train/param_io.h"

namespace camx {

void reference_actions(const Env& env, const Episode& ep, const SwarmGraph& g, uint64_t case_seed,
                       int step, float* actions) {
  PolicyConfig pf;
  pf.method = &potential_field_method();
  pf.candidates = 2000;
  pf.field_agents = false;
  pf.field_min_distance = 0.1f;
  PolicyScratch scratch;
  act_agents(env, nullptr, pf, ep, g, 0, ep.n_agents, case_seed, step, scratch, actions);
}

uint64_t training_case_seed(const TrainConfig& cfg, int episode) {
  return Stream(cfg.seed, static_cast<uint64_t>(episode), 0, 0, StreamPurpose::kScene).next();
}

namespace {

// the config's initial weights (their metadata dropped), or random ones from the seed; the
// run's residual either way
BaselineModel initial_baseline(const LearnedMethod& method, const EnvSpec& spec,
                               const TrainConfig& cfg, float residual) {
  BaselineModel m = cfg.baseline_init
                        ? *cfg.baseline_init
                        : make_random_baseline(method, spec, cfg.hidden, cfg.layers, cfg.seed);
  m.metadata.clear();
  m.residual = residual;
  return m;
}

}  // namespace

BaselineTrainer::BaselineTrainer(const Env& env, const TrainConfig& cfg,
                                 const LearnedMethod& method, float residual)
    : env_(env),
      cfg_(cfg),
      method_(method),
      model_(initial_baseline(method, env.spec(), cfg, residual)),
      adam_actor_(model_.actor, cfg.lr, cfg.weight_decay),
      adam_critic_(model_.critic, cfg.lr, cfg.weight_decay),
      plateau_(cfg.plateau_factor, cfg.plateau_patience, cfg.min_lr),
      best_model_(model_) {}

const Episode& BaselineTrainer::scene(int episode) {
  auto& slot = scenes_[episode];
  if (!slot) {
    auto made = env_.make_scene(cfg_.scene, training_case_seed(cfg_, episode));
    // training scenes always exist (their parameters are checked when the config is read)
    slot = std::make_shared<const Episode>(made ? std::move(*made) : Episode{});
  }
  return *slot;
}

void BaselineTrainer::episode_of(const StoredState& s, bool next, Episode& ep,
                                 SwarmGraph& graph) const {
  ep = *scenes_.at(s.scene);
  ep.state = next ? s.next : s.state;
  ep.goal = s.goal;
  SwarmGraph g;
  EnvScratch scratch;
  env_.build_graph(ep, g, scratch);
  add_goal_edges(env_, ep, g, graph);
}

std::optional<ValidationSummary> BaselineTrainer::best_summary() const {
  if (!best_) return std::nullopt;
  return summary_of(*best_);
}

TensorFile BaselineTrainer::best_model_file() const {
  return baseline_model_to_tensors(best_model());
}

TensorFile BaselineTrainer::last_model_file() const { return baseline_model_to_tensors(model_); }

Validation BaselineTrainer::validate() const {
  EvalConfig ec = validation_config(cfg_, method_);
  ec.policy.baseline = &model_;
  return validation_of(run_episodes(env_, nullptr, ec), episode_);
}

std::optional<Validation> BaselineTrainer::maybe_validate() {
  if (episode_ % cfg_.validate_every != 0 && !done()) return std::nullopt;
  Validation v = clock_.time("validation", [&] { return validate(); });
  v.best = better_than(v, best_, cfg_.select);
  if (v.best) {
    best_ = v;
    best_model_ = model_;
  }
  // the plateau watches collisions + 100 (1 - success), as the reference's
  const double lr = plateau_.step(v.collisions + 100.0 * (1.0 - v.success_rate), adam_actor_.lr());
  adam_actor_.set_lr(lr);
  adam_critic_.set_lr(lr);
  return v;
}

TensorFile BaselineTrainer::common_state(const std::string& format) const {
  TensorFile f;
  put_state_header(f, format, cfg_);
  f.metadata["episode"] = std::to_string(episode_);
  f.metadata["adam.actor_steps"] = std::to_string(adam_actor_.steps());
  f.metadata["adam.critic_steps"] = std::to_string(adam_critic_.steps());
  f.metadata["adam.actor_lr"] = exact_text(adam_actor_.lr());
  f.metadata["adam.critic_lr"] = exact_text(adam_critic_.lr());
  put_plateau(f, plateau_);
  put_params(f, "actor", model_.actor);
  put_params(f, "critic", model_.critic);
  put_params(f, "adam_actor.m", adam_actor_.first_moment());
  put_params(f, "adam_actor.v", adam_actor_.second_moment());
  put_params(f, "adam_critic.m", adam_critic_.first_moment());
  put_params(f, "adam_critic.v", adam_critic_.second_moment());
  put_best(f, best_);
  if (best_) {
    put_params(f, "best.actor", best_model_.actor);
    put_params(f, "best.critic", best_model_.critic);
  }
  return f;
}

void BaselineTrainer::put_states(TensorFile& f, const std::string& prefix,
                                 const Ring<StoredState>& buf) const {
  Tensor scene{"I64", {static_cast<int64_t>(buf.size())}, {}, {}}, agents = scene;
  Tensor state{"F32", {0}, {}, {}}, goal = state, rows = state, next = state;
  for (const StoredState& s : buf) {
    scene.ints.push_back(s.scene);
    agents.ints.push_back(s.n_agents);
    state.data.insert(state.data.end(), s.state.begin(), s.state.end());
    goal.data.insert(goal.data.end(), s.goal.begin(), s.goal.end());
    rows.data.insert(rows.data.end(), s.rows.begin(), s.rows.end());
    next.data.insert(next.data.end(), s.next.begin(), s.next.end());
  }
  for (Tensor* t : {&state, &goal, &rows, &next}) t->shape = {static_cast<int64_t>(t->data.size())};
  f.tensors[prefix + ".scene"] = std::move(scene);
  f.tensors[prefix + ".agents"] = std::move(agents);
  f.tensors[prefix + ".state"] = std::move(state);
  f.tensors[prefix + ".goal"] = std::move(goal);
  f.tensors[prefix + ".rows"] = std::move(rows);
  f.tensors[prefix + ".next"] = std::move(next);
}

Result<BaselineTrainer::Staged> BaselineTrainer::read_common(const TensorFile& f,
                                                             const std::string& path,
                                                             const std::string& format) const {
  if (auto st = check_state_header(f, path, format, config_fingerprint(cfg_)); !st)
    return st.error();
  StateMeta meta(f, path);
  Staged s{0, model_, model_, adam_actor_, adam_critic_, {}, {}, {}};
  const int64_t episode = meta.integer("episode");
  const int64_t as = meta.integer("adam.actor_steps"), cs = meta.integer("adam.critic_steps");
  const double alr = meta.real("adam.actor_lr"), clr = meta.real("adam.critic_lr");
  s.plateau = get_plateau(meta);
  s.best = get_best(meta);
  if (!meta.error().empty()) return Error{meta.error()};
  if (episode > cfg_.episodes)
    return Error{path + ": metadata 'episode': " + std::to_string(episode) + " is past the run's " +
                 std::to_string(cfg_.episodes) + " episodes"};
  s.episode = static_cast<int>(episode);
  const std::pair<const char*, RlNetParams<float>*> nets[] = {
      {"actor", &s.model.actor},
      {"critic", &s.model.critic},
      {"adam_actor.m", &s.actor.first_moment()},
      {"adam_actor.v", &s.actor.second_moment()},
      {"adam_critic.m", &s.critic.first_moment()},
      {"adam_critic.v", &s.critic.second_moment()}};
  for (auto [prefix, dst] : nets)
    if (auto st = get_params(f, path, prefix, *dst); !st) return st.error();
  if (s.best) {
    if (auto st = get_params(f, path, "best.actor", s.best_model.actor); !st) return st.error();
    if (auto st = get_params(f, path, "best.critic", s.best_model.critic); !st) return st.error();
  }
  s.actor.set_steps(as);
  s.critic.set_steps(cs);
  s.actor.set_lr(alr);
  s.critic.set_lr(clr);
  return s;
}

Status BaselineTrainer::read_states(const TensorFile& f, const std::string& path,
                                    const std::string& prefix, int width, bool with_next,
                                    Staged& staged, Ring<StoredState>& out) const {
  const char* keys[] = {".scene", ".agents", ".state", ".goal", ".rows", ".next"};
  const Tensor* t[6];
  for (int k = 0; k < 6; ++k) {
    auto it = f.tensors.find(prefix + keys[k]);
    const char* dtype = k < 2 ? "I64" : "F32";
    if (it == f.tensors.end() || it->second.dtype != dtype)
      return Error{path + ": key '" + prefix + keys[k] + "' is missing or not " + dtype};
    t[k] = &it->second;
  }
  const size_t n = t[0]->ints.size();
  if (t[1]->ints.size() != n)
    return Error{path + ": key '" + prefix + ".agents': expected " + std::to_string(n) + " values"};
  const size_t S = env_.spec().state_dim, P = env_.spec().pos_dim, W = width;
  size_t agents = 0;
  for (size_t i = 0; i < n; ++i) {
    const int64_t a = t[1]->ints[i], sc = t[0]->ints[i];
    if (a <= 0 || a > 100000 || sc < 0 || sc >= staged.episode)
      return Error{path + ": key '" + prefix + ".agents' / '.scene': state " + std::to_string(i) +
                   " is out of range"};
    agents += static_cast<size_t>(a);
  }
  if (t[2]->data.size() != agents * S || t[3]->data.size() != agents * P ||
      t[4]->data.size() != agents * W || t[5]->data.size() != (with_next ? agents * S : 0))
    return Error{path + ": key '" + prefix + ".state': the arrays do not match the agent counts"};
  out.clear();
  size_t at = 0;
  for (size_t i = 0; i < n; ++i) {
    StoredState s;
    s.scene = static_cast<int>(t[0]->ints[i]);
    s.n_agents = static_cast<int>(t[1]->ints[i]);
    const size_t na = static_cast<size_t>(s.n_agents);
    auto slice = [&](const Tensor* x, size_t w) {
      return std::vector<float>(x->data.begin() + at * w, x->data.begin() + (at + na) * w);
    };
    s.state = slice(t[2], S);
    s.goal = slice(t[3], P);
    s.rows = slice(t[4], W);
    if (with_next) s.next = slice(t[5], S);
    at += na;
    if (!staged.scenes.count(s.scene)) {
      // the scene the state comes from (a pure function of the seed and episode)
      auto ep = env_.make_scene(cfg_.scene, training_case_seed(cfg_, s.scene));
      if (!ep)
        return Error{path + ": the scene of episode " + std::to_string(s.scene) +
                     " cannot be made: " + ep.error().message};
      staged.scenes[s.scene] = std::make_shared<const Episode>(std::move(*ep));
    }
    if (staged.scenes[s.scene]->n_agents != s.n_agents)
      return Error{path + ": key '" + prefix + ".agents': state " + std::to_string(i) + " has " +
                   std::to_string(s.n_agents) + " agents, its scene " +
                   std::to_string(staged.scenes[s.scene]->n_agents)};
    out.push(std::move(s));
  }
  return Ok{};
}

void BaselineTrainer::commit(Staged&& s) {
  episode_ = s.episode;
  model_ = std::move(s.model);
  adam_actor_ = std::move(s.actor);
  adam_critic_ = std::move(s.critic);
  plateau_.restore(s.plateau);
  best_ = s.best;
  best_model_ = best_ ? std::move(s.best_model) : model_;
  scenes_ = std::move(s.scenes);
}

}  // namespace camx
