// `camx landscape SCENARIO.yaml --out FILE.png`: phi of one agent over a 2-D slice of its
// actions or state (cli/run/landscape_run.h).
#include <cstdio>

#include "cli/commands.h"
#include "cli/flags.h"
#include "cli/run/landscape_run.h"

namespace camx::cli {

namespace {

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

}  // namespace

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
  if (!r.count("scenario") || !r.count("out"))
    return fail("landscape", "usage: camx landscape SCENARIO.yaml --out FILE.png");
  run::LandscapeRequest a;
  a.scenario = r["scenario"].as<std::string>();
  a.out = r["out"].as<std::string>();
  try {
    std::optional<int> step;
    std::optional<double> level;
    take(r, "step", step);
    take(r, "level", level);
    take(r, "x-axis", a.x);
    take(r, "y-axis", a.y);
    take(r, "csv", a.csv);
    a.x_range = take_range(r, "x-range");
    a.y_range = take_range(r, "y-range");
    a.case_index = take_or(r, "case", 0);
    a.step = step.value_or(0);
    a.step_given = step.has_value();
    a.level_given = level.has_value();
    a.agent = take_or(r, "agent", 0);
    a.grid = take_or(r, "grid", 101);
    a.width = take_or(r, "width", a.width);
    a.height = take_or(r, "height", a.height);
    a.level = static_cast<float>(level.value_or(0.0));
  } catch (const FlagError& e) {
    return fail("landscape", e.message);
  }
  a.decompose = r.count("no-decomp") == 0;
  Terminal term("landscape", r.count("quiet") > 0);
  std::string report;
  const run::RunStatus st = run::run_landscape(a, term.hooks(), report);
  return term.finish(st, report);
}

}  // namespace camx::cli
