// The UR5 env: scenes, the complete graph and its edges, dynamics, preference, checks.
#include "envs/ur5.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

#include "core/base/rng.h"
#include "core/policy/decompose.h"
#include "envs/registry.h"
#include "envs/swarm_scene.h"

namespace camx {

TEST(Ur5, EvaluationScenesStartAndEndAtTheFixedConfigurations) {
  const Env* env = find_env("ur5");
  ASSERT_NE(env, nullptr);
  auto p = env->setting_params("ur5", 4, -1);
  ASSERT_TRUE(p.ok()) << p.error().message;
  auto ep = env->make_scene(*p, 0);
  ASSERT_TRUE(ep.ok()) << ep.error().message;
  ASSERT_EQ(ep->n_agents, 4);
  for (int a = 0; a < 4; ++a) {
    EXPECT_EQ(ep->slot[a], a);
    for (int k = 0; k < 5; ++k) {
      EXPECT_FLOAT_EQ(ep->var(k)[a], static_cast<float>(ur5::starts()[a][k]));
      EXPECT_FLOAT_EQ(ep->goal_dim(k)[a], static_cast<float>(ur5::goals()[a][k]));
    }
  }
  // the fixed starts and goals are free of contact with the built-in description
  EnvScratch s;
  uint8_t danger[4], goal[4];
  env->check(*ep, danger, goal, s);
  for (int a = 0; a < 4; ++a) EXPECT_FALSE(danger[a]) << a;
  // 2 and 3 arms: subsets that differ between cases
  std::set<std::vector<int>> subsets;
  for (uint64_t seed = 0; seed < 30; ++seed) {
    auto q = env->setting_params("ur5", 2, -1);
    auto e2 = env->make_scene(*q, seed);
    ASSERT_TRUE(e2.ok());
    EXPECT_LT(e2->slot[0], e2->slot[1]);
    subsets.insert(e2->slot);
  }
  EXPECT_GT(subsets.size(), 3u);
  EXPECT_FALSE(env->setting_params("mixed", 4, -1).ok());
  EXPECT_FALSE(env->setting_params("ur5", 5, -1).ok());
}

TEST(Ur5, TrainingScenesUseOrderedPairsOfBasesWithCollisionFreeStartsAndGoals) {
  const Env* env = find_env("ur5");
  auto p = env->setting_params("train", 2, -1);
  ASSERT_TRUE(p.ok());
  std::set<std::pair<int, int>> pairs;
  EnvScratch s;
  for (uint64_t seed = 0; seed < 200; ++seed) {
    auto ep = env->make_scene(*p, seed);
    ASSERT_TRUE(ep.ok()) << ep.error().message;
    ASSERT_EQ(ep->n_agents, 2);
    EXPECT_NE(ep->slot[0], ep->slot[1]);
    pairs.insert({ep->slot[0], ep->slot[1]});
    uint8_t danger[2], goal[2];
    env->check(*ep, danger, goal, s);
    EXPECT_FALSE(danger[0] || danger[1]);
    for (int k = 0; k < 5; ++k)
      for (int a = 0; a < 2; ++a) {
        EXPECT_GE(ep->var(k)[a], -3.0f);
        EXPECT_LE(ep->var(k)[a], 3.0f);
      }
    // goals are collision-free configurations too
    Episode at_goal = *ep;
    at_goal.state = ep->goal;
    env->check(at_goal, danger, goal, s);
    EXPECT_FALSE(danger[0] || danger[1]);
    EXPECT_TRUE(goal[0] && goal[1]);
  }
  EXPECT_EQ(pairs.size(), 12u);
  // 3 and 4 arms: random ordered subsets of the bases, contact-free
  for (int arms : {3, 4}) {
    auto p3 = env->setting_params("train", arms, -1);
    ASSERT_TRUE(p3.ok()) << p3.error().message;
    std::set<std::vector<int>> subsets;
    for (uint64_t seed = 0; seed < 40; ++seed) {
      auto ep = env->make_scene(*p3, seed);
      ASSERT_TRUE(ep.ok()) << ep.error().message;
      ASSERT_EQ(ep->n_agents, arms);
      EXPECT_EQ(std::set<int>(ep->slot.begin(), ep->slot.end()).size(), size_t(arms));
      subsets.insert(ep->slot);
      uint8_t danger[4], goal[4];
      env->check(*ep, danger, goal, s);
      for (int a = 0; a < arms; ++a) EXPECT_FALSE(danger[a]);
      Episode at_goal = *ep;
      at_goal.state = ep->goal;
      env->check(at_goal, danger, goal, s);
      for (int a = 0; a < arms; ++a) EXPECT_FALSE(danger[a]);
    }
    EXPECT_GT(subsets.size(), 8u);
  }
  EXPECT_FALSE(env->setting_params("train", 5, -1).ok());
}

// Train-parked scenes: half park the first arm at its goal; their second arm's goal is
// contact-free with a contact within the goal distance (found by random joint-space probes),
// which uniform goals have far less often.
TEST(Ur5, TrainParkedScenesParkOneArmAndPutTheOtherArmsGoalBesideAContact) {
  const Env* env = find_env("ur5");
  auto p = env->setting_params("train-parked", 2, -1);
  ASSERT_TRUE(p.ok()) << p.error().message;
  auto uniform = env->setting_params("train", 2, -1);
  EnvScratch s;
  Stream probes(7, 0, 0, 0, StreamPurpose::kScene);
  // a contact within 0.3 of the second arm's goal, the first arm at its goal
  auto contact_beside_goal = [&](const Episode& ep) {
    Episode at = ep;
    at.state = ep.goal;
    for (int probe = 0; probe < 256; ++probe) {
      float d[5], n2 = 0;
      for (float& v : d) {
        v = probes.uniform(-1.0f, 1.0f);
        n2 += v * v;
      }
      const float r = 0.3f * probes.uniform(0.5f, 1.0f) / std::sqrt(n2);
      for (int k = 0; k < 5; ++k) at.var(k)[1] = ep.goal_dim(k)[1] + r * d[k];
      uint8_t danger[2], goal[2];
      env->check(at, danger, goal, s);
      if (danger[0] || danger[1]) return true;
    }
    return false;
  };
  int parked = 0, parked_near = 0, uniform_near = 0;
  const int scenes = 200;
  for (uint64_t seed = 0; seed < scenes; ++seed) {
    auto ep = env->make_scene(*p, seed);
    ASSERT_TRUE(ep.ok()) << ep.error().message;
    ASSERT_EQ(ep->n_agents, 2);
    uint8_t danger[2], goal[2];
    env->check(*ep, danger, goal, s);
    EXPECT_FALSE(danger[0] || danger[1]) << seed;
    Episode at_goal = *ep;
    at_goal.state = ep->goal;
    env->check(at_goal, danger, goal, s);
    EXPECT_FALSE(danger[0] || danger[1]) << seed;
    bool is_parked = true;
    for (int k = 0; k < 5; ++k) is_parked = is_parked && ep->var(k)[0] == ep->goal_dim(k)[0];
    if (is_parked) {
      ++parked;
      parked_near += contact_beside_goal(*ep);
      // the parked arm holds still whatever it is told
      Episode moved = *ep;
      const float a[10] = {1, -1, 1, -1, 1, 1, 1, 1, 1, 1};
      env->step(moved, a);
      for (int k = 0; k < 5; ++k) EXPECT_EQ(moved.var(k)[0], ep->var(k)[0]);
    }
    auto u = env->make_scene(*uniform, seed);
    ASSERT_TRUE(u.ok());
    uniform_near += contact_beside_goal(*u);
  }
  EXPECT_GT(parked, scenes * 2 / 5);
  EXPECT_LT(parked, scenes * 3 / 5);
  const double share_parked = double(parked_near) / parked,
               share_uniform = double(uniform_near) / scenes;
  EXPECT_GT(share_parked, 0.8) << share_parked;
  EXPECT_GT(share_parked, share_uniform + 0.2) << share_parked << " " << share_uniform;
  EXPECT_FALSE(env->setting_params("train-parked", 3, -1).ok());
}

// Train-near scenes: contact-free starts one step from a contact (some one-step move of the
// arms touches, found by independent probes), far more often than uniform starts; goals
// contact-free; 2 to 4 arms.
TEST(Ur5, TrainNearScenesStartOneStepFromAContact) {
  const Env* env = find_env("ur5");
  EnvScratch s;
  Stream probes(11, 0, 0, 0, StreamPurpose::kScene);
  auto contact_one_step_away = [&](const Episode& ep) {
    const int n = ep.n_agents;
    std::vector<float> a(static_cast<size_t>(n) * 5);
    std::vector<uint8_t> danger(n), goal(n);
    for (int probe = 0; probe < 64; ++probe) {
      Episode moved = ep;
      for (float& v : a) v = probes.uniform(-1.0f, 1.0f);
      env->step(moved, a.data());
      env->check(moved, danger.data(), goal.data(), s);
      if (std::any_of(danger.begin(), danger.end(), [](uint8_t d) { return d != 0; })) return true;
    }
    return false;
  };
  for (int arms : {2, 4}) {
    auto p = env->setting_params("train-near", arms, -1);
    ASSERT_TRUE(p.ok()) << p.error().message;
    auto uniform = env->setting_params("train", arms, -1);
    int near = 0, uniform_near = 0;
    const int scenes = 60;
    for (uint64_t seed = 0; seed < scenes; ++seed) {
      auto ep = env->make_scene(*p, seed);
      ASSERT_TRUE(ep.ok()) << ep.error().message;
      ASSERT_EQ(ep->n_agents, arms);
      std::vector<uint8_t> danger(arms), goal(arms);
      env->check(*ep, danger.data(), goal.data(), s);
      for (int i = 0; i < arms; ++i) EXPECT_FALSE(danger[i]) << seed;
      Episode at_goal = *ep;
      at_goal.state = ep->goal;
      env->check(at_goal, danger.data(), goal.data(), s);
      for (int i = 0; i < arms; ++i) EXPECT_FALSE(danger[i]) << seed;
      near += contact_one_step_away(*ep);
      auto u = env->make_scene(*uniform, seed);
      ASSERT_TRUE(u.ok());
      uniform_near += contact_one_step_away(*u);
    }
    EXPECT_GT(near, scenes * 9 / 10) << arms;
    EXPECT_GT(near, uniform_near + scenes / 5) << arms << " " << uniform_near;
  }
  EXPECT_FALSE(env->setting_params("train-near", 5, -1).ok());
  EXPECT_FALSE(env->setting_params("train-near", 1, -1).ok());
}

TEST(Ur5, CompleteGraphEdgesCarryArmIdsAndAnglesAndDecomposeOneArmEach) {
  const Env* env = find_env("ur5");
  std::vector<float> q(15), g(15, 0.0f);
  for (int i = 0; i < 15; ++i) q[i] = 0.1f * i;
  Episode ep = Ur5Env::make_episode({0, 2, 3}, q, g);
  SwarmGraph graph;
  EnvScratch s;
  env->build_graph(ep, graph, s);
  ASSERT_EQ(graph.n_edges, 6);
  ASSERT_EQ(graph.edge_dim, 18);
  // agent 1 (arm 2) receives from agents 0 (arm 0) and 2 (arm 3)
  const float* f = graph.feature.data() + static_cast<size_t>(graph.offset[1]) * 18;
  const float want0[18] = {1, 0, 0, 0, 0.0f, 0.1f, 0.2f, 0.3f, 0.4f,
                           0, 0, 1, 0, 0.5f, 0.6f, 0.7f, 0.8f, 0.9f};
  for (int k = 0; k < 18; ++k) EXPECT_FLOAT_EQ(f[k], want0[k]) << k;
  EXPECT_EQ(graph.source[graph.offset[1] + 1], 2);
  EXPECT_FLOAT_EQ(f[18 + 3], 1.0f);  // second edge: from arm 3
  EXPECT_TRUE(env->spec().one_agent_per_subgraph);
  Subgraphs subs;
  std::vector<int> tmp;
  Stream rng(0, 0, 0, 0, StreamPurpose::kDecompose);
  DecomposeLimits lim;
  lim.one_agent_each = true;
  decompose_random(graph.type.data() + graph.offset[1], 2, lim, rng, subs, tmp);
  ASSERT_EQ(subs.count, 2);
  EXPECT_EQ(subs.size(0), 1);
  EXPECT_EQ(subs.size(1), 1);
  decompose_random(graph.type.data(), 0, lim, rng, subs, tmp);
  EXPECT_EQ(subs.count, 1);  // no other arm: one empty subgraph
  EXPECT_EQ(subs.size(0), 0);
}

TEST(Ur5, StepMovesByATenthOfTheRateWithinTheJointLimitsAndPreferenceIsTheGoalDistance) {
  const Env* env = find_env("ur5");
  std::vector<float> q = {0.0f, 1.0f, 3.12f, -6.25f, 0.5f}, g = {1.0f, 1.0f, 0.0f, 0.0f, 0.5f};
  Episode ep = Ur5Env::make_episode({1}, q, g);
  const float a[5] = {1.0f, -0.5f, 1.0f, -1.0f, 3.0f};
  float cost;
  env->preference(ep, 0, a, 1, &cost);
  env->step(ep, a);
  EXPECT_FLOAT_EQ(ep.var(0)[0], 0.1f);
  EXPECT_FLOAT_EQ(ep.var(1)[0], 0.95f);
  EXPECT_NEAR(ep.var(2)[0], 3.14159265f, 1e-5);  // the elbow stops at +-pi
  EXPECT_NEAR(ep.var(3)[0], -6.2831853f, 1e-5);  // the others at +-2 pi
  EXPECT_FLOAT_EQ(ep.var(4)[0], 0.6f);           // the action is clipped to [-1, 1]
  float want = 0;
  for (int k = 0; k < 5; ++k) want += (ep.var(k)[0] - g[k]) * (ep.var(k)[0] - g[k]);
  EXPECT_NEAR(cost, want, 1e-5);
}

// the preferred action is the lowest-cost action of the whole box: no uniform candidate and no
// small change of it costs less, also with goals beyond a rate's reach and joints at their
// limits
TEST(Ur5, ThePreferredActionIsTheLowestCostActionOfTheBox) {
  const Env* env = find_env("ur5");
  ASSERT_TRUE(env->spec().preferred_action);
  Stream rng(7, 0, 0, 0, StreamPurpose::kScene);
  std::vector<float> cand(2000 * 5), cost(2000);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<float> q(10), g(10);
    for (int k = 0; k < 10; ++k) {
      q[k] = rng.uniform(-3.0f, 3.0f);
      // half the joints a fraction of a step from the goal, the others far
      g[k] = k % 2 ? q[k] + rng.uniform(-0.05f, 0.05f) : rng.uniform(-3.0f, 3.0f);
    }
    q[2] = 3.14159265f;  // the elbow at its limit
    Episode ep = Ur5Env::make_episode({0, 3}, q, g);
    for (int i = 0; i < 2; ++i) {
      float best[5];
      ASSERT_TRUE(env->preferred_action(ep, i, best));
      float c_best;
      env->preference(ep, i, best, 1, &c_best);
      for (int k = 0; k < 5; ++k) {
        EXPECT_GE(best[k], -1.0f);
        EXPECT_LE(best[k], 1.0f);
      }
      for (float& v : cand) v = rng.uniform(-1.0f, 1.0f);
      env->preference(ep, i, cand.data(), 2000, cost.data());
      EXPECT_LE(c_best, *std::min_element(cost.begin(), cost.end()) + 1e-6f);
      for (int k = 0; k < 5; ++k)
        for (float d : {-0.01f, 0.01f}) {
          float moved[5];
          std::copy(best, best + 5, moved);
          moved[k] = std::clamp(moved[k] + d, -1.0f, 1.0f);
          float c;
          env->preference(ep, i, moved, 1, &c);
          EXPECT_LE(c_best, c + 1e-6f) << "trial " << trial << " arm " << i << " joint " << k;
        }
    }
  }
}

