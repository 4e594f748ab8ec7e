#include "core/train/train.h"

#include <gtest/gtest.h>

#include "core/engine/engine.h"
#include "core/engine/task.h"
#include "core/policy/cam.h"
#include "core/policy/ddpg.h"
#include "core/policy/greedy.h"
#include "core/policy/macbf.h"
#include "core/policy/potential_field.h"
#include "envs/car.h"
#include "envs/dubins.h"
#include "envs/registry.h"
#include "envs/swarm_scene.h"
#include "envs/ur5.h"

namespace camx {

namespace {

TrainConfig tiny_config(int threads) {
  CarEnv car;
  TrainConfig cfg;
  cfg.scene = *setting_params(car.spec(), "train", 3, -1);
  cfg.hidden = 16;
  cfg.layers = 3;
  cfg.episodes = 8;
  cfg.update_every = 4;
  cfg.updates = 3;
  cfg.batch = 32;
  cfg.candidates = 200;
  cfg.max_steps = 60;
  cfg.seed = 11;
  cfg.validate_every = 4;
  cfg.validation_scenes = 3;
  cfg.threads = threads;
  return cfg;
}

// the engine's config of one-thread episodes of `method` on a training config's scenes
EvalConfig engine_config(const TrainConfig& cfg, const Method* method) {
  EvalConfig ec;
  ec.scene = cfg.scene;
  ec.policy.method = method;
  ec.policy.candidates = cfg.candidates;
  ec.max_steps = cfg.max_steps;
  ec.threads = 1;
  return ec;
}

std::vector<float> weights(const CamModel& m) {
  std::vector<float> flat;
  for (const auto& [k, t] : cam_model_to_tensors(m).tensors)
    flat.insert(flat.end(), t.data.begin(), t.data.end());
  return flat;
}

}  // namespace

TEST(Train, RolloutLabelsAreTheNextStatesDangerAndRelabellingOnlyAddsDanger) {
  CarEnv car;
  TrainConfig cfg = tiny_config(1);
  const CamModel m = make_random_cam_model(16, 3, 9, 1, 3, "car", 0.0f);
  int64_t danger = 0, transitions = 0;
  for (int e = 0; e < 12; ++e) {
    RolloutStats st;
    auto traj = rollout(car, m, cfg, e, st);
    ASSERT_EQ(static_cast<int>(traj.size()), 3);
    int64_t labelled = 0;
    for (const auto& t : traj) {
      ASSERT_EQ(t.samples.size(), t.danger.size());
      ASSERT_EQ(t.samples.size(), t.feasible.size());
      ASSERT_EQ(static_cast<int>(t.samples.size()), st.steps);
      for (const auto& s : t.samples) {
        ASSERT_EQ(s.feature.size(), s.type.size() * 9);
        ASSERT_EQ(s.action.size(), 1u);
        ASSERT_GE(s.action[0], -1.0f);
        ASSERT_LE(s.action[0], 1.0f);
      }
      for (uint8_t d : t.danger) labelled += d;
    }
    // relabelling turns free into danger, never the other way
    EXPECT_EQ(labelled, st.danger + st.relabelled);
    danger += st.danger;
    transitions += st.transitions;
  }
  // a random network in dense training scenes collides: both labels occur
  EXPECT_GT(danger, 0);
  EXPECT_LT(danger, transitions);
}

TEST(Train, AppliedActionsRecordAnArmAtItsGoalWithZeroRatesAndTheDefaultTheChosenOnes) {
  const Env* ur5 = find_env("ur5");
  ASSERT_NE(ur5, nullptr);
  TrainConfig cfg = tiny_config(1);
  // half of these scenes park the first arm at its goal: it holds still from the first step
  cfg.scene = *ur5->setting_params("train-parked", 2, -1);
  cfg.max_steps = 20;
  const CamModel m = make_random_cam_model(16, 3, 18, 5, 3, "ur5", 0.0f);
  for (bool applied : {true, false}) {
    cfg.cam.applied_actions = applied;
    int held = 0, held_moving = 0, moved = 0;
    for (int e = 0; e < 6; ++e) {
      RolloutStats st;
      auto traj = rollout(*ur5, m, cfg, e, st);
      ASSERT_EQ(traj.size(), 2u);
      for (const auto& t : traj)
        for (size_t k = 0; k + 1 < t.samples.size(); ++k) {
          // the ego arm's angles are edge features 13..17 ([onehot_j, q_j, onehot_i, q_i])
          const auto& a = t.samples[k].action;
          ASSERT_EQ(a.size(), 5u);
          bool still = true, zero = true;
          for (int j = 0; j < 5; ++j) {
            const float dq = t.samples[k + 1].feature[13 + j] - t.samples[k].feature[13 + j];
            if (applied) {
              EXPECT_NEAR(dq, Ur5Env::kRate * a[j], 1e-5f) << "episode " << e << " step " << k;
            }
            still = still && dq == 0.0f;
            zero = zero && a[j] == 0.0f;
          }
          held += still;
          held_moving += still && !zero;
          moved += !still;
        }
    }
    EXPECT_GT(held, 10);  // the parked arms
    EXPECT_GT(moved, 10);
    // as chosen, the parked arm's transitions carry motions it did not make
    if (applied) {
      EXPECT_EQ(held_moving, 0);
    } else {
      EXPECT_GT(held_moving, 10);
    }
  }
}

TEST(Train, ChaseRolloutsChaseTheMovingTargetsAsTheEngineDoes) {
  // without exploration a rollout picks what cam-nodecomp picks: in the chase setting its
  // episodes are the engine's chases (targets moved before and after every step), not
  // navigation to the scene's initial goals
  CarEnv car;
  TrainConfig cfg = tiny_config(1);
  cfg.scene = *setting_params(car.spec(), "chase", 3, -1);
  cfg.explore = 0.0;
  const CamModel m = make_random_cam_model(16, 3, 9, 1, 3, "car", 0.0f);
  EvalConfig ec = engine_config(cfg, &cam_nodecomp_method());
  int differs_from_navigation = 0;
  for (int e = 0; e < 6; ++e) {
    RolloutStats st;
    rollout(car, m, cfg, e, st);
    const uint64_t case_seed =
        Stream(cfg.seed, static_cast<uint64_t>(e), 0, 0, StreamPurpose::kScene).next();
    auto scene = car.make_scene(cfg.scene, case_seed);
    ASSERT_TRUE(scene);
    ec.task = &task_of_setting("chase");
    const EpisodeResult chase = run_episode(car, &m, ec, *scene, case_seed);
    EXPECT_EQ(st.steps + 1, chase.metrics.states) << e;
    EXPECT_EQ(st.danger, chase.metrics.collisions) << e;
    EXPECT_EQ(st.successes, chase.metrics.successes) << e;
    ec.task = &navigation_task();
    const EpisodeResult nav = run_episode(car, &m, ec, *scene, case_seed);
    differs_from_navigation += nav.metrics.states != chase.metrics.states ||
                               nav.metrics.collisions != chase.metrics.collisions;
  }
  EXPECT_GT(differs_from_navigation, 0);
}

TEST(Train, GreedyAgentsTakeTheirGoalPreferredCandidateWhateverPhiSays) {
  // greedy_agents = 1: every agent ignores phi, so a rollout is the engine's greedy episode;
  // a fraction p of the agents ignores it, drawn per agent and episode
  CarEnv car;
  TrainConfig cfg = tiny_config(1);
  cfg.explore = 0.0;
  cfg.cam.greedy_agents = 1.0;
  // no candidate is admissible at this threshold: a CAM agent takes the argmax of phi, never
  // (but by chance) its goal-preferred candidate
  CamModel m = make_random_cam_model(16, 3, 9, 1, 3, "car", 0.0f);
  m.threshold = 1e9f;
  EvalConfig ec = engine_config(cfg, &greedy_method());
  ec.task = &navigation_task();
  int differs_from_cam = 0;
  for (int e = 0; e < 6; ++e) {
    RolloutStats st, cam;
    rollout(car, m, cfg, e, st);
    const uint64_t case_seed =
        Stream(cfg.seed, static_cast<uint64_t>(e), 0, 0, StreamPurpose::kScene).next();
    auto scene = car.make_scene(cfg.scene, case_seed);
    ASSERT_TRUE(scene);
    const EpisodeResult greedy = run_episode(car, nullptr, ec, *scene, case_seed);
    EXPECT_EQ(st.steps + 1, greedy.metrics.states) << e;
    EXPECT_EQ(st.danger, greedy.metrics.collisions) << e;
    EXPECT_EQ(st.successes, greedy.metrics.successes) << e;
    TrainConfig plain = cfg;
    plain.cam.greedy_agents = 0.0;
    rollout(car, m, plain, e, cam);
    differs_from_cam += cam.steps != st.steps || cam.danger != st.danger;
  }
  EXPECT_GT(differs_from_cam, 0);
  // p = 0.5 over 40 episodes of 3 agents: each agent is greedy or not for its whole episode,
  // about half of them greedy
  cfg.cam.greedy_agents = 0.5;
  int greedy_agents = 0, agents = 0;
  for (int e = 0; e < 40; ++e) {
    RolloutStats st, all, none;
    TrainConfig g1 = cfg, g0 = cfg;
    g1.cam.greedy_agents = 1.0;
    g0.cam.greedy_agents = 0.0;
    const auto half = rollout(car, m, cfg, e, st);
    const auto greedy = rollout(car, m, g1, e, all);
    const auto cam = rollout(car, m, g0, e, none);
    for (size_t i = 0; i < half.size(); ++i) {
      ++agents;
      // an agent's first action tells which it is (the first states are the same)
      const auto& a = half[i].samples.at(0).action;
      const bool is_greedy = a == greedy[i].samples.at(0).action;
      const bool is_cam = a == cam[i].samples.at(0).action;
      EXPECT_TRUE(is_greedy || is_cam) << e << " " << i;
      greedy_agents += is_greedy && !is_cam;
    }
  }
  EXPECT_GT(greedy_agents, agents / 4);
  EXPECT_LT(greedy_agents, agents * 3 / 4);
}

TEST(Train, EveryMixEveryThTrainingSceneComesFromTheMixSetting) {
  CarEnv car;
  TrainConfig mixed = tiny_config(1), plain = tiny_config(1), chase = tiny_config(1);
  chase.scene = *setting_params(car.spec(), "chase", 3, -1);
  mixed.cam.mix_scene = chase.scene;
  mixed.cam.mix_every = 3;
  const CamModel m = make_random_cam_model(16, 3, 9, 1, 3, "car", 0.0f);
  for (int e = 0; e < 6; ++e) {
    RolloutStats sm, so;
    auto got = rollout(car, m, mixed, e, sm);
    auto want = rollout(car, m, e % 3 == 2 ? chase : plain, e, so);
    EXPECT_EQ(&training_scene(mixed, e), e % 3 == 2 ? &mixed.cam.mix_scene : &mixed.scene);
    ASSERT_EQ(sm.steps, so.steps) << e;
    ASSERT_EQ(sm.danger, so.danger) << e;
    ASSERT_EQ(got.size(), want.size());
    for (size_t i = 0; i < got.size(); ++i) {
      ASSERT_EQ(got[i].samples.size(), want[i].samples.size());
      for (size_t t = 0; t < got[i].samples.size(); ++t)
        ASSERT_EQ(got[i].samples[t].feature, want[i].samples[t].feature)
            << e << " " << i << " " << t;
    }
  }
}

TEST(Train, MixGreedyAgentsSetTheGreedyShareOfTheMixScenesAlone) {
  // every second scene obstacle-free; agents that ignore phi there only (or everywhere else
  // only): each episode is the rollout of greedy_agents 1 or 0 for its kind of scene
  CarEnv car;
  TrainConfig cfg = tiny_config(1);
  cfg.explore = 0.0;
  cfg.cam.mix_scene = cfg.scene;
  cfg.cam.mix_scene.density = 0.0;
  cfg.cam.mix_scene.random_density = false;
  cfg.cam.mix_every = 2;
  CamModel m = make_random_cam_model(16, 3, 9, 1, 3, "car", 0.0f);
  m.threshold = 1e9f;  // nothing admissible: a CAM agent takes the argmax, a greedy one its goal
  for (const double mix_p : {1.0, 0.0}) {
    TrainConfig both = cfg, all = cfg, none = cfg;
    both.cam.greedy_agents = 1.0 - mix_p;
    both.cam.mix_greedy_agents = mix_p;
    all.cam.greedy_agents = 1.0;
    none.cam.greedy_agents = 0.0;
    int differs = 0;
    for (int e = 0; e < 6; ++e) {
      RolloutStats got_st, want_st, other_st;
      const bool greedy = (e % 2 == 1) == (mix_p == 1.0);
      const auto got = rollout(car, m, both, e, got_st);
      const auto want = rollout(car, m, greedy ? all : none, e, want_st);
      const auto other = rollout(car, m, greedy ? none : all, e, other_st);
      ASSERT_EQ(got_st.steps, want_st.steps) << mix_p << " " << e;
      ASSERT_EQ(got_st.danger, want_st.danger) << mix_p << " " << e;
      ASSERT_EQ(got.size(), want.size());
      for (size_t i = 0; i < got.size(); ++i) {
        ASSERT_EQ(got[i].samples.size(), want[i].samples.size()) << mix_p << " " << e;
        for (size_t t = 0; t < got[i].samples.size(); ++t)
          ASSERT_EQ(got[i].samples[t].action, want[i].samples[t].action) << e << " " << i;
        differs += got[i].samples.at(0).action != other[i].samples.at(0).action;
      }
    }
    EXPECT_GT(differs, 0) << mix_p;  // the two kinds of agents choose differently here
  }
}

TEST(Train, AnInitModelGivesTheFirstWeightsAndNothingElseOfIt) {
  CarEnv car;
  TrainConfig cfg = tiny_config(1);
  CamModel m = make_random_cam_model(16, 3, 9, 1, 99, "car", 0.3f);
  m.metadata["validation_episode"] = "7";
  cfg.cam.init = std::make_shared<const CamModel>(m);
  CamTrainer from_init(car, cfg);
  EXPECT_EQ(weights(from_init.model()), weights(m));
  EXPECT_EQ(from_init.model().threshold, 0.0f);  // the rollouts' threshold, not the file's
  EXPECT_TRUE(from_init.model().metadata.empty());
  cfg.cam.init = nullptr;
  CamTrainer random(car, cfg);
  EXPECT_NE(weights(random.model()), weights(m));
}

TEST(Train, RecoveryLabelsFreeSomeDangerStepsAndChangeNothingElse) {
  DubinsEnv env;
  TrainConfig cfg = tiny_config(1);
  cfg.scene = *setting_params(env.spec(), "train", 3, -1);
  const CamModel m = make_random_cam_model(16, 3, 11, 2, 3, "dubins", 0.0f);
  int64_t plain_labels = 0, recovery_labels = 0;
  for (int e = 0; e < 12; ++e) {
    RolloutStats st, sr;
    cfg.cam.recovery = false;
    auto plain = rollout(env, m, cfg, e, st);
    cfg.cam.recovery = true;
    auto rec = rollout(env, m, cfg, e, sr);
    // the same episode (labels do not steer the rollout)
    ASSERT_EQ(st.steps, sr.steps);
    ASSERT_EQ(st.danger, sr.danger);
    for (size_t i = 0; i < plain.size(); ++i) {
      ASSERT_EQ(plain[i].samples.size(), rec[i].samples.size());
      for (size_t t = 0; t < plain[i].samples.size(); ++t) {
        ASSERT_EQ(plain[i].samples[t].action, rec[i].samples[t].action);
        // a recovery label is danger only where the plain one is (relabelling included)
        if (rec[i].danger[t]) {
          ASSERT_TRUE(plain[i].danger[t]) << e << " " << i << " " << t;
        }
      }
      for (uint8_t d : plain[i].danger) plain_labels += d;
      for (uint8_t d : rec[i].danger) recovery_labels += d;
    }
  }
  // random dubins agents collide and some steps in contact get out
  EXPECT_GT(recovery_labels, 0);
  EXPECT_LT(recovery_labels, plain_labels);
}

TEST(Train, SameSeedSameModelForAnyThreadCount) {
  CarEnv car;
  std::vector<float> reference;
  for (int threads : {1, 2}) {
    CamTrainer tr(car, tiny_config(threads));
    TrainLogRow last;
    while (!tr.done()) last = tr.round();
    EXPECT_EQ(last.episode, 8);
    EXPECT_GT(last.loss.total(), 0.0);
    const TensorFile f = cam_model_to_tensors(tr.model());
    std::vector<float> flat;
    for (const auto& [k, t] : f.tensors) flat.insert(flat.end(), t.data.begin(), t.data.end());
    if (threads == 1) {
      reference = flat;
      // the updates changed the initial weights
      const TensorFile init =
          cam_model_to_tensors(make_random_cam_model(16, 3, 9, 1, 11, "car", 0.0f));
      std::vector<float> start;
      for (const auto& [k, t] : init.tensors)
        start.insert(start.end(), t.data.begin(), t.data.end());
      EXPECT_NE(flat, start);
    } else {
      EXPECT_EQ(flat, reference);
    }
  }
}

TEST(Train, ValidatesAtItsIntervalAndKeepsTheBestCheckpoint) {
  CarEnv car;
  TrainConfig cfg = tiny_config(2);
  cfg.episodes = 12;
  CamTrainer tr(car, cfg);
  std::vector<Validation> seen;
  while (!tr.done()) {
    const TrainLogRow r = tr.round();
    ASSERT_TRUE(r.validation.has_value()) << "episode " << r.episode;
    EXPECT_EQ(r.validation->episode, r.episode);
    EXPECT_GE(r.validation->unsafe_rate, 0.0);
    EXPECT_LE(r.validation->unsafe_rate, 1.0);
    seen.push_back(*r.validation);
  }
  ASSERT_EQ(seen.size(), 3u);
  EXPECT_TRUE(seen[0].best);
  // the best is the lowest unsafe rate (ties to the higher reward)
  const Validation* best = &seen[0];
  for (const Validation& v : seen) {
    if (v.unsafe_rate < best->unsafe_rate ||
        (v.unsafe_rate == best->unsafe_rate && v.reward > best->reward))
      best = &v;
  }
  ASSERT_TRUE(tr.best_validation().has_value());
  EXPECT_EQ(tr.best_validation()->episode, best->episode);
  // validation is a pure function of the weights
  EXPECT_EQ(tr.validate().unsafe_rate, seen.back().unsafe_rate);
  EXPECT_EQ(tr.best_model().threshold, cfg.threshold);
  if (best->episode == 12)
    EXPECT_EQ(weights(tr.best_model()), weights(tr.model()));
  else
    EXPECT_NE(weights(tr.best_model()), weights(tr.model()));
}

TEST(Train, RestoredStateContinuesExactlyAsAnUninterruptedRun) {
  CarEnv car;
  TrainConfig cfg = tiny_config(2);
  cfg.episodes = 12;
  CamTrainer whole(car, cfg);
  while (!whole.done()) whole.round();
  CamTrainer first(car, cfg);
  first.round();
  first.round();
  const TensorFile state = first.state();
  CamTrainer resumed(car, cfg);
  ASSERT_TRUE(resumed.restore(state, "state.safetensors").ok());
  EXPECT_EQ(resumed.episode(), 8);
  while (!resumed.done()) resumed.round();
  EXPECT_EQ(weights(resumed.model()), weights(whole.model()));
  EXPECT_EQ(weights(resumed.best_model()), weights(whole.best_model()));
  EXPECT_EQ(resumed.best_validation()->episode, whole.best_validation()->episode);
  EXPECT_EQ(resumed.state().metadata, whole.state().metadata);
}

TEST(Train, AStateOfAnotherConfigOrDamagedIsRefusedNamingTheKey) {
  CarEnv car;
  TrainConfig cfg = tiny_config(1);
  CamTrainer tr(car, cfg);
  tr.round();
  const TensorFile state = tr.state();
  TrainConfig other = cfg;
  other.updates = 5;
  CamTrainer b(car, other);
  auto st = b.restore(state, "s.safetensors");
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().message.find("updates = 3 but the config now says 5"), std::string::npos)
      << st.error().message;
  EXPECT_EQ(b.episode(), 0);
  TensorFile damaged = state;
  damaged.tensors.erase("adam.m.004");
  st = CamTrainer(car, cfg).restore(damaged, "s.safetensors");
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().message.find("s.safetensors: key 'adam.m.004'"), std::string::npos)
      << st.error().message;
  damaged = state;
  damaged.tensors["free.offset"].ints.back() += 1;
  st = CamTrainer(car, cfg).restore(damaged, "s.safetensors");
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().message.find("key 'free."), std::string::npos) << st.error().message;
  damaged = state;
  damaged.metadata["episode"] = "four";
  st = CamTrainer(car, cfg).restore(damaged, "s.safetensors");
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().message.find("metadata 'episode'"), std::string::npos) << st.error().message;
  // and an intact state restores
  EXPECT_TRUE(CamTrainer(car, cfg).restore(state, "s.safetensors").ok());
}

