#include "core/engine/engine.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "core/policy/cam.h"
#include "core/policy/ddpg.h"
#include "core/policy/greedy.h"
#include "core/policy/macbf.h"
#include "core/policy/potential_field.h"
#include "envs/car.h"
#include "envs/swarm_scene.h"

// counts heap allocations made by this thread while counting is on
namespace {
thread_local bool g_counting = false;
thread_local long g_allocations = 0;
}  // namespace

// The replacement operator new below takes its memory from malloc, so free is the matching
// release; GCC cannot see that once it inlines both into a caller.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  if (g_counting) ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace camx {

TEST(Engine, AStepAllocatesNothingOnceItsBuffersHaveGrown) {
  CarEnv car;
  const CamModel model = make_random_cam_model(32, 3, 9, 1, 2, "car", 0.0f);
  auto params = setting_params(car.spec(), "mixed", 96, -1);
  params->size = 12;
  auto scene = car.make_scene(*params, 4);
  ASSERT_TRUE(scene.ok());
  PolicyConfig cfg;
  cfg.candidates = 500;
  const int N = scene->n_agents;
  std::vector<float> actions(N);
  std::vector<uint8_t> danger(N), at_goal(N);
  SwarmGraph graph;
  EnvScratch env_scratch;
  PolicyScratch scratch;
  EpisodeTally tally(N);
  // the engine's stages: graphs, actions block by block, dynamics, checks, metrics
  auto step = [&](Episode& ep, int t) {
    car.build_graph(ep, graph, env_scratch);
    for (int first = 0; first < N; first += kAgentBlock) {
      act_agents(car, &model, cfg, ep, graph, first, std::min(kAgentBlock, N - first), 4, t,
                 scratch, actions.data() + first);
    }
    car.step(ep, actions.data());
    car.check(ep, danger.data(), at_goal.data(), env_scratch);
    tally.observe(danger.data(), at_goal.data());
  };
  Episode& ep = *scene;
  for (int t = 0; t < 20; ++t) step(ep, t);
  // buffers grow to the largest graph seen; a step that needs no larger ones allocates nothing
  Episode first = ep, again = ep;
  step(first, 20);
  g_allocations = 0;
  g_counting = true;
  step(again, 20);
  g_counting = false;
  EXPECT_EQ(g_allocations, 0);
  EXPECT_EQ(first.state, again.state);
  // and the count is real: a fresh scratch does allocate
  PolicyScratch fresh;
  g_allocations = 0;
  g_counting = true;
  act_agents(car, &model, cfg, ep, graph, 0, kAgentBlock, 4, 21, fresh, actions.data());
  g_counting = false;
  EXPECT_GT(g_allocations, 0);
}

TEST(Engine, ResultsDoNotDependOnTheThreadCount) {
  CarEnv car;
  const CamModel model = make_random_cam_model(16, 3, 9, 1, 9, "car", 0.0f);
  EvalConfig cfg;
  cfg.scene = *setting_params(car.spec(), "mixed", 40, -1);
  cfg.scene.size = 9;
  cfg.cases = 3;
  cfg.max_steps = 50;
  std::vector<EpisodeResult> base;
  for (int threads : {1, 2, 8}) {
    cfg.threads = threads;
    auto r = run_episodes(car, &model, cfg);
    ASSERT_TRUE(r.ok());
    if (threads == 1) {
      base = *r;
      continue;
    }
    for (int k = 0; k < cfg.cases; ++k) {
      EXPECT_EQ((*r)[k].steps, base[k].steps);
      EXPECT_EQ((*r)[k].metrics.collisions, base[k].metrics.collisions);
      EXPECT_EQ((*r)[k].metrics.reward, base[k].metrics.reward);
    }
  }
}

