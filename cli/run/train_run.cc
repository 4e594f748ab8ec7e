#include "cli/run/train_run.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <tuple>
#include <type_traits>

#include "cli/run/output.h"
#include "core/engine/task.h"
#include "core/io/input_file.h"
#include "core/io/memory.h"
#include "core/io/output_file.h"
#include "core/io/scenario.h"
#include "core/policy/cam.h"
#include "core/policy/ddpg.h"
#include "core/policy/macbf.h"
#include "core/train/trainer.h"
#include "envs/registry.h"
#include "envs/swarm_scene.h"

namespace camx::run {

namespace {

namespace fs = std::filesystem;

constexpr double kInf = std::numeric_limits<double>::infinity();

// every config key that goes into TrainConfig: its field and the values it takes (lo <= v <=
// hi, or lo < v when lo_open), with the words of the message when it is out of range
template <class F>
void each_train_key(TrainConfig& c, F&& f) {
  f("seed", c.seed, 0, kInf, false, "");
  f("episodes", c.episodes, 0, kInf, true, "a positive integer");
  f("hidden", c.hidden, 1, 4096, false, "an integer in [1, 4096]");
  f("layers", c.layers, 1, 16, false, "an integer in [1, 16]");
  f("max_steps", c.max_steps, 0, kInf, true, "a positive integer");
  f("candidates", c.candidates, 1, 1000000, false, "an integer in [1, 1000000]");
  f("explore", c.explore, 0, 1, false, "a probability in [0, 1]");
  f("greedy_agents", c.greedy_agents, 0, 1, false, "a probability in [0, 1]");
  f("mix_greedy_agents", c.mix_greedy_agents, 0, 1, false, "a probability in [0, 1]");
  f("update_every", c.update_every, 0, kInf, true, "a positive integer");
  f("updates", c.updates, 0, kInf, false, "a non-negative integer");
  f("batch", c.batch, 0, kInf, true, "a positive integer");
  f("buffer", c.buffer, 0, kInf, true, "a positive integer");
  f("lr", c.lr, 0, kInf, true, "a positive number");
  f("weight_decay", c.weight_decay, 0, kInf, false, "a non-negative number");
  f("clip", c.clip, 0, kInf, true, "a positive number");
  f("gamma_free", c.loss.gamma_free, 0, kInf, false, "a non-negative number");
  f("gamma_danger", c.loss.gamma_danger, 0, kInf, false, "a non-negative number");
  f("gamma_pair", c.loss.gamma_pair, 0, kInf, false, "a non-negative number");
  f("lambda", c.loss.lambda, 0, kInf, false, "a non-negative number");
  f("recovery", c.recovery, 0, 1, false, "");
  f("applied_actions", c.applied_actions, 0, 1, false, "");
  f("threads", c.threads, 0, kInf, false, "a non-negative integer");
  f("threshold", c.threshold, -kInf, kInf, true, "a finite number");
  f("validate_every", c.validate_every, 0, kInf, true, "a positive integer");
  f("validation_scenes", c.validation_scenes, 1, 100000, false, "an integer in [1, 100000]");
  f("validation_free_scenes", c.validation_free_scenes, 0, 100000, false,
    "an integer in [0, 100000]");
  f("validation_max_steps", c.validation_max_steps, 0, kInf, true, "a positive integer");
  f("mix_every", c.mix_every, 0, kInf, true, "a positive integer");
  f("plateau_patience", c.plateau_patience, 0, kInf, false, "a non-negative integer");
  f("plateau_factor", c.plateau_factor, 0, 1, true, "a number in (0, 1]");
  f("min_lr", c.min_lr, 0, kInf, false, "a non-negative number");
  f("alternate", c.alternate, 0, kInf, true, "a positive integer");
  f("noise", c.noise, 0, 10, false, "a number in [0, 10]");
  f("warmup", c.warmup, 0, kInf, false, "a non-negative integer");
}

// the options' values moved into cfg, each checked against its range => "" or the message
std::string apply_options(const std::string& file, const TrainOptions& o, TrainConfig& cfg) {
  std::string error;
  TrainOptions::visit(
      [&](const char* key, const char*, auto& opt) {
        using O = typename std::decay_t<decltype(opt)>::value_type;
        if (!opt || !error.empty()) return;
        // (two steps: clang discards a nested generic lambda's branch only on its own type)
        if constexpr (std::is_arithmetic_v<O>)
          each_train_key(cfg, [&](const char* k, auto& field, double lo, double hi, bool lo_open,
                                  const char* expected) {
            using T = std::decay_t<decltype(field)>;
            if (std::strcmp(k, key) != 0) return;
            if constexpr (std::is_arithmetic_v<T>) {
              const double v = static_cast<double>(*opt);
              const bool ok = std::isfinite(v) ? (lo_open ? v > lo : v >= lo) && v <= hi
                                               : std::is_integral_v<O>;
              if (!ok && *expected) {
                error = file + ": key '" + key + "': expected " + expected + ", got " +
                        std::to_string(*opt);
                return;
              }
              field = static_cast<T>(*opt);
            }
          });
      },
      o);
  return error;
}

}  // namespace

std::string train_progress_text(int episode, int episodes, double rate, double unsafe,
                                double success, double loss, double lr) {
  char line[200];
  std::snprintf(line, sizeof line,
                "episodes %d/%d  %.1f episodes/s  unsafe %.4f  success %.3f  loss %.4f  lr %.2g  "
                "ETA %.0fs",
                episode, episodes, rate, unsafe, success, loss, lr,
                (episodes - episode) / std::max(rate, 1e-9));
  return line;
}

namespace {

// An estimate of a training run's memory: its replay buffers (CAM: free and danger samples;
// DDPG: transitions of two states; MACBF: free and danger states), a mini-batch's activations
// and gradients through the network, the training and validation scenes
Status check_train_memory(const TrainConfig& cfg, const Env& env) {
  const EnvSpec& s = env.spec();
  const uint64_t n = static_cast<uint64_t>(std::max(cfg.scene.agents, 1));
  const uint64_t state = n * 4 * (2 * s.state_dim + s.pos_dim + s.action_dim) + 128;
  const bool transitions = cfg.method->learned() && cfg.method->learned()->second_reads_action();
  const uint64_t per_sample = transitions ? 2 * state : state;
  const uint64_t buffers = mul_sat(mul_sat(transitions ? 1 : 2, cfg.buffer), per_sample);
  // a graph of n agents with ~8 edges each through `layers` layers of width `hidden`: values,
  // gradients and the tape, for both sets of a batch (and the next states of MACBF)
  const uint64_t edges = n * 8 + n;
  const uint64_t batch = mul_sat(mul_sat(static_cast<uint64_t>(cfg.batch) * 4, edges),
                                 mul_sat(static_cast<uint64_t>(cfg.hidden) * cfg.layers, 4 * 6));
  const uint64_t scenes = mul_sat(static_cast<uint64_t>(cfg.validation_scenes),
                                  env.scene_memory(cfg.validation_scene).episode) +
                          env.scene_memory(cfg.scene).episode + env.scene_memory(cfg.scene).making;
  const uint64_t total = add_sat(add_sat(buffers, batch), add_sat(scenes, kProcessBytes));
  return check_memory(total,
                      "buffers " + memory_text(buffers) + ", a batch " + memory_text(batch) +
                          ", scenes " + memory_text(scenes) + ", the process " +
                          memory_text(kProcessBytes),
                      "lower 'buffer', 'batch', 'hidden' or 'validation_scenes'");
}

// the learned baseline a training key belongs to (LearnedMethod::own_train_keys)
std::string own_key_method(const std::string& key) {
  for (const Method* m : methods())
    if (const LearnedMethod* l = m->learned())
      for (const std::string& k : l->own_train_keys())
        if (k == key) return l->name();
  return "";
}

}  // namespace

namespace {

// the keys every trainer reads, the method and the world => plan.config, plan.world
Status plan_common(const std::string& f, const TrainOptions& o, TrainPlan& plan) {
  TrainConfig& cfg = plan.config;
  if (const std::string msg = apply_options(f, o, cfg); !msg.empty()) return Error{msg};
  if (cfg.validation_free_scenes > cfg.validation_scenes)
    return Error{f + ": key 'validation_free_scenes': expected at most validation_scenes (" +
                 std::to_string(cfg.validation_scenes) + "), got " +
                 std::to_string(cfg.validation_free_scenes)};
  if (o.agents && *o.agents <= 0)
    return Error{f + ": key 'agents': expected a positive integer, got " +
                 std::to_string(*o.agents)};
  if (o.validation_agents && *o.validation_agents <= 0)
    return Error{f + ": key 'validation_agents': expected a positive integer, got " +
                 std::to_string(*o.validation_agents)};
  if (o.method) {
    auto m = find_method(*o.method);
    if (!m || !is_trained(**m))
      return Error{f + ": key 'method': expected cam, ddpg or macbf (what is trained), got '" +
                   *o.method + "'"};
    cfg.method = *m;
  }
  if (o.select) {
    auto sel = parse_selection(*o.select);
    if (!sel)
      return Error{f + ": key 'select': expected safety or safety+success, got '" + *o.select +
                   "'"};
    cfg.select = *sel;
  }
  // keys of one learned baseline only
  const std::pair<const char*, bool> own[] = {{"alternate", o.alternate.has_value()},
                                              {"noise", o.noise.has_value()},
                                              {"warmup", o.warmup.has_value()}};
  for (const auto& [key, given] : own)
    if (given)
      if (const std::string owner = own_key_method(key); owner != cfg.method->name())
        return Error{f + ": key '" + key + "': applies to method " + owner + " only"};
  cfg.env = o.env.value_or(kDefaultWorld);
  plan.world = find_world(cfg.env);
  if (!plan.world)
    return Error{f + ": key 'env': unknown env '" + cfg.env + "' (expected one of " +
                 world_names_text() + ")"};
  if (o.mix_density && !o.mix_setting)
    return Error{f + ": key 'mix_density' needs key 'mix_setting'"};
  if (o.mix_density && !(std::isfinite(*o.mix_density) && *o.mix_density >= 0))
    return Error{f + ": key 'mix_density': expected a non-negative number, got " +
                 std::to_string(*o.mix_density)};
  return Ok{};
}

// a single-agent world's run: the keys of the swarm envs refused
Status check_single_keys(const std::string& f, const TrainOptions& o, const TrainConfig& cfg) {
  if (cfg.method != &cam_method())
    return Error{f + ": key 'method': the single-agent world " + cfg.env + " trains MLP CAMs only"};
  if (o.setting || o.agents || o.mix_setting || o.validation_setting || o.validation_agents ||
      cfg.validation_free_scenes > 0)
    return Error{f + ": key '" +
                 (o.setting              ? "setting"
                  : o.agents             ? "agents"
                  : o.mix_setting        ? "mix_setting"
                  : o.validation_setting ? "validation_setting"
                  : o.validation_agents  ? "validation_agents"
                                         : "validation_free_scenes") +
                 "': the single-agent world " + cfg.env +
                 " validates on its evaluation starts (there are no settings)"};
  if (o.greedy_agents)
    return Error{f + ": key 'greedy_agents': the single-agent world " + cfg.env +
                 " has no other agents"};
  if (o.init)
    return Error{f + ": key 'init': the single-agent world " + cfg.env +
                 " trains its MLP CAMs from random weights"};
  if (o.urdf || o.package_path)
    return Error{f + ": key '" + (o.urdf ? "urdf" : "package_path") + "': the single-agent world " +
                 cfg.env + " has no robot description"};
  if (o.select)
    return Error{f + ": key 'select': the single-agent world " + cfg.env +
                 " ranks validations by collisions, goals missed and states leaving the "
                 "admissible set"};
  return Ok{};
}

// a swarm env's run: its robot description, the method's fit, the training scenes and
// the initial weights
Status plan_swarm_scenes(const std::string& f, const TrainOptions& o, TrainPlan& plan) {
  TrainConfig& cfg = plan.config;
  // (a registry env lives as long as the program; an env with the config's description is owned)
  plan.env = std::shared_ptr<const Env>(std::shared_ptr<const Env>(), plan.world->swarm);
  if (o.urdf || o.package_path) {
    if (!o.urdf) return Error{f + ": key 'package_path' needs key 'urdf'"};
    auto owned =
        env_with_robot(*plan.world->swarm, *o.urdf, o.package_path.value_or(""), &plan.warnings);
    if (!owned) return Error{f + ": key 'urdf': " + owned.error().message};
    plan.env = *owned;
    cfg.robot_description = *o.urdf;
  }
  const Env& env = *plan.env;
  if (auto st = method_applies(*cfg.method, env.spec()); !st)
    return Error{f + ": key 'method': " + st.error().message};
  // keys of CAM training only: the key, whether it is given, what it gives
  const std::tuple<const char*, bool, const char*> cam_only[] = {
      {"recovery", cfg.recovery, "recovery labels are"},
      {"applied_actions", cfg.applied_actions, "actions recorded as applied are"},
      {"init", o.init.has_value(), "initial weights from a file are"},
      {"mix_setting", o.mix_setting.has_value(), "a second training setting is"},
      {"greedy_agents", cfg.greedy_agents > 0, "agents that ignore phi are"},
      {"mix_greedy_agents", o.mix_greedy_agents.has_value(), "agents that ignore phi are"}};
  if (cfg.method != &cam_method())
    for (const auto& [key, given, what] : cam_only)
      if (given) return Error{f + ": key '" + key + "': " + what + " a CAM training option"};
  auto tp = env.setting_params(o.setting.value_or("train"), o.agents.value_or(-1), -1);
  if (!tp)
    return Error{f + ": key '" + (o.agents ? "agents" : "setting") + "': " + tp.error().message};
  if (auto st = validate_scene_params(*tp); !st)
    return Error{f + ": key 'agents': " + st.error().message};
  cfg.scene = *tp;
  if (auto st = method_applies(*cfg.method, env.spec(), tp->agents); !st)
    return Error{f + ": key '" + (o.agents ? "agents" : "setting") + "': " + st.error().message};
  // uniform candidates unless asked (SPEC section 7): with the ur5's straight step in the rollouts
  // its training was worse (README "UR5 arms")
  cfg.preferred_candidate = o.preferred_candidate.value_or(false);
  if (o.init) {
    auto m = load_cam_model(*o.init);
    if (!m) return Error{f + ": key 'init': " + m.error().message};
    const EnvSpec& es = env.spec();
    if (m->env != es.name || m->hidden != cfg.hidden || m->layers != cfg.layers ||
        m->edge_dim != es.edge_dim || m->action_dim != es.action_dim)
      return Error{f + ": key 'init': " + *o.init + " is a CAM of env " + m->env + ", hidden " +
                   std::to_string(m->hidden) + ", layers " + std::to_string(m->layers) +
                   "; this run trains env " + cfg.env + ", hidden " + std::to_string(cfg.hidden) +
                   ", layers " + std::to_string(cfg.layers)};
    cfg.init = std::make_shared<const CamModel>(std::move(*m));
    cfg.init_file = *o.init;
  }
  return Ok{};
}

// the second training setting, the validation scenes and the memory the run needs
Status plan_mix_and_validation(const std::string& f, const TrainOptions& o, TrainPlan& plan) {
  TrainConfig& cfg = plan.config;
  const Env& env = *plan.env;
  const SceneParams* tp = &cfg.scene;
  if (o.mix_every && !o.mix_setting) return Error{f + ": key 'mix_every' needs key 'mix_setting'"};
  if (o.mix_greedy_agents && !o.mix_setting)
    return Error{f + ": key 'mix_greedy_agents' needs key 'mix_setting'"};
  if (o.mix_setting) {
    auto mp = env.setting_params(*o.mix_setting, o.agents.value_or(tp->agents), -1);
    if (!mp) return Error{f + ": key 'mix_setting': " + mp.error().message};
    if (o.mix_density) {
      if (mp->min_obstacles >= 0)
        return Error{f + ": key 'mix_density': setting " + *o.mix_setting +
                     " places a count of obstacles, not a density"};
      mp->density = *o.mix_density;
      mp->random_density = false;
    }
    if (auto st = validate_scene_params(*mp); !st)
      return Error{f + ": key '" + (o.mix_density ? "mix_density" : "mix_setting") +
                   "': " + st.error().message};
    cfg.mix_scene = *mp;
    if (!o.mix_every) cfg.mix_every = 2;
  }
  if (cfg.recovery && !env.spec().measures_penetration)
    return Error{f + ": key 'recovery': the " + cfg.env +
                 " env does not measure penetration (recovery labels need it; " +
                 env_names_with(&EnvSpec::measures_penetration) + " do)"};
  if (cfg.preferred_candidate)
    if (auto st = preferred_action_applies(env.spec()); !st)
      return Error{f + ": key 'preferred_candidate': " + st.error().message};
  // the validation scenes: the env's validation setting by default
  const std::string vs = o.validation_setting.value_or(env.spec().validation_setting);
  auto vp = env.setting_params(vs, o.validation_agents.value_or(env.defaults(vs).agents), -1);
  if (!vp) return Error{f + ": key 'validation_setting': " + vp.error().message};
  if (auto st = validate_scene_params(*vp); !st)
    return Error{f + ": key 'validation_agents': " + st.error().message};
  if (auto st = method_applies(*cfg.method, env.spec(), vp->agents); !st)
    return Error{f + ": key 'validation_agents': " + st.error().message};
  cfg.validation_scene = *vp;
  if (Status st = check_train_memory(cfg, env); !st) return Error{f + ": " + st.error().message};
  return Ok{};
}

}  // namespace

Result<TrainPlan> plan_train(const TrainRequest& a) {
  auto loaded = read_train_config(a.config);
  if (!loaded) return loaded.error();
  TrainOptions o = *loaded;
  if (a.episodes) o.episodes = a.episodes;
  if (a.threads) o.threads = a.threads;
  const std::string& f = a.config;
  TrainPlan plan;
  plan.request = a;
  if (Status st = plan_common(f, o, plan); !st) return st.error();
  if (plan.world->single) {
    if (Status st = check_single_keys(f, o, plan.config); !st) return st.error();
    return plan;
  }
  if (Status st = plan_swarm_scenes(f, o, plan); !st) return st.error();
  if (Status st = plan_mix_and_validation(f, o, plan); !st) return st.error();
  return plan;
}

namespace {

// a trained model with the metadata of SPEC: arch, seed, episodes, version, its validation
TensorFile described(TensorFile m, const Trainer& trainer, const TrainConfig& cfg,
                     const std::optional<ValidationSummary>& v) {
  m.metadata["arch"] = trainer.arch();
  m.metadata["seed"] = std::to_string(cfg.seed);
  m.metadata["episodes"] = std::to_string(trainer.episode());
  m.metadata["camx_version"] = CAMX_VERSION;
  if (v) {
    m.metadata["validation_episode"] = std::to_string(v->episode);
    m.metadata["validation_safety_rate"] = std::to_string(1.0 - v->unsafe_rate);
    m.metadata["validation_success_rate"] = std::to_string(v->success_rate);
    if (v->leaving_share)
      m.metadata["validation_leaving_share"] = std::to_string(*v->leaving_share);
    else
      m.metadata["validation_reward"] = std::to_string(v->reward);
  }
  return m;
}

struct RunFiles {
  fs::path state, log, model, last;
  explicit RunFiles(const fs::path& out)
      : state(out / "state.safetensors"),
        log(out / "train_log.csv"),
        model(out / "model.safetensors"),
        last(out / "checkpoint.safetensors") {}
};

// --resume: the trainer restored from the state file, the log cut back to its episode => the
// seconds the run spent before
Result<double> resume_run(Trainer& trainer, const TrainPlan& plan, const RunFiles& files,
                          const RunHooks& hooks) {
  if (!trainer.resumable())
    return Error{"--resume: single-agent runs (" + plan.config.env +
                 ") take minutes and are not checkpointed for resuming; start over with --force"};
  auto state = read_safetensors(files.state.string());
  if (!state) return Error{"--resume: " + state.error().message};
  if (auto st = trainer.restore(*state, files.state.string()); !st) return st.error();
  const double wall_before = std::strtod(state->metadata["wall_s"].c_str(), nullptr);
  // rows written after the checkpoint are redone: keep the header and the rows up to it
  std::ifstream in(files.log);
  if (!in) return Error{"--resume: cannot read " + files.log.string()};
  std::string kept, line;
  for (int n = 0; std::getline(in, line); ++n) {
    if (n > 0 && std::atol(line.c_str()) > trainer.episode()) break;
    kept += line + "\n";
  }
  std::string err;
  if (!write_atomic(files.log, kept, err)) return Error{"--resume: cannot rewrite the log: " + err};
  hooks.say("resuming " + files.state.string() + " at episode " +
            std::to_string(trainer.episode()));
  return wall_before;
}

// a new run: refused over another run's files (unless --force), the folder and the log's header
RunStatus start_run(const Trainer& trainer, const TrainRequest& a, const RunFiles& files) {
  const fs::path& held = trainer.resumable() ? files.state : files.model;
  if (path_exists(held) && !a.force)
    return bad_input(a.out + " already holds a training run (" + held.string() + "); pass " +
                     (trainer.resumable() ? "--resume to continue it or --force" : "--force") +
                     " to start over");
  std::error_code ec;
  fs::create_directories(a.out, ec);
  if (ec) return bad_input("cannot write to the output directory " + a.out + ": " + ec.message());
  std::string err;
  if (!write_atomic(files.log, trainer.log_header(), err)) return failed(err);
  return {};
}

// a validation's checkpoint: the best model, the latest weights, then the state that resumes
// the run
Status checkpoint(const Trainer& trainer, const TrainConfig& cfg, const RunFiles& files,
                  const ValidationSummary& v, double wall) {
  if (v.best)
    if (Status st = write_safetensors(
            files.model.string(),
            described(trainer.best_model_file(), trainer, cfg, trainer.best_summary()));
        !st)
      return st;
  if (Status st = write_safetensors(files.last.string(),
                                    described(trainer.last_model_file(), trainer, cfg, v));
      !st)
    return st;
  if (!trainer.resumable()) return Ok{};
  TensorFile state = trainer.state();
  state.metadata["wall_s"] = std::to_string(wall);
  return write_safetensors(files.state.string(), state);
}

// the status line after a round
std::string status_text(const RoundReport& r, int episodes, double rate) {
  std::string text =
      train_progress_text(r.episode, episodes, rate, r.unsafe_rate, r.success_rate, r.loss, r.lr);
  if (r.validation) {
    char line[200];
    const ValidationSummary& v = *r.validation;
    char leaving[40] = "";
    if (v.leaving_share) std::snprintf(leaving, sizeof leaving, " leaving %.4f", *v.leaving_share);
    std::snprintf(line, sizeof line, "  | validation unsafe %.4f success %.3f%s%s", v.unsafe_rate,
                  v.success_rate, leaving, v.best ? " (best)" : "");
    text += line;
  }
  return text;
}

std::string final_report(const Trainer& trainer, const RunFiles& files, double wall) {
  const auto b = trainer.best_summary();
  std::ostringstream o;
  o << "trained " << trainer.episode() << " episodes in " << static_cast<long>(wall + 0.5) << " s; "
    << files.model.string();
  if (b) {
    o << " is the checkpoint of episode " << b->episode << " (validation safety "
      << 1.0 - b->unsafe_rate << ", success " << b->success_rate;
    if (b->leaving_share) o << ", leaving " << *b->leaving_share;
    o << ")";
  }
  o << "; log " << files.log.string() << "\n";
  return o.str();
}

// The round schedule of every trainer: rounds until done, each logged; at each validation a
// checkpoint; the best model as the run's model.
RunStatus run_rounds(Trainer& trainer, const TrainPlan& plan, const RunHooks& hooks,
                     std::string& report) {
  const TrainRequest& a = plan.request;
  const TrainConfig& cfg = plan.config;
  const RunFiles files{fs::path(a.out)};
  double wall_before = 0;  // seconds spent by the run before this process (resumed runs)
  if (a.resume) {
    auto before = resume_run(trainer, plan, files, hooks);
    if (!before) return bad_input(before.error().message);
    wall_before = *before;
  } else if (RunStatus st = start_run(trainer, a, files); !st.ok()) {
    return st;
  }
  auto log = LineAppender::open(files.log.string());
  if (!log) return failed(log.error().message);
  const auto t0 = std::chrono::steady_clock::now();
  const int first_episode = trainer.episode();
  while (!trainer.done()) {
    const RoundReport r = trainer.next_round();
    // a log row the disk cannot take stops the run; the last checkpoint resumes it
    if (Status st = log->append(r.log_row); !st)
      return failed(st.error().message +
                    (trainer.resumable() ? "; --resume continues from the last checkpoint" : ""));
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (r.validation)
      if (Status st = checkpoint(trainer, cfg, files, *r.validation, wall_before + el); !st)
        return failed(st.error().message);
    if (hooks.status)
      hooks.status(status_text(r, cfg.episodes, (r.episode - first_episode) / std::max(el, 1e-9)),
                   trainer.done() || r.validation.has_value());
  }
  const double wall =
      wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // the final model is the best validation's checkpoint (it was written when it became best)
  if (!trainer.best_summary())
    if (Status st = write_safetensors(
            files.model.string(), described(trainer.best_model_file(), trainer, cfg, std::nullopt));
        !st)
      return failed(st.error().message);
  report = final_report(trainer, files, wall);
  return {};
}

}  // namespace

RunStatus run_train(const TrainPlan& plan, const RunHooks& hooks, std::string& report) {
  std::unique_ptr<Trainer> trainer = make_trainer(plan.env.get(), plan.world->single, plan.config);
  if (!trainer) return failed("no trainer for method " + std::string(plan.config.method->name()));
  return run_rounds(*trainer, plan, hooks, report);
}

}  // namespace camx::run