// validation_free_scenes: the first k validation scenes run once more with their obstacles
// removed, and the validation averages over all of them
TEST(Train, ObstacleFreeValidationScenesRepeatTheFirstScenesWithoutObstacles) {
  CarEnv car;
  TrainConfig cfg = tiny_config(1);
  cfg.validation_scene = *setting_params(car.spec(), "chase", 4, -1);
  cfg.validation_scenes = 3;
  cfg.validation_max_steps = 40;
  const Validation plain = CamTrainer(car, cfg).validate();
  cfg.validation_free_scenes = 2;
  const Validation with_free = CamTrainer(car, cfg).validate();
  // the same episodes run directly: 3 chase scenes, then scenes 0 and 1 without obstacles
  CamModel m = make_random_cam_model(cfg.hidden, cfg.layers, 9, 1, cfg.seed, "car", 0.0f);
  m.threshold = cfg.threshold;
  EvalConfig ec;
  ec.scene = cfg.validation_scene;
  ec.policy.candidates = cfg.candidates;
  ec.cases = 3;
  ec.seed = Stream(cfg.seed, 0, 0, 0, StreamPurpose::kValidation).next();
  ec.max_steps = cfg.validation_max_steps;
  ec.threads = 1;
  ec.task = &task_of_setting("chase");
  auto with = run_episodes(car, &m, ec);
  ASSERT_TRUE(with.ok());
  ec.cases = 2;
  ec.scene.density = 0.0;
  ec.scene.random_density = false;
  auto without = run_episodes(car, &m, ec);
  ASSERT_TRUE(without.ok());
  double unsafe = 0, unsafe_plain = 0;
  for (const auto& r : *with) unsafe_plain += (1.0 - r.metrics.safety_rate) / 3.0;
  unsafe = unsafe_plain * 3.0 / 5.0;
  for (const auto& r : *without) unsafe += (1.0 - r.metrics.safety_rate) / 5.0;
  EXPECT_NEAR(plain.unsafe_rate, unsafe_plain, 1e-12);
  EXPECT_NEAR(with_free.unsafe_rate, unsafe, 1e-12);
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(with->at(k).case_seed, without->at(k).case_seed);
    EXPECT_GT(with->at(k).obstacles, 0);
    EXPECT_EQ(without->at(k).obstacles, 0);
  }
}

