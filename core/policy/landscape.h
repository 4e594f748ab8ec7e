// CAM landscapes: phi of one agent over a 2-D grid of actions (or of its own state variables),
// composed by min over the subgraphs the policy would use at that step.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/base/env.h"
#include "core/base/result.h"
#include "core/nn/cam_model.h"
#include "core/policy/decompose.h"

namespace camx {

// One axis of the grid: an action dimension (values in [lo, hi]) or a state variable of the
// agent (its value plus an offset in [lo, hi]).
struct LandscapeAxis {
  bool action = true;
  int index = 0;
  float lo = -1, hi = 1;
  std::string name;  // for labels: "a0", "theta", ...
};

struct LandscapeSpec {
  int agent = 0;
  int nx = 101, ny = 101;
  LandscapeAxis x, y;
  std::vector<float> action;  // (A) the fixed values of the other action dimensions
  bool decompose = true;      // random decomposition as the policy (else one subgraph)
  DecomposeLimits limits;
  uint64_t case_seed = 0;  // with step: the decomposition stream the policy draws
  int step = 0;
};

struct Landscape {
  int nx = 0, ny = 0;
  std::vector<float> xs, ys;  // (nx), (ny) axis values
  std::vector<float> phi;     // (ny x nx) row-major: phi[j * nx + i] at (xs[i], ys[j])
  int subgraphs = 0;          // of the agent's graph at the base state
  int edges = 0;
  float min = 0, max = 0;
};

// Errors name the bad axis or agent.
Result<Landscape> cam_landscape(const Env& env, const CamModel& model, const Episode& ep,
                                const LandscapeSpec& spec);

}  // namespace camx