// an arm within the goal distance of its goal is done: it holds still whatever its action, the
// others move on, and the episode (navigation: every agent at its goal) can end
TEST(Ur5, AnArmAtItsGoalHoldsStillWhileTheOthersMove) {
  const Env* env = find_env("ur5");
  const std::vector<float> g = {0.5f, -1.0f, 1.0f, 0.0f, 0.2f, 0.0f, -1.5f, 1.5f, -1.0f, 0.0f};
  std::vector<float> q = g;
  q[0] += 0.2f;   // arm 0: 0.2 from its goal (done)
  q[5] += 0.35f;  // arm 1: 0.35 from its goal (not yet)
  Episode ep = Ur5Env::make_episode({0, 2}, q, g);
  const std::vector<float> a(10, 1.0f);
  env->step(ep, a.data());
  for (int k = 0; k < 5; ++k) EXPECT_FLOAT_EQ(ep.var(k)[0], q[k]) << k;
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(ep.var(k)[1], q[5 + k] + 0.1f, 1e-6) << k;
  // arm 1 steps onto its goal: both are done, and stay
  std::vector<float> back(10, 0.0f);
  back[5] = -1.0f;
  Episode ep2 = Ur5Env::make_episode({0, 2}, q, g);
  env->step(ep2, back.data());
  EnvScratch s;
  uint8_t danger[2], at_goal[2];
  env->check(ep2, danger, at_goal, s);
  EXPECT_TRUE(at_goal[0]);
  EXPECT_TRUE(at_goal[1]);
  const Episode held = ep2;
  env->step(ep2, a.data());
  EXPECT_EQ(ep2.state, held.state);
}

}  // namespace camx
