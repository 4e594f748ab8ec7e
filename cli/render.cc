#include "cli/render.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "cli/common.h"
#include "cli/eval.h"

namespace camx::cli {

namespace {

int bad(const std::string& msg) {
  std::cerr << "camx render: " << msg << "\n";
  return 2;
}

}  // namespace

int run_render(const RenderArgs& a) {
  if (a.video.has_value() == a.frames.has_value())
    return bad("give exactly one of --video FILE and --frames DIR");
  render::FrameOptions o = a.options;
  if (o.width < 16 || o.height < 16 || o.width > 8192 || o.height > 8192 || o.width % 2 ||
      o.height % 2)
    return bad("--width and --height must be even and in [16, 8192], got " +
               std::to_string(o.width) + "x" + std::to_string(o.height));
  if (o.fps < 1 || o.fps > 240)
    return bad("--fps must be in [1, 240], got " + std::to_string(o.fps));
  if (o.trail < 0) return bad("--trail must be >= 0, got " + std::to_string(o.trail));
  if (!std::filesystem::exists(a.input)) return bad(a.input + " does not exist");

  if (a.package_path && !a.urdf) return bad("--package-path needs --urdf");
  const std::string ext = std::filesystem::path(a.input).extension().string();
  render::TraceFile trace;
  if (ext == ".json") {
    auto t = render::read_trace(a.input);
    if (!t) return bad(t.error().message);
    trace = std::move(*t);
    if (a.urdf) {  // (a scenario's plan loads its own)
      auto robot = load_arm(*a.urdf, a.package_path.value_or(""), "camx render");
      if (!robot) return bad(robot.error().message);
      o.robot = *robot;
    }
  } else if (ext == ".yaml" || ext == ".yml") {
    EvalArgs ea;
    ea.scenario = a.input;
    ea.flags.cases = std::max(1, a.case_index + 1);
    ea.flags.urdf = a.urdf;
    ea.flags.package_path = a.package_path;
    auto plan = plan_eval(ea);
    if (!plan) return bad(plan.error().message);
    o.robot = plan_robot(*plan);
    if (!a.quiet)
      std::cerr << "camx render: running case " << a.case_index << " of " << a.input << "\n";
    auto t = record_case(*plan, a.case_index);
    if (!t) return bad(t.error().message);
    trace = std::move(*t);
  } else {
    return bad(a.input + ": expected an episode trace (.json) or a scenario file (.yaml)");
  }

  const auto t0 = std::chrono::steady_clock::now();
  const auto progress = frame_progress("camx render", a.quiet);
  const int n_states = trace.trace.states();
  if (a.state && (*a.state < 0 || *a.state >= n_states))
    return bad("--state must be in [0, " + std::to_string(n_states - 1) +
               "] (the episode's states), got " + std::to_string(*a.state));
  if (a.state && a.video) return bad("--state applies to --frames only");
  Status st = a.video ? render::write_swarm_video(trace, *a.video, o, progress)
                      : render::write_swarm_frames(trace, *a.frames, o, progress,
                                                   a.state.value_or(0), a.state.value_or(-1));
  if (!st) {
    std::cerr << "camx render: " << st.error().message << "\n";
    return 1;
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const int n = a.state ? 1 : n_states;
  std::printf("wrote %s (%d frames, %dx%d, %.1f frames/s)\n",
              (a.video ? *a.video : *a.frames).c_str(), n, o.width, o.height,
              secs > 0 ? n / secs : 0.0);
  return 0;
}

}  // namespace camx::cli
