#include "core/baselines/macbf_train.h"

#include <algorithm>
#include <cstdio>

#include "core/engine/engine.h"
#include "core/engine/episode_run.h"
#include "core/engine/metrics.h"
#include "core/engine/task.h"
#include "core/policy/macbf.h"
#include "core/train/replay.h"

namespace camx {

namespace {}  // namespace

MacbfTrainer::MacbfTrainer(const Env& env, const TrainConfig& cfg)
    : BaselineTrainer(env, cfg, macbf_method(), 0.0f), free_(cfg.buffer), danger_(cfg.buffer) {}

MacbfSample MacbfTrainer::sample_of(const StoredState& s) const {
  const int A = env_.spec().action_dim;
  MacbfSample out;
  episode_of(s, false, out.ep, out.graph);
  for (int i = 0; i < s.n_agents; ++i) {
    const float* row = s.rows.data() + static_cast<size_t>(i) * (A + 1);
    out.reference.insert(out.reference.end(), row, row + A);
    out.danger.push_back(row[A] != 0.0f);
  }
  return out;
}

MacbfLogRow MacbfTrainer::round() {
  const int A = env_.spec().action_dim;
  const int e = episode_;
  MacbfLogRow row;
  // one episode of the actor without noise: every state into a buffer
  const uint64_t case_seed = training_case_seed(cfg_, e);
  Episode ep = scene(e);
  const int N = ep.n_agents;
  if (N > 0) clock_.time("rollout", [&] {
    std::vector<float> ref(static_cast<size_t>(N) * A);
    EpisodeRun run(env_, task_of_setting(cfg_.scene.setting), ep);
    int64_t states = 0, in_danger = 0;
    // the actor's actions; the state with its reference actions and flags into a buffer
    auto act = [&](const SwarmGraph& g, const Episode& now, float* a) {
      baseline_actions(env_, model_, now, g, 0, N, a);
      reference_actions(env_, now, g, case_seed, run.steps(), ref.data());
      StoredState s{e, N, now.state, now.goal, {}, {}};
      const uint8_t* danger = run.danger();
      for (int i = 0; i < N; ++i) {
        s.rows.insert(s.rows.end(), ref.begin() + static_cast<size_t>(i) * A,
                      ref.begin() + static_cast<size_t>(i + 1) * A);
        s.rows.push_back(danger[i] ? 1.0f : 0.0f);
      }
      const bool any = std::any_of(danger, danger + N, [](uint8_t d) { return d != 0; });
      (any ? danger_ : free_).push(std::move(s));
    };
    while (run.steps() < cfg_.max_steps && !run.done()) {
      run.step(act);
      states += N;
      in_danger += std::count(run.danger(), run.danger() + N, 1);
    }
    row.unsafe_rate = states > 0 ? static_cast<double>(in_danger) / states : 0.0;
    row.success_rate = run.task().finish(run.steps()).success_rate;
  });
  ++episode_;
  // iterations on batches of both buffers, one network learning
  row.barrier = (e / cfg_.macbf.alternate) % 2 == 0;
  for (int u = 0; u < cfg_.updates; ++u) {
    Stream rng(cfg_.seed, static_cast<uint64_t>(e), static_cast<uint64_t>(u), 0,
               StreamPurpose::kTrain);
    std::vector<const StoredState*> picked;
    for (size_t i : draw_indices(free_.size(), cfg_.batch, rng)) picked.push_back(&free_[i]);
    for (size_t i : draw_indices(danger_.size(), cfg_.batch, rng)) picked.push_back(&danger_[i]);
    if (picked.empty()) break;
    std::vector<MacbfSample> samples(picked.size());
    clock_.time("batches", [&] {
      parallel_indices(static_cast<int>(picked.size()), cfg_.threads,
                       [&](int i) { samples[i] = sample_of(*picked[i]); });
    });
    std::vector<const MacbfSample*> batch;
    for (const MacbfSample& s : samples) batch.push_back(&s);
    RlNetParams<float> grad = row.barrier ? model_.critic.zeros_like() : model_.actor.zeros_like();
    // the bodies' products: three forward passes, two backward (twice a forward each; the
    // barrier's through x' only to the edges while the actor learns)
    int64_t edges = 0;
    for (const MacbfSample& s : samples) edges += s.graph.offset.back();
    clock_.add_flops((row.barrier ? 7 : 6) * gnn_record_flops(model_.critic, edges));
    const MacbfTerms t = clock_.time("forward + backward", [&] {
      return macbf_loss(env_, model_.critic, model_.actor, batch, row.barrier ? &grad : nullptr,
                        row.barrier ? nullptr : &grad, cfg_.threads);
    });
    clock_.time("optimiser", [&] {
      clip_grad_norm(grad, cfg_.clip);
      if (row.barrier)
        adam_critic_.step(model_.critic, grad);
      else
        adam_actor_.step(model_.actor, grad);
    });
    row.loss.safe += t.safe / cfg_.updates;
    row.loss.danger += t.danger / cfg_.updates;
    row.loss.deriv += t.deriv / cfg_.updates;
    row.loss.reference += t.reference / cfg_.updates;
  }
  row.episode = episode_;
  row.lr = adam_actor_.lr();
  row.free = free_.size();
  row.danger = danger_.size();
  row.validation = maybe_validate();
  return row;
}

TensorFile MacbfTrainer::state() const {
  TensorFile f = common_state("camx-macbf-state-2");
  put_states(f, "free", free_);
  put_states(f, "danger", danger_);
  return f;
}

Status MacbfTrainer::restore(const TensorFile& f, const std::string& path) {
  auto staged = read_common(f, path, "camx-macbf-state-2");
  if (!staged) return staged.error();
  const int width = env_.spec().action_dim + 1;
  Ring<StoredState> free(cfg_.buffer), danger(cfg_.buffer);
  if (auto st = read_states(f, path, "free", width, false, *staged, free); !st) return st;
  if (auto st = read_states(f, path, "danger", width, false, *staged, danger); !st) return st;
  commit(std::move(*staged));
  free_ = std::move(free);
  danger_ = std::move(danger);
  return Ok{};
}

}  // namespace camx

namespace camx {

std::string MacbfTrainer::log_header() const {
  return "episode,loss_safe,loss_danger,loss_deriv,loss_reference,loss,network,lr,unsafe_rate,"
         "success_rate,free_states,danger_states,val_unsafe_rate,val_success_rate,val_reward,"
         "val_collisions,val_best\n";
}

RoundReport MacbfTrainer::next_round() {
  const MacbfLogRow r = round();
  char line[320];
  std::snprintf(line, sizeof line, "%d,%.6f,%.6f,%.6f,%.6f,%.6f,%s,%.3g,%.6f,%.6f,%zu,%zu,",
                r.episode, r.loss.safe, r.loss.danger, r.loss.deriv, r.loss.reference,
                r.loss.total(), r.barrier ? "barrier" : "actor", r.lr, r.unsafe_rate,
                r.success_rate, r.free, r.danger);
  return report_of(r, line + validation_cells(r.validation, true));
}

}  // namespace camx
