#include "core/engine/chase_task.h"

#include <algorithm>
#include <cmath>

namespace camx {

namespace {

class ChaseEpisode : public TaskEpisode {
 public:
  explicit ChaseEpisode(int n_agents) : tally_(n_agents), dist_(n_agents), last_(n_agents, 0.0f) {}

  void place_goals(Episode& ep) override {
    const int N = ep.n_agents;
    for (int d = 0; d < ep.pos_dim; ++d)
      for (int i = 0; i < N; ++i)
        ep.goal[static_cast<size_t>(d) * N + i] = ep.var(d)[(i + N - 1) % N];
  }

  bool observe(const Episode& ep, int t, const uint8_t* danger, const uint8_t* at_goal) override {
    // the episode ends early only when every agent is at its target
    const bool caught = tally_.observe(danger, at_goal);
    const int N = ep.n_agents;
    if (t == 0) {
      for (int i = 0; i < N; ++i) dist_[i] = distance(ep, i);
      std::fill(last_.begin(), last_.end(), 0.0f);
      return caught;
    }
    // the step's progress towards the targets, clipped to [0, 2], less its dangers per agent
    double progress = 0;
    int dangers = 0;
    for (int i = 0; i < N; ++i) {
      const float d = distance(ep, i);
      const float p = std::clamp(dist_[i] - d, 0.0f, 2.0f);
      last_[i] = p - (danger[i] ? 1.0f : 0.0f);
      progress += p;
      dist_[i] = d;
      dangers += danger[i];
    }
    reward_ += progress / N - static_cast<double>(dangers) / N;
    dangers_ += dangers;
    return caught;
  }

  void rewards(float* out) const override { std::copy(last_.begin(), last_.end(), out); }

  EpisodeMetrics finish(int steps) const override {
    EpisodeMetrics m = tally_.finish();
    if (steps > 0) {
      m.collisions = dangers_;
      m.safety_rate = 1.0 - static_cast<double>(dangers_) / (static_cast<double>(steps) * m.agents);
      m.reward = reward_;
    }
    return m;
  }

 private:
  static float distance(const Episode& ep, int i) {
    float s2 = 0;
    for (int d = 0; d < ep.pos_dim; ++d) {
      const float e = ep.var(d)[i] - ep.goal_dim(d)[i];
      s2 += e * e;
    }
    return std::sqrt(s2);
  }

  EpisodeTally tally_;
  std::vector<float> dist_;  // (N) each agent's distance to its target at the last state
  std::vector<float> last_;  // (N) each agent's reward at the last state
  double reward_ = 0;
  int64_t dangers_ = 0;
};

}  // namespace

std::unique_ptr<TaskEpisode> ChaseTask::start(const Episode& ep) const {
  return std::make_unique<ChaseEpisode>(ep.n_agents);
}

}  // namespace camx
