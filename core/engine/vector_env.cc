#include "core/engine/vector_env.h"

#include <algorithm>
#include <cassert>
#include <string>

#include "core/engine/engine.h"
#include "core/engine/episode_run.h"
#include "core/policy/cam.h"

namespace camx {

struct VectorEnv::Slot {
  // shared: a caller's views of an episode keep it alive after its slot has moved on
  std::shared_ptr<Episode> ep = std::make_shared<Episode>();
  std::unique_ptr<EpisodeRun> run;  // the episode's steps, flags, graph and task
  std::vector<float> reward;        // (N)
  int64_t episodes = 0;             // episodes started in this slot
  uint64_t case_seed = 0;
  bool terminated = false, truncated = false, restarted = false;
  Status error = Ok{};
};

VectorEnv::VectorEnv(const Env& env, const VectorEnvConfig& config) : env_(env), config_(config) {
  assert(config_.batch >= 1 && config_.scene.agents >= 1);
  task_ = config_.task ? config_.task : &task_of_setting(config_.scene.setting);
  for (int b = 0; b < config_.batch; ++b) slots_.push_back(std::make_unique<Slot>());
  const int workers = worker_slots(config_.threads);
  policy_scratch_.resize(workers);
  phi_scratch_.resize(workers);
}

VectorEnv::~VectorEnv() = default;
VectorEnv::VectorEnv(VectorEnv&&) noexcept = default;

// slot b's next episode: its scene, goals, flags, first rewards and graph
Status VectorEnv::start(Slot& s, int b, Episode* given, bool features) {
  const uint64_t seed = seed_ + static_cast<uint64_t>(b) +
                        static_cast<uint64_t>(s.episodes) * static_cast<uint64_t>(config_.batch);
  auto scene = given ? Result<Episode>(std::move(*given)) : env_.make_scene(config_.scene, seed);
  if (!scene) return Error{"case seed " + std::to_string(seed) + ": " + scene.error().message};
  if (scene->n_agents != config_.scene.agents)
    return Error{"case seed " + std::to_string(seed) + ": the scene has " +
                 std::to_string(scene->n_agents) + " agents, not " +
                 std::to_string(config_.scene.agents)};
  s.ep = std::make_shared<Episode>(std::move(*scene));
  s.case_seed = seed;
  ++s.episodes;
  const int N = s.ep->n_agents;
  s.reward.assign(N, 0.0f);
  if (s.run)
    s.run->start(*task_, *s.ep);  // the slot's graph and scratch kept
  else
    s.run = std::make_unique<EpisodeRun>(env_, *task_, *s.ep);
  s.restarted = true;
  observe(s, features);
  return Ok{};
}

// the state just reached (its goals, flags and the task's observation made by the run) =>
// rewards, whether the episode ended, the graph
void VectorEnv::observe(Slot& s, bool features) {
  EpisodeRun& run = *s.run;
  s.terminated = run.done();
  s.truncated = !s.terminated && run.steps() >= config_.max_steps;
  run.task().rewards(s.reward.data());
  if (features)
    run.build_graph();
  else
    env_.build_topology(run.episode(), run.graph(), run.scratch());
}

// every slot's graph with its features (after a step that left them out)
void VectorEnv::complete_graphs() {
  bool all = true;
  for (const auto& s : slots_) all = all && s->run->graph().features;
  if (!all)
    for_each_slot([&](int b) { env_.complete_graph(*slots_[b]->ep, slots_[b]->run->graph()); });
}

Status VectorEnv::reset(uint64_t seed) {
  seed_ = seed;
  for (auto& s : slots_) s->episodes = 0;
  for_each_slot([&](int b) { slots_[b]->error = start(*slots_[b], b); });
  started_ = false;
  for (auto& s : slots_)
    if (!s->error) return s->error;
  started_ = true;
  return Ok{};
}

Status VectorEnv::reset(uint64_t seed, std::vector<Episode> scenes) {
  if (static_cast<int>(scenes.size()) != batch())
    return Error{std::to_string(scenes.size()) + " scenes for " + std::to_string(batch()) +
                 " slots"};
  seed_ = seed;
  started_ = false;
  for (int b = 0; b < batch(); ++b) {
    slots_[b]->episodes = 0;
    if (Status st = start(*slots_[b], b, &scenes[b]); !st) return st;
  }
  started_ = true;
  return Ok{};
}

Status VectorEnv::step(const float* actions, bool features) {
  if (!started_) return Error{"step() before reset()"};
  const int N = agents(), A = env_.spec().action_dim;
  for_each_slot([&](int b) {
    Slot& s = *slots_[b];
    if (s.terminated || s.truncated) {
      s.error = config_.autoreset ? start(s, b, nullptr, features)
                                  : Status(Error{"the episode has ended: reset()"});
      return;
    }
    s.error = Ok{};
    s.restarted = false;
    s.run->advance(actions + static_cast<size_t>(b) * N * A);
    observe(s, features);
  });
  for (auto& s : slots_) {
    if (!s->error) {
      started_ = false;  // a slot without a scene: reset() again
      return s->error;
    }
  }
  return Ok{};
}

void VectorEnv::policy_actions(const CamModel* model, const PolicyConfig& policy, float* actions) {
  assert(started_);
  complete_graphs();
  const int N = agents(), A = env_.spec().action_dim;
  const int blocks = (N + kAgentBlock - 1) / kAgentBlock;
  parallel_workers(batch() * blocks, config_.threads, [&](int i, int worker) {
    const int b = i / blocks, first = (i % blocks) * kAgentBlock;
    const int n = std::min(kAgentBlock, N - first);
    const Slot& s = *slots_[b];
    act_agents(env_, model, policy, *s.ep, s.run->graph(), first, n, s.case_seed, s.run->steps(),
               policy_scratch_[worker], actions + (static_cast<size_t>(b) * N + first) * A);
  });
}

void VectorEnv::phi(const CamModel& model, const Method& method, const DecomposeLimits& limits,
                    const float* actions, int n, float* out) {
  assert(started_);
  complete_graphs();
  const int N = agents(), A = env_.spec().action_dim;
  parallel_workers(batch() * N, config_.threads, [&](int i, int worker) {
    const Slot& s = *slots_[i / N];
    agent_phi(env_, model, method.decomposes(), limits, s.run->graph(), i % N, s.case_seed,
              s.run->steps(), actions + static_cast<size_t>(i) * n * A, n, phi_scratch_[worker],
              out + static_cast<size_t>(i) * n);
  });
}

const Episode& VectorEnv::episode(int b) const { return *slots_[b]->ep; }
std::shared_ptr<const Episode> VectorEnv::shared_episode(int b) const { return slots_[b]->ep; }
const SwarmGraph& VectorEnv::graph(int b) const { return slots_[b]->run->graph(); }
const uint8_t* VectorEnv::danger(int b) const { return slots_[b]->run->danger(); }
const uint8_t* VectorEnv::at_goal(int b) const { return slots_[b]->run->at_goal(); }
const float* VectorEnv::reward(int b) const { return slots_[b]->reward.data(); }
int VectorEnv::steps(int b) const { return slots_[b]->run->steps(); }
uint64_t VectorEnv::case_seed(int b) const { return slots_[b]->case_seed; }
bool VectorEnv::terminated(int b) const { return slots_[b]->terminated; }
bool VectorEnv::truncated(int b) const { return slots_[b]->truncated; }
bool VectorEnv::restarted(int b) const { return slots_[b]->restarted; }
EpisodeMetrics VectorEnv::metrics(int b) const {
  return slots_[b]->run->task().finish(slots_[b]->run->steps());
}

void VectorEnv::for_each_slot(const std::function<void(int)>& f) const {
  parallel_indices(batch(), config_.threads, f);
}

}  // namespace camx
