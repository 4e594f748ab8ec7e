// Navigation (SPEC section 6): every agent drives to its fixed goal; the episode ends when all
// are at their goals. Metrics over the L = steps + 1 states: safety 1 - collisions / (L N),
// reward (10 successes - collisions) / N - 0.01 L.
#pragma once

#include "core/engine/task.h"

namespace camx {

class NavigationTask : public Task {
 public:
  const char* name() const override { return "navigation"; }
  std::unique_ptr<TaskEpisode> start(const Episode& ep) const override;
};

}  // namespace camx
