#include "core/vector_env.h"

#include <algorithm>
#include <cassert>
#include <string>

#include "core/engine.h"

namespace camx {

struct VectorEnv::Slot {
  // shared: a caller's views of an episode keep it alive after its slot has moved on
  std::shared_ptr<Episode> ep = std::make_shared<Episode>();
  SwarmGraph graph;
  EnvScratch scratch;
  std::unique_ptr<TaskEpisode> task;
  std::vector<uint8_t> danger, at_goal;  // (N)
  std::vector<float> reward;             // (N)
  int steps = 0;
  int64_t episodes = 0;  // episodes started in this slot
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
  s.steps = 0;
  const int N = s.ep->n_agents;
  s.danger.assign(N, 0);
  s.at_goal.assign(N, 0);
  s.reward.assign(N, 0.0f);
  s.task = task_->start(*s.ep);
  s.restarted = true;
  observe(s, features);
  return Ok{};
}

// the state just reached => goals, flags, rewards, whether the episode ended, the graph
void VectorEnv::observe(Slot& s, bool features) {
  Episode& ep = *s.ep;
  s.task->place_goals(ep);
  env_.check(ep, s.danger.data(), s.at_goal.data(), s.scratch);
  s.terminated = s.task->observe(ep, s.steps, s.danger.data(), s.at_goal.data());
  s.truncated = !s.terminated && s.steps >= config_.max_steps;
  s.task->rewards(s.reward.data());
  if (features)
    env_.build_graph(ep, s.graph, s.scratch);
  else
    env_.build_topology(ep, s.graph, s.scratch);
}

// every slot's graph with its features (after a step that left them out)
void VectorEnv::complete_graphs() {
  bool all = true;
  for (const auto& s : slots_) all = all && s->graph.features;
  if (!all) for_each_slot([&](int b) { env_.complete_graph(*slots_[b]->ep, slots_[b]->graph); });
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
    env_.step(*s.ep, actions + static_cast<size_t>(b) * N * A);
    ++s.steps;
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
    select_actions(env_, model, policy, *s.ep, s.graph, first, n, s.case_seed, s.steps,
                   policy_scratch_[worker], actions + (static_cast<size_t>(b) * N + first) * A);
  });
}

void VectorEnv::phi(const CamModel& model, Method method, const DecomposeLimits& limits,
                    const float* actions, int n, float* out) {
  assert(started_);
  complete_graphs();
  const int N = agents(), A = env_.spec().action_dim;
  parallel_workers(batch() * N, config_.threads, [&](int i, int worker) {
    const Slot& s = *slots_[i / N];
    agent_phi(env_, model, method, limits, s.graph, i % N, s.case_seed, s.steps,
              actions + static_cast<size_t>(i) * n * A, n, phi_scratch_[worker],
              out + static_cast<size_t>(i) * n);
  });
}

const Episode& VectorEnv::episode(int b) const { return *slots_[b]->ep; }
std::shared_ptr<const Episode> VectorEnv::shared_episode(int b) const { return slots_[b]->ep; }
const SwarmGraph& VectorEnv::graph(int b) const { return slots_[b]->graph; }
const uint8_t* VectorEnv::danger(int b) const { return slots_[b]->danger.data(); }
const uint8_t* VectorEnv::at_goal(int b) const { return slots_[b]->at_goal.data(); }
const float* VectorEnv::reward(int b) const { return slots_[b]->reward.data(); }
int VectorEnv::steps(int b) const { return slots_[b]->steps; }
uint64_t VectorEnv::case_seed(int b) const { return slots_[b]->case_seed; }
bool VectorEnv::terminated(int b) const { return slots_[b]->terminated; }
bool VectorEnv::truncated(int b) const { return slots_[b]->truncated; }
bool VectorEnv::restarted(int b) const { return slots_[b]->restarted; }
EpisodeMetrics VectorEnv::metrics(int b) const { return slots_[b]->task->finish(slots_[b]->steps); }

void VectorEnv::for_each_slot(const std::function<void(int)>& f) const {
  parallel_indices(batch(), config_.threads, f);
}

}  // namespace camx
