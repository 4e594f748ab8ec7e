#include "core/baselines/ddpg_train.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/baselines/ddpg.h"
#include "core/engine/engine.h"
#include "core/engine/episode_run.h"
#include "core/engine/metrics.h"
#include "core/engine/task.h"
#include "core/policy/ddpg.h"
#include "core/policy/nominal.h"
#include "core/train/replay.h"

namespace camx {

void ddpg_actor_actions(const std::vector<float>& nominal, float residual, MatT<float>& y) {
  if (residual <= 0) return;
  const int A = static_cast<int>(y.cols());
  for (Eigen::Index i = 0; i < y.rows(); ++i)
    for (int c = 0; c < A; ++c)
      y(i, c) = actor_action(y(i, c), nominal[static_cast<size_t>(i) * A + c], residual);
}

double ddpg_actor_objective(const RlNetParams<float>& critic, const GraphBatch& now,
                            const MatT<float>& y, const std::vector<float>& nominal,
                            float residual, MatT<float>& dy, PhaseClock& c) {
  using DC = DdpgConstants;
  const int G = now.n_graphs, A = static_cast<int>(y.cols());
  GraphBatch with_pi = now;
  MatT<float> act = y;
  ddpg_actor_actions(nominal, residual, act);
  std::copy(act.data(), act.data() + act.size(), with_pi.action.begin());
  const RlTape<float> tpi = c.time("forward", [&] { return rl_record(critic, with_pi); });
  // (the critic's own gradients are not wanted here: only d Q / d action, through its head)
  MatT<float> dqa = MatT<float>::Constant(G, 1, -1.0f / G), da;
  c.time("backward", [&] {
    rl_backward(critic, tpi, dqa, static_cast<RlNetParams<float>*>(nullptr), &da);
  });
  double value = 0;
  dy.resize(G, A);
  for (int i = 0; i < G; ++i) {
    value -= tpi.y(i, 0) / G;
    for (int k = 0; k < A; ++k) {
      const float a = y(i, k);
      value += DC::kActionPenalty * a * a / G;
      // through the clip of a residual actor's action: residual inside the box, 0 outside
      float g = da(i, k);
      if (residual > 0) {
        const float raw = nominal[static_cast<size_t>(i) * A + k] + residual * a;
        g = raw > -1.0f && raw < 1.0f ? residual * g : 0.0f;
      }
      dy(i, k) = g + static_cast<float>(2.0 * DC::kActionPenalty) * a / G;
    }
  }
  return value;
}

DdpgTrainer::DdpgTrainer(const Env& env, const TrainConfig& cfg)
    : BaselineTrainer(env, cfg, ddpg_method(), static_cast<float>(cfg.ddpg.residual)),
      target_actor_(model_.actor),
      target_critic_(model_.critic),
      replay_(cfg.buffer) {}

DdpgTrainer::Rollout DdpgTrainer::rollout(int e, const Episode& start) const {
  const EnvSpec& spec = env_.spec();
  const int A = spec.action_dim;
  const uint64_t case_seed = training_case_seed(cfg_, e);
  Rollout r;
  Episode ep = start;
  const int N = ep.n_agents;
  r.agents = N;
  if (N == 0) return r;
  std::vector<uint8_t> with_agent(N), with_obstacle(N), hit(N, 0);
  std::vector<float> reward(N), before, after;
  EpisodeRun run(env_, task_of_setting(cfg_.scene.setting), ep);
  goal_distances(spec, ep, before);
  StoredState s;
  // the potential field while warming up, then the actor with Gaussian noise
  auto act = [&](const SwarmGraph& g, const Episode& now, float* a) {
    const int t = run.steps();
    if (e < cfg_.ddpg.warmup) {
      reference_actions(env_, now, g, case_seed, t, a);
    } else {
      baseline_actions(env_, model_, now, g, 0, N, a);
      Stream rng(case_seed, 0, 0, static_cast<uint64_t>(t), StreamPurpose::kExplore);
      for (int k = 0; k < N * A; ++k)
        a[k] = std::clamp(a[k] + static_cast<float>(cfg_.ddpg.noise * rng.normal()), -1.0f, 1.0f);
    }
    s = StoredState{e, N, now.state, now.goal, {}, {}};
  };
  while (run.steps() < cfg_.max_steps) {
    run.step(act);
    env_.contacts(ep, with_agent.data(), with_obstacle.data(), run.scratch());
    const uint8_t* danger = run.danger();
    const bool all_at_goal = run.done();
    goal_distances(spec, ep, after);
    ddpg_rewards(N, with_agent.data(), with_obstacle.data(), before.data(), after.data(),
                 all_at_goal, reward.data());
    const bool collided = std::any_of(danger, danger + N, [](uint8_t d) { return d != 0; });
    // a collision (unless end_on_collision is off) or the end of the task ends the episode: no
    // value after it; the step limit does not (its last state is bootstrapped)
    const bool finished = (collided && cfg_.ddpg.end_on_collision) || all_at_goal;
    const float* act_taken = run.actions();
    double mean = 0;
    for (int i = 0; i < N; ++i) {
      s.rows.insert(s.rows.end(), act_taken + static_cast<size_t>(i) * A,
                    act_taken + static_cast<size_t>(i + 1) * A);
      s.rows.push_back(reward[i]);
      s.rows.push_back(finished ? 1.0f : 0.0f);
      hit[i] |= danger[i];
      mean += reward[i] / N;
    }
    s.next = ep.state;
    r.transitions.push_back(std::move(s));
    before.swap(after);
    r.reward += mean;
    r.collided = r.collided || collided;
    if (finished) break;
  }
  r.collided_agents = static_cast<int>(std::count(hit.begin(), hit.end(), 1));
  r.successes = run.task().finish(run.steps()).successes;
  return r;
}

DdpgTrainer::Batch DdpgTrainer::batch_of(const std::vector<const StoredState*>& batch) const {
  const int A = env_.spec().action_dim, W = A + 2;
  Batch b;
  b.now.action_dim = b.next.action_dim = A;
  Episode ep;
  SwarmGraph g;
  for (const StoredState* s : batch) {
    for (int k = 0; k < 2; ++k) {
      episode_of(*s, k == 1, ep, g);
      append_state(k == 0 ? b.now : b.next, g);
      if (model_.residual > 0) {
        const std::vector<float> u = nominal_actions(env_, ep);
        std::vector<float>& to = k == 0 ? b.nominal : b.nominal_next;
        to.insert(to.end(), u.begin(), u.end());
      }
    }
    for (int i = 0; i < s->n_agents; ++i) {
      const float* row = s->rows.data() + static_cast<size_t>(i) * W;
      b.now.action.insert(b.now.action.end(), row, row + A);
      b.reward.push_back(row[A]);
      b.finished.push_back(row[A + 1]);
    }
  }
  return b;
}

DdpgTerms DdpgTrainer::update(const std::vector<const StoredState*>& batch, uint64_t noise_seed) {
  using DC = DdpgConstants;
  Batch b = clock_.time("batches", [&] { return batch_of(batch); });
  GraphBatch &now = b.now, &next = b.next;
  const std::vector<float>&reward = b.reward, &finished = b.finished;
  const int G = now.n_graphs;
  DdpgTerms terms;
  if (G == 0) return terms;
  // the bodies' products: five forward passes, two backward (twice a forward each; the third,
  // through the critic to the action, stops at its head)
  clock_.add_flops(9 * gnn_record_flops(model_.critic, now.offset.back()));
  // the forward passes before any update, two at a time: the target's, and the critic's and
  // the actor's at x (each a function of its own weights: the same values in any order)
  PhaseClock& c = clock_;
  MatT<float> qn;
  RlTape<float> tq, pa;
  c.time("forward", [&] {
    parallel_indices(2, cfg_.threads, [&](int k) {
      if (k == 0) {
        qn = target_values(next, b.nominal_next, noise_seed);
      } else {
        tq = rl_record(model_.critic, now);
        pa = rl_record(model_.actor, now);
      }
    });
  });
  // the critic: mean (Q(x, a) - y)^2, y = r + gamma (1 - finished) Q'(x', pi'(x') + noise)
  MatT<float> dq(G, 1);
  for (int i = 0; i < G; ++i) {
    const float y = reward[i] + static_cast<float>(DC::kDiscount) * (1.0f - finished[i]) * qn(i, 0);
    const float d = tq.y(i, 0) - y;
    terms.critic += static_cast<double>(d) * d / G;
    dq(i, 0) = 2.0f * d / G;
  }
  RlNetParams<float> gc = model_.critic.zeros_like();
  c.time("backward", [&] { rl_backward(model_.critic, tq, dq, gc); });
  c.time("optimiser", [&] {
    clip_grad_norm(gc, cfg_.clip);
    adam_critic_.step(model_.critic, gc);
  });
  // the actor: -mean Q(x, pi(x)) + 0.1 mean ||output||^2, through the updated critic
  MatT<float> dpi;
  terms.actor = ddpg_actor_objective(model_.critic, now, pa.y, b.nominal, model_.residual, dpi, c);
  RlNetParams<float> ga = model_.actor.zeros_like();
  c.time("backward", [&] { rl_backward(model_.actor, pa, dpi, ga); });
  c.time("optimiser", [&] {
    clip_grad_norm(ga, cfg_.clip);
    adam_actor_.step(model_.actor, ga);
  });
  // Polyak averaging of the targets
  auto polyak = [](RlNetParams<float>& target, const RlNetParams<float>& p) {
    const float keep = static_cast<float>(DC::kPolyak),
                take = static_cast<float>(1.0 - DC::kPolyak);
    zip_arrays(target, p, [&](float* t, const float* s, Eigen::Index n) {
      for (Eigen::Index i = 0; i < n; ++i) t[i] = keep * t[i] + take * s[i];
    });
  };
  c.time("optimiser", [&] {
    polyak(target_critic_, model_.critic);
    polyak(target_actor_, model_.actor);
  });
  return terms;
}

MatT<float> DdpgTrainer::target_values(GraphBatch& next, const std::vector<float>& nominal,
                                       uint64_t noise_seed) const {
  using DC = DdpgConstants;
  const int A = env_.spec().action_dim, G = next.n_graphs;
  MatT<float> ta = rl_forward(target_actor_, next);
  // pi'(x'): the target actor's action (on the nominal one for a residual actor)
  ddpg_actor_actions(nominal, model_.residual, ta);
  Stream rng(noise_seed, 0, 0, 0, StreamPurpose::kTrain);
  next.action.resize(static_cast<size_t>(G) * A);
  for (int i = 0; i < G; ++i) {
    for (int c = 0; c < A; ++c) {
      const float n = static_cast<float>(
          std::clamp(DC::kTargetNoise * rng.normal(), -DC::kTargetClip, DC::kTargetClip));
      next.action[static_cast<size_t>(i) * A + c] = std::clamp(ta(i, c) + n, -1.0f, 1.0f);
    }
  }
  return rl_forward(target_critic_, next);
}

DdpgLogRow DdpgTrainer::round() {
  const int M = std::min(cfg_.update_every, cfg_.episodes - episode_);
  DdpgLogRow row;
  row.warmup = episode_ < cfg_.ddpg.warmup;
  std::vector<const Episode*> starts;
  for (int k = 0; k < M; ++k) starts.push_back(&scene(episode_ + k));
  std::vector<Rollout> rolls(M);
  // episodes in parallel, the actor fixed during a round
  clock_.time("rollout", [&] {
    parallel_indices(M, cfg_.threads,
                     [&](int k) { rolls[k] = rollout(episode_ + k, *starts[k]); });
  });
  int agents = 0, collided = 0, successes = 0;
  for (Rollout& r : rolls) {
    agents += r.agents;
    collided += r.collided_agents;
    successes += r.successes;
    row.reward += r.reward / M;
    for (StoredState& s : r.transitions) {
      replay_.push(std::move(s));
    }
  }
  episode_ += M;
  for (int u = 0; u < cfg_.updates && !replay_.empty(); ++u) {
    Stream rng(cfg_.seed, static_cast<uint64_t>(round_), static_cast<uint64_t>(u), 0,
               StreamPurpose::kTrain);
    std::vector<const StoredState*> batch;
    for (size_t i : draw_indices(replay_.size(), cfg_.batch, rng)) batch.push_back(&replay_[i]);
    const DdpgTerms t = update(batch, rng.next());
    row.loss.critic += t.critic / cfg_.updates;
    row.loss.actor += t.actor / cfg_.updates;
  }
  ++round_;
  row.episode = episode_;
  row.lr = adam_actor_.lr();
  row.unsafe_rate = agents > 0 ? static_cast<double>(collided) / agents : 0.0;
  row.success_rate = agents > 0 ? static_cast<double>(successes) / agents : 0.0;
  row.transitions = replay_.size();
  row.validation = maybe_validate();
  return row;
}

TensorFile DdpgTrainer::state() const {
  TensorFile f = common_state("camx-ddpg-state-1");
  f.metadata["round"] = std::to_string(round_);
  put_params(f, "target_actor", target_actor_);
  put_params(f, "target_critic", target_critic_);
  put_states(f, "replay", replay_);
  return f;
}

Status DdpgTrainer::restore(const TensorFile& f, const std::string& path) {
  auto staged = read_common(f, path, "camx-ddpg-state-1");
  if (!staged) return staged.error();
  StateMeta meta(f, path);
  const int64_t round = meta.integer("round");
  if (!meta.error().empty()) return Error{meta.error()};
  RlNetParams<float> ta = target_actor_, tc = target_critic_;
  if (auto st = get_params(f, path, "target_actor", ta); !st) return st;
  if (auto st = get_params(f, path, "target_critic", tc); !st) return st;
  Ring<StoredState> replay(cfg_.buffer);
  if (auto st = read_states(f, path, "replay", env_.spec().action_dim + 2, true, *staged, replay);
      !st)
    return st;
  commit(std::move(*staged));
  target_actor_ = std::move(ta);
  target_critic_ = std::move(tc);
  replay_ = std::move(replay);
  round_ = static_cast<int>(round);
  return Ok{};
}

}  // namespace camx

namespace camx {

std::string DdpgTrainer::log_header() const {
  return "episode,loss_critic,loss_actor,loss,warmup,lr,unsafe_rate,success_rate,return,"
         "transitions,val_unsafe_rate,val_success_rate,val_reward,val_collisions,val_best\n";
}

RoundReport DdpgTrainer::next_round() {
  const DdpgLogRow r = round();
  char line[320];
  std::snprintf(line, sizeof line, "%d,%.6f,%.6f,%.6f,%d,%.3g,%.6f,%.6f,%.4f,%zu,", r.episode,
                r.loss.critic, r.loss.actor, r.loss.total(), r.warmup ? 1 : 0, r.lr, r.unsafe_rate,
                r.success_rate, r.reward, r.transitions);
  return report_of(r, line + validation_cells(r.validation, true));
}

}  // namespace camx
