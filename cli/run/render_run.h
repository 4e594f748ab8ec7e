// `camx render` as a library call: frames or a video of one episode, from a trace file or a
// scenario's case.
#pragma once

#include <optional>
#include <string>

#include "cli/run/hooks.h"
#include "render/swarm_view.h"

namespace camx::run {

struct RenderRequest {
  std::string input;                         // episode.json (camx-trace-1) or scenario.yaml
  std::optional<std::string> video, frames;  // an MP4 file, or a directory of PNG frames
  int case_index = 0;                        // the scenario's case to run
  std::optional<int> state;                  // with frames: only this state
  render::FrameOptions options;
  std::optional<std::string> urdf, package_path;  // a robot description to draw
};

RunStatus run_render(const RenderRequest& request, const RunHooks& hooks, std::string& report);

}  // namespace camx::run
