// camx: the command-line entry point. This is the only file that includes cxxopts.
#include <malloc.h>

#include <cxxopts.hpp>
#include <iostream>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "cli/bench.h"
#include "cli/eval.h"
#include "cli/landscape.h"
#include "cli/plot.h"
#include "cli/render.h"
#include "cli/sweep.h"
#include "cli/train.h"

namespace {

const char* kUsage =
    "usage: camx <command> [options]\n"
    "\n"
    "commands:\n"
    "  eval [SCENARIO.yaml] [flags]   evaluate a CAM or a baseline, write episodes.csv and "
    "summary.csv\n"
    "                                 (--video FILE: and an MP4 of one case)\n"
    "  train CONFIG.yaml --out DIR [--resume]\n"
    "                                 train a CAM (Algorithm 1): model.safetensors (best\n"
    "                                 validation), checkpoints, train_log.csv\n"
    "  sweep FILE.yaml [--out DIR] [--shard i/n] [--force]\n"
    "                                 run a scenario sweep (resumable, shardable)\n"
    "  check FILE.yaml                validate a sweep file without running it\n"
    "  merge DIR... --out DIR         combine shard directories of one sweep\n"
    "  plot DIR [--out FIGURE.png]    a sweep's safety rate and reward versus agents\n"
    "  landscape SCENARIO.yaml --out FILE.png [--case K --step T --agent I]\n"
    "                                 phi of one agent over a 2-D slice, as a 3-D surface\n"
    "  render EPISODE.json|SCENARIO.yaml --video FILE | --frames DIR\n"
    "                                 draw one episode as an MP4 video or PNG frames\n"
    "  bench [--json] [--quick]       performance figures measured in one run\n"
    "  version                        print the version\n"
    "\n"
    "run 'camx <command> --help' for the flags of a command\n";

struct FlagError {
  std::string message;
};

// the flag of a scenario key: max_steps => max-steps
std::string flag_name(const char* key) {
  std::string f = key;
  for (char& c : f) c = c == '_' ? '-' : c;
  return f;
}

// values are parsed here, not by cxxopts, so that a bad value names its flag
template <class T>
void take(const cxxopts::ParseResult& r, const std::string& name, std::optional<T>& out) {
  if (!r.count(name)) return;
  const std::string text = r[name].as<std::string>();
  if constexpr (std::is_same_v<T, std::string>) {
    out = text;
  } else {
    try {
      size_t used = 0;
      if constexpr (std::is_floating_point_v<T>) {
        out = std::stod(text, &used);
      } else if constexpr (std::is_signed_v<T>) {
        const long long v = std::stoll(text, &used);
        if (v < std::numeric_limits<T>::min() || v > std::numeric_limits<T>::max()) {
          throw std::out_of_range(text);
        }
        out = static_cast<T>(v);
      } else {
        if (!text.empty() && text[0] == '-') throw std::invalid_argument(text);
        out = static_cast<T>(std::stoull(text, &used));
      }
      if (used != text.size()) throw std::invalid_argument(text);
    } catch (const std::logic_error&) {
      throw FlagError{"--" + name + ": expected " + camx::expected_kind<T>() + ", got '" + text +
                      "'"};
    }
  }
}

// parses argv for one subcommand => 0 to go on, else the exit code (help shown, or bad input)
int parse_or_exit(cxxopts::Options& opts, const char* name, int argc, char** argv,
                  cxxopts::ParseResult& r) {
  try {
    r = opts.parse(argc, argv);
  } catch (const cxxopts::exceptions::exception& e) {
    std::cerr << "camx " << name << ": " << e.what() << "\n(run 'camx " << name
              << " --help' for the flags)\n";
    return 2;
  }
  if (r.count("help")) {
    std::cout << opts.help() << "\n";
    return -1;
  }
  if (!r.unmatched().empty()) {
    std::cerr << "camx " << name << ": unexpected argument '" << r.unmatched().front() << "'\n";
    return 2;
  }
  return 0;
}

// --width, --height, --fps of rendered frames
void add_frame_flags(cxxopts::OptionAdder& add) {
  add("width", "frame width in pixels, even (default 1280)", cxxopts::value<std::string>());
  add("height", "frame height in pixels, even (default 720)", cxxopts::value<std::string>());
  add("fps", "video frames per second (default 10)", cxxopts::value<std::string>());
  add("top-down", "draw 3-D worlds (drone) top-down");
}

void take_frame_flags(const cxxopts::ParseResult& r, camx::render::FrameOptions& o) {
  std::optional<int> w, h, fps;
  take(r, "width", w);
  take(r, "height", h);
  take(r, "fps", fps);
  o.width = w.value_or(o.width);
  o.height = h.value_or(o.height);
  o.fps = fps.value_or(o.fps);
  o.top_down = r.count("top-down") > 0;
}

int eval_main(int argc, char** argv) {
  cxxopts::Options opts("camx eval", "Evaluate a CAM on generated scenes.");
  opts.positional_help("[SCENARIO.yaml]");
  auto add = opts.add_options();
  add("scenario", "scenario YAML file (flags override its keys)", cxxopts::value<std::string>());
  camx::EvalOptions none;
  camx::EvalOptions::visit([&](const char* key, const char* help,
                               auto&) { add(flag_name(key), help, cxxopts::value<std::string>()); },
                           none);
  add_frame_flags(add);
  add("quiet", "no progress line");
  add("h,help", "show this help");
  opts.parse_positional({"scenario"});
  cxxopts::ParseResult r;
  if (const int code = parse_or_exit(opts, "eval", argc, argv, r)) return code < 0 ? 0 : code;
  camx::cli::EvalArgs a;
  try {
    take(r, "scenario", a.scenario);
    camx::EvalOptions::visit(
        [&](const char* key, const char*, auto& field) { take(r, flag_name(key), field); },
        a.flags);
    take_frame_flags(r, a.frames);
  } catch (const FlagError& e) {
    std::cerr << "camx eval: " << e.message << "\n";
    return 2;
  }
  a.quiet = r.count("quiet") > 0;
  return camx::cli::run_eval(a);
}

int train_main(int argc, char** argv) {
  cxxopts::Options opts("camx train", "Train a CAM with Algorithm 1.");
  opts.positional_help("CONFIG.yaml");
  opts.add_options()("config", "training config (YAML)", cxxopts::value<std::string>())(
      "out", "output directory", cxxopts::value<std::string>())(
      "episodes", "override the config's episodes", cxxopts::value<std::string>())(
      "threads", "worker threads (0: all cores)", cxxopts::value<std::string>())(
      "resume", "continue the run in --out from its last checkpoint")(
      "force", "start over in an --out that already holds a run")("quiet", "no progress line")(
      "h,help", "show this help");
  opts.parse_positional({"config"});
  cxxopts::ParseResult r;
  if (const int code = parse_or_exit(opts, "train", argc, argv, r)) return code < 0 ? 0 : code;
  if (!r.count("config") || !r.count("out")) {
    std::cerr << "camx train: usage: camx train CONFIG.yaml --out DIR\n";
    return 2;
  }
  camx::cli::TrainArgs a;
  a.config = r["config"].as<std::string>();
  a.out = r["out"].as<std::string>();
  try {
    take(r, "episodes", a.episodes);
    take(r, "threads", a.threads);
  } catch (const FlagError& e) {
    std::cerr << "camx train: " << e.message << "\n";
    return 2;
  }
  a.quiet = r.count("quiet") > 0;
  a.resume = r.count("resume") > 0;
  a.force = r.count("force") > 0;
  return camx::cli::run_train(a);
}

int sweep_main(int argc, char** argv) {
  cxxopts::Options opts("camx sweep", "Run a scenario sweep: resumable, shardable.");
  opts.positional_help("FILE.yaml");
  opts.add_options()("file", "sweep file (YAML)", cxxopts::value<std::string>())(
      "out", "output directory (default: the file's 'out')", cxxopts::value<std::string>())(
      "shard", "run the i-th of n deterministic parts of the episodes",
      cxxopts::value<std::string>())("threads",
                                     "worker threads (0: all cores; overrides the file's)",
                                     cxxopts::value<std::string>())(
      "force", "move results of another version of the file aside and start over")(
      "quiet", "no progress line")("h,help", "show this help");
  opts.parse_positional({"file"});
  cxxopts::ParseResult r;
  if (const int code = parse_or_exit(opts, "sweep", argc, argv, r)) return code < 0 ? 0 : code;
  if (!r.count("file")) {
    std::cerr << "camx sweep: usage: camx sweep FILE.yaml [--out DIR] [--shard i/n]\n";
    return 2;
  }
  camx::cli::SweepArgs a;
  a.file = r["file"].as<std::string>();
  if (r.count("out")) a.out = r["out"].as<std::string>();
  if (r.count("shard")) {
    const std::string s = r["shard"].as<std::string>();
    int i = 0, n = 0;
    char tail = 0;
    if (std::sscanf(s.c_str(), "%d/%d%c", &i, &n, &tail) != 2 || n < 1 || i < 1 || i > n) {
      std::cerr << "camx sweep: --shard: expected i/n with 1 <= i <= n, got '" << s << "'\n";
      return 2;
    }
    a.shard = i;
    a.shards = n;
  }
  try {
    take(r, "threads", a.threads);
  } catch (const FlagError& e) {
    std::cerr << "camx sweep: " << e.message << "\n";
    return 2;
  }
  if (a.threads && *a.threads < 0) {
    std::cerr << "camx sweep: --threads must be >= 0, got " << *a.threads << "\n";
    return 2;
  }
  a.force = r.count("force") > 0;
  a.quiet = r.count("quiet") > 0;
  return camx::cli::run_sweep(a);
}

int check_main(int argc, char** argv) {
  cxxopts::Options opts("camx check", "Validate a sweep file without running it.");
  opts.positional_help("FILE.yaml");
  opts.add_options()("file", "sweep file (YAML)", cxxopts::value<std::string>())("h,help",
                                                                                 "show this help");
  opts.parse_positional({"file"});
  cxxopts::ParseResult r;
  if (const int code = parse_or_exit(opts, "check", argc, argv, r)) return code < 0 ? 0 : code;
  if (!r.count("file")) {
    std::cerr << "camx check: usage: camx check FILE.yaml\n";
    return 2;
  }
  return camx::cli::run_check(r["file"].as<std::string>());
}

int merge_main(int argc, char** argv) {
  cxxopts::Options opts("camx merge", "Combine the shard directories of one sweep.");
  opts.positional_help("DIR...");
  opts.add_options()("dirs", "shard directories", cxxopts::value<std::vector<std::string>>())(
      "out", "output directory", cxxopts::value<std::string>())("h,help", "show this help");
  opts.parse_positional({"dirs"});
  cxxopts::ParseResult r;
  if (const int code = parse_or_exit(opts, "merge", argc, argv, r)) return code < 0 ? 0 : code;
  if (!r.count("dirs") || !r.count("out")) {
    std::cerr << "camx merge: usage: camx merge DIR... --out DIR\n";
    return 2;
  }
  return camx::cli::run_merge(r["dirs"].as<std::vector<std::string>>(), r["out"].as<std::string>());
}

int render_main(int argc, char** argv) {
  cxxopts::Options opts("camx render",
                        "Draw one episode (top-down swarm frames) as a video or PNG frames.");
  opts.positional_help("EPISODE.json|SCENARIO.yaml");
  auto add = opts.add_options();
  add("input", "an episode trace (camx-trace-1 JSON, from sweeps) or a scenario file",
      cxxopts::value<std::string>());
  add("video", "write an H.264 MP4 video", cxxopts::value<std::string>());
  add("frames", "write frame_00000.png ... into this directory", cxxopts::value<std::string>());
  add("case", "with a scenario: the case to run and draw (default 0)",
      cxxopts::value<std::string>());
  add("trail", "states of trail behind each agent (default 10)", cxxopts::value<std::string>());
  add("state", "with --frames: only this state (frame_<state>.png)", cxxopts::value<std::string>());
  add("urdf", "ur5: draw this robot description (URDF with meshes) instead of the built-in one",
      cxxopts::value<std::string>());
  add("package-path", "ur5: directories for package:// mesh URIs, ':'-separated",
      cxxopts::value<std::string>());
  add_frame_flags(add);
  add("quiet", "no progress");
  add("h,help", "show this help");
  opts.parse_positional({"input"});
  cxxopts::ParseResult r;
  if (const int code = parse_or_exit(opts, "render", argc, argv, r)) return code < 0 ? 0 : code;
  if (!r.count("input")) {
    std::cerr << "camx render: usage: camx render EPISODE.json|SCENARIO.yaml --video FILE | "
                 "--frames DIR\n";
    return 2;
  }
  camx::cli::RenderArgs a;
  a.input = r["input"].as<std::string>();
  try {
    take(r, "video", a.video);
    take(r, "frames", a.frames);
    std::optional<int> k, trail;
    take(r, "case", k);
    take(r, "trail", trail);
    take(r, "state", a.state);
    take(r, "urdf", a.urdf);
    take(r, "package-path", a.package_path);
    a.case_index = k.value_or(0);
    a.options.trail = trail.value_or(a.options.trail);
    take_frame_flags(r, a.options);
  } catch (const FlagError& e) {
    std::cerr << "camx render: " << e.message << "\n";
    return 2;
  }
  if (a.case_index < 0) {
    std::cerr << "camx render: --case must be >= 0, got " << a.case_index << "\n";
    return 2;
  }
  a.quiet = r.count("quiet") > 0;
  return camx::cli::run_render(a);
}

int plot_main(int argc, char** argv) {
  cxxopts::Options opts("camx plot",
                        "Plot a sweep: safety rate and reward versus agents (or obstacles).");
  opts.positional_help("DIR");
  opts.add_options()("dir", "a sweep's output directory", cxxopts::value<std::string>())(
      "out", "PNG file (default DIR/figure.png)", cxxopts::value<std::string>())(
      "x-axis", "x axis: agents, obstacles, size or density (default: the one that varies)",
      cxxopts::value<std::string>())("width", "image width (default 1600)",
                                     cxxopts::value<std::string>())(
      "height", "image height (default 640)", cxxopts::value<std::string>())("h,help",
                                                                             "show this help");
  opts.parse_positional({"dir"});
  cxxopts::ParseResult r;
  if (const int code = parse_or_exit(opts, "plot", argc, argv, r)) return code < 0 ? 0 : code;
  if (!r.count("dir")) {
    std::cerr << "camx plot: usage: camx plot DIR [--out FIGURE.png]\n";
    return 2;
  }
  camx::cli::PlotArgs a;
  a.dir = r["dir"].as<std::string>();
  try {
    take(r, "out", a.out);
    take(r, "x-axis", a.x);
    std::optional<int> w, h;
    take(r, "width", w);
    take(r, "height", h);
    a.width = w.value_or(a.width);
    a.height = h.value_or(a.height);
  } catch (const FlagError& e) {
    std::cerr << "camx plot: " << e.message << "\n";
    return 2;
  }
  return camx::cli::run_plot(a);
}

// "lo,hi" => the pair
std::optional<std::pair<float, float>> take_range(const cxxopts::ParseResult& r,
                                                  const std::string& name) {
  if (!r.count(name)) return std::nullopt;
  const std::string t = r[name].as<std::string>();
  float lo = 0, hi = 0;
  char tail = 0;
  if (std::sscanf(t.c_str(), "%f,%f%c", &lo, &hi, &tail) != 2 || !(hi > lo))
    throw FlagError{"--" + name + ": expected lo,hi with lo < hi, got '" + t + "'"};
  return std::pair{lo, hi};
}

int landscape_main(int argc, char** argv) {
  cxxopts::Options opts("camx landscape",
                        "Draw phi of one agent over a 2-D slice of actions or its state.");
  opts.positional_help("SCENARIO.yaml");
  opts.add_options()("scenario", "an eval scenario file (env, setting, agents, model, seed)",
                     cxxopts::value<std::string>())(
      "out", "PNG file", cxxopts::value<std::string>())("case", "the scenario's case (default 0)",
                                                        cxxopts::value<std::string>())(
      "step", "the step of the episode (default 0)", cxxopts::value<std::string>())(
      "agent", "the agent (default 0)", cxxopts::value<std::string>())(
      "x-axis",
      "x axis: an action (a0, or its name) or a state variable (default the first action)",
      cxxopts::value<std::string>())("y-axis",
                                     "y axis (default the second action, else the heading)",
                                     cxxopts::value<std::string>())(
      "x-range", "lo,hi of the x axis", cxxopts::value<std::string>())(
      "y-range", "lo,hi of the y axis", cxxopts::value<std::string>())(
      "grid", "points per axis (default 101)", cxxopts::value<std::string>())(
      "level", "the contour drawn (default 0)", cxxopts::value<std::string>())(
      "no-decomp", "score the whole graph as one subgraph")("csv", "also write the grid as CSV",
                                                            cxxopts::value<std::string>())(
      "width", "image width (default 1200)", cxxopts::value<std::string>())(
      "height", "image height (default 900)", cxxopts::value<std::string>())(
      "quiet", "no messages")("h,help", "show this help");
  opts.parse_positional({"scenario"});
  cxxopts::ParseResult r;
  if (const int code = parse_or_exit(opts, "landscape", argc, argv, r)) return code < 0 ? 0 : code;
  if (!r.count("scenario") || !r.count("out")) {
    std::cerr << "camx landscape: usage: camx landscape SCENARIO.yaml --out FILE.png\n";
    return 2;
  }
  camx::cli::LandscapeArgs a;
  a.scenario = r["scenario"].as<std::string>();
  a.out = r["out"].as<std::string>();
  try {
    std::optional<int> k, step, agent, grid, w, h;
    std::optional<double> level;
    take(r, "case", k);
    take(r, "step", step);
    take(r, "agent", agent);
    take(r, "grid", grid);
    take(r, "width", w);
    take(r, "height", h);
    take(r, "level", level);
    take(r, "x-axis", a.x);
    take(r, "y-axis", a.y);
    take(r, "csv", a.csv);
    a.x_range = take_range(r, "x-range");
    a.y_range = take_range(r, "y-range");
    a.case_index = k.value_or(0);
    a.step = step.value_or(0);
    a.step_given = step.has_value();
    a.level_given = level.has_value();
    a.agent = agent.value_or(0);
    a.grid = grid.value_or(101);
    a.width = w.value_or(a.width);
    a.height = h.value_or(a.height);
    a.level = static_cast<float>(level.value_or(0.0));
  } catch (const FlagError& e) {
    std::cerr << "camx landscape: " << e.message << "\n";
    return 2;
  }
  a.decompose = r.count("no-decomp") == 0;
  a.quiet = r.count("quiet") > 0;
  return camx::cli::run_landscape(a);
}

int bench_main(int argc, char** argv) {
  cxxopts::Options opts("camx bench", "Performance figures, measured in one run, as ratios.");
  opts.add_options()("model", "Car CAM file (default: camx's, else the reference one)",
                     cxxopts::value<std::string>())("json", "print one JSON object")(
      "quick", "fewer steps and sizes (a smoke test, not a measurement)")(
      "threads", "worker threads (0: all cores)", cxxopts::value<std::string>())("h,help",
                                                                                 "show this help");
  cxxopts::ParseResult r;
  if (const int code = parse_or_exit(opts, "bench", argc, argv, r)) return code < 0 ? 0 : code;
  camx::cli::BenchArgs a;
  std::optional<int> threads;
  try {
    take(r, "model", a.model);
    take(r, "threads", threads);
  } catch (const FlagError& e) {
    std::cerr << "camx bench: " << e.message << "\n";
    return 2;
  }
  a.threads = threads.value_or(0);
  a.json = r.count("json") > 0;
  a.quick = r.count("quick") > 0;
  return camx::cli::run_bench(a);
}

}  // namespace

