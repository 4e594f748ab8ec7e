// `camx landscape` as a library call: phi of one agent at one step of a scenario's case over a
// 2-D slice of its actions or state, drawn as a 3-D surface (single-agent worlds: their max-phi,
// min-phi and admissible-fraction maps).
#pragma once

#include <optional>
#include <string>
#include <utility>

#include "cli/run/hooks.h"

namespace camx::run {

struct LandscapeRequest {
  std::string scenario;            // an eval scenario file (env, setting, agents, model, seed)
  std::string out;                 // PNG
  std::optional<std::string> csv;  // the grid as CSV (x, y, phi)
  int case_index = 0, step = 0, agent = 0, grid = 101;
  std::optional<std::string> x, y;  // axis names: an action or a state variable
  std::optional<std::pair<float, float>> x_range, y_range;
  float level = 0.0f;
  bool step_given = false, level_given = false;  // the single-agent maps have other defaults
  bool decompose = true;
  int width = 1200, height = 900;
};

RunStatus run_landscape(const LandscapeRequest& request, const RunHooks& hooks,
                        std::string& report);

}  // namespace camx::run
