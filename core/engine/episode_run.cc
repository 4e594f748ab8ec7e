#include "core/engine/episode_run.h"

namespace camx {

EpisodeRun::EpisodeRun(const Env& env, const Task& task, Episode& ep) : env_(&env) {
  start(task, ep);
}

void EpisodeRun::start(const Task& task, Episode& ep) {
  ep_ = &ep;
  task_ = task.start(ep);
  danger_.assign(ep.n_agents, 0);
  at_goal_.assign(ep.n_agents, 0);
  actions_.assign(static_cast<size_t>(ep.n_agents) * env_->spec().action_dim, 0.0f);
  steps_ = 0;
  done_ = false;
  observe();
}

void EpisodeRun::build_graph() { env_->build_graph(*ep_, graph_, scratch_); }

void EpisodeRun::advance(const float* actions) {
  env_->step(*ep_, actions);
  ++steps_;
  observe();
}

// the state just reached => its goals, flags and the task's observation
void EpisodeRun::observe() {
  task_->place_goals(*ep_);
  env_->check(*ep_, danger_.data(), at_goal_.data(), scratch_);
  done_ = task_->observe(*ep_, steps_, danger_.data(), at_goal_.data());
}

}  // namespace camx
