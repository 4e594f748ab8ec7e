// `camx eval` as a library call: run a planned evaluation, write episodes.csv and summary.csv
// (and a video of one case), report what was measured.
#pragma once

#include <string>
#include <vector>

#include "cli/run/eval_plan.h"
#include "cli/run/hooks.h"
#include "cli/run/output.h"
#include "render/trace_file.h"

namespace camx::run {

struct EvalOutcome {
  std::vector<EpisodeResult> episodes;  // swarm envs, in case order
  Table single_episodes;                // a single-agent world: the rows of its episodes.csv
  std::string report;                   // the lines a user reads (stdout)
};

// runs a plan: its episodes, then the files in plan.out (and plan.video)
RunStatus run_eval(const EvalPlan& plan, const RunHooks& hooks, EvalOutcome& outcome);

// runs case k of a swarm plan (case seed seed + k) recording every state
Result<render::TraceFile> record_case(const EvalPlan& plan, int k);

// the rows of episodes.csv and summary.csv of a swarm evaluation
std::string eval_episodes_csv(const EvalPlan& plan, const std::vector<EpisodeResult>& results);
std::string eval_summary_csv(const EvalPlan& plan, const std::vector<EpisodeResult>& results);

}  // namespace camx::run
