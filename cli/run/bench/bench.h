// `camx bench` as a library call: performance figures measured in one run, as ratios against
// baselines measured beside them (the scoring kernel against plain Eigen and PyTorch, the
// encoder against the GEMM peak, end-to-end steps, the env alone, rendering, UR5 checks).
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cli/run/hooks.h"

namespace camx::run {

struct BenchRequest {
  std::optional<std::string> model;  // default: camx's Car model, else the reference one
  std::string reference_dir;         // the reference data (its Car model and UR5 meshes)
  bool quick = false;                // fewer steps and sizes, for a smoke test
  int threads = 0;                   // 0: all cores
  std::vector<std::string> only;     // the sections to run (empty: all)
};

// the sections' names, comma-separated
std::string bench_section_names();

// every figure into `figures` (the JSON of `camx bench --json`), the readable lines to `text`
RunStatus run_bench(const BenchRequest& request,
                    const std::function<void(const std::string&)>& text, nlohmann::json& figures);

}  // namespace camx::run
