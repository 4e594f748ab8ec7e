#include <gtest/gtest.h>

#include "core/baselines/ddpg_train.h"
#include "core/baselines/macbf_train.h"
#include "core/engine/engine.h"
#include "core/policy/cam.h"
#include "core/policy/ddpg.h"
#include "core/policy/greedy.h"
#include "core/policy/nominal.h"
#include "core/policy/macbf.h"
#include "core/policy/potential_field.h"
#include "envs/car.h"
#include "envs/swarm_scene.h"
#include "baseline_test_util.h"

namespace camx {

namespace {

TrainConfig tiny_macbf(int threads) {
  CarEnv car;
  TrainConfig cfg;
  cfg.method = &macbf_method();
  cfg.scene = *setting_params(car.spec(), "train", 3, -1);
  cfg.hidden = 8;
  cfg.layers = 2;
  cfg.episodes = 6;
  cfg.updates = 2;
  cfg.batch = 12;
  cfg.buffer = 500;
  cfg.lr = 3e-4;
  cfg.macbf.alternate = 2;
  cfg.max_steps = 25;
  cfg.seed = 4;
  cfg.validate_every = 3;
  cfg.validation_scenes = 2;
  cfg.validation_max_steps = 25;
  cfg.threads = threads;
  return cfg;
}

TrainConfig tiny_ddpg(int threads) {
  TrainConfig cfg = tiny_macbf(threads);
  cfg.method = &ddpg_method();
  cfg.episodes = 12;
  cfg.update_every = 4;
  cfg.updates = 3;
  cfg.batch = 8;
  cfg.ddpg.warmup = 4;
  cfg.clip = 0.5;
  cfg.validate_every = 8;
  return cfg;
}

using test::flat_of;
using test::starting_from;
using test::weights;

}  // namespace

TEST(MacbfTrain, AlternatesTheNetworksAndFillsBothBuffers) {
  CarEnv car;
  MacbfTrainer tr(car, tiny_macbf(1));
  std::vector<MacbfLogRow> rows;
  // episodes 0, 1 update the barrier, 2, 3 the actor, 4, 5 the barrier: each round changes
  // exactly the network of its phase
  const bool expect[] = {true, true, false, false, true, true};
  while (!tr.done()) {
    const BaselineModel before = tr.model();
    rows.push_back(tr.round());
    const bool barrier = expect[rows.size() - 1];
    EXPECT_EQ(rows.back().barrier, barrier);
    EXPECT_EQ(flat_of(tr.model().actor) == flat_of(before.actor), barrier) << rows.size();
    EXPECT_EQ(flat_of(tr.model().critic) == flat_of(before.critic), !barrier) << rows.size();
  }
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_GT(rows.back().free + rows.back().danger, 0u);
  EXPECT_GT(rows[0].loss.total(), 0.0);
  ASSERT_TRUE(rows[2].validation.has_value());
  ASSERT_TRUE(rows[5].validation.has_value());
  EXPECT_FALSE(rows[3].validation.has_value());
  ASSERT_TRUE(tr.best_validation().has_value());
}

TEST(MacbfTrain, SameSeedSameModelForAnyThreadCount) {
  CarEnv car;
  std::vector<float> w[2];
  for (int threads : {1, 2}) {
    MacbfTrainer tr(car, tiny_macbf(threads));
    while (!tr.done()) tr.round();
    w[threads - 1] = weights(tr.model());
  }
  EXPECT_EQ(w[0], w[1]);
}

TEST(MacbfTrain, RestoredStateContinuesExactlyAsAnUninterruptedRun) {
  CarEnv car;
  const TrainConfig cfg = tiny_macbf(2);
  MacbfTrainer whole(car, cfg);
  while (!whole.done()) whole.round();
  MacbfTrainer first(car, cfg);
  for (int i = 0; i < 4; ++i) first.round();
  MacbfTrainer resumed(car, cfg);
  ASSERT_TRUE(resumed.restore(first.state(), "state.safetensors").ok());
  EXPECT_EQ(resumed.episode(), 4);
  while (!resumed.done()) resumed.round();
  EXPECT_EQ(weights(resumed.model()), weights(whole.model()));
  EXPECT_EQ(weights(resumed.best_model()), weights(whole.best_model()));
  EXPECT_EQ(resumed.state().metadata, whole.state().metadata);
  // another configuration's state, a damaged one
  TrainConfig other = cfg;
  other.macbf.alternate = 3;
  MacbfTrainer mismatch(car, other);
  auto st = mismatch.restore(first.state(), "state.safetensors");
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().message.find("alternate"), std::string::npos) << st.error().message;
  TensorFile damaged = first.state();
  damaged.tensors["danger.agents"].ints.push_back(3);  // more counts than states
  MacbfTrainer d(car, cfg);
  auto sd = d.restore(damaged, "state.safetensors");
  ASSERT_FALSE(sd.ok());
  EXPECT_NE(sd.error().message.find("danger.agents"), std::string::npos) << sd.error().message;
  EXPECT_EQ(d.episode(), 0);
}

