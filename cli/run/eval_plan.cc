#include "cli/run/eval_plan.h"

#include <cmath>
#include <filesystem>
#include <thread>

#include "cli/run/output.h"
#include "core/io/input_file.h"
#include "core/io/memory.h"
#include "core/io/shipped.h"
#include "core/policy/method.h"
#include "envs/registry.h"
#include "envs/swarm_scene.h"

namespace camx::run {

namespace {

namespace fs = std::filesystem;

// the model file of a world when none is given: scenarios/models/<name with _ for ->.safetensors
// (a learned baseline's: <name>_<method>.safetensors), found as shipped_model_file says
std::string default_model(const std::string& world, const std::string& method = "") {
  std::string stem = world + (method.empty() ? "" : "_" + method);
  for (char& c : stem)
    if (c == '-') c = '_';
  return shipped_model_file(stem + ".safetensors");
}

Status check_counts(int cases, int candidates, int max_steps, int threads) {
  // the documented maxima, as a sweep file's
  if (cases <= 0 || cases > kMaxCases)
    return Error{"--cases must be a positive integer (at most " + std::to_string(kMaxCases) +
                 "), got " + std::to_string(cases)};
  if (candidates <= 0 || candidates > 1000000)
    return Error{"--candidates must be in [1, 1000000], got " + std::to_string(candidates)};
  if (max_steps <= 0 || max_steps > 1000000)
    return Error{"--max-steps must be a positive integer (at most 1000000), got " +
                 std::to_string(max_steps)};
  if (threads < 0) return Error{"--threads must be >= 0, got " + std::to_string(threads)};
  return Ok{};
}

// the model file the method reads (a CAM, or a learned baseline's), loaded and matched to the env
Status load_method_model(const EvalOptions& o, const Method& method, const EnvSpec& spec0,
                         SwarmEval& s) {
  s.needs_model = method.uses_model();
  if (o.threshold && !method.uses_cam())
    return Error{"--threshold applies to the CAM methods (cam, cam-nodecomp), not '" + s.method +
                 "'"};
  if (o.threshold && !std::isfinite(*o.threshold))
    return Error{"--threshold must be a finite number"};
  if (method.learned()) {
    s.model = o.model.value_or(default_model(spec0.name, s.method));
    if (!o.model && !path_exists(s.model))
      return Error{"the default model " + s.model + " is not there (it comes from `camx train " +
                   "scenarios/train/train_" + spec0.name + "_" + s.method +
                   ".yaml`); pass --model PATH"};
    auto loaded = load_baseline_model(s.model);
    if (!loaded) return loaded.error();
    if (auto st = baseline_fits(*loaded, method, spec0); !st)
      return Error{s.model + ": the model " + st.error().message};
    s.baseline = std::make_shared<const BaselineModel>(std::move(*loaded));
    s.config.policy.baseline = s.baseline.get();
  } else if (s.needs_model) {
    s.model = o.model.value_or(default_model(spec0.name));
    if (!o.model && !path_exists(s.model)) {
      return Error{"the default model " + s.model + " is not there (camx's own " + spec0.name +
                   " model comes from `camx train scenarios/train/train_" + spec0.name +
                   ".yaml`); pass --model PATH"};
    }
    auto loaded = load_cam_model(s.model);
    if (!loaded) return loaded.error();
    s.cam = std::move(*loaded);
    if (auto st = model_fits_env(s.cam, spec0); !st)
      return Error{s.model + ": the model " + st.error().message};
    if (o.threshold) {
      s.cam.threshold = static_cast<float>(*o.threshold);
    } else {
      s.cam.threshold = s.cam.threshold_in(s.setting);
      s.threshold_source = s.cam.threshold_source(s.setting);
    }
  }
  return Ok{};
}

Result<SwarmEval> plan_swarm(const EvalOptions& o, const Env& registered, EvalPlan& plan) {
  SwarmEval s;
  const Env* e = &registered;
  const EnvSpec& spec0 = e->spec();
  s.setting = o.setting.value_or(spec0.default_setting);
  s.method = o.method.value_or("cam");
  const RunDefaults d = e->defaults(s.setting);
  const int agents = o.agents.value_or(d.agents);
  EvalConfig& cfg = s.config;
  cfg.cases = o.cases.value_or(100);
  cfg.policy.candidates = o.candidates.value_or(d.candidates);
  cfg.policy.preferred_candidate = o.preferred_candidate.value_or(d.preferred_candidate);
  cfg.max_steps = o.max_steps.value_or(d.max_steps);
  cfg.threads = o.threads.value_or(0);
  cfg.seed = o.seed.value_or(0);

  // validate everything before any work
  auto m = find_method(s.method);
  if (!m) return m.error();
  if (agents <= 0)
    return Error{"--agents must be a positive integer, got " + std::to_string(agents)};
  if (auto st = method_applies(**m, spec0, agents); !st) return st.error();
  if (auto st = check_counts(cfg.cases, cfg.policy.candidates, cfg.max_steps, cfg.threads); !st)
    return st.error();
  if (cfg.policy.preferred_candidate)
    if (auto st = preferred_action_applies(spec0); !st)
      return Error{"--preferred-candidate: " + st.error().message};
  if (o.obstacles && !d.obstacle_count)
    return Error{"--obstacles applies to the static setting only"};
  if (o.obstacles && *o.obstacles < 0)
    return Error{"--obstacles must be >= 0 (the least number of obstacles), got " +
                 std::to_string(*o.obstacles)};
  plan.video_case = o.video_case.value_or(0);
  if (plan.video_case < 0 || plan.video_case >= cfg.cases)
    return Error{"--video-case must be in [0, " + std::to_string(cfg.cases - 1) +
                 "] (a case of the run), got " + std::to_string(plan.video_case)};
  if (auto st = render::check_frame_options(plan.frames); !st) return st.error();
  if (o.video && !o.video->empty()) {
    const fs::path parent = fs::path(*o.video).parent_path();
    std::error_code ec;
    if (!parent.empty() && !fs::is_directory(parent, ec) && path_exists(parent))
      return Error{"--video " + *o.video + ": " + parent.string() + " is not a directory"};
  }
  if (o.urdf || o.package_path) {
    if (spec0.robot_description && !o.urdf) return Error{"--package-path needs --urdf"};
    // (refused for envs without a robot description, naming those with one)
    std::vector<std::string> warnings;
    auto owned = env_with_robot(*e, o.urdf.value_or(""), o.package_path.value_or(""), &warnings);
    if (!owned) return owned.error();
    for (const std::string& w : warnings) plan.warnings.push_back(w);
    s.owned_env = *owned;
    e = s.owned_env.get();
  }
  s.env = e;
  auto params = e->setting_params(s.setting, agents, o.obstacles.value_or(-1));
  if (!params) return params.error();
  if (o.size) params->size = *o.size;
  if (o.density) {  // a density given is the density of every scene
    params->density = *o.density;
    params->random_density = false;
  }
  if (auto st = validate_scene_params(*params); !st) return st.error();
  cfg.scene = *params;
  cfg.policy.method = *m;
  cfg.task = &task_of_setting(s.setting);

  if (Status st = load_method_model(o, **m, spec0, s); !st) return st.error();
  plan.out = o.out.value_or("runs/eval-" + spec0.name + "-" + s.setting + "-" +
                            std::to_string(cfg.scene.agents));
  plan.video = o.video.value_or("");
  return s;
}

Result<SingleEval> plan_single(const EvalOptions& o, const SingleWorld& w,
                               const std::optional<std::string>& scenario, EvalPlan& plan) {
  const std::string where = scenario ? *scenario + ": " : "";
  // the swarm keys have no meaning here: refuse them rather than ignore them
  const std::pair<const char*, bool> swarm_keys[] = {
      {"setting", o.setting.has_value()},          {"agents", o.agents.has_value()},
      {"obstacles", o.obstacles.has_value()},      {"size", o.size.has_value()},
      {"density", o.density.has_value()},          {"video", o.video.has_value()},
      {"video_case", o.video_case.has_value()},    {"urdf", o.urdf.has_value()},
      {"package_path", o.package_path.has_value()}};
  for (const auto& [key, set] : swarm_keys)
    if (set)
      return Error{where + "key '" + key + "': the single-agent world " + w.name +
                   " has one agent, a fixed map and no video (camx landscape draws its maps)"};
  if (o.method && *o.method != "cam")
    return Error{where + "key 'method': the single-agent world " + w.name +
                 " runs its MLP CAM only (method cam), got '" + *o.method + "'"};
  SingleEval p;
  p.world = &w;
  p.cases = o.cases.value_or(100);
  p.threads = o.threads.value_or(0);
  p.options.candidates = o.candidates.value_or(2000);
  p.options.max_steps = o.max_steps.value_or(256);
  p.options.seed = o.seed.value_or(0);
  p.options.invariance = true;
  if (auto st = check_counts(p.cases, p.options.candidates, p.options.max_steps, p.threads); !st)
    return st.error();
  p.model_path = o.model.value_or(default_model(w.name));
  if (!o.model && !path_exists(p.model_path)) {
    std::string stem = fs::path(p.model_path).stem().string();
    return Error{"the default model " + p.model_path + " is not there (it comes from `camx train " +
                 "scenarios/train/train_" + stem + ".yaml`); pass --model PATH"};
  }
  auto m = load_mlp_cam(p.model_path);
  if (!m) return m.error();
  if (m->env != w.name)
    return Error{p.model_path + ": the model was trained for env '" + m->env + "', not '" + w.name +
                 "'"};
  if (m->p.input_dim != w.feature_dim || m->p.action_dim != w.action_dim)
    return Error{p.model_path + ": input_dim " + std::to_string(m->p.input_dim) + " / action_dim " +
                 std::to_string(m->p.action_dim) + " do not match env '" + w.name + "' (" +
                 std::to_string(w.feature_dim) + " / " + std::to_string(w.action_dim) + ")"};
  p.model = std::move(*m);
  if (o.threshold && !std::isfinite(*o.threshold))
    return Error{"--threshold must be a finite number"};
  if (o.threshold) p.model.threshold = static_cast<float>(*o.threshold);
  p.options.threshold = p.model.threshold;
  plan.out = o.out.value_or("runs/eval-" + w.name);
  return p;
}

}  // namespace

std::string shipped_model_file(const std::string& name, const std::vector<std::string>& roots) {
  return shipped_file("scenarios/models/" + name, roots);
}

std::string shipped_model_file(const std::string& name) {
  return shipped_model_file(name, shipped_roots());
}

Result<EvalOptions> merged_options(const EvalRequest& a) {
  EvalOptions o;
  if (a.scenario) {
    auto f = read_scenario(*a.scenario);
    if (!f) return f.error();
    o = std::move(*f);
  }
  o.merge(a.flags);
  return o;
}

Status check_run_memory(const Env& env, const EvalConfig& cfg, int scenes_held, int traces,
                        uint64_t extra) {
  const int workers = cfg.threads > 0
                          ? cfg.threads
                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const EngineMemory m = engine_memory(env, cfg, scenes_held, workers, traces);
  extra = add_sat(extra, kProcessBytes);
  std::string what = m.text() + ", the process " + memory_text(kProcessBytes);
  if (extra > kProcessBytes) what += ", frames " + memory_text(extra - kProcessBytes);
  return check_memory(add_sat(m.total(), extra), what,
                      "lower the cases, agents, map size, density or candidates, or the threads");
}

uint64_t frame_bytes(const render::FrameOptions& o) {
  return mul_sat(static_cast<uint64_t>(std::max(o.width, 1)) * std::max(o.height, 1), 4 * 8);
}

Result<EvalPlan> plan_eval(const EvalRequest& a) {
  auto merged = merged_options(a);
  if (!merged) return merged.error();
  const EvalOptions& o = *merged;
  EvalPlan plan;
  plan.env_name = o.env.value_or(kDefaultWorld);
  plan.frames = a.frames;
  const World* w = find_world(plan.env_name);
  if (!w)
    return Error{"unknown env '" + plan.env_name + "' (available: " + world_names_text() + ")"};
  if (w->single) {
    auto p = plan_single(o, *w->single, a.scenario, plan);
    if (!p) return p.error();
    plan.world = std::make_shared<SingleEval>(std::move(*p));
  } else {
    auto p = plan_swarm(o, *w->swarm, plan);
    if (!p) return p.error();
    // the engine holds every case's scene; a video keeps one episode's states and its frames
    const EvalConfig& cfg = p->config;
    if (Status st = check_run_memory(*p->env, cfg, cfg.cases, plan.video.empty() ? 0 : 1,
                                     plan.video.empty() ? 0 : frame_bytes(plan.frames));
        !st)
      return st.error();
    plan.world = std::make_shared<SwarmEval>(std::move(*p));
  }
  // the video may not replace any input of the run
  if (const std::string e = output_is_input("--video", plan.video,
                                            {{"scenario", a.scenario.value_or("")},
                                             {"model", plan.world->model_file()},
                                             {"robot description", o.urdf.value_or("")}});
      !e.empty())
    return Error{e};
  return plan;
}

Result<const SwarmEval*> swarm_of(const EvalPlan& plan, const std::string& what) {
  if (const SwarmEval* s = plan.swarm()) return s;
  return Error{plan.env_name + " has no " + what + " (a single-agent world)"};
}

}  // namespace camx::run
