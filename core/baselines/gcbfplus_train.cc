#include "core/baselines/gcbfplus_train.h"

#include <algorithm>
#include <cstdio>

#include "core/engine/engine.h"
#include "core/engine/episode_run.h"
#include "core/engine/task.h"
#include "core/policy/gcbfplus.h"
#include "core/policy/nominal.h"
#include "core/train/param_io.h"
#include "core/train/replay.h"

namespace camx {

GcbfTrainer::GcbfTrainer(const Env& env, const TrainConfig& cfg)
    : BaselineTrainer(env, cfg, gcbfplus_method(), gcbfplus_method().residual_scale()),
      all_(cfg.buffer),
      unsafe_(cfg.buffer),
      target_(model_.critic) {
  // the paper's optimiser is AdamW (optax.adamw): its weight decay shrinks the weights beside the
  // Adam step. Added to the gradient (torch.optim.Adam, the other baselines' reference), it is
  // all an Adam step sees where the loss's own gradient is small, and walks those weights to 0.
  if (cfg.gcbf.optimizer == "adamw") {
    adam_actor_.decouple_weight_decay();
    adam_critic_.decouple_weight_decay();
  }
}

GcbfLossParams GcbfTrainer::loss_params() const {
  GcbfLossParams p;
  p.residual = model_.residual;
  p.action_coef = cfg_.gcbf.action_coef;
  p.h_dot_coef = cfg_.gcbf.h_dot_coef;
  p.qp_alpha = static_cast<float>(cfg_.gcbf.qp_alpha);
  return p;
}

GcbfSample GcbfTrainer::sample_of(const StoredState& s) const {
  const int A = env_.spec().action_dim;
  GcbfSample out;
  episode_of(s, false, out.ep, out.graph);
  for (int i = 0; i < s.n_agents; ++i) {
    const float* row = s.rows.data() + static_cast<size_t>(i) * (A + 1);
    out.nominal.insert(out.nominal.end(), row, row + A);
    out.label.push_back(static_cast<uint8_t>(row[A]));
  }
  return out;
}

void GcbfTrainer::collect(int e, Episode ep, GcbfLogRow& row) {
  const int A = env_.spec().action_dim;
  const int N = ep.n_agents;
  EpisodeRun run(env_, task_of_setting(cfg_.scene.setting), ep);
  int64_t states = 0, in_danger = 0, labelled = 0;
  // the episode's states with their nominal actions, and their labels and danger in order
  std::vector<StoredState> stored;
  std::vector<std::vector<uint8_t>> labels, danger;
  const bool rollout_safe = cfg_.gcbf.safe_labels == "rollout";
  auto act = [&](const SwarmGraph& g, const Episode& now, float* a) {
    const std::vector<float> u = nominal_actions(env_, now);
    baseline_actions(env_, model_, now, g, 0, N, a, u.data());
    if (rollout_safe) danger.emplace_back();
    std::vector<uint8_t>* now_danger = rollout_safe ? &danger.back() : nullptr;
    labels.push_back(lookahead_unsafe(env_, now, cfg_.gcbf.horizon, &u, now_danger));
    StoredState s{e, N, now.state, now.goal, {}, {}};
    for (int i = 0; i < N; ++i) {
      s.rows.insert(s.rows.end(), u.begin() + static_cast<size_t>(i) * A,
                    u.begin() + static_cast<size_t>(i + 1) * A);
      s.rows.push_back(0.0f);  // its label, once the episode has ended
    }
    stored.push_back(std::move(s));
  };
  while (run.steps() < cfg_.max_steps && !run.done()) {
    run.step(act);
    states += N;
    in_danger += std::count(run.danger(), run.danger() + N, 1);
  }
  if (rollout_safe) rollout_safe_labels(labels, danger, cfg_.gcbf.horizon);
  for (size_t t = 0; t < stored.size(); ++t) {
    StoredState& s = stored[t];
    for (int i = 0; i < N; ++i)
      s.rows[static_cast<size_t>(i) * (A + 1) + A] = labels[t][i];
    const int64_t k = std::count(labels[t].begin(), labels[t].end(), kGcbfUnsafe);
    labelled += k;
    if (k > 0) unsafe_.push(s);
    all_.push(std::move(s));
  }
  row.unsafe_rate = states > 0 ? static_cast<double>(in_danger) / states : 0.0;
  row.labelled = states > 0 ? static_cast<double>(labelled) / states : 0.0;
  row.success_rate = run.task().finish(run.steps()).success_rate;
}

GcbfLogRow GcbfTrainer::round() {
  const int e = episode_;
  GcbfLogRow row;
  Episode ep = scene(e);
  if (ep.n_agents > 0) clock_.time("rollout", [&] { collect(e, std::move(ep), row); });
  ++episode_;
  const GcbfLossParams lp = loss_params();
  int done = 0;
  for (int u = 0; u < cfg_.updates; ++u) {
    Stream rng(cfg_.seed, static_cast<uint64_t>(e), static_cast<uint64_t>(u), 0,
               StreamPurpose::kTrain);
    std::vector<const StoredState*> picked;
    for (size_t i : draw_indices(all_.size(), cfg_.batch, rng)) picked.push_back(&all_[i]);
    for (size_t i : draw_indices(unsafe_.size(), cfg_.batch, rng)) picked.push_back(&unsafe_[i]);
    if (picked.empty()) break;
    std::vector<GcbfSample> samples(picked.size());
    clock_.time("batches", [&] {
      parallel_indices(static_cast<int>(picked.size()), cfg_.threads,
                       [&](int i) { samples[i] = sample_of(*picked[i]); });
    });
    std::vector<const GcbfSample*> batch;
    for (const GcbfSample& s : samples) batch.push_back(&s);
    RlNetParams<float> gc = model_.critic.zeros_like(), ga = model_.actor.zeros_like();
    // the bodies' products: five forward passes (barrier at x and x', policy, the target at x
    // and x'), three backward (twice a forward each) and the target's to its inputs
    int64_t edges = 0;
    for (const GcbfSample& s : samples) edges += s.graph.offset.back();
    clock_.add_flops(12 * gnn_record_flops(model_.critic, edges));
    const GcbfTerms t = clock_.time("forward + backward", [&] {
      return gcbfplus_loss(env_, model_.critic, target_, model_.actor, batch, lp, &gc, &ga,
                           cfg_.threads);
    });
    clock_.time("optimiser", [&] {
      clip_grad_norm(gc, cfg_.clip);
      clip_grad_norm(ga, cfg_.clip);
      adam_critic_.step(model_.critic, gc);
      adam_actor_.step(model_.actor, ga);
    });
    row.loss += t;
    ++done;
  }
  if (done > 0) {
    for (double* v : {&row.loss.unsafe, &row.loss.safe, &row.loss.h_dot, &row.loss.action,
                      &row.loss.sum, &row.loss.slack})
      *v /= done;
    // the target barrier half-way towards the barrier
    zip_arrays(target_, model_.critic, [](float* t, const float* s, Eigen::Index n) {
      for (Eigen::Index i = 0; i < n; ++i) t[i] = 0.5f * t[i] + 0.5f * s[i];
    });
  }
  row.episode = episode_;
  row.lr = adam_actor_.lr();
  row.all = all_.size();
  row.unsafe = unsafe_.size();
  row.validation = maybe_validate();
  return row;
}

TensorFile GcbfTrainer::state() const {
  TensorFile f = common_state("camx-gcbfplus-state-1");
  put_params(f, "target_cbf", target_);
  put_states(f, "all", all_);
  put_states(f, "unsafe", unsafe_);
  return f;
}

Status GcbfTrainer::restore(const TensorFile& f, const std::string& path) {
  auto staged = read_common(f, path, "camx-gcbfplus-state-1");
  if (!staged) return staged.error();
  const int width = env_.spec().action_dim + 1;
  RlNetParams<float> target = target_;
  if (auto st = get_params(f, path, "target_cbf", target); !st) return st;
  Ring<StoredState> all(cfg_.buffer), unsafe(cfg_.buffer);
  if (auto st = read_states(f, path, "all", width, false, *staged, all); !st) return st;
  if (auto st = read_states(f, path, "unsafe", width, false, *staged, unsafe); !st) return st;
  for (const auto& [name, ring] : {std::pair{"all", &all}, std::pair{"unsafe", &unsafe}})
    for (const StoredState& s : *ring)
      for (size_t at = width - 1; at < s.rows.size(); at += width)
        if (const float l = s.rows[at]; l != 0.0f && l != 1.0f && l != 2.0f)
          return Error{path + ": tensor '" + name + ".rows': expected labels 0 (safe), 1 (unsafe) "
                       "or 2 (unlabelled), got " + std::to_string(s.rows[at])};
  commit(std::move(*staged));
  target_ = std::move(target);
  all_ = std::move(all);
  unsafe_ = std::move(unsafe);
  return Ok{};
}

std::string GcbfTrainer::log_header() const {
  return "episode,loss_unsafe,loss_safe,loss_h_dot,loss_action,loss,qp_slack,lr,unsafe_rate,"
         "labelled_unsafe,success_rate,all_states,unsafe_states,val_unsafe_rate,"
         "val_success_rate,val_reward,val_collisions,val_best\n";
}

RoundReport GcbfTrainer::next_round() {
  const GcbfLogRow r = round();
  char line[320];
  std::snprintf(line, sizeof line, "%d,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.3g,%.6f,%.6f,%.6f,%zu,%zu,",
                r.episode, r.loss.unsafe, r.loss.safe, r.loss.h_dot, r.loss.action, r.loss.total(),
                r.loss.slack, r.lr, r.unsafe_rate, r.labelled, r.success_rate, r.all, r.unsafe);
  return report_of(r, line + validation_cells(r.validation, true));
}

}  // namespace camx
