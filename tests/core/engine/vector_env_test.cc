#include "core/engine/vector_env.h"

#include <gtest/gtest.h>

#include "core/engine/engine.h"
#include "core/nn/cam_forward.h"
#include "core/policy/cam.h"
#include "core/policy/ddpg.h"
#include "core/policy/greedy.h"
#include "core/policy/macbf.h"
#include "core/policy/potential_field.h"
#include "envs/car.h"
#include "envs/swarm_scene.h"

namespace camx {

namespace {

EvalConfig small_eval(const Env& car) {
  EvalConfig cfg;
  cfg.scene = *setting_params(car.spec(), "mixed", 12, -1);
  cfg.scene.size = 6;
  cfg.cases = 3;
  cfg.seed = 4;
  cfg.max_steps = 30;
  return cfg;
}

VectorEnvConfig vector_of(const EvalConfig& cfg, int threads) {
  VectorEnvConfig vc;
  vc.scene = cfg.scene;
  vc.batch = cfg.cases;
  vc.max_steps = cfg.max_steps;
  vc.threads = threads;
  return vc;
}

}  // namespace

TEST(VectorEnv, TheEnginesChoiceStepByStepGivesTheEnginesEpisodes) {
  CarEnv car;
  const CamModel model = make_random_cam_model(16, 3, 9, 1, 9, "car", 0.0f);
  const EvalConfig cfg = small_eval(car);
  auto want = run_episodes(car, &model, cfg);
  ASSERT_TRUE(want.ok());
  for (int threads : {1, 2}) {
    VectorEnv v(car, vector_of(cfg, threads));
    ASSERT_TRUE(v.reset(cfg.seed).ok());
    std::vector<float> actions(static_cast<size_t>(v.batch()) * v.agents());
    std::vector<bool> ended(v.batch(), false);
    std::vector<double> reward(v.batch(), 0.0);
    for (int b = 0; b < v.batch(); ++b)
      for (int i = 0; i < v.agents(); ++i) reward[b] += v.reward(b)[i] / v.agents();
    for (int t = 0; t < cfg.max_steps; ++t) {
      v.policy_actions(&model, cfg.policy, actions.data());
      ASSERT_TRUE(v.step(actions.data()).ok());
      for (int b = 0; b < v.batch(); ++b) {
        if (ended[b]) continue;
        for (int i = 0; i < v.agents(); ++i) reward[b] += v.reward(b)[i] / v.agents();
        if (!v.terminated(b) && !v.truncated(b)) continue;
        ended[b] = true;
        const EpisodeResult& e = (*want)[b];
        EXPECT_EQ(v.case_seed(b), e.case_seed);
        EXPECT_EQ(v.steps(b), e.steps);
        EXPECT_EQ(v.metrics(b).collisions, e.metrics.collisions);
        EXPECT_EQ(v.metrics(b).reward, e.metrics.reward);
        EXPECT_NEAR(reward[b], e.metrics.reward, 1e-4);
      }
    }
    EXPECT_EQ(ended, std::vector<bool>(v.batch(), true));
  }
}

TEST(VectorEnv, EndedSlotsRestartWithTheNextCaseSeedAtTheFollowingStep) {
  CarEnv car;
  EvalConfig cfg = small_eval(car);
  cfg.max_steps = 2;
  VectorEnv v(car, vector_of(cfg, 2));
  std::vector<float> actions(static_cast<size_t>(v.batch()) * v.agents(), 0.5f);
  EXPECT_FALSE(v.step(actions.data()).ok());  // before reset
  ASSERT_TRUE(v.reset(10).ok());
  ASSERT_TRUE(v.step(actions.data()).ok());
  ASSERT_TRUE(v.step(actions.data()).ok());
  EXPECT_TRUE(v.truncated(0) && !v.terminated(0));
  ASSERT_TRUE(v.step(actions.data()).ok());
  for (int b = 0; b < v.batch(); ++b) {
    EXPECT_TRUE(v.restarted(b));
    EXPECT_EQ(v.steps(b), 0);
    EXPECT_EQ(v.case_seed(b), 10u + b + v.batch());
  }
  // without autoreset an ended episode is an error
  VectorEnvConfig once = vector_of(cfg, 1);
  once.autoreset = false;
  VectorEnv w(car, once);
  ASSERT_TRUE(w.reset(10).ok());
  ASSERT_TRUE(w.step(actions.data()).ok());
  ASSERT_TRUE(w.step(actions.data()).ok());
  EXPECT_FALSE(w.step(actions.data()).ok());
}

TEST(VectorEnv, ComposedPhiIsTheMinOverThePolicysSubgraphs) {
  CarEnv car;
  const CamModel model = make_random_cam_model(16, 3, 9, 1, 5, "car", 0.0f);
  EvalConfig cfg = small_eval(car);
  cfg.cases = 1;
  VectorEnv v(car, vector_of(cfg, 2));
  ASSERT_TRUE(v.reset(3).ok());
  const int N = v.agents(), K = 5;
  std::vector<float> a(static_cast<size_t>(N) * K);
  for (size_t k = 0; k < a.size(); ++k) a[k] = -1.0f + 2.0f * static_cast<float>(k % K) / (K - 1);
  std::vector<float> composed(a.size()), full(a.size());
  v.phi(model, cam_method(), DecomposeLimits{}, a.data(), K, composed.data());
  v.phi(model, cam_nodecomp_method(), DecomposeLimits{}, a.data(), K, full.data());
  const SwarmGraph& g = v.graph(0);
  for (int i = 0; i < N; ++i) {
    // the plain reference of the full graph
    std::vector<int> edges(g.edges_of(i));
    for (int e = 0; e < g.edges_of(i); ++e) edges[e] = e;
    const int off = g.offset[i];
    const auto h = encode_reference(model, g.feature.data() + static_cast<size_t>(off) * g.edge_dim,
                                    g.type.data() + off, edges.data(), g.edges_of(i));
    for (int k = 0; k < K; ++k)
      EXPECT_NEAR(full[i * K + k], phi_reference(model, h, &a[i * K + k]), 1e-4);
  }
  EXPECT_NE(composed, full);
}

}  // namespace camx
