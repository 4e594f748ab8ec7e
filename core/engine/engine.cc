#include "core/engine/engine.h"

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "core/engine/episode_run.h"
#include "core/io/memory.h"

namespace camx {

namespace {

// The one parallel loop of camx: f(i, worker) for i in [0, n), worker < worker_capacity().
// Release builds run it on TBB's work-stealing scheduler, the worker being TBB's slot index.
// ThreadSanitizer builds run it on plain std::threads instead: libtbb is not instrumented, so
// TSan cannot see the ordering TBB provides and reports its internals; plain threads let TSan
// check camx's own sharing, which is the same under both (nested loops run inline there).
#if defined(__SANITIZE_THREAD__)
thread_local int t_worker = -1;
int g_threads = 0;

int worker_capacity() {
  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return g_threads > 0 ? g_threads : hw;
}

template <class F>
void for_each_index(int n, F&& f) {
  if (t_worker >= 0 || n <= 1) {
    for (int i = 0; i < n; ++i) f(i, std::max(t_worker, 0));
    return;
  }
  const int workers = std::min(n, worker_capacity());
  std::atomic<int> next{0};
  auto work = [&](int w) {
    t_worker = w;
    for (int i; (i = next.fetch_add(1)) < n;) f(i, w);
    t_worker = -1;
  };
  std::vector<std::thread> threads;
  for (int w = 1; w < workers; ++w) threads.emplace_back(work, w);
  work(0);
  for (auto& t : threads) t.join();
}

struct ThreadLimit {
  explicit ThreadLimit(int threads) : saved(g_threads) {
    g_threads = threads > 0 ? threads : g_threads;
  }
  ~ThreadLimit() { g_threads = saved; }
  int saved;
};
#else
int worker_capacity() { return tbb::this_task_arena::max_concurrency(); }

template <class F>
void for_each_index(int n, F&& f) {
  tbb::parallel_for(tbb::blocked_range<int>(0, n, 1), [&](const tbb::blocked_range<int>& r) {
    const int w = tbb::this_task_arena::current_thread_index();
    for (int i = r.begin(); i < r.end(); ++i) f(i, w);
  });
}

// limits TBB's workers while it lives (threads <= 0: no limit)
struct ThreadLimit {
  explicit ThreadLimit(int threads) {
    if (threads > 0)
      control.emplace(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(threads));
  }
  std::optional<tbb::global_control> control;
};
#endif

// one policy scratch per worker; a worker uses its own only inside a loop body, which never
// waits on other tasks, so no two tasks share one at a time
using PolicyArenas = std::vector<PolicyScratch>;

// a recorded episode's scene, its states to come
std::shared_ptr<EpisodeTrace> start_trace(const Episode& ep, const Task& task) {
  auto trace = std::make_shared<EpisodeTrace>();
  trace->n_agents = ep.n_agents;
  trace->n_obstacles = ep.n_obstacles;
  trace->state_dim = ep.state_dim;
  trace->pos_dim = ep.pos_dim;
  trace->map_size = ep.map_size;
  trace->goal = ep.goal;
  trace->obstacle = ep.obstacle;
  trace->slot = ep.slot;
  trace->chase = task.goals_are_agents();
  return trace;
}

// the run's current state and flags appended to the trace
void keep_state(const EpisodeRun& run, EpisodeTrace& trace) {
  const int N = run.episode().n_agents;
  const auto& state = run.episode().state;
  trace.state.insert(trace.state.end(), state.begin(), state.end());
  trace.danger.insert(trace.danger.end(), run.danger(), run.danger() + N);
  trace.at_goal.insert(trace.at_goal.end(), run.at_goal(), run.at_goal() + N);
}

EpisodeResult run_one(const Env& env, const CamModel* model, const EvalConfig& cfg, Episode ep,
                      uint64_t case_seed, EngineProgress* progress, PolicyArenas& arenas) {
  const auto t0 = std::chrono::steady_clock::now();
  const int N = ep.n_agents, A = env.spec().action_dim;
  const Task& task = cfg.task ? *cfg.task : navigation_task();
  std::shared_ptr<EpisodeTrace> trace = cfg.record ? start_trace(ep, task) : nullptr;
  EpisodeRun run(env, task, ep);
  if (trace) keep_state(run, *trace);
  // per block of agents, in parallel: the method's actions
  auto act = [&](const SwarmGraph& graph, const Episode& e, float* actions) {
    const int blocks = (N + kAgentBlock - 1) / kAgentBlock;
    for_each_index(blocks, [&](int b, int worker) {
      const int first = b * kAgentBlock, n = std::min(kAgentBlock, N - first);
      act_agents(env, model, cfg.policy, e, graph, first, n, case_seed, run.steps(), arenas[worker],
                 actions + static_cast<size_t>(first) * A);
    });
  };
  while (!run.done() && run.steps() < cfg.max_steps) {
    if (progress && progress->stop.load(std::memory_order_relaxed)) break;
    run.step(act);
    if (trace) keep_state(run, *trace);
    if (progress) progress->agent_steps.fetch_add(N, std::memory_order_relaxed);
  }

  EpisodeResult r;
  r.case_seed = case_seed;
  r.agents = N;
  r.obstacles = ep.n_obstacles;
  r.steps = run.steps();
  r.metrics = run.task().finish(run.steps());
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.trace = std::move(trace);
  return r;
}

}  // namespace

EpisodeResult run_episode(const Env& env, const CamModel* model, const EvalConfig& cfg, Episode ep,
                          uint64_t case_seed, EngineProgress* progress) {
  ThreadLimit limit(cfg.threads);
  PolicyArenas arenas(worker_capacity());
  return run_one(env, model, cfg, std::move(ep), case_seed, progress, arenas);
}

Result<std::vector<EpisodeResult>> run_episodes(const Env& env, const CamModel* model,
                                                const EvalConfig& cfg, EngineProgress* progress) {
  ThreadLimit limit(cfg.threads);
  const int n = cfg.cases;
  std::vector<std::optional<Result<Episode>>> scenes(n);
  for_each_index(n,
                 [&](int k, int) { scenes[k].emplace(env.make_scene(cfg.scene, cfg.seed + k)); });
  for (int k = 0; k < n; ++k) {
    if (!scenes[k]->ok()) return scenes[k]->error();
  }
  std::vector<Episode> eps;
  eps.reserve(n);
  for (int k = 0; k < n; ++k) eps.push_back(std::move(scenes[k]->value()));
  scenes.clear();
  return run_scenes(env, model, cfg, std::move(eps), cfg.seed, progress);
}

std::vector<EpisodeResult> run_scenes(const Env& env, const CamModel* model, const EvalConfig& cfg,
                                      std::vector<Episode> scenes, uint64_t first_case_seed,
                                      EngineProgress* progress) {
  ThreadLimit limit(cfg.threads);
  const int n = static_cast<int>(scenes.size());
  std::vector<EpisodeResult> results(n);
  PolicyArenas arenas(worker_capacity());
  for_each_index(n, [&](int k, int) {
    results[k] =
        run_one(env, model, cfg, std::move(scenes[k]), first_case_seed + k, progress, arenas);
    if (progress) progress->cases_done.fetch_add(1, std::memory_order_relaxed);
  });
  return results;
}

Status run_cases(const Env& env, const CamModel* model, const EvalConfig& cfg,
                 const std::vector<uint64_t>& seeds,
                 const std::function<void(size_t, const EpisodeResult&)>& done,
                 EngineProgress* progress) {
  ThreadLimit limit(cfg.threads);
  PolicyArenas arenas(worker_capacity());
  std::mutex report;
  std::string error;
  for_each_index(static_cast<int>(seeds.size()), [&](int k, int) {
    if (progress && progress->stop.load(std::memory_order_relaxed)) return;
    auto scene = env.make_scene(cfg.scene, seeds[k]);
    if (!scene) {
      std::lock_guard<std::mutex> lock(report);
      if (error.empty())
        error = "case seed " + std::to_string(seeds[k]) + ": " + scene.error().message;
      return;
    }
    const EpisodeResult r = run_one(env, model, cfg, std::move(*scene), seeds[k], progress, arenas);
    if (progress && progress->stop.load(std::memory_order_relaxed))
      return;  // cut short: not a result
    std::lock_guard<std::mutex> lock(report);
    done(static_cast<size_t>(k), r);
    if (progress) progress->cases_done.fetch_add(1, std::memory_order_relaxed);
  });
  if (!error.empty()) return Error{error};
  return Ok{};
}

void parallel_indices(int n, int threads, const std::function<void(int)>& f) {
  ThreadLimit limit(threads);
  for_each_index(n, [&](int i, int) { f(i); });
}

void parallel_workers(int n, int threads, const std::function<void(int, int)>& f) {
  ThreadLimit limit(threads);
  for_each_index(n, f);
}

int worker_slots(int threads) {
  ThreadLimit limit(threads);
  return worker_capacity();
}

uint64_t EngineMemory::total() const { return add_sat(add_sat(scenes, workers), traces); }

std::string EngineMemory::text() const {
  return "scenes " + memory_text(scenes) + ", workers " + memory_text(workers) + ", traces " +
         memory_text(traces);
}

EngineMemory engine_memory(const Env& env, const EvalConfig& cfg, int scenes_held, int workers,
                           int traces) {
  const EnvSpec& s = env.spec();
  const Env::SceneMemory scene = env.scene_memory(cfg.scene);
  const uint64_t n = static_cast<uint64_t>(std::max(cfg.scene.agents, 1));
  const uint64_t cells = std::max<uint64_t>(
      1, uint64_t(std::max(cfg.scene.size, 1)) * uint64_t(std::max(cfg.scene.size, 1)));
  // edges per agent: the agents and obstacles (at most ~1.2 per cell) within the radius
  const uint64_t edges = std::min<uint64_t>(
      n + 64,
      static_cast<uint64_t>(3.1416 * s.radius * s.radius * (double(n) / double(cells) + 1.2)) + 16);
  const uint64_t cand = static_cast<uint64_t>(std::max(cfg.policy.candidates, 1));
  const uint64_t graph = mul_sat(n * edges, 4 * (s.edge_dim + 4));
  const uint64_t hidden = 128;  // a CAM's usual width: subgraph states and projections
  const uint64_t arena = mul_sat(cand, 4 * (kAgentBlock * (s.action_dim + 1) + s.pos_dim + 12)) +
                         mul_sat(kAgentBlock * edges, 8 * hidden);
  EngineMemory m;
  m.scenes = mul_sat(static_cast<uint64_t>(std::max(scenes_held, 1)), scene.episode);
  m.workers = mul_sat(static_cast<uint64_t>(std::max(workers, 1)),
                      add_sat(add_sat(scene.making, graph), arena));
  m.traces = mul_sat(static_cast<uint64_t>(std::max(traces, 0)),
                     mul_sat(static_cast<uint64_t>(cfg.max_steps) + 1, n * (4 * s.state_dim + 2)));
  return m;
}

}  // namespace camx
