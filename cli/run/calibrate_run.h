// `camx calibrate MODEL` as a library call: a CAM evaluated over a suite of settings at each of
// a list of admissibility thresholds, on case seeds no shipped table or figure uses, and the
// threshold chosen by a fixed rule: the highest sum over the suite of the mean reward (the
// paper's reward, which charges every step in danger), ties to the higher least safety rate,
// then to the lower threshold. It writes the table (threshold x setting: safety, reward,
// success) as calibration.csv, its figure, and the model with the chosen threshold and the
// calibration's facts in its metadata; with per_task, also each task's threshold by the same rule
// over that task's entries, for the settings of that task. Each suite entry runs as a sweep of its own under OUT/
// (resumable like any sweep).
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cli/run/hooks.h"
#include "core/base/env.h"

namespace camx::run {

// every shipped table and figure uses case seeds below this; a calibration's start here
inline constexpr uint64_t kCalibrationSeeds = 1000000;

struct SuiteEntry {
  std::string label;  // its name in the table (default: setting and agents)
  std::string setting;
  int agents = 0;
  int obstacles = -1;             // the static setting's count (else the setting's)
  std::optional<double> density;  // else the setting's (the chasing game without obstacles: 0)
  int cases = 0;                  // 0: the suite's
};

struct Suite {
  std::vector<SuiteEntry> entries;
  std::vector<double> thresholds;
  uint64_t seed = kCalibrationSeeds;  // case k of an entry runs case seed seed + k
  int cases = 20;
  int max_steps = -1, candidates = -1;  // -1: each setting's
  std::string text;                     // what it is, for the model's metadata
};

// an env's default suite: its EnvSpec::calibration_points (the swarm envs: the static setting's
// 3 agents among 10 obstacles, dynamic 16 and 128, mixed 64 and 256, the chasing game of 64 with
// and without obstacles; the UR5's 2, 3 and 4 arms), thresholds 0, 0.01, 0.02, 0.03, 0.05, 0.07
// and 0.1, 20 cases each from case seed 1000000
Suite default_suite(const EnvSpec& spec);

// a suite file (YAML: seed, cases, thresholds, max_steps, candidates, settings: a list of
// {setting, agents, obstacles, density, cases, label}); every error names the file, line and key.
// Case seeds below kCalibrationSeeds are refused: they overlap the shipped tables'.
Result<Suite> read_suite(const std::string& path, const EnvSpec& spec);

struct CalibrationRow {
  double threshold = 0;
  std::string label;
  int episodes = 0;
  double safety = 0, reward = 0, success = 0;  // means over the entry's episodes
};

// the rule: the index into thresholds of the highest sum of reward over the entries, ties (within
// 1e-9 of it) to the higher least safety, then to the lower threshold
int choose_threshold(const std::vector<double>& thresholds,
                     const std::vector<CalibrationRow>& rows);

// `--per-task`: the rule applied to the entries of each task (navigation, the chasing game) alone
// => setting -> index into thresholds, for every setting of the env whose task the suite has
std::map<std::string, int> choose_task_thresholds(const Suite& suite,
                                                  const std::vector<CalibrationRow>& rows,
                                                  const EnvSpec& spec);

struct CalibrateRequest {
  std::string model;                 // a CAM file
  std::optional<std::string> suite;  // a suite file, else the env's default
  std::optional<std::vector<double>> thresholds;  // over the suite's
  std::optional<std::string> out;                 // default runs/calibrate-<model's file stem>
  std::optional<int> threads;
  // a threshold for each task of the suite as well, written for each of the env's settings of
  // that task (metadata `threshold.<setting>`); the suite-wide one stays the default of the rest
  bool per_task = false;
};

RunStatus run_calibration(const CalibrateRequest& request, const RunHooks& hooks,
                          std::string& report);

}  // namespace camx::run
