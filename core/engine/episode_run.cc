#include "core/engine/episode_run.h"

namespace camx {

EpisodeRun::EpisodeRun(const Env& env, const Task& task, Episode& ep)
    : env_(&env),
      ep_(&ep),
      task_(task.start(ep)),
      danger_(ep.n_agents),
      at_goal_(ep.n_agents),
      actions_(static_cast<size_t>(ep.n_agents) * env.spec().action_dim) {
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