// the selection ranks validations: by the unsafe rate alone, or by the unsafe rate plus the
// missed-goal rate; ties go to the higher reward; and a non-default selection is part of a
// run's fingerprint (a state written under another ranking does not resume)
TEST(Train, SelectionRanksValidationsBySafetyOrBySafetyAndSuccess) {
  Validation still{400, 0.010, 0.30, -1.0, false, 0.0};  // safe, but arms held short
  Validation moving{800, 0.015, 0.95, 8.0, false, 0.0};  // a little less safe, goals reached
  EXPECT_TRUE(better_than(still, moving, Selection::kSafety));
  EXPECT_FALSE(better_than(moving, still, Selection::kSafety));
  EXPECT_TRUE(better_than(moving, still, Selection::kSafetyAndSuccess));
  EXPECT_FALSE(better_than(still, moving, Selection::kSafetyAndSuccess));
  EXPECT_NEAR(selection_score(moving, Selection::kSafetyAndSuccess), 0.065, 1e-12);
  EXPECT_DOUBLE_EQ(selection_score(moving, Selection::kSafety), 0.015);
  Validation tie = moving;
  tie.reward = 9.0;
  EXPECT_TRUE(better_than(tie, moving, Selection::kSafetyAndSuccess));
  EXPECT_FALSE(better_than(moving, tie, Selection::kSafetyAndSuccess));
  EXPECT_TRUE(better_than(still, std::nullopt, Selection::kSafetyAndSuccess));
  EXPECT_EQ(parse_selection("safety+success"), Selection::kSafetyAndSuccess);
  EXPECT_EQ(parse_selection("safety"), Selection::kSafety);
  EXPECT_FALSE(parse_selection("reward").has_value());

  CarEnv car;
  TrainConfig cfg = tiny_config(1);
  const TensorFile state = CamTrainer(car, cfg).state();
  cfg.select = Selection::kSafetyAndSuccess;
  const Status st = CamTrainer(car, cfg).restore(state, "s.safetensors");
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().message.find("select"), std::string::npos) << st.error().message;
}

}  // namespace camx
