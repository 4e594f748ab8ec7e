// Episode metrics as the reference code computes them (SPEC section 6), and their summaries.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace camx {

struct EpisodeMetrics {
  int agents = 0;
  int states = 0;          // L = steps + 1, the initial state counts
  int64_t collisions = 0;  // (agent, state) pairs in danger
  int successes = 0;       // agents at their goal at any state
  double safety_rate = 0;  // 1 - collisions / (L N)
  double reward = 0;       // (10 successes - collisions) / N - step_penalty L
  double success_rate = 0;
};

// Accumulates one episode's states.
class EpisodeTally {
 public:
  explicit EpisodeTally(int n_agents) : reached_(n_agents, 0), last_(n_agents, 0.0f) {}
  // one state's flags => the running counts; returns whether every agent is at its goal
  bool observe(const uint8_t* danger, const uint8_t* at_goal);
  EpisodeMetrics finish(double step_penalty = 0.01) const;
  // each agent's share of the last observed state in finish()'s reward (n_agents): 10 when it
  // reached its goal for the first time there, -1 when in danger, less the step penalty
  void rewards(float* out, double step_penalty = 0.01) const;

 private:
  std::vector<uint8_t> reached_;  // (n_agents)
  std::vector<float> last_;       // (n_agents) rewards of the last observed state
  int states_ = 0;
  int64_t collisions_ = 0;
};

EpisodeMetrics make_metrics(int agents, int states, int64_t collisions, int successes,
                            double step_penalty = 0.01);

// mean and population standard deviation (numpy's default) of a sample
struct MeanStd {
  double mean = 0, std = 0;
};
MeanStd mean_std(const std::vector<double>& v);

}  // namespace camx