int main(int argc, char** argv) {
  // glibc serves large blocks with mmap and returns them at once; the trainer's per-update
  // matrices then page-fault on every allocation. Keep freed memory in the process instead.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  if (argc < 2) {
    std::cerr << kUsage;
    return 2;
  }
  const std::string cmd = argv[1];
  if (cmd == "eval") return eval_main(argc - 1, argv + 1);
  if (cmd == "bench") return bench_main(argc - 1, argv + 1);
  if (cmd == "render") return render_main(argc - 1, argv + 1);
  if (cmd == "plot") return plot_main(argc - 1, argv + 1);
  if (cmd == "landscape") return landscape_main(argc - 1, argv + 1);
  if (cmd == "train") return train_main(argc - 1, argv + 1);
  if (cmd == "sweep") return sweep_main(argc - 1, argv + 1);
  if (cmd == "check") return check_main(argc - 1, argv + 1);
  if (cmd == "merge") return merge_main(argc - 1, argv + 1);
  if (cmd == "version" || cmd == "--version") {
    std::cout << "camx " << CAMX_VERSION << "\n";
    return 0;
  }
  if (cmd == "-h" || cmd == "--help" || cmd == "help") {
    std::cout << kUsage;
    return 0;
  }
  std::cerr << "camx: unknown command '" << cmd << "'\n" << kUsage;
  return 2;
}
