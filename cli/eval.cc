// `camx eval [SCENARIO.yaml] [flags]`: evaluate a CAM or a baseline on generated scenes
// (cli/run/eval_run.h).
#include <iostream>

#include "cli/commands.h"
#include "cli/flags.h"
#include "cli/run/eval_run.h"
#include "envs/registry.h"

namespace camx::cli {

int eval_main(int argc, char** argv) {
  cxxopts::Options opts("camx eval", "Evaluate a CAM on generated scenes.");
  opts.positional_help("[SCENARIO.yaml]");
  auto add = opts.add_options();
  add_memory_flag(add);
  add("scenario", "scenario YAML file (flags override its keys)", cxxopts::value<std::string>());
  // the envs and their settings as the registry lists them
  const std::string envs = world_names_text() + " (default " + kDefaultWorld + ")";
  std::string defaults;
  for (const std::string& n : env_names())
    defaults += (defaults.empty() ? "" : ", ") + n + " " + find_env(n)->spec().default_setting;
  const std::string settings = settings_text() + " (default: " + defaults + ")";
  EvalOptions none;
  EvalOptions::visit(
      [&](const char* key, const char* help, auto&) {
        const std::string k = key;
        add(flag_name(key),
            k == "env"       ? envs
            : k == "setting" ? settings
                             : help,
            cxxopts::value<std::string>());
      },
      none);
  add_frame_flags(add);
  add("quiet", "no progress line");
  add("h,help", "show this help");
  opts.parse_positional({"scenario"});
  cxxopts::ParseResult r;
  if (const int code = parse_or_exit(opts, "eval", argc, argv, r)) return code < 0 ? 0 : code;
  run::EvalRequest request;
  try {
    take(r, "scenario", request.scenario);
    EvalOptions::visit(
        [&](const char* key, const char*, auto& field) { take(r, flag_name(key), field); },
        request.flags);
    take_frame_flags(r, request.frames);
  } catch (const FlagError& e) {
    return fail("eval", e.message);
  }
  Terminal term("eval", r.count("quiet") > 0, true);
  auto plan = run::plan_eval(request);
  if (!plan) return fail("eval", plan.error().message);
  for (const std::string& w : plan->warnings) term.hooks().warn("warning: " + w);
  run::EvalOutcome outcome;
  const run::RunStatus st = run::run_eval(*plan, term.hooks(), outcome);
  return term.finish(st, outcome.report);
}

}  // namespace camx::cli
