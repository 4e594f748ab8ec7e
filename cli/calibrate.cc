// `camx calibrate MODEL [--suite FILE] [--thresholds LIST] [--out DIR] [--per-task]`: a CAM's
// threshold (and with --per-task each task's) chosen by calibration (cli/run/calibrate_run.h).
#include <cmath>

#include "cli/commands.h"
#include "cli/flags.h"
#include "cli/run/calibrate_run.h"

namespace camx::cli {

int calibrate_main(int argc, char** argv) {
  cxxopts::Options opts("camx calibrate",
                        "Choose a CAM's admissibility threshold over a suite of settings.");
  opts.positional_help("MODEL.safetensors");
  opts.add_options()("model", "the CAM file", cxxopts::value<std::string>())(
      "suite", "a suite file (default: every setting of the model's env; docs: Calibration)",
      cxxopts::value<std::string>())(
      "thresholds", "the thresholds tried, comma-separated (default: the suite's)",
      cxxopts::value<std::vector<double>>())(
      "out", "output directory (default: runs/calibrate-<model's name>)",
      cxxopts::value<std::string>())("threads", "worker threads (0: all cores)",
                                     cxxopts::value<std::string>())(
      "per-task",
      "also a threshold for each task of the suite (navigation, the chasing game), by the same "
      "rule over its entries alone, for every setting of that task")("quiet", "no progress line")(
      "h,help", "show this help");
  opts.parse_positional({"model"});
  cxxopts::ParseResult r;
  if (const int code = parse_or_exit(opts, "calibrate", argc, argv, r)) return code < 0 ? 0 : code;
  if (!r.count("model"))
    return fail("calibrate", "usage: camx calibrate MODEL.safetensors [--suite FILE] [--out DIR]");
  run::CalibrateRequest request;
  request.model = r["model"].as<std::string>();
  try {
    take(r, "suite", request.suite);
    take(r, "out", request.out);
    take(r, "threads", request.threads);
    request.per_task = r.count("per-task") > 0;
    if (r.count("thresholds")) request.thresholds = r["thresholds"].as<std::vector<double>>();
  } catch (const FlagError& e) {
    return fail("calibrate", e.message);
  } catch (const cxxopts::exceptions::exception& e) {
    return fail("calibrate", std::string("--thresholds: ") + e.what());
  }
  if (request.threads && *request.threads < 0)
    return fail("calibrate", "--threads must be >= 0, got " + std::to_string(*request.threads));
  Terminal term("calibrate", r.count("quiet") > 0, true);
  std::string report;
  const run::RunStatus st = run::run_calibration(request, term.hooks(), report);
  return term.finish(st, report);
}

}  // namespace camx::cli
