// `camx render EPISODE.json|SCENARIO.yaml (--video FILE | --frames DIR)`: draw one episode
// (cli/run/render_run.h).
#include "cli/commands.h"
#include "cli/flags.h"
#include "cli/run/render_run.h"

namespace camx::cli {

int render_main(int argc, char** argv) {
  cxxopts::Options opts("camx render",
                        "Draw one episode (top-down swarm frames) as a video or PNG frames.");
  opts.positional_help("EPISODE.json|SCENARIO.yaml");
  auto add = opts.add_options();
  add_memory_flag(add);
  add("input", "an episode trace (camx-trace-1 JSON, from sweeps) or a scenario file",
      cxxopts::value<std::string>());
  add("video", "write an H.264 MP4 video", cxxopts::value<std::string>());
  add("frames", "write frame_00000.png ... into this directory", cxxopts::value<std::string>());
  add("case", "with a scenario: the case to run and draw (default 0)",
      cxxopts::value<std::string>());
  add("trail", "states of trail behind each agent (default 10)", cxxopts::value<std::string>());
  add("state", "with --frames: only this state (frame_<state>.png)", cxxopts::value<std::string>());
  add("urdf",
      "envs with robots (ur5): draw this description (URDF with meshes) instead of the "
      "built-in one",
      cxxopts::value<std::string>());
  add("package-path", "directories for package:// mesh URIs of --urdf, ':'-separated",
      cxxopts::value<std::string>());
  add_frame_flags(add);
  add("quiet", "no progress");
  add("h,help", "show this help");
  opts.parse_positional({"input"});
  cxxopts::ParseResult r;
  if (const int code = parse_or_exit(opts, "render", argc, argv, r)) return code < 0 ? 0 : code;
  if (!r.count("input"))
    return fail("render",
                "usage: camx render EPISODE.json|SCENARIO.yaml --video FILE | --frames DIR");
  run::RenderRequest request;
  request.input = r["input"].as<std::string>();
  try {
    take(r, "video", request.video);
    take(r, "frames", request.frames);
    take(r, "state", request.state);
    take(r, "urdf", request.urdf);
    take(r, "package-path", request.package_path);
    request.case_index = take_or(r, "case", 0);
    request.options.trail = take_or(r, "trail", request.options.trail);
    take_frame_flags(r, request.options);
  } catch (const FlagError& e) {
    return fail("render", e.message);
  }
  if (request.case_index < 0)
    return fail("render", "--case must be >= 0, got " + std::to_string(request.case_index));
  Terminal term("render", r.count("quiet") > 0);
  std::string report;
  const run::RunStatus st = run::run_render(request, term.hooks(), report);
  return term.finish(st, report);
}

}  // namespace camx::cli
