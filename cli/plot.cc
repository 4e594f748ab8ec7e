// `camx plot DIR [--out FIGURE.png]`: a sweep's safety rate and reward versus agents, or a
// training run's curves (cli/run/plot_run.h).
#include "cli/commands.h"
#include "cli/flags.h"
#include "cli/run/plot_run.h"

namespace camx::cli {

int plot_main(int argc, char** argv) {
  cxxopts::Options opts(
      "camx plot",
      "Plot a sweep: safety rate and reward versus agents (or obstacles); or a training "
      "run: loss, unsafe and success rate versus episodes.");
  opts.positional_help("DIR");
  opts.add_options()("dir", "a sweep's or a training run's output directory",
                     cxxopts::value<std::string>())(
      "out", "PNG file (default DIR/figure.png, DIR/training.png)", cxxopts::value<std::string>())(
      "x-axis", "x axis: agents, obstacles, size or density (default: the one that varies)",
      cxxopts::value<std::string>())("width", "image width (default 1600)",
                                     cxxopts::value<std::string>())(
      "height", "image height (default 640)", cxxopts::value<std::string>())("h,help",
                                                                             "show this help");
  opts.parse_positional({"dir"});
  cxxopts::ParseResult r;
  if (const int code = parse_or_exit(opts, "plot", argc, argv, r)) return code < 0 ? 0 : code;
  if (!r.count("dir")) return fail("plot", "usage: camx plot DIR [--out FIGURE.png]");
  run::PlotRequest request;
  request.dir = r["dir"].as<std::string>();
  try {
    take(r, "out", request.out);
    take(r, "x-axis", request.x);
    request.width = take_or(r, "width", request.width);
    request.height = take_or(r, "height", request.height);
  } catch (const FlagError& e) {
    return fail("plot", e.message);
  }
  Terminal term("plot", true);
  std::string report;
  const run::RunStatus st = run::run_plot(request, report);
  return term.finish(st, report);
}

}  // namespace camx::cli
