// The single-agent worlds (SPEC section 5): one agent among fixed axis-aligned rectangles on
// the map [-2, 2]^2, no graph; the CAM is an MLP on the state's features and the action
// (core/mlp_cam.h). The worlds live in envs/single_worlds.h, their table in envs/registry.h.
#pragma once

#include <string>
#include <vector>

#include "core/base/rng.h"

namespace camx {

struct Rect {
  float cx = 0, cy = 0;  // centre
  float hx = 0, hy = 0;  // half extents
};

// signed distance from (x, y) to the rectangle: negative inside
float rect_distance(const Rect& r, float x, float y);

class SingleWorld {
 public:
  virtual ~SingleWorld() = default;

  std::string name;
  int state_dim = 0, action_dim = 0, feature_dim = 0;
  std::vector<std::string> state_names, action_names;
  std::vector<Rect> rects;
  float lo = -2.0f, hi = 2.0f;   // the map [lo, hi]^2 (no walls: training states lie inside)
  float agent_radius = 0.05f;    // collision: distance to a rectangle below this
  float goal_dist = 0.2f;        // goal reached: distance to the goal below this
  float goal[2] = {0.0f, 1.7f};  // the evaluation goal

  // state (state_dim) => the MLP's input (feature_dim)
  virtual void features(const float* x, float* f) const = 0;
  // state, action (action_dim, in [-1, 1]) => next state
  virtual void step(const float* x, const float* a, float* next) const = 0;
  // the preference cost of action a at x towards goal g (lower is better)
  virtual float preference(const float* x, const float* a, const float* g) const = 0;
  // a start of the evaluation distribution (SPEC / the issue): the point world's fixed start,
  // the single dynamic Dubins' x in U(-0.3, 0.3)
  virtual void evaluation_start(Stream& rng, float* x) const = 0;
  // a collision-free state of the training distribution (position uniform on the map)
  virtual void training_state(Stream& rng, float* x) const = 0;

  bool danger(const float* x) const;
  bool at_goal(const float* x, const float* g) const;
  // a uniform collision-free point of the map
  void free_point(Stream& rng, float* p) const;
};

}  // namespace camx
