#include <gtest/gtest.h>

#include <cmath>

#include "core/base/rng.h"
#include "core/baselines/cbf_qp.h"
#include "core/baselines/gcbfplus.h"
#include "core/baselines/gcbfplus_train.h"
#include "core/baselines/macbf.h"
#include "core/policy/gcbfplus.h"
#include "core/policy/candidates.h"
#include "core/policy/nominal.h"
#include "envs/car.h"
#include "envs/registry.h"
#include "envs/swarm_scene.h"
#include "baseline_test_util.h"

namespace camx {

namespace {

// the best objective over a fine grid of the box (the slack at its best for each point)
double grid_minimum(const CbfQp& qp, int steps) {
  const int A = static_cast<int>(qp.nominal.size());
  double best = 1e300;
  std::vector<float> u(A);
  int n = 1;
  for (int d = 0; d < A; ++d) n *= steps + 1;
  for (int j = 0; j < n; ++j) {
    for (int d = 0, rest = j; d < A; ++d, rest /= steps + 1)
      u[d] = qp.lo + (qp.hi - qp.lo) * static_cast<float>(rest % (steps + 1)) / steps;
    best = std::min(best, cbf_qp_objective(qp, u.data()));
  }
  return best;
}

// a barrier whose values over the samples' graphs are centred on `at` (the head's bias moved)
void centre(RlNetParams<float>& barrier, const std::vector<const GcbfSample*>& batch, float at) {
  double sum = 0;
  int n = 0;
  for (const GcbfSample* s : batch) {
    const MatT<float> h = rl_forward(barrier, agent_graphs(s->graph));
    sum += h.sum();
    n += static_cast<int>(h.rows());
  }
  barrier.head.l2.b(0) += at - static_cast<float>(sum / n);
}

GcbfSample sample_of(const Env& env, uint64_t seed, int horizon) {
  auto params = env.setting_params("chase", 9, -1);
  auto ep = env.make_scene(*params, seed);
  EXPECT_TRUE(ep.ok());
  GcbfSample s;
  s.ep = *ep;
  SwarmGraph base;
  EnvScratch scratch;
  env.build_graph(s.ep, base, scratch);
  EXPECT_TRUE(add_goal_edges(env, s.ep, base, s.graph));
  s.nominal = nominal_actions(env, s.ep);
  s.label = lookahead_unsafe(env, s.ep, horizon);  // unsafe (1) or safe (0)
  return s;
}

TrainConfig tiny_gcbf(int threads) {
  CarEnv car;
  TrainConfig cfg;
  cfg.method = &gcbfplus_method();
  cfg.scene = *setting_params(car.spec(), "train", 4, -1);
  cfg.hidden = 8;
  cfg.layers = 2;
  cfg.episodes = 5;
  cfg.updates = 2;
  cfg.batch = 10;
  cfg.buffer = 400;
  cfg.lr = 3e-4;
  cfg.max_steps = 20;
  cfg.seed = 5;
  cfg.validate_every = 3;
  cfg.validation_scenes = 2;
  cfg.validation_max_steps = 20;
  cfg.gcbf.horizon = 8;
  cfg.threads = threads;
  return cfg;
}

using test::weights;

}  // namespace

// the exact solver against a fine grid of the box, on random problems of one and two actions
// whose condition holds at the nominal action, needs the box, or needs the slack
TEST(CbfQp, MatchesTheBestPointOfAFineGrid) {
  Stream rng(3, 0, 0, 0, StreamPurpose::kTrain);
  int relaxed = 0, moved = 0;
  for (int k = 0; k < 300; ++k) {
    const int A = 1 + k % 2;
    CbfQp qp;
    for (int d = 0; d < A; ++d) {
      qp.nominal.push_back(rng.uniform(-1.0f, 1.0f));
      qp.gradient.push_back(k % 7 == 0 && d == 0 ? 0.0f : rng.uniform(-3.0f, 3.0f));
    }
    qp.bound = rng.uniform(-3.0f, 6.0f);
    qp.slack_price = k % 3 == 0 ? 0.5f : 1000.0f;  // a cheap slack too: both parts move
    const CbfQpSolution s = solve_cbf_qp(qp);
    double cu = 0;
    for (int d = 0; d < A; ++d) {
      EXPECT_GE(s.action[d], qp.lo);
      EXPECT_LE(s.action[d], qp.hi);
      cu += qp.gradient[d] * s.action[d];
    }
    EXPECT_GE(s.slack, 0.0f);
    EXPECT_GE(cu + s.slack - qp.bound, -1e-4) << k;
    EXPECT_NEAR(s.objective, cbf_qp_objective(qp, s.action.data()), 1e-3 * (1 + s.objective));
    const double grid = grid_minimum(qp, A == 1 ? 20000 : 400);
    EXPECT_LE(s.objective, grid + 1e-5 * (1 + grid)) << k;
    EXPECT_GE(s.objective, grid - 0.02 * (1 + grid)) << k;  // the grid's own spacing
    relaxed += s.slack > 0;
    moved += s.objective > 1e-6 && s.slack == 0;
  }
  EXPECT_GT(relaxed, 20);
  EXPECT_GT(moved, 20);
}

// the nominal action is the lowest preference cost of the box: closed form for the car and the
// drone, the lattice for the dynamic Dubins car
TEST(Nominal, IsTheBoxsLowestPreferenceCost) {
  for (const char* name : {"car", "dubins", "drone"}) {
    const Env& env = *find_env(name);
    const int A = env.spec().action_dim;
    auto params = env.setting_params("mixed", 12, -1);
    auto ep = env.make_scene(*params, 7);
    ASSERT_TRUE(ep.ok());
    const int n = 20000;
    std::vector<float> cand(static_cast<size_t>(n) * A), cost(n), u(A), uc(1);
    sample_candidates(11, 0, 0, n, A, cand.data());
    for (int i = 0; i < ep->n_agents; ++i) {
      nominal_action(env, *ep, i, u.data());
      for (float v : u) {
        EXPECT_GE(v, -1.0f);
        EXPECT_LE(v, 1.0f);
      }
      env.preference(*ep, i, u.data(), 1, uc.data());
      env.preference(*ep, i, cand.data(), n, cost.data());
      const float lowest = *std::min_element(cost.begin(), cost.end());
      // the lattice's spacing costs the dubins a little
      // (the car's and the drone's up to the roundings of the cost)
      const float slack = (std::string(name) == "dubins" ? 1e-2f : 1e-5f) * (1 + std::abs(lowest));
      EXPECT_LE(uc[0], lowest + slack) << name << " agent " << i;
    }
  }
}

// look-ahead labels: what check flags now is unsafe; a longer horizon only adds agents; the
// nominal controller runs some agents into obstacles or each other within a few dozen steps of
// the training scenes
TEST(Gcbf, LookAheadLabelsGrowWithTheHorizon) {
  const Env& env = *find_env("car");
  auto params = env.setting_params("train", 8, -1);
  ASSERT_TRUE(params.ok());
  int grown = 0;
  for (uint64_t seed : {1, 2, 3}) {
    auto ep = env.make_scene(*params, seed);
    ASSERT_TRUE(ep.ok()) << ep.error().message;
    std::vector<uint8_t> danger(ep->n_agents), at_goal(ep->n_agents);
    EnvScratch scratch;
    env.check(*ep, danger.data(), at_goal.data(), scratch);
    EXPECT_EQ(lookahead_unsafe(env, *ep, 0), danger);
    std::vector<uint8_t> prev = danger;
    for (int h : {8, 32}) {
      const std::vector<uint8_t> now = lookahead_unsafe(env, *ep, h);
      for (int i = 0; i < ep->n_agents; ++i) EXPECT_GE(now[i], prev[i]);
      grown += std::count(now.begin(), now.end(), 1) > std::count(prev.begin(), prev.end(), 1);
      prev = now;
    }
  }
  EXPECT_GT(grown, 0);
}

// the QP actions keep the linearised condition: at the returned action the target's first-order
// h-dot + alpha h is at least minus the slack
TEST(Gcbf, QpActionsKeepTheLinearisedCondition) {
  const Env& env = *find_env("car");
  const GcbfSample s = sample_of(env, 4, 16);
  RlNetParams<float> barrier = make_random_rl_net(8, 2, env.spec().edge_dim, 0, 1, false, 9);
  centre(barrier, {&s}, -0.05f);  // near the boundary, the condition asks h to grow
  std::vector<float> slack;
  const GcbfLossParams p;
  const std::vector<float> u = cbf_qp_actions(env, barrier, s, p, &slack);
  ASSERT_EQ(u.size(), s.nominal.size());
  int changed = 0;
  for (size_t i = 0; i < u.size(); ++i) {
    EXPECT_GE(u[i], -1.0f);
    EXPECT_LE(u[i], 1.0f);
    changed += std::abs(u[i] - s.nominal[i]) > 1e-6f;
  }
  EXPECT_GT(changed, 0);  // a random barrier asks for changes somewhere
}

// the losses' gradients, to the barrier and to the policy through the next state's edges, match
// central differences of the total (a sample of the parameters of each)
TEST(Gcbf, LossGradientsMatchFiniteDifferences) {
  for (const char* name : {"car", "drone"}) {
    const Env& env = *find_env(name);
    const int A = env.spec().action_dim, E = env.spec().edge_dim;
    std::vector<GcbfSample> samples = {sample_of(env, 10, 16), sample_of(env, 11, 16)};
    samples[0].label[0] = kGcbfUnsafe;  // both kinds of agents in the batch
    samples[0].label[1] = kGcbfSafe;
    std::vector<const GcbfSample*> batch;
    for (const auto& s : samples) batch.push_back(&s);
    RlNetParams<float> cbf = make_random_rl_net(8, 3, E, 0, 1, false, 31);
    RlNetParams<float> target = make_random_rl_net(8, 3, E, 0, 1, false, 33);
    RlNetParams<float> actor = make_random_rl_net(8, 3, E, 0, A, true, 32);
    actor.head.l2.w *= 0.1f;  // small residuals: most actions inside the box
    actor.head.l2.b *= 0.1f;
    centre(cbf, batch, 0.0f);  // every term active somewhere
    centre(target, batch, -0.05f);
    GcbfLossParams p;
    p.action_coef = 0.5;  // every term large enough to be seen
    RlNetParams<float> gc = cbf.zeros_like(), ga = actor.zeros_like();
    const GcbfTerms t = gcbfplus_loss(env, cbf, target, actor, batch, p, &gc, &ga);
    EXPECT_GT(t.unsafe + t.safe, 0.0) << name;
    EXPECT_GT(t.h_dot, 0.0) << name;
    EXPECT_GT(t.action, 0.0) << name;
    auto loss = [&] { return gcbfplus_loss(env, cbf, target, actor, batch, p, nullptr, nullptr).total(); };
    test::expect_gradients_match(cbf, gc, loss, 47, std::string(name) + " cbf");
    test::expect_gradients_match(actor, ga, loss, 47, std::string(name) + " actor");
    // the chunks sum to the same values on two threads
    RlNetParams<float> gc2 = cbf.zeros_like(), ga2 = actor.zeros_like();
    std::vector<const GcbfSample*> many;
    for (int k = 0; k < 20; ++k) many.push_back(&samples[k % 2]);
    RlNetParams<float> gc1 = cbf.zeros_like(), ga1 = actor.zeros_like();
    const double one = gcbfplus_loss(env, cbf, target, actor, many, p, &gc1, &ga1, 1).total();
    const double two = gcbfplus_loss(env, cbf, target, actor, many, p, &gc2, &ga2, 2).total();
    EXPECT_EQ(one, two);
    EXPECT_EQ(weights(BaselineModel{&gcbfplus_method(), name, 8, 3, E, A, ga1, gc1, 2.0f, {}}),
              weights(BaselineModel{&gcbfplus_method(), name, 8, 3, E, A, ga2, gc2, 2.0f, {}}));
  }
}

// the paper code's safe labels: safe when the episode keeps the agent out of danger for the
// state and the `horizon` after it (fewer at the episode's end); unsafe labels stay
TEST(Gcbf, RolloutSafeLabelsNeedTheHorizonFree) {
  // agents: 0 in danger at t = 3; 1 never; 2 at the last state; 3 labelled unsafe at t = 1
  const std::vector<std::vector<uint8_t>> danger = {
      {0, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0}, {1, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 1, 0}};
  std::vector<std::vector<uint8_t>> labels(6, std::vector<uint8_t>(4, kGcbfSafe));
  labels[1][3] = kGcbfUnsafe;
  rollout_safe_labels(labels, danger, 2);
  const uint8_t S = kGcbfSafe, U = kGcbfUnsafe, L = kGcbfUnlabelled;
  const std::vector<std::vector<uint8_t>> want = {
      {S, S, S, S}, {L, S, S, U}, {L, S, S, S}, {L, S, L, S}, {S, S, L, S}, {S, S, L, S}};
  EXPECT_EQ(labels, want);
}

// the QP's class-K rate: at a positive barrier a smaller rate asks more of every agent's action
TEST(Gcbf, ASmallerQpRateMovesTheActionsFurther) {
  const Env& env = *find_env("car");
  const GcbfSample s = sample_of(env, 4, 16);
  RlNetParams<float> barrier = make_random_rl_net(8, 2, env.spec().edge_dim, 0, 1, false, 9);
  centre(barrier, {&s}, 0.05f);
  GcbfLossParams p;
  const std::vector<float> fast = cbf_qp_actions(env, barrier, s, p);
  p.qp_alpha = 0.1f;
  const std::vector<float> slow = cbf_qp_actions(env, barrier, s, p);
  const int A = env.spec().action_dim;
  int further = 0;
  for (int i = 0; i < s.ep.n_agents; ++i) {
    double d_fast = 0, d_slow = 0;
    for (int c = 0; c < A; ++c) {
      const size_t j = static_cast<size_t>(i) * A + c;
      d_fast += std::pow(fast[j] - s.nominal[j], 2);
      d_slow += std::pow(slow[j] - s.nominal[j], 2);
    }
    EXPECT_GE(d_slow, d_fast - 1e-9) << i;
    further += d_slow > d_fast + 1e-9;
  }
  EXPECT_GT(further, 0);
}

// an unlabelled agent's h-dot term teaches the policy (its gradient is the total's) and not the
// barrier, as the paper's code stops it
TEST(Gcbf, UnlabelledAgentsTeachThePolicyOnly) {
  const Env& env = *find_env("car");
  const int A = env.spec().action_dim, E = env.spec().edge_dim;
  std::vector<GcbfSample> samples = {sample_of(env, 10, 16), sample_of(env, 11, 16)};
  for (GcbfSample& s : samples) std::fill(s.label.begin(), s.label.end(), kGcbfUnlabelled);
  std::vector<const GcbfSample*> batch;
  for (const auto& s : samples) batch.push_back(&s);
  RlNetParams<float> cbf = make_random_rl_net(8, 3, E, 0, 1, false, 31);
  RlNetParams<float> target = make_random_rl_net(8, 3, E, 0, 1, false, 33);
  RlNetParams<float> actor = make_random_rl_net(8, 3, E, 0, A, true, 32);
  actor.head.l2.w *= 0.1f;
  actor.head.l2.b *= 0.1f;
  centre(cbf, batch, 0.0f);
  centre(target, batch, -0.05f);
  GcbfLossParams p;
  p.action_coef = 0.0;  // the h-dot term alone, large enough to be seen
  p.h_dot_coef = 20.0;
  RlNetParams<float> gc = cbf.zeros_like(), ga = actor.zeros_like();
  const GcbfTerms t = gcbfplus_loss(env, cbf, target, actor, batch, p, &gc, &ga);
  EXPECT_EQ(t.unsafe + t.safe, 0.0);
  EXPECT_GT(t.h_dot, 0.0);
  for (float v : test::flat_of(gc)) ASSERT_EQ(v, 0.0f);
  auto loss = [&] { return gcbfplus_loss(env, cbf, target, actor, batch, p, nullptr, nullptr).total(); };
  test::expect_gradients_match(actor, ga, loss, 47, "actor");
  // labelled, the same term teaches the barrier too
  for (GcbfSample& s : samples) std::fill(s.label.begin(), s.label.end(), kGcbfSafe);
  RlNetParams<float> gc2 = cbf.zeros_like(), ga2 = actor.zeros_like();
  gcbfplus_loss(env, cbf, target, actor, batch, p, &gc2, &ga2);
  double norm = 0;
  for (float v : test::flat_of(gc2)) norm += std::abs(v);
  EXPECT_GT(norm, 0.0);
  const std::vector<float> a1 = test::flat_of(ga), a2 = test::flat_of(ga2);
  for (size_t i = 0; i < a1.size(); ++i) EXPECT_NEAR(a2[i], a1[i], 1e-6 + 1e-5 * std::abs(a1[i]));
}

TEST(GcbfTrain, BothNetworksLearnAndTheTargetFollows) {
  CarEnv car;
  GcbfTrainer tr(car, tiny_gcbf(1));
  const BaselineModel before = tr.model();
  const GcbfLogRow row = tr.round();
  EXPECT_GT(row.all, 0u);
  EXPECT_GT(row.loss.total(), 0.0);
  EXPECT_NE(weights(tr.model()), weights(before));
  BaselineModel a = tr.model(), b = tr.model();
  a.actor = before.actor, b.actor = before.actor;
  b.critic = tr.target();
  EXPECT_NE(weights(b), weights(a));  // the target lags the barrier
  while (!tr.done()) tr.round();
  ASSERT_TRUE(tr.best_validation().has_value());
}

// a run from a trained model (key init) starts at its weights, the target barrier too
TEST(GcbfTrain, AnInitialModelIsWhereTheRunAndItsTargetStart) {
  CarEnv car;
  GcbfTrainer first(car, tiny_gcbf(1));
  first.round();
  GcbfTrainer second(car,
                     test::starting_from(tiny_gcbf(1), first.model(), "first.safetensors", 11));
  EXPECT_EQ(weights(second.model()), weights(first.model()));
  BaselineModel target = second.model();
  target.critic = second.target();
  EXPECT_EQ(weights(target), weights(first.model()));
}

// the optimiser: AdamW by default (the paper's); adam keeps the decay in the gradient, and the
// two train different models
TEST(GcbfTrain, AdamWByDefaultAndAdamWhenAsked) {
  CarEnv car;
  TrainConfig cfg = tiny_gcbf(1);
  cfg.weight_decay = 0.1;  // large enough to tell the two apart in a few steps
  GcbfTrainer w(car, cfg);
  cfg.gcbf.optimizer = "adam";
  GcbfTrainer a(car, cfg);
  while (!w.done()) w.round();
  while (!a.done()) a.round();
  EXPECT_NE(weights(w.model()), weights(a.model()));
  // and a state of one is refused by a run of the other, naming the key
  auto st = a.restore(w.state(), "state.safetensors");
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().message.find("optimizer"), std::string::npos) << st.error().message;
}

