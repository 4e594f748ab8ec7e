// `camx landscape`: a CAM landscape figure of one agent at one step of a scenario's case.
#pragma once

#include <optional>
#include <string>

namespace camx::cli {

struct LandscapeArgs {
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
  bool quiet = false;
};

int run_landscape(const LandscapeArgs& args);

}  // namespace camx::cli
