#include "core/engine/metrics.h"

#include <cmath>

namespace camx {

bool EpisodeTally::observe(const uint8_t* danger, const uint8_t* at_goal) {
  bool all = true;
  for (size_t i = 0; i < reached_.size(); ++i) {
    collisions_ += danger[i] ? 1 : 0;
    last_[i] = (at_goal[i] && !reached_[i] ? 10.0f : 0.0f) - (danger[i] ? 1.0f : 0.0f);
    reached_[i] |= at_goal[i];
    all = all && at_goal[i];
  }
  ++states_;
  return all;
}

EpisodeMetrics EpisodeTally::finish(double step_penalty) const {
  int successes = 0;
  for (uint8_t r : reached_) successes += r ? 1 : 0;
  return make_metrics(static_cast<int>(reached_.size()), states_, collisions_, successes,
                      step_penalty);
}

void EpisodeTally::rewards(float* out, double step_penalty) const {
  for (size_t i = 0; i < last_.size(); ++i) out[i] = last_[i] - static_cast<float>(step_penalty);
}

EpisodeMetrics make_metrics(int agents, int states, int64_t collisions, int successes,
                            double step_penalty) {
  EpisodeMetrics m;
  m.agents = agents;
  m.states = states;
  m.collisions = collisions;
  m.successes = successes;
  const double n = agents;
  m.safety_rate = 1.0 - static_cast<double>(collisions) / (static_cast<double>(states) * n);
  m.reward = (10.0 * successes - static_cast<double>(collisions)) / n - step_penalty * states;
  m.success_rate = successes / n;
  return m;
}

MeanStd mean_std(const std::vector<double>& v) {
  MeanStd r;
  if (v.empty()) return r;
  for (double x : v) r.mean += x;
  r.mean /= static_cast<double>(v.size());
  double ss = 0;
  for (double x : v) ss += (x - r.mean) * (x - r.mean);
  r.std = std::sqrt(ss / static_cast<double>(v.size()));
  return r;
}

}  // namespace camx
