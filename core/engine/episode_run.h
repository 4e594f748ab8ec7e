// The one episode step: state => graphs => the agents act => env step => task checks. The
// engine, the vector env and every trainer's rollouts run their episodes through it, so each
// of them follows the setting's task (the chasing game moves the goals) and Env::step is
// called from here alone.
#pragma once

#include <memory>
#include <vector>

#include "core/base/env.h"
#include "core/base/graph.h"
#include "core/engine/task.h"

namespace camx {

class EpisodeRun {
 public:
  // state 0 of the episode: goals placed, checked, observed by the task
  EpisodeRun(const Env& env, const Task& task, Episode& ep);
  // the same for another episode of the env, the buffers (graph, scratch) kept
  void start(const Task& task, Episode& ep);

  // graphs of the current state => graph()
  void build_graph();
  // the agents' actions (n_agents x A) => the next state, its goals, flags and observation
  void advance(const float* actions);
  // one whole step: build_graph, act(graph, episode, actions (n_agents x A)), advance
  template <class Act>
  void step(Act&& act) {
    build_graph();
    act(static_cast<const SwarmGraph&>(graph_), static_cast<const Episode&>(*ep_), actions_.data());
    advance(actions_.data());
  }

  const Env& env() const { return *env_; }
  const Episode& episode() const { return *ep_; }
  Episode& episode() { return *ep_; }
  const TaskEpisode& task() const { return *task_; }
  const SwarmGraph& graph() const { return graph_; }
  SwarmGraph& graph() { return graph_; }  // (the vector env builds topology-only graphs)
  EnvScratch& scratch() { return scratch_; }
  const uint8_t* danger() const { return danger_.data(); }    // (n_agents) of the current state
  const uint8_t* at_goal() const { return at_goal_.data(); }  // (n_agents)
  const float* actions() const { return actions_.data(); }    // (n_agents x A) of the last step
  int steps() const { return steps_; }
  bool done() const { return done_; }  // the task ended the episode

 private:
  void observe();

  const Env* env_;
  Episode* ep_;
  std::unique_ptr<TaskEpisode> task_;
  std::vector<uint8_t> danger_, at_goal_;  // (n_agents)
  std::vector<float> actions_;             // (n_agents x A)
  SwarmGraph graph_;
  EnvScratch scratch_;
  int steps_ = 0;
  bool done_ = false;
};

}  // namespace camx
