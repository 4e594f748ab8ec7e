#include "core/engine.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <optional>

namespace camx {

namespace {

using PolicyArenas = tbb::enumerable_thread_specific<PolicyScratch>;

EpisodeResult run_one(const Env& env, const CamModel* model, const EvalConfig& cfg, Episode ep,
                      uint64_t case_seed, EngineProgress* progress, PolicyArenas& arenas) {
  const auto t0 = std::chrono::steady_clock::now();
  const int N = ep.n_agents, A = env.spec().action_dim;
  std::vector<float> actions(static_cast<size_t>(N) * A);  // (N x A)
  std::vector<uint8_t> danger(N), at_goal(N);             // (N)
  SwarmGraph graph;
  EnvScratch env_scratch;
  EpisodeTally tally(N);

  env.check(ep, danger.data(), at_goal.data(), env_scratch);
  bool done = tally.observe(danger.data(), at_goal.data());
  int steps = 0;
  while (!done && steps < cfg.max_steps) {
    // state => graphs => actions (agents in parallel) => next state => checks
    env.build_graph(ep, graph, env_scratch);
    const int blocks = (N + kAgentBlock - 1) / kAgentBlock;
    tbb::parallel_for(0, blocks, [&](int b) {
      const int first = b * kAgentBlock, n = std::min(kAgentBlock, N - first);
      select_actions(env, model, cfg.policy, ep, graph, first, n, case_seed, steps,
                     arenas.local(), actions.data() + static_cast<size_t>(first) * A);
    });
    env.step(ep, actions.data());
    ++steps;
    env.check(ep, danger.data(), at_goal.data(), env_scratch);
    done = tally.observe(danger.data(), at_goal.data());
    if (progress) progress->agent_steps.fetch_add(N, std::memory_order_relaxed);
  }

  EpisodeResult r;
  r.case_seed = case_seed;
  r.agents = N;
  r.obstacles = ep.n_obstacles;
  r.steps = steps;
  r.metrics = tally.finish();
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

std::optional<tbb::global_control> thread_limit(int threads) {
  if (threads <= 0) return std::nullopt;
  return std::make_optional<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                 static_cast<size_t>(threads));
}

}  // namespace

EpisodeResult run_episode(const Env& env, const CamModel* model, const EvalConfig& cfg,
                          Episode ep, uint64_t case_seed, EngineProgress* progress) {
  auto limit = thread_limit(cfg.threads);
  PolicyArenas arenas;
  return run_one(env, model, cfg, std::move(ep), case_seed, progress, arenas);
}

Result<std::vector<EpisodeResult>> run_episodes(const Env& env, const CamModel* model,
                                                const EvalConfig& cfg,
                                                EngineProgress* progress) {
  auto limit = thread_limit(cfg.threads);
  const int n = cfg.cases;
  std::vector<std::optional<Result<Episode>>> scenes(n);
  tbb::parallel_for(0, n, [&](int k) { scenes[k].emplace(env.make_scene(cfg.scene, cfg.seed + k)); });
  for (int k = 0; k < n; ++k) {
    if (!scenes[k]->ok()) return scenes[k]->error();
  }
  std::vector<Episode> eps;
  eps.reserve(n);
  for (int k = 0; k < n; ++k) eps.push_back(std::move(scenes[k]->value()));
  scenes.clear();
  return run_scenes(env, model, cfg, std::move(eps), cfg.seed, progress);
}

std::vector<EpisodeResult> run_scenes(const Env& env, const CamModel* model,
                                      const EvalConfig& cfg, std::vector<Episode> scenes,
                                      uint64_t first_case_seed, EngineProgress* progress) {
  auto limit = thread_limit(cfg.threads);
  const int n = static_cast<int>(scenes.size());
  std::vector<EpisodeResult> results(n);
  PolicyArenas arenas;
  tbb::parallel_for(tbb::blocked_range<int>(0, n, 1), [&](const tbb::blocked_range<int>& r) {
    for (int k = r.begin(); k < r.end(); ++k) {
      results[k] = run_one(env, model, cfg, std::move(scenes[k]), first_case_seed + k, progress, arenas);
      if (progress) progress->cases_done.fetch_add(1, std::memory_order_relaxed);
    }
  });
  return results;
}

void parallel_indices(int n, int threads, const std::function<void(int)>& f) {
  auto limit = thread_limit(threads);
  tbb::parallel_for(0, n, [&](int i) { f(i); });
}

}  // namespace camx
