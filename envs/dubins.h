// Dynamic Dubins swarm (SPEC section 5): state (x, y, v, theta), actions (acceleration, turn),
// 11-float edges; the preference adds a heading term to the distance to the goal.
#pragma once

#include "core/base/env.h"
#include "envs/swarm_scene.h"

namespace camx {

class DubinsEnv : public SwarmEnv {
 public:
  enum Var { kX = 0, kY = 1, kV = 2, kTheta = 3 };
  static constexpr float kTurn = 0.2f;    // heading change per unit turn action
  static constexpr float kAccel = 0.05f;  // speed change per unit acceleration action
  static constexpr float kDt = 0.05f;     // distance per step at speed 1
  static constexpr float kHeadingWeight = 0.1f;

  DubinsEnv();
  const EnvSpec& spec() const override { return spec_; }
  Result<Episode> make_scene(const SceneParams& params, uint64_t case_seed) const override;
  void build_topology(const Episode& ep, SwarmGraph& graph, EnvScratch& scratch) const override;
  void write_features(const Episode& ep, const SwarmGraph& graph, float* out) const override;
  bool edge_features(EdgeType type, const float* receiver, const float* sender, float* out,
                     float* d_receiver, float* d_sender) const override;
  bool step_agent(const float* state, const float* action, float* next,
                  float* jacobian) const override;
  void preference(const Episode& ep, int agent, const float* actions, int n,
                  float* cost) const override;
  bool preference_estimate(const Episode& ep, int agent, const float* actions, int n, float* cost,
                           float* err) const override;
  bool velocity(const Episode& ep, int agent, float* v) const override;
  void next_positions(const Episode& ep, int agent, const float* actions, int n,
                      float* pos) const override;
  void step(Episode& ep, const float* actions) const override;
  void check(const Episode& ep, uint8_t* danger, uint8_t* at_goal,
             EnvScratch& scratch) const override;
  bool penetration(const Episode& ep, float* depth, EnvScratch& scratch) const override;
  bool contacts(const Episode& ep, uint8_t* with_agent, uint8_t* with_obstacle,
                EnvScratch& scratch) const override;

  // an episode from explicit agents (x, y, v, theta) and obstacles, goals at the starts
  static Episode make_episode(const std::vector<float>& x, const std::vector<float>& y,
                              const std::vector<float>& v, const std::vector<float>& theta,
                              const std::vector<float>& ox, const std::vector<float>& oy,
                              float map_size, float radius);

 private:
  EnvSpec spec_;
};

}  // namespace camx
