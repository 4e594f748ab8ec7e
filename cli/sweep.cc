// `camx sweep FILE --out DIR [--shard i/n]`, `camx check FILE`, `camx merge DIR... --out DIR`
// (cli/run/sweep_run.h).
#include <cstdio>

#include "cli/commands.h"
#include "cli/flags.h"
#include "cli/run/sweep_run.h"

namespace camx::cli {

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
      "rerun-changed",
      "run again the episodes of models whose files changed since they ran (their rows moved "
      "aside)")("quiet", "no progress line")("h,help", "show this help");
  auto add = opts.add_options();
  add_memory_flag(add);
  opts.parse_positional({"file"});
  cxxopts::ParseResult r;
  if (const int code = parse_or_exit(opts, "sweep", argc, argv, r)) return code < 0 ? 0 : code;
  if (!r.count("file"))
    return fail("sweep", "usage: camx sweep FILE.yaml [--out DIR] [--shard i/n]");
  run::SweepRequest request;
  request.file = r["file"].as<std::string>();
  if (r.count("out")) request.out = r["out"].as<std::string>();
  if (r.count("shard")) {
    const std::string s = r["shard"].as<std::string>();
    int i = 0, n = 0;
    char tail = 0;
    if (std::sscanf(s.c_str(), "%d/%d%c", &i, &n, &tail) != 2 || n < 1 || i < 1 || i > n)
      return fail("sweep", "--shard: expected i/n with 1 <= i <= n, got '" + s + "'");
    request.shard = i;
    request.shards = n;
  }
  try {
    take(r, "threads", request.threads);
  } catch (const FlagError& e) {
    return fail("sweep", e.message);
  }
  if (request.threads && *request.threads < 0)
    return fail("sweep", "--threads must be >= 0, got " + std::to_string(*request.threads));
  request.force = r.count("force") > 0;
  request.rerun_changed = r.count("rerun-changed") > 0;
  Terminal term("sweep", r.count("quiet") > 0, true);
  std::string report;
  const run::RunStatus st = run::run_sweep(request, term.hooks(), report);
  return term.finish(st, report);
}

int check_main(int argc, char** argv) {
  cxxopts::Options opts("camx check", "Validate a sweep file without running it.");
  opts.positional_help("FILE.yaml");
  auto add = opts.add_options();
  add_memory_flag(add);
  opts.add_options()("file", "sweep file (YAML)", cxxopts::value<std::string>())("h,help",
                                                                                 "show this help");
  opts.parse_positional({"file"});
  cxxopts::ParseResult r;
  if (const int code = parse_or_exit(opts, "check", argc, argv, r)) return code < 0 ? 0 : code;
  if (!r.count("file")) return fail("check", "usage: camx check FILE.yaml");
  Terminal term("check", true);
  std::string report;
  const run::RunStatus st = run::check_sweep(r["file"].as<std::string>(), report);
  return term.finish(st, report);
}

int merge_main(int argc, char** argv) {
  cxxopts::Options opts("camx merge", "Combine the shard directories of one sweep.");
  opts.positional_help("DIR...");
  opts.add_options()("dirs", "shard directories", cxxopts::value<std::vector<std::string>>())(
      "out", "output directory", cxxopts::value<std::string>())(
      "complete", "fail, writing nothing, when any episode is missing")("h,help", "show this help");
  opts.parse_positional({"dirs"});
  cxxopts::ParseResult r;
  if (const int code = parse_or_exit(opts, "merge", argc, argv, r)) return code < 0 ? 0 : code;
  if (!r.count("dirs") || !r.count("out"))
    return fail("merge", "usage: camx merge DIR... --out DIR");
  Terminal term("merge", true);
  std::string report;
  const run::RunStatus st =
      run::merge_sweeps(r["dirs"].as<std::vector<std::string>>(), r["out"].as<std::string>(),
                        r.count("complete") > 0, report);
  return term.finish(st, report);
}

}  // namespace camx::cli
