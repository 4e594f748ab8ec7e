// Scenario sweeps (the paper's figures): one YAML file names an env, a setting, grids over agent
// and obstacle counts (and map size / density), methods and models, cases and seeds. The sweep
// is a fixed, ordered list of episodes ("jobs"); results are rows of episodes.csv keyed by job,
// so runs can be resumed, sharded and merged and always summarise to the same numbers.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/base/env.h"
#include "core/base/result.h"
#include "core/engine/engine.h"
#include "core/engine/metrics.h"
#include "core/nn/cam_model.h"
#include "core/policy/baseline_model.h"
#include "core/policy/method.h"

namespace camx::run {

// a model of the sweep: a CAM, or a learned baseline's under the name of its method (`ddpg:`,
// `macbf:`, `gcbfplus:` in `models:`)
struct SweepModel {
  std::string name, path;
  // a CAM's admissibility threshold for this entry (`name: {path: P, threshold: T}`): over the
  // sweep's `threshold` and the file's own
  std::optional<double> threshold;
  std::shared_ptr<const CamModel> model;          // loaded and checked by read_sweep (check_models)
  std::shared_ptr<const BaselineModel> baseline;  // the same, for a baseline's name
  // how the CAM's threshold was chosen when its file has one per setting and the sweep gives none
  // ("the model's for <setting>"), else ""
  std::string threshold_source;
  // the methods it serves: the CAM methods, or the baseline of its name
  bool serves(const Method& m) const;
};

// one (method, model) pair: CAM methods run once per CAM model, a learned baseline with the
// model of its name, the others once with model ""
struct SweepRun {
  const Method* method = &default_method();
  std::string model;  // a SweepModel name, or "" for methods without a model
};

// one grid point: the sweep's run config with these grid values
struct SweepPoint {
  int agents = 0;
  int obstacles = -1;  // static setting: at least this many; -1 elsewhere
  int size = 0;
  double density = 0;
  SceneParams scene;
};

struct SweepSpec {
  std::string path;  // the scenario file
  std::string env, setting;
  std::vector<SweepModel> models;
  std::vector<SweepRun> runs;
  std::vector<SweepPoint> points;
  // cases, seed (case k of every point runs with case seed seed + k), max_steps,
  // policy.candidates, threads and the task; a point's engine config is this with its scene
  EvalConfig base;
  std::optional<double> threshold;  // admissible: phi > threshold for every model (default: each
                                    // model's own)
  std::string out;                  // the output directory the file names ("" when none)
  // episodes whose every state is written to DIR/traces/ (for rendering): these case indices
  // at the grid points with these agent counts (all points when empty)
  std::vector<int> trace_cases, trace_agents;
  bool trace_video = false;  // and each drawn as DIR/videos/<trace name>.mp4
  bool traced(int point, int case_index) const;
  int64_t jobs() const { return static_cast<int64_t>(points.size()) * runs.size() * base.cases; }
  // the engine's config of a run at a point
  EvalConfig config(int point, int run) const;
};

// Reads and checks a sweep file: unknown keys (with the nearest valid key), wrong types,
// out-of-range values, scenes that cannot exist, and (when check_models) model files that do not
// load or do not match the env, all reported with file, line and column. Relative model paths
// are resolved against the file's directory.
Result<SweepSpec> read_sweep(const std::string& path, bool check_models = true);

// Every key of a sweep file, once: the reader's lists of valid keys and the key reference are
// made from it. Nested keys are dotted ("grid.agents"; "models.NAME.path" for an entry).
struct SweepKey {
  const char* name;
  const char* kind;  // what its value must be: "an integer", "a list of numbers", ...
  const char* help;
};
const std::vector<SweepKey>& sweep_keys();

// One row of episodes.csv.
struct SweepRow {
  int point = 0;
  int run = 0;
  int case_index = 0;
  std::string line;  // the row as written, without the newline
};

// the header of episodes.csv
std::string sweep_episode_header();
// the row of a finished episode
std::string sweep_episode_row(const SweepSpec& spec, int point, int run, int case_index,
                              uint64_t case_seed, int obstacles, int steps,
                              const EpisodeMetrics& m);
// a row of episodes.csv => its job; an error when it does not belong to this sweep
Result<SweepRow> parse_sweep_row(const SweepSpec& spec, const std::string& line);
// the job index of (point, run, case): the canonical order of rows
inline int64_t sweep_job(const SweepSpec& s, int point, int run, int case_index) {
  return (static_cast<int64_t>(point) * static_cast<int64_t>(s.runs.size()) + run) * s.base.cases +
         case_index;
}

// summary.csv of rows (one per (point, run) that has rows): the mean and population standard
// deviation of every metric, computed from the rows' printed values so that any set of runs
// holding the same rows gives the same bytes
std::string sweep_summary(const SweepSpec& spec, const std::vector<SweepRow>& rows);

// the same numbers as a Markdown table (summary.md)
std::string sweep_summary_markdown(const SweepSpec& spec, const std::vector<SweepRow>& rows);

}  // namespace camx::run