TEST(MacbfLoss, ChunksGiveTheSameLossAndGradientsForAnyThreadCount) {
  CarEnv car;
  const int A = car.spec().action_dim, E = car.spec().edge_dim;
  auto params = setting_params(car.spec(), "train", 3, -1);
  std::vector<MacbfSample> samples;
  for (int k = 0; k < 40; ++k) {  // more than two chunks
    auto ep = car.make_scene(*params, 100 + k);
    ASSERT_TRUE(ep.ok());
    MacbfSample s;
    s.ep = *ep;
    SwarmGraph g;
    EnvScratch es;
    car.build_graph(s.ep, g, es);
    ASSERT_TRUE(add_goal_edges(car, s.ep, g, s.graph));
    s.reference.assign(static_cast<size_t>(s.ep.n_agents) * A, 0.25f);
    std::vector<uint8_t> at_goal(s.ep.n_agents);
    s.danger.resize(s.ep.n_agents);
    car.check(s.ep, s.danger.data(), at_goal.data(), es);
    samples.push_back(std::move(s));
  }
  std::vector<const MacbfSample*> batch;
  for (const auto& s : samples) batch.push_back(&s);
  const RlNetParams<float> barrier = make_random_rl_net(8, 2, E, 0, 1, false, 1);
  const RlNetParams<float> actor = make_random_rl_net(8, 2, E, 0, A, false, 2);
  RlNetParams<float> gb[2] = {barrier.zeros_like(), barrier.zeros_like()};
  RlNetParams<float> ga[2] = {actor.zeros_like(), actor.zeros_like()};
  double total[2];
  for (int t = 0; t < 2; ++t)
    total[t] = macbf_loss(car, barrier, actor, batch, &gb[t], &ga[t], t + 1).total();
  EXPECT_EQ(total[0], total[1]);
  EXPECT_EQ(flat_of(gb[0]), flat_of(gb[1]));
  EXPECT_EQ(flat_of(ga[0]), flat_of(ga[1]));
  // the means are over the whole batch, not per chunk: every sample twice (other chunk
  // boundaries) is the same loss
  std::vector<const MacbfSample*> twice = batch;
  twice.insert(twice.end(), batch.begin(), batch.end());
  EXPECT_NEAR(macbf_loss(car, barrier, actor, twice, nullptr, nullptr, 2).total(), total[0],
              1e-6 * total[0]);
  EXPECT_GT(total[0], 0.0);
}

