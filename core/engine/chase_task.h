// The chasing game (SPEC sections 5 and 6): agent i's goal is agent (i - 1) mod N's position,
// re-set before and after every step in every position dimension; the episode runs to the step
// limit, or ends when every agent is within the goal distance of its target. Metrics over steps 1
// .. T: safety 1 - dangers / (T N); reward the sum over steps of the mean progress towards the
// targets (clipped to [0, 2]) less the step's dangers per agent; success the agents that came
// within the goal distance of their target.
#pragma once

#include "core/engine/task.h"

namespace camx {

class ChaseTask : public Task {
 public:
  const char* name() const override { return "chase"; }
  bool goals_are_agents() const override { return true; }
  std::unique_ptr<TaskEpisode> start(const Episode& ep) const override;
};

}  // namespace camx
