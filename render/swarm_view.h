// Top-down swarm frames (SPEC section 8): obstacles as dark-blue discs with black rims, goals as
// pale discs underneath, agents in hue i/N with black heading arrows and trails of their last
// steps, agents in collision ringed in red, and a title line (env, method, step, agents, safety
// so far).
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "envs/robot.h"
#include "render/renderer.h"
#include "render/trace_file.h"

namespace camx::render {

struct FrameOptions {
  int width = 1280, height = 720;
  int fps = 10;
  int trail = 10;         // states of trail behind each agent (0: none)
  bool top_down = false;  // 3-D worlds (drone) drawn top-down instead of in 3-D
  // the arms' description for UR5 traces (null: the built-in one); its visual geometry is drawn
  std::shared_ptr<const Robot> robot;
};

// frame sizes are even and in [16, 8192], the rate in [1, 240] frames/s, the trail >= 0; else
// the message naming the flag
Status check_frame_options(const FrameOptions& options);

// the scene of state k of a trace; UR5 traces are drawn as the paper's figure: the arms (their
// visual meshes or primitives, Phong-lit), the cubes, end-effector traces in the arms' colours
// and their goals, from a fixed camera (target (0, 0, 0.7), distance 1.1, yaw 12, pitch -37.6
// degrees)
void swarm_frame(const TraceFile& trace, int state, const FrameOptions& options, Scene& out);

// every state of a trace as frames: a video (H.264 MP4) or PNG files frame_00000.png ... in a
// directory; progress(done, total) after each frame
Status write_swarm_video(const TraceFile& trace, const std::string& path,
                         const FrameOptions& options,
                         const std::function<void(int, int)>& progress = {});
// (only states [first, last] when given)
Status write_swarm_frames(const TraceFile& trace, const std::string& dir,
                          const FrameOptions& options,
                          const std::function<void(int, int)>& progress = {}, int first = 0,
                          int last = -1);

}  // namespace camx::render