TEST(DdpgTrain, SameSeedSameModelForAnyThreadCountAndAResumeContinuesExactly) {
  CarEnv car;
  std::vector<float> w[2];
  for (int threads : {1, 2}) {
    DdpgTrainer tr(car, tiny_ddpg(threads));
    while (!tr.done()) tr.round();
    w[threads - 1] = weights(tr.model());
  }
  EXPECT_EQ(w[0], w[1]);
  const TrainConfig cfg = tiny_ddpg(2);
  DdpgTrainer whole(car, cfg);
  std::vector<DdpgLogRow> rows;
  while (!whole.done()) rows.push_back(whole.round());
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_TRUE(rows[0].warmup);
  EXPECT_FALSE(rows[1].warmup);
  EXPECT_GT(rows[0].transitions, 0u);
  EXPECT_TRUE(rows[1].validation.has_value());  // episode 8
  EXPECT_TRUE(rows[2].validation.has_value());  // the last
  DdpgTrainer first(car, cfg);
  first.round();
  DdpgTrainer resumed(car, cfg);
  ASSERT_TRUE(resumed.restore(first.state(), "state.safetensors").ok());
  while (!resumed.done()) resumed.round();
  EXPECT_EQ(weights(resumed.model()), weights(whole.model()));
  EXPECT_EQ(resumed.state().metadata, whole.state().metadata);
  // a MACBF state is not a DDPG one
  MacbfTrainer macbf(car, tiny_macbf(1));
  macbf.round();
  auto st = resumed.restore(macbf.state(), "m.safetensors");
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().message.find("m.safetensors"), std::string::npos);
}

// a curriculum's next stage starts from the earlier stage's weights (key init): the trainer's
// first model is the given one, its targets too, and training goes on from there as it would
// have from a random start of those weights
TEST(BaselineTrain, AnInitialModelIsWhereEveryTrainerStarts) {
  CarEnv car;
  TrainConfig stage1 = tiny_ddpg(1);
  DdpgTrainer first(car, stage1);
  while (!first.done()) first.round();
  const TrainConfig stage2 = starting_from(tiny_ddpg(1), first.model(), "stage1.safetensors", 9);
  DdpgTrainer second(car, stage2);
  EXPECT_EQ(weights(second.model()), weights(first.model()));
  EXPECT_TRUE(second.model().metadata.empty());
  TrainConfig fresh = stage2;
  fresh.baseline_init = nullptr;
  fresh.init_file.clear();
  EXPECT_NE(weights(DdpgTrainer(car, fresh).model()), weights(first.model()));
  second.round();
  EXPECT_NE(weights(second.model()), weights(first.model()));
  // the same for MACBF: its first model is the file's
  MacbfTrainer macbf_first(car, tiny_macbf(1));
  macbf_first.round();
  const TrainConfig m2 = starting_from(tiny_macbf(1), macbf_first.model(), "macbf.safetensors", 4);
  EXPECT_EQ(weights(MacbfTrainer(car, m2).model()), weights(macbf_first.model()));
  // and a run from initial weights is not resumed from a state of one without them
  EXPECT_NE(config_fingerprint(stage2), config_fingerprint(fresh));
}

// with end_on_collision off an episode goes on past its collisions: the warm-up's dense scenes
// give longer episodes, so more transitions, and such a run's state is not the default's
TEST(DdpgTrain, EpisodesGoOnPastCollisionsWhenAsked) {
  CarEnv car;
  TrainConfig cfg = tiny_ddpg(1);
  cfg.episodes = 4;  // the warm-up's episodes only
  cfg.max_steps = 60;
  DdpgTrainer ends(car, cfg);
  const DdpgLogRow a = ends.round();
  cfg.ddpg.end_on_collision = false;
  DdpgTrainer goes_on(car, cfg);
  const DdpgLogRow b = goes_on.round();
  EXPECT_GT(a.unsafe_rate, 0.0);  // some episodes collided
  EXPECT_GT(b.transitions, a.transitions);
  EXPECT_GE(b.unsafe_rate, a.unsafe_rate);
  // neither run's state resumes the other
  for (auto [to, from] : {std::pair{&ends, &goes_on}, std::pair{&goes_on, &ends}}) {
    auto st = to->restore(from->state(), "state.safetensors");
    ASSERT_FALSE(st.ok());
    EXPECT_NE(st.error().message.find("end_on_collision"), std::string::npos)
        << st.error().message;
  }
}

