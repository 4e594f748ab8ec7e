#include "cli/eval.h"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <thread>

#include "cli/common.h"
#include "cli/single.h"
#include "core/cam_model.h"
#include "core/engine.h"
#include "core/scenario.h"
#include "envs/registry.h"
#include "envs/swarm_scene.h"
#include "envs/ur5.h"

namespace camx::cli {

namespace {

namespace fs = std::filesystem;

struct Resolved {
  std::string env, setting, method, model, out;
  int agents = 0, obstacles = -1, cases = 100, candidates = 2000, max_steps = 512, threads = 0;
  uint64_t seed = 0;
  bool model_is_default = false;
};

int bad(const std::string& msg) {
  std::cerr << "camx eval: " << msg << "\n";
  return 2;
}

}  // namespace

Result<EvalOptions> merged_options(const EvalArgs& a) {
  EvalOptions o;
  if (a.scenario) {
    auto f = read_scenario(*a.scenario);
    if (!f) return f.error();
    o = std::move(*f);
  }
  o.merge(a.flags);
  return o;
}

Result<std::shared_ptr<const Robot>> load_arm(const std::string& urdf,
                                               const std::string& package_path,
                                               const std::string& who) {
  std::vector<std::string> dirs, warnings;
  for (size_t b = 0; b <= package_path.size();) {
    const size_t e = std::min(package_path.find(':', b), package_path.size());
    if (e > b) dirs.push_back(package_path.substr(b, e - b));
    b = e + 1;
  }
  auto robot = load_robot(urdf, dirs, ur5::kDof, &warnings);
  if (!robot) return robot.error();
  for (const std::string& w : warnings) std::cerr << who << ": warning: " << w << "\n";
  return std::shared_ptr<const Robot>(std::make_shared<Robot>(std::move(*robot)));
}

std::shared_ptr<const Robot> plan_robot(const EvalPlan& plan) {
  const auto* arm = dynamic_cast<const Ur5Env*>(plan.env);
  return arm ? arm->robot_ptr() : nullptr;
}

Result<EvalPlan> plan_eval(const EvalArgs& a) {
  // defaults <- scenario file <- flags
  auto merged = merged_options(a);
  if (!merged) return merged.error();
  const EvalOptions& o = *merged;
  Resolved r;
  r.env = o.env.value_or("car");
  // the UR5 has its own setting, 4 arms, 20000 candidates and 256 steps by default (SPEC 5, 6)
  const bool arms = r.env == "ur5";
  r.setting = o.setting.value_or(arms ? "ur5" : "mixed");
  r.method = o.method.value_or("cam");
  r.agents = o.agents.value_or(arms ? 4 : r.setting == "static" || r.setting == "train" ? 3 : 64);
  r.obstacles = o.obstacles.value_or(-1);
  r.cases = o.cases.value_or(100);
  r.candidates = o.candidates.value_or(arms ? 20000 : 2000);
  r.max_steps = o.max_steps.value_or(arms || r.setting == "chase" ? 256 : 512);
  r.threads = o.threads.value_or(0);
  r.seed = o.seed.value_or(0);

  // validate everything before any work
  const Env* e = find_env(r.env);
  if (!e) {
    std::string names;
    for (const auto& n : env_names()) names += (names.empty() ? "" : ", ") + n;
    return Error{"unknown env '" + r.env + "' (available: " + names + ")"};
  }
  auto m = parse_method(r.method);
  if (!m) return m.error();
  if (*m == Method::kPotentialField && r.env == "ur5")
    return Error{"the potential-field baseline works on positions; the ur5 env's state is joint "
                 "angles (use greedy or a CAM)"};
  if (r.agents <= 0)
    return Error{"--agents must be a positive integer, got " + std::to_string(r.agents)};
  if (r.cases <= 0)
    return Error{"--cases must be a positive integer, got " + std::to_string(r.cases)};
  if (r.candidates <= 0 || r.candidates > 1000000) {
    return Error{"--candidates must be in [1, 1000000], got " + std::to_string(r.candidates)};
  }
  if (r.max_steps <= 0)
    return Error{"--max-steps must be a positive integer, got " + std::to_string(r.max_steps)};
  if (r.threads < 0) return Error{"--threads must be >= 0, got " + std::to_string(r.threads)};
  if (o.obstacles && r.setting != "static")
    return Error{"--obstacles applies to the static setting only"};
  const int video_case = o.video_case.value_or(0);
  if (video_case < 0 || video_case >= r.cases)
    return Error{"--video-case must be in [0, " + std::to_string(r.cases - 1) +
                 "] (a case of the run), got " + std::to_string(video_case)};
  const render::FrameOptions& fo = a.frames;
  if (fo.width < 16 || fo.height < 16 || fo.width > 8192 || fo.height > 8192 || fo.width % 2 ||
      fo.height % 2)
    return Error{"--width and --height must be even and in [16, 8192], got " +
                 std::to_string(fo.width) + "x" + std::to_string(fo.height)};
  if (fo.fps < 1 || fo.fps > 240)
    return Error{"--fps must be in [1, 240], got " + std::to_string(fo.fps)};
  if (o.video && !o.video->empty()) {
    const fs::path parent = fs::path(*o.video).parent_path();
    if (!parent.empty() && !fs::is_directory(parent) && fs::exists(parent))
      return Error{"--video " + *o.video + ": " + parent.string() + " is not a directory"};
  }
  std::shared_ptr<const Env> owned;
  if (o.urdf || o.package_path) {
    if (r.env != "ur5")
      return Error{"--urdf and --package-path apply to the ur5 env only (env '" + r.env + "')"};
    if (!o.urdf) return Error{"--package-path needs --urdf"};
    auto robot = load_arm(*o.urdf, o.package_path.value_or(""), "camx eval");
    if (!robot) return robot.error();
    owned = std::make_shared<Ur5Env>(*robot);
    e = owned.get();
  }
  auto params = setting_params(e->spec(), r.setting, r.agents, r.obstacles);
  if (!params) return params.error();
  if (o.size) params->size = *o.size;
  if (o.density) params->density = *o.density;
  if (auto st = validate_scene_params(*params); !st) return st.error();

  EvalPlan plan;
  CamModel& cam = plan.cam;
  const bool needs_model = uses_model(*m);
  if (o.threshold && !needs_model)
    return Error{"--threshold applies to the CAM methods (cam, cam-nodecomp), not '" + r.method + "'"};
  if (o.threshold && !std::isfinite(*o.threshold))
    return Error{"--threshold must be a finite number"};
  if (needs_model) {
    if (!o.model) {
      r.model = "scenarios/models/" + r.env + ".safetensors";
      r.model_is_default = true;
    } else {
      r.model = *o.model;
    }
    if (r.model_is_default && !fs::exists(r.model)) {
      return Error{"the default model " + r.model + " is not there (camx's own " + r.env +
                   " model comes from `camx train`); pass --model PATH, e.g. --model "
                   "../shared/reference/models/car_v125.safetensors"};
    }
    auto loaded = load_cam_model(r.model);
    if (!loaded) return loaded.error();
    cam = std::move(*loaded);
    if (cam.env != r.env) {
      return Error{r.model + ": the model was trained for env '" + cam.env + "', not '" + r.env +
                   "'"};
    }
    if (cam.edge_dim != e->spec().edge_dim || cam.action_dim != e->spec().action_dim) {
      return Error{r.model + ": edge_dim " + std::to_string(cam.edge_dim) + " / action_dim " +
                   std::to_string(cam.action_dim) + " do not match env '" + r.env + "' (" +
                   std::to_string(e->spec().edge_dim) + " / " +
                   std::to_string(e->spec().action_dim) + ")"};
    }
    if (o.threshold) cam.threshold = static_cast<float>(*o.threshold);
  }
  r.out = o.out.value_or("runs/eval-" + r.env + "-" + r.setting + "-" + std::to_string(r.agents));
  plan.env_name = r.env;
  plan.setting = r.setting;
  plan.method = r.method;
  plan.model = needs_model ? r.model : "";
  plan.out = r.out;
  plan.video = o.video.value_or("");
  plan.video_case = video_case;
  plan.env = e;
  plan.owned_env = owned;
  plan.needs_model = needs_model;
  EvalConfig& cfg = plan.config;
  cfg.scene = *params;
  cfg.policy.method = *m;
  cfg.policy.candidates = r.candidates;
  cfg.cases = r.cases;
  cfg.seed = r.seed;
  cfg.max_steps = r.max_steps;
  cfg.threads = r.threads;
  cfg.chase = r.setting == "chase";
  return plan;
}

Result<render::TraceFile> record_case(const EvalPlan& plan, int k) {
  EvalConfig cfg = plan.config;
  cfg.record = true;
  render::TraceFile f;
  Status st =
      run_cases(*plan.env, plan.needs_model ? &plan.cam : nullptr, cfg,
                {cfg.seed + static_cast<uint64_t>(k)}, [&](size_t, const EpisodeResult& res) {
                  f.trace = *res.trace;
                  f.info.metrics = res.metrics;
                  f.info.case_seed = res.case_seed;
                });
  if (!st) return st.error();
  f.info.env = plan.env_name;
  f.info.setting = plan.setting;
  f.info.method = plan.method;
  f.info.model = plan.model;
  f.info.case_index = k;
  return f;
}

int run_eval(const EvalArgs& a) {
  if (const SingleWorld* w = single_world_of(a)) return run_single_eval(a, *w);
  auto planned = plan_eval(a);
  if (!planned) return bad(planned.error().message);
  const EvalPlan& plan = *planned;
  const EvalConfig& cfg = plan.config;
  const Env* e = plan.env;
  const CamModel& cam = plan.cam;
  const bool needs_model = plan.needs_model;
  const SceneParams* params = &cfg.scene;
  Resolved r;
  r.env = plan.env_name;
  r.setting = plan.setting;
  r.method = plan.method;
  r.model = plan.model;
  r.out = plan.out;
  r.cases = cfg.cases;
  r.candidates = cfg.policy.candidates;
  {
    std::error_code ec;
    fs::create_directories(r.out, ec);
    const fs::path probe = fs::path(r.out) / ".camx-write-test";
    std::ofstream t(probe);
    if (ec || !t) return bad("cannot write to the output directory " + r.out);
    t.close();
    fs::remove(probe, ec);
  }

  if (!a.quiet) {
    std::cerr << "camx eval: env " << r.env << ", setting " << r.setting << ", " << params->agents
              << " agents, map " << params->size << "x" << params->size << ", method " << r.method
              << (needs_model ? ", model " + r.model : "") << ", " << r.cases << " cases, "
              << r.candidates << " candidates\n";
  }
  EngineProgress progress;
  const auto t0 = std::chrono::steady_clock::now();
  Result<std::vector<EpisodeResult>> results = [&] {
    ProgressLine line(progress, r.cases, !a.quiet);
    return run_episodes(*e, needs_model ? &cam : nullptr, cfg, &progress);
  }();
  if (!results) return bad(results.error().message);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::ostringstream ep;
  ep << "env,setting,agents,obstacles,case_seed,method,steps,safety_rate,reward,success_rate,"
        "collisions,wall_time_s\n";
  std::vector<double> safety, reward, success, collisions, steps, obstacles_n;
  int64_t agent_steps = 0;
  for (const auto& x : *results) {
    ep << r.env << ',' << r.setting << ',' << x.agents << ',' << x.obstacles << ',' << x.case_seed
       << ',' << r.method << ',' << x.steps << ',' << fmt6(x.metrics.safety_rate) << ','
       << fmt6(x.metrics.reward) << ',' << fmt6(x.metrics.success_rate) << ','
       << x.metrics.collisions << ',' << fmt6(x.wall_seconds) << '\n';
    safety.push_back(x.metrics.safety_rate);
    reward.push_back(x.metrics.reward);
    success.push_back(x.metrics.success_rate);
    collisions.push_back(static_cast<double>(x.metrics.collisions));
    steps.push_back(x.steps);
    obstacles_n.push_back(x.obstacles);
    agent_steps += static_cast<int64_t>(x.agents) * x.steps;
  }
  std::ostringstream sm;
  sm << "env,setting,agents,method,episodes,safety_rate_mean,safety_rate_std,reward_mean,"
        "reward_std,success_rate_mean,success_rate_std,collisions_mean,collisions_std,steps_mean,"
        "obstacles_mean\n";
  const MeanStd s = mean_std(safety), rw = mean_std(reward), sc = mean_std(success),
                c = mean_std(collisions);
  sm << r.env << ',' << r.setting << ',' << params->agents << ',' << r.method << ','
     << results->size() << ',' << fmt6(s.mean) << ',' << fmt6(s.std) << ',' << fmt6(rw.mean) << ','
     << fmt6(rw.std) << ',' << fmt6(sc.mean) << ',' << fmt6(sc.std) << ',' << fmt6(c.mean) << ','
     << fmt6(c.std) << ',' << fmt6(mean_std(steps).mean) << ',' << fmt6(mean_std(obstacles_n).mean)
     << '\n';
  std::string err;
  if (!write_atomic(fs::path(r.out) / "episodes.csv", ep.str(), err) ||
      !write_atomic(fs::path(r.out) / "summary.csv", sm.str(), err)) {
    std::cerr << "camx eval: " << err << "\n";
    return 1;
  }
  const std::string tau = plan.needs_model ? " (threshold " + fmt6(plan.cam.threshold) + ")" : "";
  char line[320];
  std::snprintf(line, sizeof line,
                "%s %s %d agents, %s%s: safety %.4f +- %.4f, reward %.3f +- %.3f, success %.3f; "
                "%.3f ms per agent-step (%lld agent-steps in %.1f s)",
                r.env.c_str(), r.setting.c_str(), params->agents, r.method.c_str(), tau.c_str(), s.mean, s.std,
                rw.mean, rw.std, sc.mean, agent_steps > 0 ? 1000.0 * wall / agent_steps : 0.0,
                static_cast<long long>(agent_steps), wall);
  std::cout << line << "\nwrote " << (fs::path(r.out) / "episodes.csv").string() << " and "
            << (fs::path(r.out) / "summary.csv").string() << "\n";
  if (!plan.video.empty()) {
    if (!a.quiet)
      std::cerr << "camx eval: recording case " << plan.video_case << " for " << plan.video << "\n";
    const fs::path parent = fs::path(plan.video).parent_path();
    std::error_code ec;
    if (!parent.empty()) fs::create_directories(parent, ec);
    if (ec)
      return bad("cannot create the directory of --video " + plan.video + ": " + ec.message());
    auto trace = record_case(plan, plan.video_case);
    if (!trace) return bad(trace.error().message);
    const auto v0 = std::chrono::steady_clock::now();
    render::FrameOptions fo = a.frames;
    fo.robot = plan_robot(plan);
    Status st = render::write_swarm_video(*trace, plan.video, fo,
                                          frame_progress("camx eval", a.quiet));
    if (!st) {
      std::cerr << "camx eval: " << st.error().message << "\n";
      return 1;
    }
    const double vs = std::chrono::duration<double>(std::chrono::steady_clock::now() - v0).count();
    std::printf("wrote %s (%d frames, %dx%d, %d fps; rendered and encoded in %.1f s)\n",
                plan.video.c_str(), trace->trace.states(), a.frames.width, a.frames.height,
                a.frames.fps, vs);
  }
  return 0;
}

}  // namespace camx::cli