TEST(GcbfTrain, SameModelForAnyThreadCountAndAResumeContinuesExactly) {
  CarEnv car;
  std::vector<float> w[2];
  for (int threads : {1, 2}) {
    GcbfTrainer tr(car, tiny_gcbf(threads));
    while (!tr.done()) tr.round();
    w[threads - 1] = weights(tr.model());
  }
  EXPECT_EQ(w[0], w[1]);
  const TrainConfig cfg = tiny_gcbf(2);
  GcbfTrainer first(car, cfg);
  for (int i = 0; i < 3; ++i) first.round();
  GcbfTrainer resumed(car, cfg);
  ASSERT_TRUE(resumed.restore(first.state(), "state.safetensors").ok());
  EXPECT_EQ(resumed.episode(), 3);
  while (!resumed.done()) resumed.round();
  EXPECT_EQ(weights(resumed.model()), w[1]);
  EXPECT_EQ(weights(resumed.best_model()), [&] {
    GcbfTrainer whole(car, cfg);
    while (!whole.done()) whole.round();
    return weights(whole.best_model());
  }());
  TrainConfig other = cfg;
  other.gcbf.horizon = 9;
  GcbfTrainer mismatch(car, other);
  auto st = mismatch.restore(first.state(), "state.safetensors");
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().message.find("horizon"), std::string::npos) << st.error().message;
  TensorFile damaged = first.state();
  damaged.tensors.erase("target_cbf.000");
  GcbfTrainer d(car, cfg);
  auto sd = d.restore(damaged, "state.safetensors");
  ASSERT_FALSE(sd.ok());
  EXPECT_NE(sd.error().message.find("target_cbf"), std::string::npos) << sd.error().message;
  EXPECT_EQ(d.episode(), 0);
}