// repeated updates on one batch fit the critic to its (moving, Polyak-averaged) targets: the
// TD error falls
TEST(DdpgTrain, UpdatesOnOneBatchLowerTheCriticsError) {
  CarEnv car;
  TrainConfig cfg = tiny_ddpg(1);
  cfg.updates = 0;  // rounds only collect
  cfg.lr = 1e-2;
  cfg.clip = 100.0;
  DdpgTrainer tr(car, cfg);
  tr.round();
  TensorFile st = tr.state();
  // the replay's first states as a batch
  Ring<StoredState> replay(cfg.buffer);
  struct Probe : DdpgTrainer {
    using DdpgTrainer::DdpgTrainer;
    using DdpgTrainer::read_common;
    using DdpgTrainer::read_states;
  };
  Probe probe(car, cfg);
  ASSERT_TRUE(probe.restore(st, "s").ok());
  auto staged = probe.read_common(st, "s", "camx-ddpg-state-1");
  ASSERT_TRUE(staged.ok());
  ASSERT_TRUE(
      probe.read_states(st, "s", "replay", car.spec().action_dim + 2, true, *staged, replay).ok());
  std::vector<const StoredState*> batch;
  for (size_t i = 0; i < replay.size() && i < 16; ++i) batch.push_back(&replay[i]);
  const double first = probe.update(batch, 1).critic;
  double last = first;
  for (int k = 0; k < 200; ++k) last = probe.update(batch, 1).critic;
  EXPECT_LT(last, 0.5 * first) << first << " -> " << last;
}

// the baselines' rollouts run through the one episode step with the setting's task: on the
// chasing game the stored goals move with the chased agents within an episode (navigation
// keeps one goal per episode)
TEST(BaselineTrainers, RolloutsFollowTheSettingsTask) {
  CarEnv car;
  for (const bool chase : {false, true}) {
    TrainConfig cfg = tiny_ddpg(1);
    cfg.scene = *setting_params(car.spec(), chase ? "chase" : "train", 3, -1);
    cfg.episodes = 4;
    cfg.validate_every = 4;
    cfg.ddpg.warmup = 4;
    DdpgTrainer tr(car, cfg);
    while (!tr.done()) tr.next_round();
    const TensorFile f = tr.state();
    const Tensor& scene = f.tensors.at("replay.scene");
    const Tensor& goal = f.tensors.at("replay.goal");
    ASSERT_GT(scene.ints.size(), 2u);
    const size_t width = goal.data.size() / scene.ints.size();
    int moved = 0;
    for (size_t k = 1; k < scene.ints.size(); ++k)
      if (scene.ints[k] == scene.ints[k - 1] &&
          !std::equal(goal.data.begin() + k * width, goal.data.begin() + (k + 1) * width,
                      goal.data.begin() + (k - 1) * width))
        ++moved;
    if (chase)
      EXPECT_GT(moved, 0);
    else
      EXPECT_EQ(moved, 0);
  }
}

}  // namespace camx

