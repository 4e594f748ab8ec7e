#include "core/engine/navigation_task.h"

namespace camx {

namespace {

class NavigationEpisode : public TaskEpisode {
 public:
  explicit NavigationEpisode(int n_agents) : tally_(n_agents) {}
  bool observe(const Episode&, int, const uint8_t* danger, const uint8_t* at_goal) override {
    return tally_.observe(danger, at_goal);
  }
  EpisodeMetrics finish(int) const override { return tally_.finish(); }
  void rewards(float* out) const override { tally_.rewards(out); }

 private:
  EpisodeTally tally_;
};

}  // namespace

std::unique_ptr<TaskEpisode> NavigationTask::start(const Episode& ep) const {
  return std::make_unique<NavigationEpisode>(ep.n_agents);
}

}  // namespace camx
