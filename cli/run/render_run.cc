#include "cli/run/render_run.h"

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "cli/run/eval_plan.h"
#include "cli/run/eval_run.h"
#include "cli/run/output.h"
#include "core/io/input_file.h"
#include "core/io/memory.h"
#include "envs/registry.h"

namespace camx::run {

RunStatus run_render(const RenderRequest& a, const RunHooks& hooks, std::string& report) {
  if (a.video.has_value() == a.frames.has_value())
    return bad_input("give exactly one of --video FILE and --frames DIR");
  render::FrameOptions o = a.options;
  if (Status st = render::check_frame_options(o); !st) return bad_input(st.error().message);
  if (!path_exists(a.input)) return bad_input(a.input + " does not exist");
  if (const std::string e =
          output_is_input("--video", a.video.value_or(""),
                          {{"trace", a.input}, {"robot description", a.urdf.value_or("")}});
      !e.empty())
    return bad_input(e);

  if (a.package_path && !a.urdf) return bad_input("--package-path needs --urdf");
  const std::string ext = std::filesystem::path(a.input).extension().string();
  render::TraceFile trace;
  if (ext == ".json") {
    // the parsed JSON takes about four times the file, the episode's arrays a fraction of it
    std::error_code ec;
    const uint64_t bytes = std::filesystem::file_size(a.input, ec);
    if (Status st = check_memory(
            add_sat(mul_sat(ec ? 0 : bytes, 5), frame_bytes(o) + kProcessBytes),
            "the trace " + memory_text(ec ? 0 : bytes) + " parsed, frames " +
                memory_text(frame_bytes(o)) + ", the process " + memory_text(kProcessBytes),
            "render a shorter episode");
        !st)
      return bad_input(a.input + ": " + st.error().message);
    auto t = render::read_trace(a.input);
    if (!t) return bad_input(t.error().message);
    trace = std::move(*t);
    if (a.urdf) {  // (a scenario's plan loads its own)
      const Env* env = find_env(trace.info.env);
      if (!env)
        return bad_input(a.input + ": --urdf: the trace's env '" + trace.info.env + "' is unknown");
      std::vector<std::string> warnings;
      auto robot = load_env_robot(*env, *a.urdf, a.package_path.value_or(""), &warnings);
      if (!robot) return bad_input(robot.error().message);
      for (const std::string& w : warnings) hooks.warn("warning: " + w);
      o.robot = *robot;
    }
  } else if (ext == ".yaml" || ext == ".yml") {
    EvalRequest ea;
    ea.scenario = a.input;
    ea.flags.cases = std::max(1, a.case_index + 1);
    ea.flags.urdf = a.urdf;
    ea.flags.package_path = a.package_path;
    auto plan = plan_eval(ea);
    if (!plan) return bad_input(plan.error().message);
    for (const std::string& w : plan->warnings) hooks.warn("warning: " + w);
    auto swarm = swarm_of(*plan, "episode frames (camx landscape draws its maps)");
    if (!swarm) return bad_input(a.input + ": " + swarm.error().message);
    o.robot = env_robot(*(*swarm)->env);
    hooks.say("running case " + std::to_string(a.case_index) + " of " + a.input);
    auto t = record_case(*plan, a.case_index);
    if (!t) return bad_input(t.error().message);
    trace = std::move(*t);
  } else {
    return bad_input(a.input + ": expected an episode trace (.json) or a scenario file (.yaml)");
  }

  const auto t0 = std::chrono::steady_clock::now();
  const auto& progress = hooks.frames;
  const int n_states = trace.trace.states();
  if (a.state && (*a.state < 0 || *a.state >= n_states))
    return bad_input("--state must be in [0, " + std::to_string(n_states - 1) +
                     "] (the episode's states), got " + std::to_string(*a.state));
  if (a.state && a.video) return bad_input("--state applies to --frames only");
  Status st = a.video ? render::write_swarm_video(trace, *a.video, o, progress)
                      : render::write_swarm_frames(trace, *a.frames, o, progress,
                                                   a.state.value_or(0), a.state.value_or(-1));
  if (!st) return failed(st.error().message);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const int n = a.state ? 1 : n_states;
  char text[512];
  std::snprintf(text, sizeof text, "wrote %s (%d frames, %dx%d, %.1f frames/s)\n",
                (a.video ? *a.video : *a.frames).c_str(), n, o.width, o.height,
                secs > 0 ? n / secs : 0.0);
  report = text;
  return {};
}

}  // namespace camx::run
