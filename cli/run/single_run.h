// The single-agent worlds (point, dubins-single) through the runs: evaluation with the
// forward-invariance statistics, the max-phi / min-phi / admissible-fraction maps, training an
// MLP CAM. eval_run, landscape_run and train_run dispatch here once, from their plans.
#pragma once

#include <string>

#include "cli/run/eval_plan.h"
#include "cli/run/hooks.h"
#include "cli/run/landscape_run.h"
#include "cli/run/output.h"
#include "cli/run/train_run.h"

namespace camx::run {

// plan.single's trajectories => episodes.csv and summary.csv in plan.out
// (and, when episodes is given, those rows as a table)
RunStatus run_single_eval(const EvalPlan& plan, const RunHooks& hooks, std::string& report,
                          Table* episodes = nullptr);
// the maps of plan.single at the request's case and step
RunStatus run_single_maps(const LandscapeRequest& request, const EvalPlan& plan,
                          const RunHooks& hooks, std::string& report);

}  // namespace camx::run
