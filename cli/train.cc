// `camx train CONFIG.yaml --out DIR [--resume]`: train a CAM with Algorithm 1
// (cli/run/train_run.h).
#include "cli/commands.h"
#include "cli/flags.h"
#include "cli/run/train_run.h"

namespace camx::cli {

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
  auto add = opts.add_options();
  add_memory_flag(add);
  opts.parse_positional({"config"});
  cxxopts::ParseResult r;
  if (const int code = parse_or_exit(opts, "train", argc, argv, r)) return code < 0 ? 0 : code;
  if (!r.count("config") || !r.count("out"))
    return fail("train", "usage: camx train CONFIG.yaml --out DIR");
  run::TrainRequest request;
  request.config = r["config"].as<std::string>();
  request.out = r["out"].as<std::string>();
  try {
    take(r, "episodes", request.episodes);
    take(r, "threads", request.threads);
  } catch (const FlagError& e) {
    return fail("train", e.message);
  }
  request.resume = r.count("resume") > 0;
  request.force = r.count("force") > 0;
  Terminal term("train", r.count("quiet") > 0);
  auto plan = run::plan_train(request);
  if (!plan) return fail("train", plan.error().message);
  for (const std::string& w : plan->warnings) term.hooks().warn("warning: " + w);
  std::string report;
  const run::RunStatus st = run::run_train(*plan, term.hooks(), report);
  return term.finish(st, report);
}

}  // namespace camx::cli