TEST(Engine, RunCasesReportsEachListedCaseAsRunEpisodesComputesIt) {
  CarEnv car;
  const CamModel model = make_random_cam_model(16, 3, 9, 1, 9, "car", 0.0f);
  EvalConfig cfg;
  cfg.scene = *setting_params(car.spec(), "mixed", 12, -1);
  cfg.scene.size = 8;
  cfg.cases = 6;
  cfg.max_steps = 40;
  cfg.threads = 2;
  auto all = run_episodes(car, &model, cfg);
  ASSERT_TRUE(all.ok());
  // cases 4, 1 and 5 only, in that order; with the states recorded
  const std::vector<uint64_t> seeds = {4, 1, 5};
  cfg.record = true;
  std::vector<int> reported(seeds.size(), 0);
  auto st = run_cases(car, &model, cfg, seeds, [&](size_t k, const EpisodeResult& r) {
    ++reported[k];
    const EpisodeResult& want = (*all)[seeds[k]];
    EXPECT_EQ(r.case_seed, seeds[k]);
    EXPECT_EQ(r.steps, want.steps);
    EXPECT_EQ(r.metrics.collisions, want.metrics.collisions);
    EXPECT_EQ(r.metrics.reward, want.metrics.reward);
    ASSERT_TRUE(r.trace);
    EXPECT_EQ(r.trace->states(), r.steps + 1);
    int64_t dangers = 0;
    for (uint8_t d : r.trace->danger) dangers += d;
    EXPECT_EQ(dangers, r.metrics.collisions);
  });
  ASSERT_TRUE(st.ok());
  EXPECT_EQ(reported, (std::vector<int>{1, 1, 1}));
  // with the stop flag set, nothing is reported
  EngineProgress progress;
  progress.stop = true;
  int after_stop = 0;
  ASSERT_TRUE(
      run_cases(
          car, &model, cfg, seeds, [&](size_t, const EpisodeResult&) { ++after_stop; }, &progress)
          .ok());
  EXPECT_EQ(after_stop, 0);
  // a scene that cannot be generated is an error naming its case seed
  EvalConfig bad = cfg;
  bad.scene = *setting_params(car.spec(), "static", 3, 500);
  auto err = run_cases(car, &model, bad, {7}, [](size_t, const EpisodeResult&) {});
  ASSERT_FALSE(err.ok());
  EXPECT_NE(err.error().message.find("case seed 7"), std::string::npos) << err.error().message;
}

}  // namespace camx

namespace camx {

TEST(Engine, TheChasingGameFollowsTheChasedAgentsAndScoresProgress) {
  CarEnv car;
  auto p = setting_params(car.spec(), "chase", 9, -1);
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(p->size, 3);        // max(3, floor(sqrt 9))
  EXPECT_EQ(p->density, 30.0);  // obstacles at a density ~ U(0, 30) per scene
  EXPECT_TRUE(p->random_density);
  EvalConfig cfg;
  cfg.scene = *p;
  cfg.policy.method = &greedy_method();
  cfg.max_steps = 40;
  cfg.task = &task_of_setting("chase");
  cfg.record = true;
  cfg.threads = 1;
  auto ep = car.make_scene(*p, 4);
  ASSERT_TRUE(ep.ok());
  const EpisodeResult r = run_episode(car, nullptr, cfg, *ep, 4);
  const EpisodeTrace& t = *r.trace;
  ASSERT_TRUE(t.chase);
  const int T = r.steps;
  ASSERT_EQ(t.states(), T + 1);
  // safety over steps 1..T and the progress reward, recomputed from the states
  const int N = 9;
  int64_t dangers = 0;
  double reward = 0;
  auto dist = [&](int k, int i) {
    const float* x = t.state.data() + static_cast<size_t>(k) * 3 * N;
    const int j = (i + N - 1) % N;
    return std::hypot(x[i] - x[j], x[N + i] - x[N + j]);
  };
  // the episode runs to the step limit or to the first state with every chaser at its target
  auto all_caught = [&](int k) {
    for (int i = 0; i < N; ++i)
      if (!(dist(k, i) < 0.45f)) return false;
    return true;
  };
  for (int k = 0; k < T; ++k) EXPECT_FALSE(all_caught(k)) << k;
  EXPECT_TRUE(T == 40 || all_caught(T));
  for (int k = 1; k <= T; ++k) {
    double prog = 0;
    int dk = 0;
    for (int i = 0; i < N; ++i) {
      prog += std::clamp(dist(k - 1, i) - dist(k, i), 0.0f, 2.0f);
      dk += t.danger[static_cast<size_t>(k) * N + i];
    }
    reward += prog / N - static_cast<double>(dk) / N;
    dangers += dk;
  }
  EXPECT_EQ(r.metrics.collisions, dangers);
  EXPECT_NEAR(r.metrics.safety_rate, 1.0 - dangers / (static_cast<double>(T) * N), 1e-12);
  EXPECT_NEAR(r.metrics.reward, reward, 1e-4);
  EXPECT_GT(reward + static_cast<double>(dangers) / N, 0.1);  // greedy chasers make progress
}

}  // namespace camx
