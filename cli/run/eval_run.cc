#include "cli/run/eval_run.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "cli/run/output.h"
#include "core/io/dir_lock.h"
#include "envs/registry.h"

namespace camx::run {

namespace {

namespace fs = std::filesystem;

// the means and standard deviations of an evaluation's episodes (summary.csv, the report line)
struct EvalStats {
  MeanStd safety, reward, success, collisions, steps, obstacles;
  int64_t agent_steps = 0;
};

EvalStats eval_stats(const std::vector<EpisodeResult>& results) {
  std::vector<double> safety, reward, success, collisions, steps, obstacles;
  EvalStats st;
  for (const auto& x : results) {
    safety.push_back(x.metrics.safety_rate);
    reward.push_back(x.metrics.reward);
    success.push_back(x.metrics.success_rate);
    collisions.push_back(static_cast<double>(x.metrics.collisions));
    steps.push_back(x.steps);
    obstacles.push_back(x.obstacles);
    st.agent_steps += static_cast<int64_t>(x.agents) * x.steps;
  }
  st.safety = mean_std(safety);
  st.reward = mean_std(reward);
  st.success = mean_std(success);
  st.collisions = mean_std(collisions);
  st.steps = mean_std(steps);
  st.obstacles = mean_std(obstacles);
  return st;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// case plan.video_case drawn into plan.video
RunStatus write_video(const EvalPlan& plan, const RunHooks& hooks, std::string& report) {
  hooks.say("recording case " + std::to_string(plan.video_case) + " for " + plan.video);
  const fs::path parent = fs::path(plan.video).parent_path();
  std::error_code ec;
  if (!parent.empty()) fs::create_directories(parent, ec);
  if (ec)
    return bad_input("cannot create the directory of --video " + plan.video + ": " + ec.message());
  auto trace = record_case(plan, plan.video_case);
  if (!trace) return bad_input(trace.error().message);
  const auto v0 = std::chrono::steady_clock::now();
  render::FrameOptions fo = plan.frames;
  fo.robot = env_robot(*plan.swarm()->env);
  Status st = render::write_swarm_video(*trace, plan.video, fo, hooks.frames);
  if (!st) return failed(st.error().message);
  char line[320];
  std::snprintf(
      line, sizeof line, "wrote %s (%d frames, %dx%d, %d fps; rendered and encoded in %.1f s)\n",
      plan.video.c_str(), trace->trace.states(), fo.width, fo.height, fo.fps, seconds_since(v0));
  report += line;
  return {};
}

}  // namespace

RunStatus SwarmEval::run(const EvalPlan& plan, const RunHooks& hooks, EvalOutcome& outcome) const {
  const SwarmEval& s = *this;
  const EvalConfig& cfg = s.config;
  std::string err;
  if (!writable_directory(plan.out, err)) return bad_input(err);
  auto lock = DirLock::acquire(plan.out, "camx eval");
  if (!lock) return bad_input(lock.error().message);
  hooks.say("env " + plan.env_name + ", setting " + s.setting + ", " +
            std::to_string(cfg.scene.agents) + " agents, map " + std::to_string(cfg.scene.size) +
            "x" + std::to_string(cfg.scene.size) + ", method " + s.method +
            (s.needs_model ? ", model " + s.model : "") + ", " + std::to_string(cfg.cases) +
            " cases, " + std::to_string(cfg.policy.candidates) + " candidates" +
            (cfg.policy.preferred_candidate ? " (the last the preferred action)" : ""));
  EngineProgress own;
  EngineProgress& progress = hooks.progress ? *hooks.progress : own;
  const auto t0 = std::chrono::steady_clock::now();
  Result<std::vector<EpisodeResult>> results = [&] {
    auto watching = hooks.watching(progress, cfg.cases, "cases");
    return run_episodes(*s.env, s.cam_model(), cfg, &progress);
  }();
  if (!results) return bad_input(results.error().message);
  if (progress.stop)
    return {kInterrupted, "interrupted; episodes cut short, nothing written to " + plan.out};
  const double wall = seconds_since(t0);
  outcome.episodes = std::move(*results);
  const std::vector<EpisodeResult>& eps = outcome.episodes;
  if (!write_atomic(fs::path(plan.out) / "episodes.csv", eval_episodes_csv(plan, eps), err) ||
      !write_atomic(fs::path(plan.out) / "summary.csv", eval_summary_csv(plan, eps), err))
    return failed(err);
  const EvalStats st = eval_stats(eps);
  const MeanStd &sf = st.safety, &rw = st.reward, &sc = st.success;
  const int64_t agent_steps = st.agent_steps;
  const std::string tau =
      s.cam_model() ? " (threshold " + fmt6(s.cam.threshold) +
                          (s.threshold_source.empty() ? "" : ", " + s.threshold_source) + ")"
                    : "";
  char line[320];
  std::snprintf(line, sizeof line,
                "%s %s %d agents, %s%s: safety %.4f +- %.4f, reward %.3f +- %.3f, success %.3f; "
                "%.3f ms per agent-step (%lld agent-steps in %.1f s)",
                plan.env_name.c_str(), s.setting.c_str(), cfg.scene.agents, s.method.c_str(),
                tau.c_str(), sf.mean, sf.std, rw.mean, rw.std, sc.mean,
                agent_steps > 0 ? 1000.0 * wall / agent_steps : 0.0,
                static_cast<long long>(agent_steps), wall);
  outcome.report = std::string(line) + "\nwrote " + (fs::path(plan.out) / "episodes.csv").string() +
                   " and " + (fs::path(plan.out) / "summary.csv").string() + "\n";
  if (plan.video.empty()) return {};
  return write_video(plan, hooks, outcome.report);
}

std::string eval_episodes_csv(const EvalPlan& plan, const std::vector<EpisodeResult>& results) {
  const SwarmEval& s = *plan.swarm();
  std::ostringstream ep;
  ep << "env,setting,agents,obstacles,case_seed,method,steps,safety_rate,reward,success_rate,"
        "collisions,wall_time_s\n";
  for (const auto& x : results) {
    ep << plan.env_name << ',' << s.setting << ',' << x.agents << ',' << x.obstacles << ','
       << x.case_seed << ',' << s.method << ',' << x.steps << ',' << fmt6(x.metrics.safety_rate)
       << ',' << fmt6(x.metrics.reward) << ',' << fmt6(x.metrics.success_rate) << ','
       << x.metrics.collisions << ',' << fmt6(x.wall_seconds) << '\n';
  }
  return ep.str();
}

std::string eval_summary_csv(const EvalPlan& plan, const std::vector<EpisodeResult>& results) {
  const SwarmEval& s = *plan.swarm();
  const EvalStats st = eval_stats(results);
  const MeanStd &sf = st.safety, &rw = st.reward, &sc = st.success, &c = st.collisions;
  std::ostringstream sm;
  sm << "env,setting,agents,method,episodes,safety_rate_mean,safety_rate_std,reward_mean,"
        "reward_std,success_rate_mean,success_rate_std,collisions_mean,collisions_std,steps_mean,"
        "obstacles_mean\n";
  sm << plan.env_name << ',' << s.setting << ',' << s.config.scene.agents << ',' << s.method << ','
     << results.size() << ',' << fmt6(sf.mean) << ',' << fmt6(sf.std) << ',' << fmt6(rw.mean) << ','
     << fmt6(rw.std) << ',' << fmt6(sc.mean) << ',' << fmt6(sc.std) << ',' << fmt6(c.mean) << ','
     << fmt6(c.std) << ',' << fmt6(st.steps.mean) << ',' << fmt6(st.obstacles.mean) << '\n';
  return sm.str();
}

Result<render::TraceFile> record_case(const EvalPlan& plan, int k) {
  auto swarm = swarm_of(plan, "episode trace");
  if (!swarm) return swarm.error();
  const SwarmEval& s = **swarm;
  EvalConfig cfg = s.config;
  cfg.record = true;
  render::TraceFile f;
  Status st = run_cases(*s.env, s.cam_model(), cfg, {cfg.seed + static_cast<uint64_t>(k)},
                        [&](size_t, const EpisodeResult& res) {
                          f.trace = *res.trace;
                          f.info.metrics = res.metrics;
                          f.info.case_seed = res.case_seed;
                        });
  if (!st) return st.error();
  f.info.env = plan.env_name;
  f.info.setting = s.setting;
  f.info.method = s.method;
  f.info.model = s.model;
  f.info.case_index = k;
  return f;
}

RunStatus run_eval(const EvalPlan& plan, const RunHooks& hooks, EvalOutcome& outcome) {
  return plan.world->run(plan, hooks, outcome);
}

}  // namespace camx::run
