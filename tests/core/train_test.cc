#include "core/train.h"

#include <gtest/gtest.h>

#include "envs/car.h"
#include "envs/swarm_scene.h"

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
  cfg.threads = threads;
  return cfg;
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

TEST(Train, SameSeedSameModelForAnyThreadCount) {
  CarEnv car;
  std::vector<float> reference;
  for (int threads : {1, 2}) {
    Trainer tr(car, tiny_config(threads));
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
      const TensorFile init = cam_model_to_tensors(make_random_cam_model(16, 3, 9, 1, 11, "car", 0.0f));
      std::vector<float> start;
      for (const auto& [k, t] : init.tensors) start.insert(start.end(), t.data.begin(), t.data.end());
      EXPECT_NE(flat, start);
    } else {
      EXPECT_EQ(flat, reference);
    }
  }
}

}  // namespace camx
