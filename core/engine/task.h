// A task: what the agents of an episode are after (SPEC sections 5 and 6). The engine calls it
// around every step: it moves the goals, turns each checked state into the terms of the
// metrics, and says when the episode ends. A new task is a file pair beside this one and a row
// in task.cc's table; the engine does not change.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/base/env.h"
#include "core/base/result.h"
#include "core/engine/metrics.h"

namespace camx {

// the running state of a task in one episode
class TaskEpisode {
 public:
  virtual ~TaskEpisode() = default;
  // before the first check and after every step: goals that move are set (positions of the
  // episode's agents, say); the default leaves them
  virtual void place_goals(Episode& /*ep*/) {}
  // state t (0 the initial one; t steps taken) and its flags => true when the episode ends
  virtual bool observe(const Episode& ep, int t, const uint8_t* danger, const uint8_t* at_goal) = 0;
  // the episode's metrics after `steps` steps
  virtual EpisodeMetrics finish(int steps) const = 0;
  // each agent's reward at the last observed state (n_agents): summed over the states and
  // averaged over the agents they give the metrics' episode reward
  virtual void rewards(float* out) const = 0;
};

class Task {
 public:
  virtual ~Task() = default;
  virtual const char* name() const = 0;
  // the goals are other agents (frames draw no goal discs)
  virtual bool goals_are_agents() const { return false; }
  // a fresh state for an episode of this scene
  virtual std::unique_ptr<TaskEpisode> start(const Episode& ep) const = 0;
};

// the task of a setting: the chasing game for "chase", navigation for every other
const Task& task_of_setting(const std::string& setting);
// navigation to fixed goals, the default task
const Task& navigation_task();

}  // namespace camx