namespace camx {

namespace {

// a car scene of 4 agents as the DDPG critic's batch (one group), its nominal actions
struct ActorBatch {
  GraphBatch now;
  std::vector<float> nominal;
};
ActorBatch actor_batch(const Env& env) {
  auto ep = env.make_scene(*setting_params(env.spec(), "train", 4, -1), 3);
  EXPECT_TRUE(ep.ok());
  SwarmGraph g, with_goal;
  EnvScratch scratch;
  env.build_graph(*ep, g, scratch);
  add_goal_edges(env, *ep, g, with_goal);
  ActorBatch b;
  append_state(b.now, with_goal);
  b.now.action_dim = env.spec().action_dim;
  b.now.action.assign(static_cast<size_t>(b.now.n_graphs) * b.now.action_dim, 0.0f);
  b.nominal = nominal_actions(env, *ep);
  return b;
}

}  // namespace

// the actor's step: d/dy of -mean Q(x, pi(x)) + 0.1 mean ||y||^2 against central differences,
// for the reference's actor (pi = y) and a residual one (pi = clip(nominal + r y), 0 where the
// clip binds)
TEST(DdpgActor, ObjectiveGradientMatchesFiniteDifferences) {
  CarEnv car;
  const ActorBatch b = actor_batch(car);
  const BaselineModel m = make_random_baseline(ddpg_method(), car.spec(), 8, 2, 5);
  const int G = b.now.n_graphs, A = car.spec().action_dim;
  Stream rng(7, 0, 0, 0, StreamPurpose::kTrain);
  MatT<float> y(G, A);
  for (int i = 0; i < G; ++i)
    for (int c = 0; c < A; ++c) y(i, c) = static_cast<float>(0.8 * (2.0 * rng.uniform() - 1.0));
  for (float residual : {0.0f, 1.5f}) {
    MatT<float> dy, unused;
    PhaseClock clock;
    ddpg_actor_objective(m.critic, b.now, y, b.nominal, residual, dy, clock);
    int clipped = 0;
    for (int i = 0; i < G; ++i) {
      for (int c = 0; c < A; ++c) {
        MatT<float> hi = y, lo = y;
        const float eps = 1e-3f;
        hi(i, c) += eps;
        lo(i, c) -= eps;
        auto objective = [&](const MatT<float>& at) {
          return ddpg_actor_objective(m.critic, b.now, at, b.nominal, residual, unused, clock);
        };
        const double fd = (objective(hi) - objective(lo)) / (2.0 * eps);
        EXPECT_NEAR(dy(i, c), fd, 1e-3 + 1e-2 * std::abs(fd)) << residual << " " << i << " " << c;
        const float raw = b.nominal[static_cast<size_t>(i) * A + c] + residual * y(i, c);
        if (residual > 0 && (raw <= -1.0f || raw >= 1.0f)) ++clipped;
      }
    }
    if (residual > 0) {
      EXPECT_GT(clipped, 0) << "the clip is not exercised";
    }
  }
}

// key residual: the actor acts on the nominal action (an actor whose outputs are 0 takes it),
// the model file says so in its metadata and reads back, the run's state is not the default's
TEST(DdpgTrain, AResidualActorActsOnTheNominalAction) {
  CarEnv car;
  TrainConfig cfg = tiny_ddpg(1);
  cfg.ddpg.residual = 0.5;
  DdpgTrainer tr(car, cfg);
  EXPECT_EQ(tr.model().residual, 0.5f);
  BaselineModel m = tr.model();
  m.actor.head.l2.w.setZero();
  m.actor.head.l2.b.setZero();
  auto ep = car.make_scene(*setting_params(car.spec(), "train", 3, -1), 1);
  ASSERT_TRUE(ep.ok());
  SwarmGraph g;
  EnvScratch scratch;
  car.build_graph(*ep, g, scratch);
  std::vector<float> acts(static_cast<size_t>(3) * car.spec().action_dim);
  baseline_actions(car, m, *ep, g, 0, 3, acts.data());
  EXPECT_EQ(acts, nominal_actions(car, *ep));
  // the file keeps the scale; a default model's file has no such key
  const TensorFile f = baseline_model_to_tensors(m);
  EXPECT_EQ(f.metadata.at("residual"), "0.5");
  auto back = baseline_model_from_tensors(f, "r.safetensors");
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->residual, 0.5f);
  EXPECT_EQ(baseline_model_to_tensors(DdpgTrainer(car, tiny_ddpg(1)).model()).metadata.count(
                "residual"),
            0u);
  TensorFile bad = f;
  bad.metadata["residual"] = "-1";
  auto refused = baseline_model_from_tensors(bad, "r.safetensors");
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("'residual'"), std::string::npos);
  // training runs and moves the actor; the fingerprint names the key
  tr.round();
  tr.round();
  EXPECT_NE(weights(tr.model()), weights(m));
  EXPECT_NE(config_fingerprint(cfg), config_fingerprint(tiny_ddpg(1)));
}

}  // namespace camx
