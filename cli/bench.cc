// `camx bench [--json] [--quick] [--only SECTIONS]`: performance figures measured in one run, as ratios
// (cli/run/bench/bench.h).
#include "cli/run/bench/bench.h"

#include <iostream>

#include "cli/commands.h"
#include "cli/flags.h"

namespace camx::cli {

int bench_main(int argc, char** argv) {
  cxxopts::Options opts("camx bench", "Performance figures, measured in one run, as ratios.");
  opts.add_options()("model", "Car CAM file (default: camx's, else the reference one)",
                     cxxopts::value<std::string>())(
      "reference", "the reference data directory (default: ../shared/reference beside the source)",
      cxxopts::value<std::string>())("json", "print one JSON object")(
      "quick", "fewer steps and sizes (a smoke test, not a measurement)")(
      "only", "the sections to run, comma-separated (" + run::bench_section_names() + ")",
      cxxopts::value<std::vector<std::string>>())(
      "threads", "worker threads (0: all cores)", cxxopts::value<std::string>())("h,help",
                                                                                 "show this help");
  cxxopts::ParseResult r;
  if (const int code = parse_or_exit(opts, "bench", argc, argv, r)) return code < 0 ? 0 : code;
  run::BenchRequest request;
  request.reference_dir = CAMX_SOURCE_DIR "/../shared/reference";
  try {
    take(r, "model", request.model);
    if (r.count("only")) request.only = r["only"].as<std::vector<std::string>>();
    request.reference_dir = take_or(r, "reference", request.reference_dir);
    request.threads = take_or(r, "threads", 0);
  } catch (const FlagError& e) {
    return fail("bench", e.message);
  }
  request.quick = r.count("quick") > 0;
  const bool json = r.count("json") > 0;
  nlohmann::json figures;
  const run::RunStatus st = run::run_bench(
      request,
      [&](const std::string& s) {
        if (!json) std::cout << s << std::flush;
      },
      figures);
  if (!st.ok()) return fail("bench", st.message, st.code);
  if (json) std::cout << figures.dump(1) << "\n";
  return 0;
}

}  // namespace camx::cli
