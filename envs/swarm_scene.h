// Scene layout shared by the 2-D/3-D swarm envs (SPEC sections 5 and 6): starts at distinct
// grid-cell centres, goals cell by cell within [min_dist, max_dist], obstacles accepted greedily.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/base/env.h"
#include "core/base/result.h"
#include "core/base/rng.h"

namespace camx {

struct SwarmLayout {
  std::vector<float> start_x, start_y;  // (N)
  std::vector<float> goal_x, goal_y;    // (N)
  std::vector<float> obs_x, obs_y;      // (M)
};

// the paper's settings of a swarm env: train, static (obstacles = d), dynamic, mixed, chase
Result<SceneParams> setting_params(const EnvSpec& spec, const std::string& setting, int agents,
                                   int obstacles);

// The swarm envs (car, dubins, drone): the settings above, their defaults, penetration measured.
class SwarmEnv : public Env {
 public:
  Result<SceneParams> setting_params(const std::string& setting, int agents,
                                     int obstacles) const override {
    return camx::setting_params(spec(), setting, agents, obstacles);
  }
  // 3 agents in the static and training settings, else 64; 2000 candidates; 256 steps in the
  // chasing game (its T), else 512
  RunDefaults defaults(const std::string& setting) const override;
  // edge_features of the agent's state and goal
  bool goal_edge(const Episode& ep, int agent, float* out) const override;
  // the layout's cell arrays and obstacle buckets while drawing, the obstacles and their grid
  SceneMemory scene_memory(const SceneParams& p) const override;
  Result<Episode> given_scene(std::vector<float> state, std::vector<float> goal,
                              std::vector<float> obstacle, float map_size) const override;

 protected:
  // the spec fields every swarm env shares
  static void swarm_spec(EnvSpec& spec);
};

// the documented maxima of a swarm scene (the memory of a scene grows with each)
inline constexpr int kMaxAgents = 100000;
inline constexpr int kMaxMapSide = 4096;
inline constexpr int64_t kMaxObstacleCandidates = 20000000;
inline constexpr int64_t kMaxGoalWork = 50000000000;  // agents x map cells (goal drawing)

// Checks params against the map (agents fit, sizes positive) before any scene is drawn.
Status validate_scene_params(const SceneParams& p);

// An episode from SoA state rows (state_dim x N, the first pos_dim rows the position) and
// obstacles; goals at the starts, the obstacle grid built.
Episode assemble_episode(int state_dim, int pos_dim, std::vector<float> state,
                         const std::vector<float>& ox, const std::vector<float>& oy, float map_size,
                         float radius);

// The layout of one scene, drawn from rng; an error when a static scene cannot reach its
// obstacle count.
Result<SwarmLayout> generate_swarm_layout(const SceneParams& p, Stream& rng);

}  // namespace camx
