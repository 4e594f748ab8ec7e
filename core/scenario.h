// Scenario files: YAML with the same keys as the command-line flags of `camx eval`.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/result.h"

namespace camx {

struct ScenarioFile {
  std::string path;
  std::optional<std::string> env, setting, model, out, method;
  std::optional<int> agents, obstacles, size, cases, candidates, max_steps, threads;
  std::optional<double> density;
  std::optional<uint64_t> seed;
};

// the keys a scenario file may hold
const std::vector<std::string>& scenario_keys();

// Reads a scenario; unknown keys (with the nearest valid key), wrong types and YAML syntax
// errors are reported with file, line and column. A relative model path is resolved against
// the scenario file's directory, a relative out path against the working directory.
Result<ScenarioFile> read_scenario(const std::string& path);

// the valid key closest to `key` by edit distance, or "" when none is close
std::string nearest_key(const std::string& key, const std::vector<std::string>& valid);

}  // namespace camx