// safe labels from the episode: every kind of label is stored, the run is the same for any
// thread count, resumes exactly, and a stored label out of range is refused by name
TEST(GcbfTrain, RolloutSafeLabelsAreStoredAndDeterministic) {
  CarEnv car;
  std::vector<float> w[2];
  std::vector<int> kinds(3, 0);
  for (int threads : {1, 2}) {
    TrainConfig cfg = tiny_gcbf(threads);
    cfg.gcbf.safe_labels = "rollout";
    cfg.gcbf.qp_alpha = 0.1;
    GcbfTrainer tr(car, cfg);
    while (!tr.done()) tr.round();
    w[threads - 1] = weights(tr.model());
    const TensorFile state = tr.state();  // by value: the rows live as long as it does
    const Tensor& rows = state.tensors.at("all.rows");
    const int width = car.spec().action_dim + 1;
    for (size_t at = width - 1; at < rows.data.size(); at += width)
      ++kinds.at(static_cast<size_t>(rows.data[at]));
  }
  EXPECT_EQ(w[0], w[1]);
  for (int k = 0; k < 3; ++k) EXPECT_GT(kinds[k], 0) << "label " << k;
  GcbfTrainer labelled_all(car, tiny_gcbf(2));
  while (!labelled_all.done()) labelled_all.round();
  EXPECT_NE(weights(labelled_all.model()), w[1]);
  TrainConfig cfg = tiny_gcbf(2);
  cfg.gcbf.safe_labels = "rollout";
  cfg.gcbf.qp_alpha = 0.1;
  GcbfTrainer first(car, cfg);
  for (int i = 0; i < 3; ++i) first.round();
  GcbfTrainer resumed(car, cfg);
  ASSERT_TRUE(resumed.restore(first.state(), "state.safetensors").ok());
  while (!resumed.done()) resumed.round();
  EXPECT_EQ(weights(resumed.model()), w[1]);
  TensorFile damaged = first.state();
  damaged.tensors.at("all.rows").data[car.spec().action_dim] = 7.0f;
  GcbfTrainer d(car, cfg);
  auto st = d.restore(damaged, "state.safetensors");
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().message.find("all.rows"), std::string::npos) << st.error().message;
  // a state of the default labels is refused by a run of the paper's
  GcbfTrainer other(car, cfg);
  auto so = other.restore(labelled_all.state(), "state.safetensors");
  ASSERT_FALSE(so.ok());
  EXPECT_NE(so.error().message.find("safe_labels"), std::string::npos) << so.error().message;
}

}  // namespace camx
